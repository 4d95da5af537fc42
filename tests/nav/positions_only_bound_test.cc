// Why positions-only aiding falls short of the drive targets (issue 5):
// the bound any forward filter has when GNSS gives positions only, computed
// independently of the navigator, and the navigator measured against it.
//
// One horizontal axis of the INS error, with tilt as the only attitude error:
//   p' = v,  v' = g phi + w_a,  phi' = b_g + w_g,  b_g' = w_b,
// position measured every 0.2 s with 1.5 m (1 sigma) white noise.  w_a, w_g
// are the accelerometer and gyro white noise (VRW 0.14 mg/sqrt(Hz), ARW
// 0.0035 deg/s/sqrt(Hz)) and w_b drives the gyro bias as the filter models
// vn-sim's Gauss-Markov in-run bias (10 deg/h Allan floor, 100 s: sigma
// 10 / 0.617 deg/h, drive 2 sigma^2 / T).  This model knows more than the
// navigator does (heading, scale factors, turn-on biases are exact in it), so
// its steady-state covariance is a lower bound of the navigator's.  It says:
// the accelerometer noise alone would give 0.17 m per axis (the closed form
// sqrt(2) q^1/4 r^3/4 of a double integrator), but gravity turns the gyro's
// drift into horizontal acceleration, and the position becomes a 4-fold
// integral of the bias drive: 0.36 m per axis, 0.51 m horizontal, 0.092 m/s.
// Even the gyro's white noise alone (no bias drift) leaves 0.41 m horizontal.  The issue's
// 0.35 m / 0.04 m/s are below the bound of a forward filter on a VN-200-class
// gyro with positions only; even 0.001 deg/s/sqrt(Hz) and 1 deg/h leave
// 0.39 m / 0.041 m/s (the same computation).  The offline smoother is not
// bound by it: `vn-estimator --smooth` meets the position, velocity, pitch
// and heading targets on the i2Nav drive (I2navAccuracy.Smoothed*).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Core>

#include "nav_sim_harness.h"

