// Replay of i2Nav / KF-GINS text files.
#include <gtest/gtest.h>

#include <sstream>

#include "vn/sim/replay.h"

namespace vn::sim {
namespace {

TEST(Replay, ReadsImuIncrementsAndDerivesIntervals) {
  std::istringstream in(
      "# t dthx dthy dthz dvx dvy dvz\n"
      "100.000 1e-5 -2e-5 3e-5 0.001 -0.002 -0.049\n"
      "100.005,2e-5,0,0,0,0,-0.049\n"
      "\n"
      "100.010\t0 0 0\t0 0 -0.049\r\n");
  auto r = readReplayImu(in, "imu.txt");
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->size(), 3u);
  EXPECT_NEAR((*r)[0].dt, 0.005, 1e-12);  // first interval taken from the second
  EXPECT_NEAR((*r)[2].dt, 0.005, 1e-12);
  EXPECT_DOUBLE_EQ((*r)[0].delta_theta.y(), -2e-5);
  EXPECT_DOUBLE_EQ((*r)[1].delta_theta.x(), 2e-5);
  const ImuMeasurement m = replayMeasurement((*r)[0]);
  // Averages over the interval (100.005 - 100.000 is 0.005 only to ~1e-14 in doubles).
  EXPECT_NEAR(m.accel.z(), -0.049 / 0.005, 1e-9);
  EXPECT_NEAR(m.gyro.x(), 1e-5 / 0.005, 1e-14);
  EXPECT_EQ(m.delta_v, (*r)[0].delta_v);
  EXPECT_FALSE(replayTruth(100.0).valid);
}

TEST(Replay, ImuErrorsNameTheLineAndTheFormat) {
  auto check = [](const std::string& text, const std::string& want) {
    std::istringstream in(text);
    auto r = readReplayImu(in, "imu.txt");
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.message().find(want), std::string::npos) << r.message();
  };
  check("1 0 0 0 0 0 0\n2 0 0 0 0 0\n", "imu.txt line 2: 6 columns; expected 7");
  check("1 0 0 0 0 0 0\n2 0 0 0 0 0 x\n", "line 2: column 7 is not a number");
  check("1 0 0 0 0 0 0\n1 0 0 0 0 0 0\n", "strictly increasing");
  check("1 0 0 0 0 0 0\n", "at least 2");
}

TEST(Replay, ReadsGnssPositions) {
  std::istringstream in(
      "357000.0 30.4447873 114.4718015 20.899 0.005 0.004 0.008\n"
      "357001.0 30.4447874 114.4718016 20.901 0.005 0.004 0.008 0.1 0.2 -0.1 0.02 0.02 0.03\n");
  auto r = readReplayGnss(in, "gnss.pos");
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->size(), 2u);
  EXPECT_NEAR((*r)[0].latitude, 30.4447873 * 0.017453292519943295, 1e-15);
  EXPECT_DOUBLE_EQ((*r)[0].sigma_ned.z(), 0.008);
  EXPECT_FALSE((*r)[0].has_velocity);
  EXPECT_TRUE((*r)[1].has_velocity);
  EXPECT_DOUBLE_EQ((*r)[1].velocity_ned.y(), 0.2);
  const GnssFix f = replayFix((*r)[1]);
  EXPECT_EQ(f.fix, GnssFixType::k3D);
  EXPECT_DOUBLE_EQ(f.height, 20.901);
  std::istringstream bad("1 95 0 0 1 1 1\n");
  auto e = readReplayGnss(bad, "gnss.pos");
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("gnss.pos line 1: latitude"), std::string::npos) << e.message();
  std::istringstream short_line("1 30 114 20\n");
  auto s = readReplayGnss(short_line, "gnss.pos");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("expected 7"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace vn::sim
