// AhrsFilter and AdaptiveNoise without the simulator: options from YAML,
// initialisation from vectors with known answers, refusals, and garbage input.
#include "vn/nav/ahrs_filter.h"

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "vn/nav/rotations.h"

namespace vn::nav {
namespace {

constexpr double kDeg = 0.017453292519943295;
constexpr double kG = 9.80665;
const Eigen::Vector3d kRefField(0.21, 0.01, 0.42);  // Gauss, NED: dip 63 deg, declination 2.7 deg

bool spd(const Eigen::Matrix<double, 6, 6>& P) {
  if (!P.allFinite() || !(P - P.transpose()).isZero(0.0)) return false;
  return Eigen::LLT<Eigen::Matrix<double, 6, 6>>(P).info() == Eigen::Success;
}

TEST(AhrsOptions, DefaultsAreValidAndYamlOverridesThem) {
  EXPECT_TRUE(validate(AhrsOptions{}).ok());
  auto o = ahrsOptionsFromYaml(YAML::Load(
      "{gyro_noise_density: 1e-4, initial_heading_sigma: 0.2, mag: {base_sigma: 0.01, adaptive_gain: 0},"
      " accel: {time_constant: 3}}"));
  ASSERT_TRUE(o.ok()) << o.message();
  EXPECT_EQ(o->gyro_noise_density, 1e-4);
  EXPECT_EQ(o->initial_heading_sigma, 0.2);
  EXPECT_EQ(o->mag.base_sigma, 0.01);
  EXPECT_EQ(o->mag.adaptive_gain, 0.0);
  EXPECT_EQ(o->accel.time_constant, 3.0);
  EXPECT_EQ(o->accel.base_sigma, AhrsOptions{}.accel.base_sigma);
  // An absent mapping is all defaults.
  auto d = ahrsOptionsFromYaml(YAML::Node());
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->gyro_bias_correlation_time, AhrsOptions{}.gyro_bias_correlation_time);
}

TEST(AhrsOptions, UnknownKeysAndBadValuesAreNamed) {
  auto a = ahrsOptionsFromYaml(YAML::Load("{gyro_noise: 1}"));
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.message().find("ahrs.gyro_noise"), std::string::npos) << a.message();
  EXPECT_NE(a.message().find("gyro_noise_density"), std::string::npos) << a.message();  // what is allowed
  auto b = ahrsOptionsFromYaml(YAML::Load("{mag: {sigma: 1}}"));
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.message().find("ahrs.mag.sigma"), std::string::npos) << b.message();
  auto c = ahrsOptionsFromYaml(YAML::Load("{accel: {base_sigma: -1}}"));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("ahrs.accel.base_sigma"), std::string::npos) << c.message();
  auto d = ahrsOptionsFromYaml(YAML::Load("{initial_tilt_sigma: abc}"));
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("ahrs.initial_tilt_sigma"), std::string::npos) << d.message();
  EXPECT_NE(d.message().find("number"), std::string::npos) << d.message();
  auto e = ahrsOptionsFromYaml(YAML::Load("[1, 2]"));
  EXPECT_FALSE(e.ok());
}

// The specific force and field a still, perfect sensor sees at attitude ypr.
void perfectSensors(const Eigen::Vector3d& ypr, Eigen::Vector3d& f_b, Eigen::Vector3d& m_b) {
  const Eigen::Matrix3d C_bn = dcmFromYpr(ypr);
  f_b = C_bn * Eigen::Vector3d(0, 0, -kG);
  m_b = C_bn * kRefField;
}

TEST(AhrsFilter, InitialisesFromGravityAndFieldExactly) {
  for (const Eigen::Vector3d& ypr_deg : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(123, -20, 35),
                                        Eigen::Vector3d(-170, 60, -150), Eigen::Vector3d(45, 5, 178)}) {
    const Eigen::Vector3d ypr = ypr_deg * kDeg;
    Eigen::Vector3d f, m;
    perfectSensors(ypr, f, m);
    AhrsFilter ahrs(AhrsOptions{});
    EXPECT_FALSE(ahrs.initialized());
    ASSERT_TRUE(ahrs.initialize(f, m, kRefField).ok());
    EXPECT_TRUE(ahrs.initialized());
    const Eigen::Vector3d err =
        rotationVectorFromQuaternion(quaternionFromYpr(ypr) * ahrs.attitude().conjugate());
    EXPECT_LT(err.norm(), 1e-9) << ypr_deg.transpose();
    EXPECT_TRUE(ahrs.gyroBias().isZero());
    EXPECT_NEAR(ahrs.attitudeCovariance()(2, 2), std::pow(AhrsOptions{}.initial_heading_sigma, 2), 1e-15);
  }
}

