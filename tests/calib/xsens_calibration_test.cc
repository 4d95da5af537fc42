// The real Xsens multi-position recording of imu_tk (tests/data/imu_tk,
// README there): raw 16-bit counts, no ground truth.  Issue 6's targets: at
// least 35 static intervals, static-interval accelerometer norm error RMS
// <= 0.0075 m/s^2 after calibration (local gravity 9.81744 m/s^2), and the
// gyro solution with its rotation-matching residual.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "vn/calib/imu_calibration.h"
#include "vn/calib/scale_misalignment.h"

namespace vn::calib {
namespace {

constexpr double kGravity = 9.81744;
constexpr double kDeg = 180.0 / std::numbers::pi;
const std::string kDir = VN_SOURCE_DIR "/tests/data/imu_tk/";

class Xsens : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto a = readTextSamples(kDir + "xsens_acc.mat");
    auto g = readTextSamples(kDir + "xsens_gyro.mat");
    ASSERT_TRUE(a.ok()) << a.message();
    ASSERT_TRUE(g.ok()) << g.message();
    accel_ = new Vector3Series(std::move(*a));
    gyro_ = new Vector3Series(std::move(*g));
    ImuCalibrationOptions o;
    o.accel.gravity = kGravity;
    auto c = calibrateImu(*accel_, *gyro_, o);
    ASSERT_TRUE(c.ok()) << c.message();
    calibration_ = new ImuCalibration(std::move(*c));
  }
  static void TearDownTestSuite() {
    delete accel_;
    delete gyro_;
    delete calibration_;
  }
  static inline Vector3Series* accel_ = nullptr;
  static inline Vector3Series* gyro_ = nullptr;
  static inline ImuCalibration* calibration_ = nullptr;
};

TEST_F(Xsens, ReadsBothFilesWhole) {
  // 51175 lines each (wc -l), the same time stamps.
  ASSERT_EQ(accel_->size(), 51175u);
  ASSERT_EQ(gyro_->size(), 51175u);
  EXPECT_DOUBLE_EQ(accel_->time.front(), 2.9840000e-02);
  EXPECT_DOUBLE_EQ(accel_->value.front()(2), 3.6429000e+04);
  EXPECT_DOUBLE_EQ(gyro_->time.back(), 5.1171800e+02);
}

TEST_F(Xsens, FindsAtLeast35StaticIntervals) {
  ASSERT_NE(calibration_, nullptr);
  std::printf("static intervals: %zu at threshold multiple %g\n", calibration_->intervals.size(),
              calibration_->threshold_multiple);
  EXPECT_GE(calibration_->intervals.size(), 35u);
  // The first is the initial rest of about 50 s (README).
  const StaticInterval& first = calibration_->intervals.front();
  EXPECT_GT(accel_->time[first.end - 1] - accel_->time[first.start], 40.0);
}

TEST_F(Xsens, AccelerometerNormErrorAfterIsWithinTarget) {
  ASSERT_NE(calibration_, nullptr);
  const CompensationResult& r = calibration_->accel.result;
  // "Before", computed here independently of the fit: the counts with the
  // nominal offset of 32768 (README) and the one common scale that makes the
  // mean static norm equal to g, i.e. no per-axis calibration at all.
  const auto& means = calibration_->static_means;
  double mean_norm = 0.0;
  for (const auto& m : means) mean_norm += (m - Eigen::Vector3d::Constant(32768.0)).norm();
  mean_norm /= static_cast<double>(means.size());
  double before = 0.0;
  for (const auto& m : means) {
    const double e = (m - Eigen::Vector3d::Constant(32768.0)).norm() * kGravity / mean_norm - kGravity;
    before += e * e;
  }
  before = std::sqrt(before / static_cast<double>(means.size()));
  // The after figure recomputed from C, B and the means, not taken from the fit's report.
  double after = 0.0;
  for (const auto& m : means) {
    const double e = (r.C * (m - r.B)).norm() - kGravity;
    after += e * e;
  }
  after = std::sqrt(after / static_cast<double>(means.size()));
  std::printf("accel norm error RMS: before %.5f m/s^2 (nominal offset, common scale), after %.5f m/s^2\n", before, after);
  RecordProperty("accel_rms_before_mps2", std::to_string(before));
  RecordProperty("accel_rms_after_mps2", std::to_string(after));
  EXPECT_LE(after, 0.0075);
  EXPECT_NEAR(after, r.residual_rms_after, 1e-9);
  EXPECT_GT(before, 5.0 * after);
  // README: bias near 32768 counts.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.B(i), 32768.0, 1000.0) << i;
  EXPECT_EQ(r.verdict, Verdict::kAccept) << r.reason;
}

