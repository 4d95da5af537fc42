// Magnetometer, barometer and GNSS models against the manual's definitions
// and independent references (standard-atmosphere tables, geometry).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "vn/nav/wgs84.h"
#include "vn/sim/baro_model.h"
#include "vn/sim/gnss_model.h"
#include "vn/sim/mag_model.h"
#include "vn/sim/scenario.h"
#include "vn/sim/static_scenario.h"

namespace vn::sim {
namespace {

constexpr double kDeg = 0.017453292519943295;

// The device's compensation X = C (M - B) with C = S^-1 undoes the model exactly.
TEST(MagModel, UserCompensationWithInverseSoftIronUndoesTheDistortion) {
  MagOptions o;
  o.noise = 0.0;
  auto mag = MagModel::create(o, 1);
  ASSERT_TRUE(mag.ok());
  const Eigen::Vector3d m_b(0.21, -0.05, 0.43);
  const Eigen::Vector3d raw = mag->measure(m_b);
  EXPECT_GT((raw - m_b).norm(), 0.01);  // the default installation does distort
  const Eigen::Vector3d x = mag->compensationMatrix() * (raw - mag->hardIron());
  EXPECT_LT((x - m_b).norm(), 1e-14);
  EXPECT_LT((mag->compensationMatrix() * mag->softIron() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
}

TEST(MagModel, NoiseHasTheConfiguredRms) {
  MagOptions o;
  o.hard_iron.setZero();
  o.soft_iron.setIdentity();
  auto mag = MagModel::create(o, 2);
  ASSERT_TRUE(mag.ok());
  double sum = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) sum += (mag->measure(Eigen::Vector3d::Zero())).squaredNorm();
  EXPECT_NEAR(std::sqrt(sum / (3.0 * n)), 0.0015, 0.0015 * 0.01);
}

TEST(MagModel, RejectsASingularSoftIron) {
  MagOptions o;
  o.soft_iron = Eigen::Matrix3d::Zero();
  auto mag = MagModel::create(o, 1);
  ASSERT_FALSE(mag.ok());
  EXPECT_NE(mag.message().find("mag.soft_iron"), std::string::npos) << mag.message();
}

// US Standard Atmosphere 1976 table values (geopotential altitude).
TEST(BaroModel, StandardAtmosphereMatchesTheTable) {
  EXPECT_NEAR(standardAtmospherePressure(0.0), 101.325, 1e-9);
  EXPECT_NEAR(standardAtmospherePressure(1000.0), 89.8746, 0.0005);
  EXPECT_NEAR(standardAtmospherePressure(5000.0), 54.0199, 0.0005);
  EXPECT_NEAR(standardAtmospherePressure(11000.0), 22.6321, 0.0005);
  EXPECT_NEAR(standardAtmospherePressure(20000.0), 5.47489, 0.0005);
  for (double h : {-300.0, 0.0, 812.5, 10999.0, 15000.0}) {
    EXPECT_NEAR(pressureAltitude(standardAtmospherePressure(h)), h, 1e-6) << h;
  }
}

TEST(BaroModel, BiasAndNoiseAsConfigured) {
  BaroOptions o;
  o.bias = 0.04;
  o.noise = 0.003;
  auto baro = BaroModel::create(o, 3);
  ASSERT_TRUE(baro.ok());
  double sum = 0, sum2 = 0;
  const int n = 50000;
  for (int i = 0; i < n; ++i) {
    const double e = baro->measure(95.0, 20.0).pressure - 95.0;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.04, 0.0001);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.003, 0.003 * 0.02);
}

struct StaticRun {
  std::vector<GnssFix> fixes;
  std::vector<TruthState> truth_at_fix;
};

StaticRun runGnss(const GnssOptions& g, double duration, double heading_deg = 0.0) {
  ScenarioOptions o;
  o.duration = duration;
  auto gen = TruthGenerator::create(makeStaticMotion(o, {heading_deg, 0.0, 0.0}), o);
  auto gnss = GnssModel::create(g, 5);
  EXPECT_TRUE(gen.ok() && gnss.ok());
  StaticRun run;
  std::vector<TruthState> history{gen->current().truth};
  if (auto f = gnss->update(gen->current().truth)) run.fixes.push_back(*f);
  while (!gen->done()) {
    const TruthState& t = gen->step().truth;
    history.push_back(t);
    if (auto f = gnss->update(t)) run.fixes.push_back(*f);
  }
  for (const GnssFix& f : run.fixes) run.truth_at_fix.push_back(history[static_cast<std::size_t>(std::lround(f.time * 800.0))]);
  return run;
}

TEST(GnssModel, FiveHertzWithLatencyAndScheduledOutage) {
  GnssOptions g;
  g.outages = {{10.0, 5.0}};
  const StaticRun run = runGnss(g, 30.0);
  ASSERT_EQ(run.fixes.size(), 150u);  // epochs 0.0 .. 29.8 s delivered 50 ms later
  int no_fix = 0;
  for (std::size_t i = 0; i < run.fixes.size(); ++i) {
    const GnssFix& f = run.fixes[i];
    EXPECT_NEAR(f.time, 0.2 * static_cast<double>(i), 1e-9);
    EXPECT_NEAR(f.delivery_time - f.time, 0.05, 1e-12);
    const bool in_outage = f.time >= 10.0 - 1e-9 && f.time < 15.0 - 1e-9;
    EXPECT_EQ(f.fix == GnssFixType::kNoFix, in_outage) << f.time;
    if (in_outage) {
      ++no_fix;
      EXPECT_LT(f.num_sats, 4);
    } else {
      EXPECT_EQ(f.fix, GnssFixType::k3D);
      EXPECT_GE(f.num_sats, 9);
      EXPECT_LE(f.num_sats, 15);
    }
  }
  EXPECT_EQ(no_fix, 25);
}

// The antenna sits at the lever arm: facing east (yaw 90), an antenna 1 m
// forward and 2 m above the IMU (Z down: -2) is 1 m east and 2 m higher.
TEST(GnssModel, LeverArmPlacesTheAntenna) {
  GnssOptions g;
  g.horizontal_sigma = g.vertical_sigma = g.velocity_noise = 0.0;
  g.antenna_offset = {1.0, 0.0, -2.0};
  const StaticRun run = runGnss(g, 2.0, 90.0);
  ASSERT_FALSE(run.fixes.empty());
  const GnssFix& f = run.fixes.back();
  const TruthState& t = run.truth_at_fix.back();
  const double r_m = nav::meridianRadius(t.latitude) + t.height;
  const double r_n = nav::primeVerticalRadius(t.latitude) + t.height;
  EXPECT_NEAR((f.latitude - t.latitude) * r_m, 0.0, 1e-6);
  EXPECT_NEAR((f.longitude - t.longitude) * r_n * std::cos(t.latitude), 1.0, 1e-6);
  EXPECT_NEAR(f.height - t.height, 2.0, 1e-9);
  EXPECT_LT(f.velocity_ned.norm(), 1e-3);  // only the earth rate moves it (r x w_ie ~ 1e-4 m/s)
}

TEST(GnssModel, PositionErrorIsGaussMarkovWithTheConfiguredSigmaAndCorrelation) {
  GnssOptions g;
  g.horizontal_sigma = 1.5;
  g.vertical_sigma = 2.5;
  g.position_correlation_time = 1.0;  // short, so a few thousand fixes are independent enough
  g.latency = 0.0;
  auto gnss = GnssModel::create(g, 8);
  ASSERT_TRUE(gnss.ok());
  TruthState t;
  t.latitude = 0.7;
  std::vector<double> n, d;
  for (int k = 0; k < 20000; ++k) {
    t.time = k / 5.0;
    auto f = gnss->update(t);
    ASSERT_TRUE(f.has_value());
    n.push_back(f->position_error_ned.x());
    d.push_back(f->position_error_ned.z());
  }
  auto stats = [](const std::vector<double>& x, double& sigma, double& rho) {
    double s2 = 0, c = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      s2 += x[i] * x[i];
      if (i) c += x[i] * x[i - 1];
    }
    sigma = std::sqrt(s2 / static_cast<double>(x.size()));
    rho = c / s2;
  };
  double sigma_n, rho_n, sigma_d, rho_d;
  stats(n, sigma_n, rho_n);
  stats(d, sigma_d, rho_d);
  EXPECT_NEAR(sigma_n, 1.5, 0.1);
  EXPECT_NEAR(sigma_d, 2.5, 0.17);
  EXPECT_NEAR(rho_n, std::exp(-0.2), 0.02);  // lag 0.2 s at T = 1 s
  EXPECT_NEAR(rho_d, std::exp(-0.2), 0.02);
}

TEST(TimeWindow, StartColonDurationTextOfOutagesAndUnplugs) {
  auto ok = parseTimeWindow("120:30.5");
  ASSERT_TRUE(ok.ok());
  EXPECT_DOUBLE_EQ(ok->start, 120.0);
  EXPECT_DOUBLE_EQ(ok->duration, 30.5);
  EXPECT_TRUE(ok->contains(120.0));
  EXPECT_TRUE(ok->contains(150.4));
  EXPECT_FALSE(ok->contains(150.5));
  EXPECT_FALSE(ok->contains(119.9));
  for (const char* bad : {"120-30", "x:3", "10:", "10:-1", ":5", "10:5s", "-1:5", "10:0", "1e999:5", "10:5:3"}) {
    auto r = parseTimeWindow(bad);
    EXPECT_FALSE(r.ok()) << bad;
    if (!r.ok()) {
      EXPECT_NE(r.message().find("start:duration"), std::string::npos) << r.message();
    }
  }
}

}  // namespace
}  // namespace vn::sim
