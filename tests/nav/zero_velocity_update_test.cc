// The stationary detector against IMU samples of known statistics, and the
// zero-velocity measurement model.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <yaml-cpp/yaml.h>

#include "vn/nav/navigator.h"
#include "vn/nav/rotations.h"
#include "vn/nav/zero_velocity_update.h"

namespace vn::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = 9.80665;
// VN-200 datasheet densities (the navigator's defaults) in SI, at 800 Hz.
constexpr double kGyroDensity = 0.0035 * kDeg;     // rad/s/sqrt(Hz)
constexpr double kAccelDensity = 0.14e-3 * kG;     // m/s^2/sqrt(Hz)
constexpr double kDt = 1.0 / 800.0;

struct Imu {
  std::mt19937_64 rng{7};
  std::normal_distribution<double> n{0.0, 1.0};
  Eigen::Vector3d noise(double density) { return Eigen::Vector3d(n(rng), n(rng), n(rng)) * density / std::sqrt(kDt); }
};

// At rest the statistic is chi-square-like with 3 + 3 (N-1)/N degrees of
// freedom per sample over N: about 6, and the detector calls it still.
TEST(StationaryDetector, AtRestTheStatisticIsSixAndTheImuIsStill) {
  StationaryDetector d(kGyroDensity, kAccelDensity, 0.5, 1.3);
  Imu imu;
  const Eigen::Vector3d f_rest(0.02, -0.01, -kG);  // a small tilt: only the spread about the mean counts
  int windows = 0, still = 0;
  double sum = 0.0;
  for (int k = 0; k < 800 * 60; ++k) {
    if (d.add(imu.noise(kGyroDensity), f_rest + imu.noise(kAccelDensity), kDt)) {
      ++windows;
      still += d.still();
      sum += d.statistic();
    }
  }
  ASSERT_EQ(windows, 120);
  EXPECT_NEAR(sum / windows, 6.0, 0.1);
  EXPECT_EQ(still, windows) << "threshold 1.3 x 6 = 7.8 is 10 sigma of T (0.17) above its mean at 400 samples";
}

// Motion raises it: a slow turn, or the vibration of a moving car.
TEST(StationaryDetector, RotationOrVibrationIsNotStill) {
  Imu imu;
  const Eigen::Vector3d f_rest(0.0, 0.0, -kG);
  {
    StationaryDetector d(kGyroDensity, kAccelDensity, 0.5, 1.3);
    const Eigen::Vector3d turn(0.0, 0.0, 0.1 * kDeg);  // 0.1 deg/s: |w|^2 / sg^2 = 1.0 more
    int windows = 0, still = 0;
    for (int k = 0; k < 800 * 10; ++k) {
      if (d.add(turn + imu.noise(kGyroDensity), f_rest + imu.noise(kAccelDensity), kDt)) {
        ++windows;
        still += d.still();
      }
    }
    EXPECT_EQ(windows, 20);
    EXPECT_EQ(still, 20) << "the limit: 0.1 deg/s still reads as rest at ratio 1.3 (the earth's rate is 0.004 deg/s)";
  }
  {
    StationaryDetector d(kGyroDensity, kAccelDensity, 0.5, 1.3);
    const Eigen::Vector3d turn(0.0, 0.0, 0.2 * kDeg);  // |w|^2 / sg^2 = 4.1 more: T about 10
    int still = 0;
    for (int k = 0; k < 800 * 10; ++k) {
      if (d.add(turn + imu.noise(kGyroDensity), f_rest + imu.noise(kAccelDensity), kDt)) still += d.still();
    }
    EXPECT_EQ(still, 0);
  }
  {
    StationaryDetector d(kGyroDensity, kAccelDensity, 0.5, 1.3);
    // A 17 Hz vertical vibration of 0.1 m/s^2 amplitude: variance 0.005 against the noise's 0.0015 per axis.
    int still = 0;
    for (int k = 0; k < 800 * 10; ++k) {
      const Eigen::Vector3d vib(0.0, 0.0, 0.1 * std::sin(2.0 * std::numbers::pi * 17.0 * k * kDt));
      if (d.add(imu.noise(kGyroDensity), f_rest + vib + imu.noise(kAccelDensity), kDt)) still += d.still();
    }
    EXPECT_EQ(still, 0);
  }
}

TEST(StationaryDetector, ResetStartsAWindowOver) {
  StationaryDetector d(kGyroDensity, kAccelDensity, 0.5, 1.3);
  Imu imu;
  for (int k = 0; k < 300; ++k) EXPECT_FALSE(d.add(imu.noise(kGyroDensity), imu.noise(kAccelDensity), kDt));
  d.reset();
  EXPECT_FALSE(d.still());
  int closed_at = -1;
  for (int k = 0; k < 800 && closed_at < 0; ++k) {
    if (d.add(imu.noise(kGyroDensity), imu.noise(kAccelDensity), kDt)) closed_at = k + 1;
  }
  EXPECT_EQ(closed_at, 400) << "0.5 s at 800 Hz after the reset, not counting the 300 samples before it";
}

TEST(ZeroVelocityUpdate, InnovationIsTheVelocityAndTheJacobianPicksIt) {
  InsState s;
  s.q_nb = quaternionFromYpr(Eigen::Vector3d(30.0 * kDeg, 2.0 * kDeg, -1.0 * kDeg));
  s.v_n = Eigen::Vector3d(0.12, -0.05, 0.01);
  const Measurement<3> m = zeroVelocityMeasurement(s, 0.01);
  EXPECT_EQ(m.dz, s.v_n);
  // dv = v_computed - v_true with v_true = 0: H dx must give dz for dx = (0, v, 0...).
  ErrorVector dx = ErrorVector::Zero();
  dx.segment<3>(ekf::kVel) = s.v_n;
  EXPECT_LE((m.H * dx - m.dz).norm(), 1e-15);
  EXPECT_EQ(m.H.leftCols<ekf::kVel>().norm() + m.H.rightCols<ekf::kStates - ekf::kAtt>().norm(), 0.0);
  EXPECT_DOUBLE_EQ(m.R(0, 0), 1e-4);
  EXPECT_DOUBLE_EQ(m.R(2, 2), 1e-4);
  EXPECT_DOUBLE_EQ(m.R(0, 1), 0.0);
}

TEST(ZeroVelocityUpdate, OffByDefaultAndReadFromYaml) {
  const NavigatorOptions d;
  EXPECT_FALSE(d.zero_velocity);
  auto o = navigatorOptionsFromYaml(YAML::Load(
      "{zero_velocity: true, zero_velocity_window: 1.0, zero_velocity_threshold: 2.0, zero_velocity_sigma: 0.02, "
      "zero_velocity_max_speed: 0.3}"));
  ASSERT_TRUE(o.ok()) << o.message();
  EXPECT_TRUE(o->zero_velocity);
  EXPECT_EQ(o->zero_velocity_window, 1.0);
  EXPECT_EQ(o->zero_velocity_threshold, 2.0);
  EXPECT_EQ(o->zero_velocity_sigma, 0.02);
  EXPECT_EQ(o->zero_velocity_max_speed, 0.3);
  auto bad = navigatorOptionsFromYaml(YAML::Load("{zero_velocity_window: 0}"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("zero_velocity_window"), std::string::npos) << bad.message();
}

}  // namespace
}  // namespace vn::nav
