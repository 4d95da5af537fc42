# scripts/demo's summary: the two rows of vn-report's accuracy table
# (formatAccuracyTable, tools/vn/report/accuracy.cc) side by side.  The
# columns are found by position after the row's name; the order is
# samples, horiz RMS, horiz max, vert RMS, vel RMS, hvel RMS, yaw RMS, pitch,
# roll, att max, in 3sig (tests/report/demo_summary_test.cc runs this file on
# the table's own output, so a new column cannot shift the figures unseen).
# Usage: awk -v scenario=drive -f accuracy-summary.awk accuracy.txt
/^vn-estimator \(INS_STATE\)/ { for (i = 1; i <= 11; i++) h[i] = $(i + 2); have_h = 1 }
/^device INS \(VN200_INS\)/ { for (i = 1; i <= 11; i++) d[i] = $(i + 3); have_d = 1 }
END {
  print "Which solution is which (both scored against SIM_TRUTH, the simulated true motion):"
  print "  vn-estimator (INS_STATE)  the host INS: vn-estimator on VN200_IMU + VN200_GNSS from vn-driver over LCM"
  print "  device INS (VN200_INS)    the VN-200\047s own onboard INS (vn-sim runs the same navigator on the"
  print "                            device\047s sensors, without the serial link), read back by vn-driver"
  if (have_h && have_d) {
    printf "  RMS, host vs device:  horizontal %s vs %s m, vertical %s vs %s m, velocity %s vs %s m/s (horizontal %s vs %s),\n", h[2], d[2], h[4], d[4], h[5], d[5], h[6], d[6]
    printf "                        yaw %s vs %s deg, pitch %s vs %s deg, roll %s vs %s deg\n", h[7], d[7], h[8], d[8], h[9], d[9]
  }
  if (scenario == "drive") {
    print "  vn-sim\047s default GNSS error is correlated (Gauss-Markov, 60 s, 1.5 m horizontal): a loosely coupled"
    print "  filter follows it, so about 1.5-2 m horizontal is the figure both can reach on this drive."
  }
}