namespace vn::nav::testing {
namespace {

struct ChainNoise {
  double arw = 0.0035;          // deg/s/sqrt(Hz)
  double bias_instability = 10; // deg/h, Allan floor of a Gauss-Markov bias
  double correlation_time = 100.0;  // s
  double vrw = 0.14;            // mg/sqrt(Hz)
};

struct ChainBound {
  double position = 0.0;  // m, 1 sigma per horizontal axis, after an update
  double velocity = 0.0;  // m/s per axis
  double tilt = 0.0;      // deg
};

// Steady state of the discrete Riccati recursion: propagation in 1 ms steps
// (third-order transition, Qc h per step), a scalar position update every
// `interval` s.  Independent of vn::nav's error model and filter.
ChainBound chainSteadyState(const ChainNoise& n, double sigma_r, double interval) {
  constexpr double kG = 9.80665, kMg = 9.80665e-3;
  const double sigma_b = n.bias_instability * kDeg / 3600.0 / 0.617364;
  const Eigen::Vector4d qc(0.0, std::pow(n.vrw * kMg, 2), std::pow(n.arw * kDeg, 2),
                           2.0 * sigma_b * sigma_b / n.correlation_time);
  Eigen::Matrix4d F = Eigen::Matrix4d::Zero();
  F(0, 1) = 1.0;
  F(1, 2) = kG;
  F(2, 3) = 1.0;
  const int steps = static_cast<int>(std::lround(interval / 0.001));
  const double h = interval / steps;
  const Eigen::Matrix4d Phi = Eigen::Matrix4d::Identity() + F * h + F * F * (h * h / 2) + F * F * F * (h * h * h / 6);
  // Tilt and bias start known: their steady state comes from the drives alone.
  Eigen::Matrix4d P = Eigen::Vector4d(100.0, 1.0, 0.0, 0.0).asDiagonal();
  for (int k = 0; k < 4000; ++k) {  // 800 s: the slowest mode settles within ~100 s
    for (int i = 0; i < steps; ++i) {
      P = Phi * P * Phi.transpose();
      P.diagonal() += qc * h;
    }
    const Eigen::Vector4d K = P.col(0) / (P(0, 0) + sigma_r * sigma_r);
    P -= K * P.row(0);
  }
  return {std::sqrt(P(0, 0)), std::sqrt(P(1, 1)), std::sqrt(P(2, 2)) / kDeg};
}

// Error budget of the positions-only drive (seed 4, 240 s, 200 Hz, scored
// after 60 s; `build/tests/positions_only_bound_test`, the DISABLED_ runs of
// ins_accuracy_test.cc, or the same with vn-sim's errors switched off):
//   default VN-200 sim + default tuning           0.62 m  0.116 m/s  yaw 0.42 deg
//   sim gyro in-run bias 0 (filter told 0.01 deg/h) 0.54 m  0.085 m/s  yaw 0.26
//   sim gyro white noise 0 (filter told 1e-5)       0.63 m  0.122 m/s  (no gain)
//   sim accel white noise / in-run bias 0           0.61 / 0.62 m     (no gain)
//   sim turn-on biases, scale, misalignment, temperature 0 (filter unchanged)
//                                                   0.61-0.62 m       (no gain)
//   perfect IMU, filter told nearly perfect          0.51 m  0.073 m/s  yaw 0.16
//   ... and the constants' initial sigmas ~0         0.37 m  0.027 m/s  yaw 0.07
//   GNSS 0.1 m instead of 1.5 m                      0.055 m
// Checked and not the cause: the filter's Q is the sim's (same densities, the
// bias drive 2 sigma^2/T of its Gauss-Markov, Qd = Qc T over the elapsed time
// of the 200 Hz increments; covariance_interval 0.005 instead of 0.02 s: no
// change, nor 0.2 s, the default since session 10); R is the receiver's 1.5/1.5/3 m, what vn-sim draws (white:
// correlation time 1 ms); the gate (x60) changes nothing; the lever arm is 0
// in this drive; there is no adaptive GNSS R; a time offset explains 1.6 % of
// the squared error (regression of the error on the true velocity: 2.8 ms).
TEST(InsAccuracy, ErrorBudgetPositionsOnlyIsTheGyroDrivenTiltBound) {
  // The computation reproduces the closed form for the accelerometer noise alone.
  ChainNoise accel_only;
  accel_only.arw = 1e-9;
  accel_only.bias_instability = 1e-7;
  const ChainBound a = chainSteadyState(accel_only, 1.5, 0.2);
  const double q = std::pow(0.14 * 9.80665e-3, 2), r = 1.5 * 1.5 * 0.2;
  const double closed_form = std::sqrt(std::sqrt(2.0) * std::pow(q, 0.25) * std::pow(r, 0.75));
  std::printf("accelerometer noise alone: %.3f m per axis (closed form of the double integrator %.3f m)\n",
              a.position, closed_form);
  // The closed form is the continuous-time limit (r = sigma^2 dt); measured 0.169 against 0.170 m.
  EXPECT_NEAR(a.position, closed_form, 0.02 * closed_form);

  ChainNoise no_drift;
  no_drift.bias_instability = 1e-7;
  const ChainBound w = chainSteadyState(no_drift, 1.5, 0.2);
  const ChainBound b = chainSteadyState(ChainNoise{}, 1.5, 0.2);
  const double bound_h = b.position * std::sqrt(2.0), bound_v = b.velocity * std::sqrt(2.0);
  std::printf("gyro white noise, no bias drift: %.3f m horizontal\n", w.position * std::sqrt(2.0));
  std::printf("VN-200 (ARW, 10 deg/h, VRW): %.3f m per axis = %.3f m horizontal, %.4f m/s horizontal, tilt %.4f deg\n",
              b.position, bound_h, bound_v, b.tilt);
  EXPECT_GT(bound_h, 0.35) << "the issue's 0.35 m is below the forward-filter bound";
  EXPECT_GT(w.position * std::sqrt(2.0), 0.35);
  EXPECT_GT(bound_v, 0.04);

  // The navigator (which also has to learn heading, biases and scale factors)
  // against the bound: not better than it can be, and not far above it (a
  // filter defect would show as a large ratio; measured 1.20 for seed 4).
  auto c = vn::sim::simConfigFromYamlText(driveYaml(240.0, 4));
  ASSERT_TRUE(c.ok()) << c.message();
  NavigatorOptions o;
  o.decimal_year = c->scenario_options.decimal_year;
  o.antenna_offset = c->gnss.antenna_offset;
  HarnessOptions h;
  h.imu_decimation = 4;
  h.gnss_velocity = false;
  h.use_mag = false;
  h.use_baro = false;
  const RunResult run = runNavigator(*c, o, h);
  ASSERT_FALSE(run.any_nan);
  std::vector<double> hp, hv;
  for (const Epoch& e : run.epochs) {
    if (e.time < 60.0) continue;
    ASSERT_TRUE(e.valid && !e.ahrs) << "an INS solution at every scored epoch, " << e.time;
    hp.push_back(e.pos_err.head<2>().norm());
    hv.push_back(e.vel_err.head<2>().norm());
  }
  ASSERT_GT(hp.size(), 1000u);
  const double h_pos = rms(hp), h_vel = rms(hv);
  std::printf("navigator, positions only: %.3f m, %.4f m/s horizontal RMS = %.2f / %.2f x the bound\n", h_pos, h_vel,
              h_pos / bound_h, h_vel / bound_v);
  EXPECT_GE(h_pos, 0.8 * bound_h);
  EXPECT_LE(h_pos, 1.35 * bound_h);
  EXPECT_LE(h_vel, 1.5 * bound_v);
}

// vn-sim's default GNSS error is not white: a Gauss-Markov position error per
// axis (1.5 m horizontal, 2.5 m vertical, 60 s), which the filter's white R
// averages down as if it were noise.  DISABLED until the GNSS model is made
// consistent with it (issue 5, second part; needs a position-error state per
// axis or an equivalent, which the 25-state layout does not have yet).
// Measured (session 4, `--gtest_also_run_disabled_tests`): GNSS pos+vel, mag,
// baro, 800 Hz, seed 2: horizontal 1.63 m, position NEES inside its 95 %
// interval 0.00 of the run (velocity 0.95, attitude 0.96: the velocity aiding
// keeps them right); positions only, 200 Hz, seed 4: 2.20 m, velocity
// 0.29 m/s, pitch/roll 0.16/0.18 deg, NEES inside 0.13 / 0.20 / 0.47 (the
// wandering error is taken for motion).  Session 8, with the accelerometer-
// misalignment consider term in the reported attitude covariance: attitude
// NEES 0.93 (seed 2) and 0.51 (positions only, seed 4).  Inflating R by the correlation time
// alone ((1 + phi) / (1 - phi), 37 m per fix) would not do it either: by a
// back-of-envelope steady state, with velocity aiding the filter's position
// sigma would settle near 0.4 m while the error is the GNSS's own 1.5 m.
TEST(InsAccuracy, DISABLED_FilterIsConsistentWithGaussMarkovGnssErrors) {
  constexpr double kChi3Low = 0.2158, kChi3High = 9.348;  // two-sided 95 % of chi-square, 3 dof
  const std::string gm =
      "seed: SEED\nscenario: {name: drive, duration: 240}\ngnss: {horizontal_sigma: 1.5, vertical_sigma: 2.5, "
      "position_correlation_time: 60, velocity_noise: 0.05}\n";
  for (bool velocity : {true, false}) {
    std::string yaml = gm;
    yaml.replace(yaml.find("SEED"), 4, velocity ? "2" : "4");
    auto c = vn::sim::simConfigFromYamlText(yaml);
    ASSERT_TRUE(c.ok()) << c.message();
    NavigatorOptions o;
    o.decimal_year = c->scenario_options.decimal_year;
    o.antenna_offset = c->gnss.antenna_offset;
    HarnessOptions h;
    if (!velocity) {
      h.imu_decimation = 4;
      h.gnss_velocity = false;
      h.use_mag = false;
      h.use_baro = false;
    }
    const RunResult run = runNavigator(*c, o, h);
    int n = 0, in_pos = 0, in_vel = 0, in_att = 0;
    std::vector<double> hp;
    for (const Epoch& e : run.epochs) {
      if (e.time < 60.0 || !e.valid || e.ahrs) continue;
      ++n;
      hp.push_back(e.pos_err.head<2>().norm());
      in_pos += e.nees_pos > kChi3Low && e.nees_pos < kChi3High;
      in_vel += e.nees_vel > kChi3Low && e.nees_vel < kChi3High;
      in_att += e.nees_att > kChi3Low && e.nees_att < kChi3High;
    }
    ASSERT_GT(n, 1000);
    const double fn = n;
    std::printf("%s, Gauss-Markov GNSS (60 s): horizontal %.2f m; NEES inside 95 %%: pos %.2f vel %.2f att %.2f\n",
                velocity ? "pos+vel+mag+baro, seed 2" : "positions only, seed 4", rms(hp), in_pos / fn,
                in_vel / fn, in_att / fn);
    EXPECT_GE(in_pos / fn, 0.9) << "target: position NEES inside its 95 % interval >= 90 % of the run";
    EXPECT_GE(in_vel / fn, 0.9);
    EXPECT_GE(in_att / fn, 0.9);
  }
}

}  // namespace
}  // namespace vn::nav::testing
