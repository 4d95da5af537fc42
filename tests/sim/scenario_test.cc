// Scenario properties: the motions are what their descriptions promise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "vn/nav/rotations.h"
#include "vn/sim/calibration_scenario.h"
#include "vn/sim/drive_scenario.h"
#include "vn/sim/flight_scenario.h"
#include "vn/sim/jonswap.h"
#include "vn/sim/scenario.h"
#include "vn/sim/ship_scenario.h"
#include "vn/sim/smooth_profile.h"

namespace vn::sim {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kDeg = kPi / 180.0;

ScenarioOptions options(double duration, std::uint64_t seed = 3) {
  ScenarioOptions o;
  o.duration = duration;
  o.seed = seed;
  return o;
}

TEST(SmoothProfile, ValueRateAndIntegralAgreeWithNumericalCalculus) {
  SmoothProfile p(2.0);
  p.moveTo(1.0, 4.0, 10.0);
  p.moveTo(8.0, 2.0, -1.0);
  EXPECT_DOUBLE_EQ(p.value(0.5), 2.0);
  EXPECT_DOUBLE_EQ(p.value(5.0), 10.0);
  EXPECT_DOUBLE_EQ(p.value(3.0), 6.0);  // the cycloid passes the middle at half time
  EXPECT_DOUBLE_EQ(p.value(20.0), -1.0);
  // Central differences err by ~h^2 |f'''| inside a transition and by
  // ~h |jump of f'''| at its ends (the cycloid is C2; its third derivative
  // jumps by 4 pi^2 delta / T^3 <= 220 here): tolerances from that.
  const double h = 1e-6;
  double numeric_integral = 0.0;
  for (int i = 0; i < 12000; ++i) {
    const double t = i * 1e-3;
    EXPECT_NEAR(p.rate(t), (p.value(t + h) - p.value(t - h)) / (2 * h), 1e-6) << t;
    EXPECT_NEAR(p.acceleration(t), (p.rate(t + h) - p.rate(t - h)) / (2 * h), 3e-4) << t;
    numeric_integral += 1e-3 * p.value(t + 0.5e-3);  // midpoint rule
  }
  EXPECT_NEAR(p.integral(12.0), numeric_integral, 1e-5);
}

TEST(DriveScenario, SpeedsTurnsStopsAndHillsInRealisticRanges) {
  const ScenarioOptions o = options(1200.0);
  auto motion = makeDriveMotion(o);
  double max_speed = 0, max_lateral = 0, min_yaw_rate = 0, max_yaw_rate = 0, max_grade = 0;
  double stopped_time = 0, max_long = 0;
  for (double t = 0.0; t <= o.duration; t += 0.05) {
    const MotionSample m = motion->at(t);
    const double speed = m.velocity_ned.norm();
    max_speed = std::max(max_speed, speed);
    if (speed < 0.01) stopped_time += 0.05;
    // Horizontal acceleration across and along the track, from the NED truth.
    const Eigen::Vector3d v_h(m.velocity_ned.x(), m.velocity_ned.y(), 0.0);
    if (v_h.norm() > 1.0) {
      const Eigen::Vector3d along = v_h.normalized();
      const Eigen::Vector3d across(-along.y(), along.x(), 0.0);
      max_lateral = std::max(max_lateral, std::abs(m.acceleration_ned.dot(across)));
      max_long = std::max(max_long, std::abs(m.acceleration_ned.dot(along)));
    }
    const Eigen::Vector3d ypr = nav::yprFromQuaternion(m.q_nb);
    max_grade = std::max(max_grade, std::abs(ypr.y()));
    const double yaw_rate = (m.q_nb * m.w_nb_b).z();  // rotation about down
    min_yaw_rate = std::min(min_yaw_rate, yaw_rate);
    max_yaw_rate = std::max(max_yaw_rate, yaw_rate);
  }
  EXPECT_LE(max_speed, 25.0 + 1e-6);
  EXPECT_GT(max_speed, 20.0);
  EXPECT_LT(max_lateral, 4.0);
  EXPECT_GT(max_lateral, 2.0);
  EXPECT_LT(max_long, 3.0 + 0.1);
  EXPECT_GT(max_yaw_rate, 5 * kDeg);   // right turns
  EXPECT_LT(min_yaw_rate, -5 * kDeg);  // left turns
  EXPECT_GT(stopped_time, 10.0);
  EXPECT_GT(max_grade, 1.5 * kDeg);  // hills (plus squat) ...
  EXPECT_LT(max_grade, 6.0 * kDeg);  // ... of ordinary roads
}

TEST(DriveScenario, RouteRunsForAnyDurationAndDependsOnTheSeed) {
  auto a = makeDriveMotion(options(7200.0, 1));
  auto b = makeDriveMotion(options(7200.0, 2));
  double moving_late = 0, differ = 0;
  for (double t = 6000.0; t < 7200.0; t += 1.0) {
    moving_late += a->at(t).velocity_ned.norm() > 1.0 ? 1.0 : 0.0;
    differ = std::max(differ, (a->at(t).velocity_ned - b->at(t).velocity_ned).norm());
  }
  EXPECT_GT(moving_late, 600.0);  // still driving two hours in
  EXPECT_GT(differ, 1.0);
}

TEST(FlightScenario, TakeOffClimbCoordinatedTurnsBothWays) {
  ScenarioOptions o = options(900.0);
  o.substeps = 1;  // properties, not precision: halves the run time
  auto gen = TruthGenerator::create(makeFlightMotion(o), o);
  ASSERT_TRUE(gen.ok());
  double max_speed = 0, max_height = -1e9, min_bank = 0, max_bank = 0, worst_side_force = 0;
  bool descended = false;
  int n = 0;
  while (!gen->done()) {
    const TruthState& t = gen->step().truth;
    if (++n % 40) continue;  // 20 Hz is plenty
    max_speed = std::max(max_speed, t.velocity_ned.norm());
    max_height = std::max(max_height, t.height - o.height);
    if (t.velocity_ned.z() > 2.0 && t.height - o.height > 100) descended = true;
    const Eigen::Vector3d ypr = nav::yprFromQuaternion(t.q_nb);
    min_bank = std::min(min_bank, ypr.z());
    max_bank = std::max(max_bank, ypr.z());
    // Coordinated: no sideways specific force (only the angle-of-attack
    // cosine leaves a trace, < 0.2% of the turn's acceleration).
    if (t.height - o.height > 10.0) worst_side_force = std::max(worst_side_force, std::abs(t.f_b.y()));
  }
  EXPECT_GT(max_speed, 55.0);
  EXPECT_LT(max_speed, 65.0);
  EXPECT_GT(max_height, 500.0);
  EXPECT_TRUE(descended);
  EXPECT_GT(max_bank, 14 * kDeg);
  EXPECT_LT(min_bank, -14 * kDeg);
  EXPECT_LE(std::max(max_bank, -min_bank), 30 * kDeg + 1e-9);
  EXPECT_LT(worst_side_force, 0.02);
}

TEST(Jonswap, ComponentsSumToTheSignificantHeight) {
  const auto c = jonswapComponents(3.0, 9.0, 3.3, 80, 5);
  double m0 = 0;
  for (const auto& w : c) m0 += 0.5 * w.amplitude * w.amplitude;
  EXPECT_NEAR(4.0 * std::sqrt(m0), 3.0, 1e-12);
  // The spectral shape peaks at wp (gamma enhancement included).
  const double wp = 2 * kPi / 9.0;
  EXPECT_GT(jonswapShape(wp, wp, 3.3), jonswapShape(0.95 * wp, wp, 3.3));
  EXPECT_GT(jonswapShape(wp, wp, 3.3), jonswapShape(1.05 * wp, wp, 3.3));
  // gamma multiplies the peak by exactly gamma relative to Pierson-Moskowitz.
  EXPECT_NEAR(jonswapShape(wp, wp, 3.3) / jonswapShape(wp, wp, 1.0), 3.3, 1e-12);
}

// Hs and Tp measured from the heave series the way an analyst would: 4 x the
// standard deviation, and the peak of a smoothed periodogram.
TEST(ShipScenario, HeaveSpectrumRecoversHsAndTp) {
  ScenarioOptions o = options(3600.0, 11);
  ShipOptions ship;
  ship.significant_wave_height = 2.5;
  ship.peak_period = 9.0;
  auto motion = makeShipMotion(o, ship);
  const double fs = 4.0;
  std::vector<double> z;
  for (double t = 0.0; t < o.duration; t += 1.0 / fs) z.push_back(motion->at(t).heave);
  double mean = 0, var = 0;
  for (double v : z) mean += v;
  mean /= static_cast<double>(z.size());
  for (double v : z) var += (v - mean) * (v - mean);
  var /= static_cast<double>(z.size());
  EXPECT_NEAR(4.0 * std::sqrt(var), 2.5, 0.25);
  // Periodogram on a grid of angular frequencies, smoothed over +-0.03 rad/s.
  std::vector<double> w, p;
  for (double omega = 0.2; omega < 2.5; omega += 0.004) {
    std::complex<double> acc = 0;
    const std::complex<double> step = std::polar(1.0, -omega / fs);
    std::complex<double> phasor = 1.0;
    for (double v : z) {
      acc += (v - mean) * phasor;
      phasor *= step;
    }
    w.push_back(omega);
    p.push_back(std::norm(acc));
  }
  double best = 0, best_w = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    double sum = 0;
    for (std::size_t j = 0; j < w.size(); ++j) {
      if (std::abs(w[j] - w[i]) <= 0.03) sum += p[j];
    }
    if (sum > best) {
      best = sum;
      best_w = w[i];
    }
  }
  EXPECT_NEAR(2 * kPi / best_w, 9.0, 0.9);
}

