// vn-report --nav --truth: the accuracy of an i2Nav .nav result against a
// truth .nav, on records built with known errors.
#include "vn/report/nav_file_accuracy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace vn::report {
namespace {

using estimator::I2navNavRecord;

// 200 Hz for `seconds`, heading north-east at 10 m/s near 45 deg N.
std::vector<I2navNavRecord> truthTrack(double seconds) {
  std::vector<I2navNavRecord> t;
  for (int k = 0; k < static_cast<int>(seconds * 200); ++k) {
    I2navNavRecord r;
    r.week = 2399;
    r.time = 345618.0 + k * 0.005;
    r.latitude_deg = 45.0 + k * 1e-7;
    r.longitude_deg = 7.5 + k * 1e-7;
    r.height = 300.0;
    r.velocity_ned = Eigen::Vector3d(7.0, 7.0, 0.0);
    r.yaw_deg = 45.0;
    r.pitch_deg = 1.0;
    r.roll_deg = -2.0;
    t.push_back(r);
  }
  return t;
}

TEST(NavFileAccuracy, KnownOffsetsGiveTheirRms) {
  const auto truth = truthTrack(20.0);
  std::vector<I2navNavRecord> result = truth;
  // 1 m north (a degree of latitude at 45 deg, 300 m: M + h = 111 137.0 m), 0.5 m
  // high, 0.1 m/s east, yaw +0.2 deg, pitch -0.05 deg; week 0 as KF-GINS writes.
  const double deg_per_m_north = 1.0 / 111137.013;
  for (auto& r : result) {
    r.week = 0;
    r.latitude_deg += deg_per_m_north;
    r.height += 0.5;
    r.velocity_ned.y() += 0.1;
    r.yaw_deg += 0.2;
    r.pitch_deg -= 0.05;
  }
  auto a = navFileAccuracy("run.nav", result, truth);
  ASSERT_TRUE(a) << a.message();
  EXPECT_EQ(a->samples, static_cast<int>(truth.size()));
  EXPECT_NEAR(a->horizontal_rms_m, 1.0, 1e-3);
  EXPECT_NEAR(a->vertical_rms_m, 0.5, 1e-3);
  EXPECT_NEAR(a->velocity_rms_mps, 0.1, 1e-9);
  EXPECT_NEAR(a->horizontal_velocity_rms_mps, 0.1, 1e-9);  // the offset is east
  EXPECT_NEAR(a->yaw_rms_deg, 0.2, 1e-6);
  EXPECT_NEAR(a->pitch_rms_deg, 0.05, 1e-6);
  EXPECT_NEAR(a->roll_rms_deg, 0.0, 1e-6);
  EXPECT_LT(a->position_within_3sigma, 0.0) << "a .nav has no sigma";
}

// A result at 100 Hz against a 200 Hz truth: every result epoch is scored;
// the skip leaves out the first seconds of the truth.
TEST(NavFileAccuracy, SkipsTheStartAndScoresEachResultEpoch) {
  const auto truth = truthTrack(20.0);
  std::vector<I2navNavRecord> result;
  for (std::size_t i = 1; i < truth.size(); i += 2) result.push_back(truth[i]);
  for (std::size_t i = 0; i < result.size(); ++i)
    if (result[i].time < truth.front().time + 5.0) result[i].height += 100.0;  // alignment garbage
  NavFileScoreOptions o;
  o.skip_s = 5.0;
  auto a = navFileAccuracy("run.nav", result, truth, o);
  ASSERT_TRUE(a) << a.message();
  EXPECT_EQ(a->samples, 1500);  // 15 s at 100 Hz
  EXPECT_NEAR(a->vertical_rms_m, 0.0, 1e-6);
}

TEST(NavFileAccuracy, RecordsOfAnotherRunAreAnErrorSayingSo) {
  const auto truth = truthTrack(5.0);
  auto later = truthTrack(5.0);
  for (auto& r : later) r.time += 3600.0;
  auto a = navFileAccuracy("run.nav", later, truth);
  ASSERT_FALSE(a);
  EXPECT_NE(a.message().find("no result epoch lies inside the truth's span"), std::string::npos) << a.message();
  EXPECT_FALSE(navFileAccuracy("run.nav", truth, {}));
}

}  // namespace
}  // namespace vn::report
