// lcm-spy, headless under Xvfb, decodes the stack's channels with
// build/lcmtypes.jar: LCM's own Spy class runs in tests/ops/SpyProbe.java,
// which reads the Spy window's channel table (Type column: the vn type, not
// "?? fingerprint"; Undecodable column: 0).
#include <gtest/gtest.h>

#include "ops_support.h"

namespace {
using namespace vn::ops::testing;

bool haveXvfb() { return run("command -v xvfb-run && command -v java").find("xvfb-run") != std::string::npos; }

TEST(LcmSpy, DecodesTheStacksChannelsUnderXvfb) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run or java missing (apt-get install xvfb xauth default-jdk-headless)";
  const std::string port = uniquePath("ops_spy");
  const std::string url = uniqueLcm(61);
  Process sim(kSim, {"--port", port, "--scenario", "drive", "--speed", "1", "--lcm-url", url, "--duration", "300"});
  ASSERT_TRUE(waitForPath(port, std::chrono::seconds(10))) << "vn-sim made no pty at " << port;
  // VN200_TIME goes out for every packet only when asked (vn-driver --help).
  Process driver(kDriver, {"--port", port, "--lcm-url", url, "--time-every-packet"});

  const std::string cp = "/usr/share/java/lcm.jar:/usr/share/java/jchart2d.jar:" + kBin + "/lcmtypes.jar";
  int status = -1;
  const std::string out =
      run("timeout 90 xvfb-run -a java -Djava.net.preferIPv4Stack=true -Xmx256m -cp " + quote(cp) + " " +
              quote(kSrc + "/tests/ops/SpyProbe.java") + " " + quote(url) +
              " 45 VN200_IMU VN200_GNSS VN200_INS VN200_TIME VN200_STATUS SIM_TRUTH",
          &status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("DECODED 6 of 6"), std::string::npos) << out;
  // The Type column names our types.
  for (const char* row : {"ROW VN200_IMU imu_t ", "ROW VN200_STATUS status_t ", "ROW SIM_TRUTH sim_truth_t "})
    EXPECT_NE(out.find(row), std::string::npos) << row << " in\n" << out;
  EXPECT_EQ(out.find("??"), std::string::npos) << "a channel lcm-spy could not decode:\n" << out;
}

}  // namespace