TEST(AhrsFilter, InitialisationRefusesWhatGivesNoAttitude) {
  AhrsFilter ahrs(AhrsOptions{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d f(0, 0, -kG);
  EXPECT_FALSE(ahrs.initialize(Eigen::Vector3d::Zero(), kRefField, kRefField).ok());
  EXPECT_FALSE(ahrs.initialize(Eigen::Vector3d(nan, 0, -kG), kRefField, kRefField).ok());
  EXPECT_FALSE(ahrs.initialize(f, Eigen::Vector3d::Zero(), kRefField).ok());
  EXPECT_FALSE(ahrs.initialize(f, kRefField, Eigen::Vector3d(0, 0, 0.5)).ok());  // reference straight down
  // The measured field along gravity: no heading in it.
  const Status s = ahrs.initialize(f, Eigen::Vector3d(0, 0, 0.4), kRefField);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("heading"), std::string::npos) << s.message();
  EXPECT_FALSE(ahrs.initialized());
}

TEST(AhrsFilter, InitialiseFromAnAttitudeKeepsItAndRefusesABadCovariance) {
  AhrsFilter ahrs(AhrsOptions{});
  const Eigen::Quaterniond q = quaternionFromYpr(Eigen::Vector3d(30, 10, -5) * kDeg);
  const Eigen::Matrix3d cov = Eigen::Vector3d(1e-4, 2e-4, 3e-4).asDiagonal();
  ahrs.initialize(q, Eigen::Vector3d(1e-4, 0, 0), cov);
  EXPECT_TRUE(ahrs.attitude().isApprox(q, 1e-12));
  EXPECT_EQ(ahrs.gyroBias(), Eigen::Vector3d(1e-4, 0, 0));
  EXPECT_TRUE(ahrs.attitudeCovariance().isApprox(cov, 1e-15));
  Eigen::Matrix3d not_pd = Eigen::Matrix3d::Identity();
  not_pd(2, 2) = -1.0;
  ahrs.initialize(q, Eigen::Vector3d::Zero(), not_pd);
  EXPECT_NEAR(ahrs.attitudeCovariance()(0, 0), std::pow(AhrsOptions{}.initial_tilt_sigma, 2), 1e-15);
  EXPECT_TRUE(spd(ahrs.covariance()));
}

TEST(AhrsFilter, PropagatesAConstantRateAndRemovesTheBias) {
  AhrsFilter ahrs(AhrsOptions{});
  const Eigen::Vector3d bias(0.001, -0.002, 0.003);
  ahrs.initialize(Eigen::Quaterniond::Identity(), bias, Eigen::Matrix3d::Identity() * 1e-4);
  // 90 deg/s about body z for 1 s, measured with the bias: exactly 90 deg yaw.
  const double dt = 1.0 / 800.0;
  const Eigen::Vector3d rate(0, 0, 90.0 * kDeg);
  for (int i = 0; i < 800; ++i) ahrs.propagate((rate + bias) * dt, dt);
  const Eigen::Vector3d ypr = yprFromQuaternion(ahrs.attitude());
  EXPECT_NEAR(ypr.x(), 90.0 * kDeg, 1e-9);
  EXPECT_NEAR(ypr.y(), 0.0, 1e-9);
  EXPECT_NEAR(ypr.z(), 0.0, 1e-9);
  // Uncertainty grows with the angle random walk: + N^2 * 1 s, and the bias term.
  EXPECT_GT(ahrs.attitudeCovariance()(0, 0), 1e-4 + std::pow(AhrsOptions{}.gyro_noise_density, 2) * 0.99);
}

TEST(AhrsFilter, MagnetometerNeverChangesRollOrPitch) {
  AhrsFilter ahrs(AhrsOptions{});
  const Eigen::Vector3d ypr = Eigen::Vector3d(20, 10, -15) * kDeg;
  // Correlated uncertainty, as after manoeuvres: tilt and heading errors mixed.
  Eigen::Matrix3d cov;
  cov << 4e-4, 1e-4, 2e-4, 1e-4, 4e-4, -2e-4, 2e-4, -2e-4, 1e-2;
  ahrs.initialize(quaternionFromYpr(ypr), Eigen::Vector3d::Zero(), cov);
  Eigen::Vector3d f, m;
  perfectSensors(ypr + Eigen::Vector3d(0.2, 0, 0), f, m);  // field says 11 deg more heading
  const Eigen::Vector3d down_before = ahrs.attitude().conjugate() * Eigen::Vector3d::UnitZ();
  for (int i = 0; i < 50; ++i) ahrs.updateMag(m, kRefField);
  const Eigen::Vector3d down_after = ahrs.attitude().conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_LT((down_after - down_before).norm(), 1e-12);
  // ... while it did turn the heading.
  EXPECT_GT(yprFromQuaternion(ahrs.attitude()).x() - ypr.x(), 0.05);
  EXPECT_TRUE(spd(ahrs.covariance()));
}

TEST(AhrsFilter, AccelerometerTurnsOnlyAboutHorizontalAxes) {
  AhrsFilter ahrs(AhrsOptions{});
  const Eigen::Vector3d ypr = Eigen::Vector3d(20, 10, -15) * kDeg;
  const Eigen::Quaterniond q0 = quaternionFromYpr(ypr);
  ahrs.initialize(q0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * 1e-3);
  Eigen::Vector3d f, m;
  perfectSensors(ypr + Eigen::Vector3d(0, 0.02, 0.02), f, m);  // tilted by ~1.6 deg
  for (int i = 0; i < 200; ++i) ahrs.updateAccel(f, kG);
  // Down in body axes goes to what the accelerometer says ...
  const Eigen::Vector3d down_b = ahrs.attitude().conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_LT((down_b + f.normalized()).norm(), 1e-4);
  // ... by a rotation about horizontal NED axes only (second order aside:
  // small rotations about N and E compose to ~phi^2/2 about D).
  const Eigen::Vector3d phi = rotationVectorFromQuaternion(ahrs.attitude() * q0.conjugate());
  EXPECT_GT(phi.head<2>().norm(), 0.02);
  EXPECT_LT(std::abs(phi.z()), 0.5 * phi.head<2>().squaredNorm());
}

TEST(AhrsFilter, GarbageNeverProducesNaNAndCovarianceStaysPositiveDefinite) {
  AhrsFilter ahrs(AhrsOptions{});
  // Before initialisation everything is ignored.
  ahrs.propagate(Eigen::Vector3d(1, 2, 3), 0.01);
  ahrs.updateAccel(Eigen::Vector3d(0, 0, -kG), kG);
  EXPECT_FALSE(ahrs.initialized());
  ASSERT_TRUE(ahrs.initialize(Eigen::Vector3d(0, 0, -kG), kRefField, kRefField).ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double big = 1e300;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double specials[] = {nan, inf, -inf, big, -big, 0.0, 1e-300, -1e-300};
  auto pick = [&](int i) {
    const int k = static_cast<int>(rng() % 12);
    return k < 8 ? specials[k] : u(rng) * std::pow(10.0, (i % 7) - 2);
  };
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d v(pick(i), pick(i + 1), pick(i + 2));
    switch (i % 4) {
      case 0: ahrs.propagate(v, pick(i + 3)); break;
      case 1: ahrs.updateAccel(v, pick(i + 4)); break;
      case 2: ahrs.updateMag(v, Eigen::Vector3d(pick(i + 5), pick(i + 6), pick(i + 7))); break;
      default: ahrs.propagate(Eigen::Vector3d(u(rng), u(rng), u(rng)) * 1e-3, 1.0 / 800.0); break;
    }
    ASSERT_TRUE(ahrs.attitude().coeffs().allFinite()) << i;
    ASSERT_NEAR(ahrs.attitude().norm(), 1.0, 1e-9) << i;
    ASSERT_TRUE(ahrs.gyroBias().allFinite()) << i;
    ASSERT_TRUE(spd(ahrs.covariance())) << i << " kind " << i % 4 << "\n" << ahrs.covariance() << "\nv " << v.transpose();
  }
  // And it still works afterwards: good data brings the attitude back, at the
  // latest once the sensors have been rejected for max_rejection_time (the
  // garbage left a wrong attitude, here ~110 deg off, with a confident
  // covariance).  Measured: back within 0.1 deg after ~110 s.
  const double recovery = 150.0;  // s
  for (int i = 0; i < static_cast<int>(recovery * 100.0); ++i) {
    ahrs.propagate(Eigen::Vector3d::Zero(), 0.01);
    ahrs.updateAccel(Eigen::Vector3d(0, 0, -kG), kG);
    ahrs.updateMag(kRefField, kRefField);
  }
  const Eigen::Vector3d phi = rotationVectorFromQuaternion(ahrs.attitude());
  EXPECT_LT(phi.norm(), 0.5 * kDeg) << phi.transpose();
}

TEST(AhrsFilter, KnownDisturbancesStopTheUpdates) {
  AhrsFilter ahrs(AhrsOptions{});
  ahrs.initialize(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * 1e-2);
  const Eigen::Quaterniond q0 = ahrs.attitude();
  const Eigen::Matrix<double, 6, 6> P0 = ahrs.covariance();
  ahrs.setKnownAccelerationDisturbance(true);
  ahrs.setKnownMagneticDisturbance(true);
  Eigen::Vector3d f, m;
  perfectSensors(Eigen::Vector3d(0.3, 0.1, 0.1), f, m);
  ahrs.updateAccel(f, kG);
  ahrs.updateMag(m, kRefField);
  EXPECT_TRUE(ahrs.attitude().isApprox(q0, 0.0));
  EXPECT_EQ(ahrs.covariance(), P0);
  ahrs.setKnownAccelerationDisturbance(false);
  ahrs.updateAccel(f, kG);
  EXPECT_FALSE(ahrs.attitude().isApprox(q0, 1e-6));
}

TEST(AdaptiveNoise, StaysAtOneForNormalStatisticsAndRisesForADisturbance) {
  AdaptiveNoiseOptions o;
  AdaptiveNoise n(o);
  std::mt19937_64 rng(1);
  std::chi_squared_distribution<double> chi2(3.0);
  int inflated = 0;
  for (int i = 0; i < 10000; ++i) {
    if (n.update(chi2(rng) / 3.0, 0.01) > 1.0) ++inflated;
  }
  // Undisturbed: the average of chi2(3)/3 is 1, far below the threshold 4.
  EXPECT_LT(inflated, 10);
  // A residual 20 sigma large: within 5 attack times R is up by ~gain * (e - threshold).
  for (int i = 0; i < 25; ++i) n.update(400.0, 0.01);
  EXPECT_GT(n.scale(), 0.9 * (1.0 + o.adaptive_gain * (400.0 - o.threshold)));
  // After it ends, trust returns within a few time constants, not at once.
  n.update(1.0, 0.01);
  EXPECT_GT(n.scale(), 100.0);
  for (int i = 0; i < 2000; ++i) n.update(1.0, 0.01);  // 20 s = 10 time constants
  EXPECT_EQ(n.scale(), 1.0);
  // Non-finite statistics count as disturbed, not as NaN.
  n.update(std::numeric_limits<double>::quiet_NaN(), 0.01);
  EXPECT_TRUE(std::isfinite(n.scale()));
  EXPECT_GT(n.scale(), 1.0);
  // Gain 0: fixed R whatever happens.
  o.adaptive_gain = 0.0;
  AdaptiveNoise fixed(o);
  fixed.update(1e6, 1.0);
  EXPECT_EQ(fixed.scale(), 1.0);
}

}  // namespace
}  // namespace vn::nav