TEST(ShipScenario, HeaveTruthIsExactInTheTrajectory) {
  ScenarioOptions o = options(60.0);
  auto gen = TruthGenerator::create(makeShipMotion(o), o);
  ASSERT_TRUE(gen.ok());
  double worst = 0, worst_rate = 0, prev_heave = gen->current().truth.heave, max_heave = 0;
  while (!gen->done()) {
    const TruthState& t = gen->step().truth;
    // Height above the configured (mean) height = -heave (heave positive down).
    worst = std::max(worst, std::abs((t.height - o.height) + t.heave));
    worst_rate = std::max(worst_rate, std::abs(t.heave_rate - (t.heave - prev_heave) * 800.0));
    EXPECT_DOUBLE_EQ(t.heave_rate, t.velocity_ned.z());
    prev_heave = t.heave;
    max_heave = std::max(max_heave, std::abs(t.heave));
  }
  EXPECT_GT(max_heave, 0.5);
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_rate, 2e-3);  // finite difference vs analytic: O(dt * acceleration)
}

TEST(CalibrationScenario, HoldsInAtLeastTwelveAttitudesAndCoversTheSphere) {
  ScenarioOptions o = options(400.0);
  auto motion = makeCalibrationMotion(o);
  const double dt = 0.01;
  // Static holds: stretches with zero body rate.
  std::vector<Eigen::Vector3d> hold_up;  // "up" (-gravity direction) in body axes per hold
  double still_since = -1;
  bool recorded = false;
  // Coverage: the body-frame direction of a fixed NED field vector.
  const Eigen::Vector3d field_n = Eigen::Vector3d(0.21, 0.0, 0.43).normalized();
  std::vector<Eigen::Vector3d> probes;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) probes.push_back(Eigen::Vector3d(x, y, z).normalized());
  std::vector<double> closest(probes.size(), kPi);
  for (double t = 0.0; t <= o.duration; t += dt) {
    const MotionSample m = motion->at(t);
    EXPECT_EQ(m.velocity_ned.norm(), 0.0);
    const Eigen::Vector3d field_b = m.q_nb.conjugate() * field_n;
    for (std::size_t i = 0; i < probes.size(); ++i) {
      closest[i] = std::min(closest[i], std::acos(std::clamp(field_b.dot(probes[i]), -1.0, 1.0)));
    }
    if (m.w_nb_b.norm() < 1e-12) {
      if (still_since < 0) still_since = t;
      if (!recorded && t - still_since >= 3.0) {
        hold_up.push_back(m.q_nb.conjugate() * Eigen::Vector3d(0, 0, -1));
        recorded = true;
      }
    } else {
      still_since = -1;
      recorded = false;
    }
  }
  // Distinct: up directions at least 30 deg apart.
  std::vector<Eigen::Vector3d> distinct;
  for (const auto& u : hold_up) {
    bool is_new = true;
    for (const auto& d : distinct) is_new = is_new && std::acos(std::clamp(u.dot(d), -1.0, 1.0)) > 30 * kDeg;
    if (is_new) distinct.push_back(u);
  }
  EXPECT_GE(distinct.size(), 12u);
  for (std::size_t i = 0; i < probes.size(); ++i) {
    EXPECT_LT(closest[i], 20 * kDeg) << "field never came near body direction " << probes[i].transpose();
  }
}

TEST(Scenarios, SameSeedSameMotionDifferentSeedDifferentMotion) {
  for (auto make : {+[](const ScenarioOptions& o) { return makeDriveMotion(o); },
                    +[](const ScenarioOptions& o) { return makeFlightMotion(o); },
                    +[](const ScenarioOptions& o) { return makeShipMotion(o); },
                    +[](const ScenarioOptions& o) { return makeCalibrationMotion(o); }}) {
    auto a = make(options(300.0, 5));
    auto b = make(options(300.0, 5));
    auto c = make(options(300.0, 6));
    double same = 0, diff = 0;
    for (double t = 0.0; t < 300.0; t += 0.37) {
      const MotionSample ma = a->at(t), mb = b->at(t), mc = c->at(t);
      same = std::max(same, (ma.velocity_ned - mb.velocity_ned).norm() + (ma.q_nb.coeffs() - mb.q_nb.coeffs()).norm());
      diff = std::max(diff, (ma.velocity_ned - mc.velocity_ned).norm() + (ma.q_nb.coeffs() - mc.q_nb.coeffs()).norm());
    }
    EXPECT_EQ(same, 0.0);
    EXPECT_GT(diff, 1e-3);
  }
}

}  // namespace
}  // namespace vn::sim
