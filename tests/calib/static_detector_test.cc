// Static intervals from the accelerometer variance (Tedaldi et al.): a
// synthetic signal with rests and movements at known sample indices.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "vn/calib/static_detector.h"

namespace vn::calib {
namespace {

// 100 Hz: 0-30 s rest, then 5 cycles of 2 s movement (a 1 Hz swing of 2 m/s^2) and 5 s rest.
Vector3Series restsAndMoves() {
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.01);
  Vector3Series s;
  int k = 0;
  auto add = [&](int n, bool moving) {
    for (int i = 0; i < n; ++i, ++k) {
      const double swing = moving ? 2.0 * std::sin(2.0 * std::numbers::pi * i / 100.0) : 0.0;
      s.push_back(k * 0.01, Eigen::Vector3d(swing + noise(rng), noise(rng), 9.8 + noise(rng)));
    }
  };
  add(3000, false);
  for (int c = 0; c < 5; ++c) {
    add(200, true);
    add(500, false);
  }
  return s;
}

TEST(StaticDetector, FindsEveryRestWithItsIndices) {
  const Vector3Series s = restsAndMoves();
  StaticDetectorOptions o;
  o.initial_static_duration = 20.0;
  auto d = StaticDetector::create(s, o);
  ASSERT_TRUE(d.ok()) << d.message();
  const auto iv = d->intervals();
  ASSERT_EQ(iv.size(), 6u);
  // The window is 1 s (half width 50 samples): a rest is found up to 50
  // samples short at each end, never longer than it is.
  EXPECT_EQ(iv[0].start, 0u);
  EXPECT_LE(iv[0].end, 3000u);
  EXPECT_GE(iv[0].end, 2950u);
  for (int c = 0; c < 5; ++c) {
    const std::size_t rest_start = 3000 + static_cast<std::size_t>(c) * 700 + 200, rest_end = rest_start + 500;
    EXPECT_GE(iv[static_cast<std::size_t>(c) + 1].start, rest_start) << c;
    EXPECT_LE(iv[static_cast<std::size_t>(c) + 1].start, rest_start + 50) << c;
    EXPECT_LE(iv[static_cast<std::size_t>(c) + 1].end, rest_end) << c;
    EXPECT_GE(iv[static_cast<std::size_t>(c) + 1].end, rest_end - 50) << c;
  }
  // Noise 0.01 per axis: the variance magnitude is sqrt(3) * 1e-4.
  EXPECT_NEAR(d->initialVarianceMagnitude(), std::sqrt(3.0) * 1e-4, 0.1 * std::sqrt(3.0) * 1e-4);
  const auto means = intervalMeans(s, iv);
  ASSERT_EQ(means.size(), 6u);
  EXPECT_NEAR(means[3](2), 9.8, 0.005);
}

TEST(StaticDetector, MinimumDurationDropsShortRests) {
  const Vector3Series s = restsAndMoves();
  StaticDetectorOptions o;
  o.initial_static_duration = 20.0;
  o.min_interval_duration = 4.5;  // longer than a 5 s rest shrunk by the window at both ends
  auto d = StaticDetector::create(s, o);
  ASSERT_TRUE(d.ok()) << d.message();
  // Left: the initial rest, and the last rest, which the end of the
  // recording does not shrink (the window is clipped there, not widened).
  const auto iv = d->intervals();
  ASSERT_EQ(iv.size(), 2u);
  EXPECT_EQ(iv[0].start, 0u);
  EXPECT_EQ(iv[1].end, s.size());
}

TEST(StaticDetector, BadInputIsAnError) {
  const Vector3Series s = restsAndMoves();
  StaticDetectorOptions o;
  o.initial_static_duration = 100.0;  // the recording lasts 65 s
  auto d = StaticDetector::create(s, o);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("not longer than its initial static period"), std::string::npos) << d.message();

  o = {};
  o.initial_static_duration = 20.0;
  o.window_duration = 0.01;  // one sample
  d = StaticDetector::create(s, o);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("fewer than 3 samples"), std::string::npos) << d.message();

  o = {};
  o.threshold_multiple = -1.0;
  d = StaticDetector::create(s, o);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("must be > 0"), std::string::npos) << d.message();

  Vector3Series flat;
  for (int k = 0; k < 10000; ++k) flat.push_back(k * 0.01, Eigen::Vector3d(0, 0, 9.8));
  o = {};
  d = StaticDetector::create(flat, o);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("zero variance"), std::string::npos) << d.message();

  Vector3Series two;
  two.push_back(0.0, Eigen::Vector3d::Zero());
  two.push_back(0.01, Eigen::Vector3d::Zero());
  d = StaticDetector::create(two, o);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("2 samples"), std::string::npos) << d.message();
}

}  // namespace
}  // namespace vn::calib
