// Accelerometer and gyro calibration on simulated multi-position recordings
// with known C and B (multi_position_sim.h): recovered within 0.1 % in scale,
// 0.05 deg in misalignment, 1 mg in accelerometer bias and 0.01 deg/s in gyro
// bias (issue 6's targets), in device units and in raw counts.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "multi_position_sim.h"
#include "vn/calib/imu_calibration.h"
#include "vn/calib/scale_misalignment.h"

namespace vn::calib {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kMg = 9.80665e-3;  // 1 mg in m/s^2

ImuCalibrationOptions simOptions(double gravity) {
  ImuCalibrationOptions o;
  o.detector.initial_static_duration = 20.0;  // inside the simulated 30 s rest
  o.accel.gravity = gravity;
  return o;
}

// Scale, misalignment and bias of a fitted C, B against the truth; the bias
// error is compared in physical units, C_true (B - B_true).
void expectRecovered(const Eigen::Matrix3d& C, const Eigen::Vector3d& B, const Eigen::Matrix3d& C_true,
                     const Eigen::Vector3d& B_true, double bias_tolerance, const char* what) {
  SCOPED_TRACE(what);
  const ScaleMisalignment est = decomposeScaleMisalignment(C), tru = decomposeScaleMisalignment(C_true);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(est.scale(i) / tru.scale(i), 1.0, 1e-3) << "scale " << i;
    for (int j = 0; j < 3; ++j) {
      if (i != j) {
        EXPECT_NEAR(est.misalignment_deg(i, j), tru.misalignment_deg(i, j), 0.05) << "misalignment " << i << j;
      }
    }
  }
  const Eigen::Vector3d bias_error = C_true * (B - B_true);
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(bias_error(i)), bias_tolerance) << "bias " << i;
}

TEST(ImuCalibrationSim, RecoversAccelAndGyroInDeviceUnits) {
  testing::SimOptions so;
  const auto truth = testing::defaultTruth();
  const auto rec = testing::simulateMultiPosition(truth, so);
  auto c = calibrateImu(rec.accel, rec.gyro, simOptions(so.gravity));
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->intervals.size(), static_cast<std::size_t>(so.positions + 1));  // the rest plus every position
  expectRecovered(c->accel.result.C, c->accel.result.B, rec.accel_C, rec.accel_B, kMg, "accel");
  expectRecovered(c->gyro.result.C, c->gyro.result.B, rec.gyro_C, rec.gyro_B, 0.01 / kDeg, "gyro");
  // The accelerometer's lower triangle is fixed at zero by the model.
  EXPECT_EQ(c->accel.result.C(1, 0), 0.0);
  EXPECT_EQ(c->accel.result.C(2, 0), 0.0);
  EXPECT_EQ(c->accel.result.C(2, 1), 0.0);
  // Before = uncompensated: the true distortion leaves errors of order 1-3 % of g.
  EXPECT_GT(c->accel.result.residual_rms_before, 0.05);
  EXPECT_LT(c->accel.result.residual_rms_after, 0.002);
  EXPECT_LT(c->gyro.result.residual_rms_after * kDeg, 0.2);
  EXPECT_GT(c->gyro.result.residual_rms_before * kDeg, 1.0);
  EXPECT_EQ(c->accel.result.verdict, Verdict::kAccept) << c->accel.result.reason;
  EXPECT_EQ(c->gyro.result.verdict, Verdict::kAccept) << c->gyro.result.reason;
}

TEST(ImuCalibrationSim, RecoversAccelAndGyroInRawCounts) {
  testing::SimOptions so;
  // Like the Xsens: 16-bit counts around 32768.
  so.accel_k = 2.7e-3;
  so.accel_offset = 32768.0;
  so.gyro_k = 1.0 / 6258.0;
  so.gyro_offset = 32768.0;
  so.seed = 11;
  const auto truth = testing::defaultTruth();
  const auto rec = testing::simulateMultiPosition(truth, so);
  auto c = calibrateImu(rec.accel, rec.gyro, simOptions(so.gravity));
  ASSERT_TRUE(c.ok()) << c.message();
  expectRecovered(c->accel.result.C, c->accel.result.B, rec.accel_C, rec.accel_B, kMg, "accel");
  expectRecovered(c->gyro.result.C, c->gyro.result.B, rec.gyro_C, rec.gyro_B, 0.01 / kDeg, "gyro");
}

TEST(ImuCalibrationSim, GyroBiasFromAllIntervalsAlsoRecovers) {
  testing::SimOptions so;
  so.seed = 3;
  const auto rec = testing::simulateMultiPosition(testing::defaultTruth(), so);
  auto o = simOptions(so.gravity);
  o.gyro.bias_source = GyroCalibrationOptions::BiasSource::kAllIntervals;
  auto c = calibrateImu(rec.accel, rec.gyro, o);
  ASSERT_TRUE(c.ok()) << c.message();
  expectRecovered(c->gyro.result.C, c->gyro.result.B, rec.gyro_C, rec.gyro_B, 0.01 / kDeg, "gyro");
}

TEST(ImuCalibrationSim, RotationErrorsOfTheTruthAreSmall) {
  // The residual the gyro fit minimises, evaluated at the true C and B, is
  // at the noise level: the integrator and the gravity directions agree.
  testing::SimOptions so;
  so.gyro_noise = 0.0;
  so.accel_noise = 1e-4;  // the detector needs some noise to set its threshold
  const auto rec = testing::simulateMultiPosition(testing::defaultTruth(), so);
  auto c = calibrateAccelOnly(rec.accel, simOptions(so.gravity));
  ASSERT_TRUE(c.ok()) << c.message();
  const auto errors = rotationErrors(rec.gyro, c->poses, rec.gyro_C, rec.gyro_B);
  ASSERT_EQ(errors.size(), c->poses.size() - 1);
  for (double e : errors) EXPECT_LT(e * kDeg, 0.01);
}

TEST(ImuCalibrationSim, TooFewPositionsIsAnError) {
  testing::SimOptions so;
  so.positions = 6;
  const auto rec = testing::simulateMultiPosition(testing::defaultTruth(), so);
  auto c = calibrateImu(rec.accel, rec.gyro, simOptions(so.gravity));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("needs more orientations"), std::string::npos) << c.message();
  EXPECT_NE(c.message().find("12 needed"), std::string::npos) << c.message();
}

}  // namespace
}  // namespace vn::calib
