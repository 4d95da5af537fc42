// The i2Nav / KF-GINS text formats: writer -> reader round trips, the layouts
// of that project (7-column IMU, 7/13-column .pos, 11-column .nav), and bad
// lines reported as file:line with what was expected.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "vn/estimator/i2nav_format.h"

namespace vn::estimator {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(I2navImu, RoundTripIsExact) {
  std::vector<nav::ImuSample> in(5);
  for (std::size_t i = 0; i < in.size(); ++i) {
    in[i].time = 345600.0 + 0.005 * static_cast<double>(i);
    in[i].delta_theta = {1.234567890123e-5 * static_cast<double>(i + 1), -3.3e-6, 0.1 / 3.0};
    in[i].delta_v = {0.01 / 7.0, -2.5e-4, -0.049033 * static_cast<double>(i)};
  }
  std::stringstream text;
  for (const auto& s : in) writeI2navImu(text, s);
  auto out = readI2navImu(text, "imu.txt");
  ASSERT_TRUE(out) << out.message();
  ASSERT_EQ(out->size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ((*out)[i].time, in[i].time);
    EXPECT_EQ((*out)[i].delta_theta, in[i].delta_theta);
    EXPECT_EQ((*out)[i].delta_v, in[i].delta_v);
    // dt from the times; the first record's is the second's.
    const std::size_t j = i == 0 ? 1 : i;
    EXPECT_DOUBLE_EQ((*out)[i].dt, in[j].time - in[j - 1].time);
  }
}

TEST(I2navImu, CommasCommentsBlankLinesAndTheOdometerColumn) {
  std::stringstream text(
      "# t dthx dthy dthz dvx dvy dvz\n"
      "\n"
      "100.000, 1e-5, 2e-5, 3e-5, 0.001, 0.002, -0.049\n"
      "  100.005\t1e-5 2e-5 3e-5 0.001 0.002 -0.049 12.5\r\n"
      "100.010 1e-5 2e-5 3e-5 0.001 0.002 -0.049\n");
  auto out = readI2navImu(text, "imu.txt");
  ASSERT_TRUE(out) << out.message();
  ASSERT_EQ(out->size(), 3u);
  EXPECT_DOUBLE_EQ((*out)[1].time, 100.005);
  EXPECT_DOUBLE_EQ((*out)[2].delta_v.z(), -0.049);
  EXPECT_NEAR((*out)[2].dt, 0.005, 1e-12);
}

TEST(I2navImu, GapsKeepTheNominalInterval) {
  // KF-GINS: an interval of 0.1 s or more is a gap, not a sample period.
  std::stringstream text("1.000 0 0 0 0 0 0\n1.005 0 0 0 0 0 0\n3.000 0 0 0 0 0 0\n");
  auto out = readI2navImu(text, "imu.txt");
  ASSERT_TRUE(out);
  EXPECT_NEAR((*out)[2].dt, 0.005, 1e-12);
}

void expectImuError(const std::string& text, const std::string& needle) {
  std::stringstream in(text);
  auto out = readI2navImu(in, "imu.txt");
  ASSERT_FALSE(out) << text;
  EXPECT_NE(out.message().find(needle), std::string::npos) << out.message();
}

TEST(I2navImu, BadLinesNameFileLineAndWhatWasExpected) {
  expectImuError("1.0 0 0 0 0 0 0\n# c\n1.005 0 0 0 0 0\n", "imu.txt:3: 6 fields; expected 7");
  expectImuError("1.0 0 0 0 0 0 0\n1.005 0 0 x 0 0 0\n", "imu.txt:2: field 4 'x' is not a finite number");
  expectImuError("1.0 0 0 0 0 0 0\n1.005 0 0 nan 0 0 0\n", "imu.txt:2: field 4 'nan'");
  expectImuError("1.0 0 0 0 0 0 0\n1.005 0 0 1e5000 0 0 0\n", "imu.txt:2: field 4");
  expectImuError("1.0 0 0 0 0 0 0\n1.0 0 0 0 0 0 0\n", "imu.txt:2: time");
  expectImuError("1.0 0 0 0 0 0 0\n0.5 0 0 0 0 0 0\n", "strictly increasing");
  expectImuError("1.0 0 0 0 0 0 0\n", "at least 2");
  expectImuError("1.0 0 0 0 0 0 0 0 0\n", "imu.txt:1: 9 fields");
  expectImuError("1.0 0 0 0 0 0 0x\n", "imu.txt:1: field 7 '0x'");
}

TEST(I2navImu, MissingFileIsNamed) {
  auto out = readI2navImuFile("/nonexistent/imu.txt");
  ASSERT_FALSE(out);
  EXPECT_NE(out.message().find("/nonexistent/imu.txt"), std::string::npos);
}

TEST(I2navGnss, SevenColumnsRoundTripExactly) {
  nav::GnssSample g;
  g.time = 345600.2;
  g.latitude = 30.4447873311 * kPi / 180.0;
  g.longitude = 114.4718632828 * kPi / 180.0;
  g.height = 20.899;
  g.position_sigma = {0.005, 0.004, 0.008};
  std::stringstream text;
  writeI2navGnss(text, g);
  auto out = readI2navGnss(text, "gnss.pos", 9);
  ASSERT_TRUE(out) << out.message();
  ASSERT_EQ(out->size(), 1u);
  const auto& r = out->front();
  EXPECT_EQ(r.time, g.time);
  EXPECT_DOUBLE_EQ(r.latitude, g.latitude);
  EXPECT_DOUBLE_EQ(r.longitude, g.longitude);
  EXPECT_EQ(r.height, g.height);
  EXPECT_EQ(r.position_sigma, g.position_sigma);
  EXPECT_FALSE(r.has_velocity);
  EXPECT_EQ(r.fix, 3);
  EXPECT_EQ(r.num_sats, 9);
}

TEST(I2navGnss, ThirteenColumnsCarryVelocityAndSigmasInThatOrder) {
  // t lat lon h vN vE vD sN sE sD svN svE svD
  std::stringstream text("10.0 45.0 7.5 300.0 1.5 -2.5 0.25 1.1 1.2 2.9 0.05 0.06 0.04\n");
  auto out = readI2navGnss(text, "gnss.pos");
  ASSERT_TRUE(out) << out.message();
  const auto& r = out->front();
  EXPECT_DOUBLE_EQ(r.latitude, kPi / 4.0);
  EXPECT_DOUBLE_EQ(r.longitude, 7.5 * kPi / 180.0);
  EXPECT_DOUBLE_EQ(r.height, 300.0);
  ASSERT_TRUE(r.has_velocity);
  EXPECT_EQ(r.velocity_ned, Eigen::Vector3d(1.5, -2.5, 0.25));
  EXPECT_EQ(r.position_sigma, Eigen::Vector3d(1.1, 1.2, 2.9));
  EXPECT_DOUBLE_EQ(r.velocity_sigma, 0.06);  // the largest axis
  EXPECT_EQ(r.num_sats, 0);                  // unknown by default
  // And back out in the 13-column form.
  std::stringstream again;
  writeI2navGnss(again, r);
  auto back = readI2navGnss(again, "again.pos");
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->front().velocity_ned, r.velocity_ned);
  EXPECT_EQ(back->front().position_sigma, r.position_sigma);
}

