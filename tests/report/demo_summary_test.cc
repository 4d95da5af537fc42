// scripts/demo's side-by-side summary (scripts/demo.d/accuracy-summary.awk)
// reads vn-report's accuracy table by column position: run it on the table's
// own output, with a different figure in every column, so a column added to
// formatAccuracyTable cannot shift the demo's figures unseen (the hvel column
// once made it print the horizontal velocity as "yaw").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../ctl/run_program.h"
#include "../driver/sim_process.h"
#include "vn/report/accuracy.h"

namespace vn::report {
namespace {

Accuracy row(std::string name, double base) {
  Accuracy a;
  a.name = std::move(name);
  a.samples = 100;
  a.horizontal_rms_m = base + 0.001;
  a.horizontal_max_m = base + 0.002;
  a.vertical_rms_m = base + 0.003;
  a.velocity_rms_mps = base + 0.004;
  a.horizontal_velocity_rms_mps = base + 0.005;
  a.yaw_rms_deg = base + 0.006;
  a.pitch_rms_deg = base + 0.007;
  a.roll_rms_deg = base + 0.008;
  a.attitude_max_deg = base + 0.009;
  a.position_within_3sigma = 0.5;
  return a;
}

TEST(DemoSummary, PrintsEachFigureOfBothRowsUnderItsName) {
  const std::string dir = vn::driver::testing::uniquePath("demo_summary");
  std::filesystem::create_directories(dir);
  const std::string table = dir + "/accuracy.txt";
  {
    std::ofstream out(table);
    out << formatAccuracyTable({row("vn-estimator (INS_STATE)", 1.0), row("device INS (VN200_INS)", 2.0)});
  }
  const auto run = vn::ctl::testing::runProgram(
      "/usr/bin/awk",
      {"-v", "scenario=drive", "-f", std::string(VN_SOURCE_DIR) + "/scripts/demo.d/accuracy-summary.awk", table});
  ASSERT_EQ(run.exit, 0) << run.err;
  const std::string& s = run.out;
  EXPECT_NE(s.find("horizontal 1.001 vs 2.001 m, vertical 1.003 vs 2.003 m, velocity 1.004 vs 2.004 m/s "
                   "(horizontal 1.005 vs 2.005)"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("yaw 1.006 vs 2.006 deg, pitch 1.007 vs 2.007 deg, roll 1.008 vs 2.008 deg"), std::string::npos)
      << s;
  EXPECT_NE(s.find("Gauss-Markov"), std::string::npos) << "the drive's note on correlated GNSS: " << s;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vn::report