TEST_F(Xsens, GyroSolutionWithItsRotationMatchingResidual) {
  ASSERT_NE(calibration_, nullptr);
  const CompensationResult& r = calibration_->gyro.result;
  const auto d = decomposeScaleMisalignment(r.C);
  std::printf("gyro scale [rad/s/count]: %.6e %.6e %.6e (1/6258 = %.6e)\n", d.scale(0), d.scale(1), d.scale(2),
              1.0 / 6258.0);
  std::printf("gyro rotation-matching RMS: after %.4f deg (max %.4f)\n", r.residual_rms_after * kDeg,
              r.residual_max_after * kDeg);
  // The same residual evaluated independently at the nominal model (scale
  // 1/6258, the fitted bias): the fit must explain the rotations better.
  const auto nominal = rotationErrors(*gyro_, calibration_->poses, Eigen::Matrix3d::Identity() / 6258.0, r.B);
  double rms_nominal = 0.0;
  for (double e : nominal) rms_nominal += e * e;
  rms_nominal = std::sqrt(rms_nominal / static_cast<double>(nominal.size()));
  std::printf("gyro rotation-matching RMS with the nominal scale 1/6258: %.4f deg\n", rms_nominal * kDeg);
  RecordProperty("gyro_rms_after_deg", std::to_string(r.residual_rms_after * kDeg));
  RecordProperty("gyro_rms_nominal_deg", std::to_string(rms_nominal * kDeg));
  EXPECT_EQ(nominal.size(), calibration_->poses.size() - 1);
  EXPECT_LT(r.residual_rms_after, rms_nominal);
  EXPECT_LT(r.residual_rms_after * kDeg, 1.0);
}

TEST_F(Xsens, TheTurnsBoundTheGyroScaleFromBelow) {
  // The README's 1/6258 rad/s per count is imu_tk's starting guess, not a
  // calibrated value.  A check independent of the fit: over a movement the
  // gravity direction turns by at most the rotation angle, which is at most
  // scale * the integrated raw rate magnitude.  So turn / (integrated raw rate)
  // is a lower bound on every axis's scale, within the misalignment.
  ASSERT_NE(calibration_, nullptr);
  const auto& poses = calibration_->poses;
  const Eigen::Vector3d bias = calibration_->gyro.result.B;
  double bound = 0.0;
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    const Eigen::Vector3d u0 = poses[i].gravity.normalized(), u1 = poses[i + 1].gravity.normalized();
    const double turn = std::acos(std::clamp(u0.dot(u1), -1.0, 1.0));
    double path = 0.0;
    for (std::size_t k = 0; k + 1 < gyro_->size(); ++k) {
      if (gyro_->time[k] < poses[i].end_time || gyro_->time[k + 1] > poses[i + 1].start_time) continue;
      const double dt = gyro_->time[k + 1] - gyro_->time[k];
      path += 0.5 * ((gyro_->value[k] - bias).norm() + (gyro_->value[k + 1] - bias).norm()) * dt;
    }
    bound = std::max(bound, turn / path);
  }
  const auto d = decomposeScaleMisalignment(calibration_->gyro.result.C);
  std::printf("gyro scale lower bound from the turns: %.4e rad/s/count (%.3f x 1/6258); fitted %.4e %.4e %.4e\n", bound,
              bound * 6258.0, d.scale(0), d.scale(1), d.scale(2));
  EXPECT_GT(bound * 6258.0, 1.1);  // the nominal guess cannot explain the recorded turns
  for (int i = 0; i < 3; ++i) EXPECT_GE(d.scale(i), 0.97 * bound) << i;
}

}  // namespace
}  // namespace vn::calib
