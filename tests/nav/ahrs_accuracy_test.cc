// The AHRS against vn-sim's truth (physics in-process): convergence from a
// wrong attitude, accuracy at rest and while being rotated, gyro bias.
// Measured figures are printed (RecordProperty and stdout) for the README.
#include <cstdio>

#include <gtest/gtest.h>

#include "ahrs_sim_run.h"

namespace vn::nav::test {
namespace {

const char* kStatic =
    "seed: 3\n"
    "scenario: {name: static, duration: 120, static: {heading: 40, pitch: 3, roll: -2}}\n";

const char* kCalibration =
    "seed: 5\n"
    "scenario: {name: calibration, duration: 300}\n";

void report(const char* what, const AhrsRms& r) {
  std::printf("[ AHRS ] %s: tilt RMS %.4f deg (max %.4f), heading RMS %.4f deg (max %.4f)\n", what,
              r.tilt / kDeg, r.max_tilt / kDeg, r.heading / kDeg, r.max_heading / kDeg);
}

TEST(AhrsAccuracy, ConvergesAtRestFromAWrongInitialAttitude) {
  AhrsFilter ahrs(AhrsOptions{});
  AhrsRunOptions o;
  o.initialize_from_sensors = false;
  // 30 deg off in heading and 5 deg in tilt, with an honest uncertainty.
  o.initial_q = quaternionFromYpr(Eigen::Vector3d(10.0, 8.0, -7.0) * kDeg);
  o.initial_cov = Eigen::Vector3d(0.1, 0.1, 0.3).cwiseAbs2().asDiagonal();
  o.check_covariance = true;
  const AhrsRunResult run = runAhrs(kStatic, ahrs, o);
  ASSERT_FALSE(run.errors.empty());
  EXPECT_TRUE(run.covariance_ok);
  // Initial error (10 - 40 deg heading, 5 deg tilt) is gone within 20 s.
  const AhrsRms converged = rmsAfter(run.errors, 20.0);
  report("static, from 30 deg / 5 deg off, after 20 s", converged);
  // Tilt: what an accelerometer bias of ~1 mg leaves (it is indistinguishable
  // from tilt at rest): 0.06 deg/mg; the sim's turn-on bias is 1 mg 1 sigma.
  EXPECT_LT(converged.max_tilt, 0.25 * kDeg);
  // Heading: tilt error through the 62 deg dip, plus magnetometer noise.
  EXPECT_LT(converged.max_heading, 0.6 * kDeg);
}

TEST(AhrsAccuracy, RotatedLikeACalibrationRun) {
  AhrsFilter ahrs(AhrsOptions{});
  AhrsRunOptions o;
  o.check_covariance = true;
  const AhrsRunResult run = runAhrs(kCalibration, ahrs, o);
  ASSERT_FALSE(run.errors.empty());
  EXPECT_TRUE(run.covariance_ok);
  const AhrsRms r = rmsAfter(run.errors, 30.0);
  report("calibration motion (holds + tumbling), after 30 s", r);
  EXPECT_LT(r.tilt, 0.3 * kDeg);
  EXPECT_LT(r.heading, 1.0 * kDeg);
  EXPECT_LT(r.max_tilt, 1.0 * kDeg);
  EXPECT_LT(r.max_heading, 3.0 * kDeg);
}

TEST(AhrsAccuracy, EstimatesTheGyroBiasAtRest) {
  AhrsFilter ahrs(AhrsOptions{});
  AhrsRunOptions o;
  const AhrsRunResult run = runAhrs(kStatic, ahrs, o);
  const Eigen::Vector3d error = ahrs.gyroBias() - run.effective_gyro_bias;
  // RMS of the estimation error over the last minute, per axis.
  Eigen::Vector3d rms = Eigen::Vector3d::Zero();
  int n = 0;
  for (const AhrsErrors& e : run.errors) {
    if (e.time < 60.0) continue;
    rms += e.bias_error.cwiseAbs2();
    ++n;
  }
  ASSERT_GT(n, 0);
  rms = (rms / n).cwiseSqrt();
  std::printf("[ AHRS ] gyro bias error RMS over 60-120 s (deg/s) %.5f %.5f %.5f\n", rms.x() / kDeg,
              rms.y() / kDeg, rms.z() / kDeg);
  std::printf("[ AHRS ] gyro bias truth (deg/s) %.5f %.5f %.5f, estimate %.5f %.5f %.5f\n",
              run.effective_gyro_bias.x() / kDeg, run.effective_gyro_bias.y() / kDeg,
              run.effective_gyro_bias.z() / kDeg, ahrs.gyroBias().x() / kDeg, ahrs.gyroBias().y() / kDeg,
              ahrs.gyroBias().z() / kDeg);
  // The truth bias is some 0.02 deg/s per axis (turn-on, 1 sigma) and keeps
  // wandering by the in-run instability (10 deg/h = 0.0028 deg/s, a
  // Gauss-Markov process in the sim whose sigma is 0.0045 deg/s): it cannot
  // be tracked much more closely than that, so the RMS error over the last
  // minute must be below the instability, and the final error within the
  // filter's own 3 sigma.
  EXPECT_GT(run.effective_gyro_bias.norm(), 0.005 * kDeg);
  const Eigen::Vector3d sigma = ahrs.gyroBiasCovariance().diagonal().cwiseSqrt();
  std::printf("[ AHRS ] gyro bias 1 sigma (deg/s) %.5f %.5f %.5f\n", sigma.x() / kDeg, sigma.y() / kDeg,
              sigma.z() / kDeg);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(rms(i), 0.0028 * kDeg) << "axis " << i;
    EXPECT_LT(std::abs(error(i)), 3.0 * sigma(i)) << "axis " << i;
  }
  // At least five times better than not estimating it.
  EXPECT_LT(error.norm(), run.effective_gyro_bias.norm() / 5.0);
}

}  // namespace
}  // namespace vn::nav::test