void expectGnssError(const std::string& text, const std::string& needle) {
  std::stringstream in(text);
  auto out = readI2navGnss(in, "gnss.pos");
  ASSERT_FALSE(out) << text;
  EXPECT_NE(out.message().find(needle), std::string::npos) << out.message();
}

TEST(I2navGnss, BadLinesNameFileLineAndWhatWasExpected) {
  expectGnssError("1 45 7 300 1 1\n", "gnss.pos:1: 6 fields; expected 7");
  expectGnssError("1 45 7 300 1 1 1 2\n", "gnss.pos:1: 8 fields");
  expectGnssError("1 45 7 300 1 1 1\n2 95 7 300 1 1 1\n", "gnss.pos:2: latitude");
  expectGnssError("1 45 7 300 1 0 1\n", "gnss.pos:1: position sigmas must be > 0");
  expectGnssError("1 45 7 300 1 1 1\n1 45 7 300 1 1 1\n", "gnss.pos:2: time");
  expectGnssError("1 45 7 300 0 0 0 1 1 1 0 1 1\n", "gnss.pos:1: velocity sigmas");
  expectGnssError("1 45 seven 300 1 1 1\n", "gnss.pos:1: field 3 'seven'");
}

TEST(I2navNav, ElevenColumnsInKfGinsOrder) {
  I2navNavRecord r;
  r.week = 2400;
  r.time = 345600.125;
  r.latitude_deg = 30.4447873311;
  r.longitude_deg = -114.4718632828;
  r.height = 20.8991;
  r.velocity_ned = {1.2345, -0.5, 0.0125};
  r.roll_deg = 1.25;
  r.pitch_deg = -2.5;
  r.yaw_deg = 179.999999;
  std::stringstream text;
  writeI2navNav(text, r);
  // week t lat lon h vN vE vD roll pitch yaw, as KF-GINS' navfile.
  EXPECT_EQ(text.str(),
            "2400 345600.125000 30.4447873311 -114.4718632828 20.8991 1.2345 -0.5000 0.0125 1.250000 -2.500000 "
            "179.999999\n");
  auto out = readI2navNav(text, "out.nav");
  ASSERT_TRUE(out) << out.message();
  const auto& b = out->front();
  EXPECT_EQ(b.week, 2400);
  EXPECT_DOUBLE_EQ(b.time, r.time);
  EXPECT_NEAR(b.latitude_deg, r.latitude_deg, 0.5e-10);
  EXPECT_NEAR(b.longitude_deg, r.longitude_deg, 0.5e-10);
  EXPECT_NEAR(b.height, r.height, 0.5e-4);
  EXPECT_NEAR((b.velocity_ned - r.velocity_ned).norm(), 0.0, 1e-4);
  EXPECT_NEAR(b.roll_deg, 1.25, 0.5e-6);
  EXPECT_NEAR(b.pitch_deg, -2.5, 0.5e-6);
  EXPECT_NEAR(b.yaw_deg, 179.999999, 0.5e-6);
}

