// The IMU error model produces the datasheet's noise density and bias
// stability, measured the way datasheets define them: the (overlapping)
// Allan deviation of a long static record, computed here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "vn/sim/imu_error_model.h"

namespace vn::sim {
namespace {

constexpr double kDeg = 0.017453292519943295;
constexpr double kMg = 9.80665e-3;

// Overlapping Allan deviation of rate samples y (spacing dt) at tau = m dt.
double allanDeviation(const std::vector<double>& y, double dt, std::size_t m) {
  std::vector<double> theta(y.size() + 1, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) theta[i + 1] = theta[i] + y[i] * dt;
  const double tau = static_cast<double>(m) * dt;
  double sum = 0.0;
  const std::size_t n = theta.size() - 2 * m;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
    sum += d * d;
  }
  return std::sqrt(sum / (2.0 * tau * tau * static_cast<double>(n)));
}

ImuErrorOptions quiet() {
  ImuErrorOptions o;
  GyroErrorOptions& g = o.gyro;
  AccelErrorOptions& a = o.accel;
  g.noise_density = g.bias_instability = g.turn_on_bias_sigma = g.scale_factor_sigma = 0.0;
  g.misalignment_sigma = g.temperature_sigma = g.g_sensitivity_sigma = 0.0;
  a.noise_density = a.bias_instability = a.turn_on_bias_sigma = a.scale_factor_sigma = 0.0;
  a.misalignment_sigma = a.temperature_sigma = 0.0;
  return o;
}

struct Series {
  std::vector<double> gyro_x, accel_y, dtheta_x;
};

Series record(const ImuErrorOptions& o, double seconds, std::uint64_t seed = 9) {
  auto model = ImuErrorModel::create(o, seed);
  EXPECT_TRUE(model.ok()) << model.message();
  Series s;
  const auto n = static_cast<std::size_t>(seconds * o.rate);
  s.gyro_x.reserve(n);
  s.accel_y.reserve(n);
  ImuTruthSample truth;
  truth.dt = 1.0 / o.rate;
  for (std::size_t i = 0; i < n; ++i) {
    const ImuMeasurement m = model->apply(truth);
    s.gyro_x.push_back(m.gyro.x());
    s.accel_y.push_back(m.accel.y());
    if (i < 100000) s.dtheta_x.push_back(m.delta_theta.x());
  }
  return s;
}

TEST(ImuErrorModel, WhiteNoiseHasTheConfiguredDensity) {
  ImuErrorOptions o = quiet();
  o.gyro.noise_density = 0.0035;  // deg/s/sqrt(Hz)
  o.accel.noise_density = 0.14;   // mg/sqrt(Hz)
  const Series s = record(o, 600.0);
  const double dt = 1.0 / 800.0;
  // White noise: sigma(tau) = N / sqrt(tau).
  for (auto [m, tolerance] : {std::pair<std::size_t, double>{80, 0.03}, {800, 0.05}, {8000, 0.2}}) {
    const double tau = static_cast<double>(m) * dt;
    EXPECT_NEAR(allanDeviation(s.gyro_x, dt, m) * std::sqrt(tau), 0.0035 * kDeg, tolerance * 0.0035 * kDeg) << tau;
    EXPECT_NEAR(allanDeviation(s.accel_y, dt, m) * std::sqrt(tau), 0.14 * kMg, tolerance * 0.14 * kMg) << tau;
  }
  // The increment carries the same sample's noise: sigma = N sqrt(dt).
  double var = 0;
  for (double v : s.dtheta_x) var += v * v;
  var /= static_cast<double>(s.dtheta_x.size());
  EXPECT_NEAR(std::sqrt(var), 0.0035 * kDeg * std::sqrt(dt), 0.01 * 0.0035 * kDeg * std::sqrt(dt));
}

// The datasheet's "in-run bias stability" is the peak of the bias's Allan
// deviation.  A short correlation time (2 s) keeps the record short.
TEST(ImuErrorModel, BiasInstabilityIsTheAllanPeak) {
  ImuErrorOptions o = quiet();
  o.gyro.bias_instability = 10.0;  // deg/h
  o.gyro.bias_correlation_time = 2.0;
  o.accel.bias_instability = 0.04;  // mg
  o.accel.bias_correlation_time = 2.0;
  const Series s = record(o, 3000.0);
  const double dt = 1.0 / 800.0;
  double peak_gyro = 0, peak_accel = 0, peak_tau = 0;
  for (double tau = 0.5; tau <= 40.0; tau *= 1.12) {
    const auto m = static_cast<std::size_t>(tau / dt);
    const double g = allanDeviation(s.gyro_x, dt, m);
    if (g > peak_gyro) {
      peak_gyro = g;
      peak_tau = tau;
    }
    peak_accel = std::max(peak_accel, allanDeviation(s.accel_y, dt, m));
  }
  std::printf("Allan peak: gyro %.3f deg/h at %.2f s, accel %.4f mg\n", peak_gyro / kDeg * 3600.0,
              peak_tau, peak_accel / kMg);
  EXPECT_NEAR(peak_gyro, 10.0 * kDeg / 3600.0, 0.1 * 10.0 * kDeg / 3600.0);
  EXPECT_NEAR(peak_accel, 0.04 * kMg, 0.1 * 0.04 * kMg);
  // A first-order Markov process peaks near tau = 1.89 T.
  EXPECT_GT(peak_tau, 2.5);
  EXPECT_LT(peak_tau, 5.5);
}

TEST(ImuErrorModel, DefaultsGiveTheDatasheetNoiseAtOneSecond) {
  ImuErrorOptions o;  // all defaults; the in-run bias (T = 100 s) barely shows at 1 s
  const Series s = record(o, 300.0);
  const double dt = 1.0 / 800.0;
  EXPECT_NEAR(allanDeviation(s.gyro_x, dt, 800), 0.0035 * kDeg, 0.07 * 0.0035 * kDeg);
  EXPECT_NEAR(allanDeviation(s.accel_y, dt, 800), 0.14 * kMg, 0.07 * 0.14 * kMg);
}

TEST(ImuErrorModel, TurnOnBiasSpreadMatchesSigmaAcrossSeeds) {
  ImuErrorOptions o = quiet();
  o.gyro.turn_on_bias_sigma = 0.02;  // deg/s
  o.accel.turn_on_bias_sigma = 1.0;  // mg
  double sg = 0, sa = 0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    auto model = ImuErrorModel::create(o, seed);
    ASSERT_TRUE(model.ok());
    for (int i = 0; i < 3; ++i) {
      sg += model->state().gyro_turn_on_bias[i] * model->state().gyro_turn_on_bias[i];
      sa += model->state().accel_turn_on_bias[i] * model->state().accel_turn_on_bias[i];
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(sg / n), 0.02 * kDeg, 0.08 * 0.02 * kDeg);
  EXPECT_NEAR(std::sqrt(sa / n), 1.0 * kMg, 0.08 * kMg);
}

TEST(ImuErrorModel, ScaleMisalignmentAndGSensitivityApplyAsConfigured) {
  ImuErrorOptions o = quiet();
  Eigen::Matrix3d m;
  m << 1.001, 0.002, -0.001, 0.0005, 0.998, 0.003, -0.002, 0.001, 1.0004;
  Eigen::Matrix3d g_deg_per_g;  // deg/s per g
  g_deg_per_g << 0.01, 0, 0, 0, -0.02, 0, 0.005, 0, 0.0;
  o.gyro.scale_misalignment = m;
  o.accel.scale_misalignment = m.transpose();
  o.gyro.g_sensitivity = g_deg_per_g;
  auto model = ImuErrorModel::create(o, 1);
  ASSERT_TRUE(model.ok());
  ImuTruthSample t;
  t.w_ib_b = {0.3, -0.2, 1.1};
  t.f_b = {1.0, 2.0, -9.8};
  t.delta_theta = t.w_ib_b / 800.0;
  t.delta_v = t.f_b / 800.0;
  const ImuMeasurement out = model->apply(t);
  const Eigen::Vector3d expected_gyro = m * t.w_ib_b + g_deg_per_g * kDeg / 9.80665 * t.f_b;
  EXPECT_LT((out.gyro - expected_gyro).norm(), 1e-15);
  EXPECT_LT((out.accel - m.transpose() * t.f_b).norm(), 1e-14);
  EXPECT_LT((out.delta_theta - expected_gyro / 800.0).norm(), 1e-17);
}

TEST(ImuErrorModel, TemperatureDriftIsLinearAboutTheReference) {
  ImuErrorOptions o = quiet();
  o.gyro.temperature_sigma = 0.001;
  auto model = ImuErrorModel::create(o, 4);
  ASSERT_TRUE(model.ok());
  ImuTruthSample t;
  t.temperature = 25.0;
  const Eigen::Vector3d at25 = model->apply(t).gyro;
  t.temperature = 35.0;
  const Eigen::Vector3d at35 = model->apply(t).gyro;
  t.temperature = 45.0;
  const Eigen::Vector3d at45 = model->apply(t).gyro;
  EXPECT_LT(at25.norm(), 1e-18);
  EXPECT_GT(at35.norm(), 1e-7);
  EXPECT_LT((at45 - 2.0 * at35).norm(), 1e-18);
}

TEST(ImuErrorModel, OutputsSaturateAtTheRange) {
  ImuErrorOptions o = quiet();
  auto model = ImuErrorModel::create(o, 1);
  ASSERT_TRUE(model.ok());
  ImuTruthSample t;
  t.w_ib_b = {100.0, -100.0, 0.0};   // rad/s, beyond 2000 deg/s
  t.f_b = {0.0, 0.0, -300.0};        // beyond 16 g
  const ImuMeasurement out = model->apply(t);
  EXPECT_DOUBLE_EQ(out.gyro.x(), 2000.0 * kDeg);
  EXPECT_DOUBLE_EQ(out.gyro.y(), -2000.0 * kDeg);
  EXPECT_DOUBLE_EQ(out.accel.z(), -16.0 * 9.80665);
}

TEST(ImuErrorModel, SameSeedSameBytesOtherSeedOtherBytes) {
  auto run = [](std::uint64_t seed) {
    auto model = ImuErrorModel::create(ImuErrorOptions{}, seed);
    std::vector<double> out;
    ImuTruthSample t;
    t.f_b = {0, 0, -9.8};
    for (int i = 0; i < 5000; ++i) {
      const ImuMeasurement m = model->apply(t);
      out.insert(out.end(), {m.gyro.x(), m.gyro.y(), m.gyro.z(), m.accel.x(), m.accel.y(), m.accel.z(),
                             m.delta_theta.x(), m.delta_v.z()});
    }
    return out;
  };
  const auto a = run(42), b = run(42), c = run(43);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
}

TEST(ImuErrorModel, RejectsNegativeNoiseAndSingularMatrices) {
  ImuErrorOptions o;
  o.gyro.noise_density = -1.0;
  auto bad = ImuErrorModel::create(o, 1);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("imu.gyro"), std::string::npos) << bad.message();
  ImuErrorOptions s;
  s.accel.scale_misalignment = Eigen::Matrix3d::Zero();
  auto singular = ImuErrorModel::create(s, 1);
  ASSERT_FALSE(singular.ok());
  EXPECT_NE(singular.message().find("imu.accel.scale_misalignment"), std::string::npos) << singular.message();
}

}  // namespace
}  // namespace vn::sim