TEST(I2navNav, FromSolutionInDegreesRollPitchYaw) {
  nav::NavSolution s;
  s.time = 12.5;
  s.latitude = kPi / 6.0;
  s.longitude = -kPi / 3.0;
  s.height = 99.5;
  s.velocity_ned = {3, 4, 5};
  s.ypr = {kPi / 2.0, -kPi / 18.0, kPi / 36.0};  // yaw 90, pitch -10, roll 5 deg
  const I2navNavRecord r = navRecordFromSolution(s, 7);
  EXPECT_EQ(r.week, 7);
  EXPECT_DOUBLE_EQ(r.time, 12.5);
  EXPECT_DOUBLE_EQ(r.latitude_deg, 30.0);
  EXPECT_DOUBLE_EQ(r.longitude_deg, -60.0);
  EXPECT_DOUBLE_EQ(r.height, 99.5);
  EXPECT_DOUBLE_EQ(r.yaw_deg, 90.0);
  EXPECT_DOUBLE_EQ(r.pitch_deg, -10.0);
  EXPECT_DOUBLE_EQ(r.roll_deg, 5.0);
}

TEST(I2navNav, BadLinesNameFileLine) {
  std::stringstream short_line("0 1 2 3 4 5 6 7 8 9\n");
  auto a = readI2navNav(short_line, "x.nav");
  ASSERT_FALSE(a);
  EXPECT_NE(a.message().find("x.nav:1: 10 fields; expected 11"), std::string::npos) << a.message();
  std::stringstream bad_week("0.5 1 2 3 4 5 6 7 8 9 10\n");
  auto b = readI2navNav(bad_week, "x.nav");
  ASSERT_FALSE(b);
  EXPECT_NE(b.message().find("x.nav:1: week"), std::string::npos) << b.message();
}

}  // namespace
}  // namespace vn::estimator
