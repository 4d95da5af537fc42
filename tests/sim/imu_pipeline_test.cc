// The IMU chain: compensation registers exactly X = C (M - B), register 26
// only after reset, register 85 boxcars and modes, increments rotated.
#include <gtest/gtest.h>

#include "vn/protocol/register_value.h"
#include "vn/sim/imu_pipeline.h"
#include "vn/sim/register_file.h"

namespace vn::sim {
namespace {

ImuSample sample(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, const Eigen::Vector3d& mag) {
  ImuSample s;
  s.imu.gyro = gyro;
  s.imu.accel = accel;
  s.imu.dt = 1.0 / 800.0;
  s.imu.delta_theta = gyro * s.imu.dt;
  s.imu.delta_v = accel * s.imu.dt;
  s.mag = mag;
  s.temperature = 30.0;
  s.pressure = 99.0;
  return s;
}

ImuFilterConfig noFiltering() { return {}; }

TEST(ImuPipeline, UserCompensationIsCTimesMMinusB) {
  RegisterFile regs;
  ASSERT_TRUE(regs.write(23, "1.1,0.1,0,0,0.9,0.2,0,0,1,0.1,-0.2,0.3", SerialPort::kOne).ok());
  ASSERT_TRUE(regs.write(25, "1,0,0,0.05,1,0,0,0,1.02,0.5,0,-0.25", SerialPort::kOne).ok());
  ASSERT_TRUE(regs.write(84, "0.99,0,0,0,1.01,0,0.01,0,1,0.01,0.02,-0.03", SerialPort::kOne).ok());
  ImuPipeline p;
  p.reset(regs.get(26));
  const ImuSample s = sample({0.5, -0.25, 1.0}, {1.0, 2.0, -9.0}, {0.2, 0.1, 0.4});
  ImuPipelineOutput out;
  p.step(s, compensationFromRegister(regs.get(23)), compensationFromRegister(regs.get(25)),
         compensationFromRegister(regs.get(84)), noFiltering(), {}, out);
  // Expected by hand from the written numbers (float-representable to ~1e-7).
  // mag: C (M - B), M - B = (0.1, 0.3, 0.1)
  EXPECT_NEAR(out.mag.x(), 1.1 * 0.1 + 0.1 * 0.3, 1e-6);
  EXPECT_NEAR(out.mag.y(), 0.9 * 0.3 + 0.2 * 0.1, 1e-6);
  EXPECT_NEAR(out.mag.z(), 0.1, 1e-6);
  // UncompMag carries the user compensation (4.6.2) but no HSI.
  EXPECT_NEAR((out.uncomp_mag - out.mag).norm(), 0.0, 1e-12);
  // accel: M - B = (0.5, 2, -8.75)
  EXPECT_NEAR(out.accel.x(), 0.5, 1e-6);
  EXPECT_NEAR(out.accel.y(), 0.05 * 0.5 + 2.0, 1e-6);
  EXPECT_NEAR(out.accel.z(), 1.02 * -8.75, 1e-5);
  // gyro: M - B = (0.49, -0.27, 1.03)
  EXPECT_NEAR(out.gyro.x(), 0.99 * 0.49, 1e-6);
  EXPECT_NEAR(out.gyro.y(), 1.01 * -0.27, 1e-6);
  EXPECT_NEAR(out.gyro.z(), 0.01 * 0.49 + 1.03, 1e-6);
  // UncompAccel / UncompGyro: static calibration only (4.6.3, 4.6.4).
  EXPECT_EQ(out.uncomp_accel, s.imu.accel);
  EXPECT_EQ(out.uncomp_gyro, s.imu.gyro);
  // Increments: the bias integrates over the step, B dt.
  EXPECT_NEAR((out.delta_theta - out.gyro * s.imu.dt).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out.delta_v - out.accel * s.imu.dt).norm(), 0.0, 1e-12);
}

TEST(ImuPipeline, ReferenceFrameRotationOnlyAfterReset) {
  RegisterFile regs;
  ImuPipeline p;
  p.reset(regs.get(26));  // power-up with identity
  // 90 deg about Z: user X = body Y, user Y = -body X.
  ASSERT_TRUE(regs.write(26, "0,1,0,-1,0,0,0,0,1", SerialPort::kOne).ok());
  const ImuSample s = sample({0.1, 0.2, 0.3}, {1.0, 2.0, 3.0}, {0.3, 0.2, 0.1});
  const Compensation id;
  ImuPipelineOutput out;
  p.step(s, id, id, id, noFiltering(), {}, out);
  EXPECT_EQ(out.gyro, s.imu.gyro) << "register 26 must not apply before reset";
  p.reset(regs.get(26));
  p.step(s, id, id, id, noFiltering(), {}, out);
  EXPECT_NEAR((out.gyro - Eigen::Vector3d(0.2, -0.1, 0.3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out.accel - Eigen::Vector3d(2.0, -1.0, 3.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out.mag - Eigen::Vector3d(0.2, -0.3, 0.1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out.uncomp_gyro - Eigen::Vector3d(0.2, -0.1, 0.3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out.delta_theta - Eigen::Vector3d(0.2, -0.1, 0.3) / 800.0).norm(), 0.0, 1e-15);
  EXPECT_NEAR((out.delta_v - Eigen::Vector3d(2.0, -1.0, 3.0) / 800.0).norm(), 0.0, 1e-15);
}

TEST(ImuPipeline, DynamicCalibrationOnlyInCompensatedOutputs) {
  ImuPipeline p;
  p.reset(RegisterFile().get(26));
  const ImuSample s = sample({0.1, 0.2, 0.3}, {1.0, 2.0, 3.0}, {0.3, 0.2, 0.1});
  DynamicCalibration dyn;
  dyn.gyro_bias = {0.01, 0.02, 0.03};
  dyn.accel_bias = {0.1, 0.2, 0.3};
  dyn.hsi.B = {0.1, 0.1, 0.1};
  dyn.hsi.C = 2.0 * Eigen::Matrix3d::Identity();
  dyn.apply_hsi = true;
  const Compensation id;
  ImuPipelineOutput out;
  p.step(s, id, id, id, noFiltering(), dyn, out);
  EXPECT_NEAR((out.gyro - Eigen::Vector3d(0.09, 0.18, 0.27)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out.accel - Eigen::Vector3d(0.9, 1.8, 2.7)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out.mag - Eigen::Vector3d(0.4, 0.2, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(out.uncomp_gyro, s.imu.gyro);
  EXPECT_EQ(out.uncomp_mag, s.mag);
  dyn.apply_hsi = false;  // register 44 HsiOutput = 1
  p.step(s, id, id, id, noFiltering(), dyn, out);
  EXPECT_EQ(out.mag, s.mag);
}

TEST(ImuPipeline, FilterModesSelectOutputs) {
  RegisterFile regs;
  // Gyro window 4: mode 1 uncompensated only; accel window 4 mode 2 compensated only;
  // mag window 2 mode 3 both; temperature window 2 mode 3; pressure mode 0.
  ASSERT_TRUE(regs.write(85, "2,4,4,2,4,3,2,1,3,0", SerialPort::kOne).ok());
  const ImuFilterConfig f = imuFilterConfigFromRegister(regs.get(85));
  ASSERT_EQ(f.gyro.window, 4);
  ASSERT_EQ(f.gyro.mode, FilterMode::kUncompensated);
  ImuPipeline p;
  p.reset(regs.get(26));
  const Compensation id;
  ImuPipelineOutput out;
  for (int k = 1; k <= 4; ++k) {
    const double v = k;
    ImuSample s = sample({v, v, v}, {v, v, v}, {v, v, v});
    s.temperature = v;
    s.pressure = v;
    p.step(s, id, id, id, f, {}, out);
  }
  // Last sample 4; window-4 mean of 1..4 = 2.5; window-2 mean of 3,4 = 3.5.
  EXPECT_DOUBLE_EQ(out.uncomp_gyro.x(), 2.5);
  EXPECT_DOUBLE_EQ(out.gyro.x(), 4.0);
  EXPECT_DOUBLE_EQ(out.uncomp_accel.x(), 4.0);
  EXPECT_DOUBLE_EQ(out.accel.x(), 2.5);
  EXPECT_DOUBLE_EQ(out.uncomp_mag.x(), 3.5);
  EXPECT_DOUBLE_EQ(out.mag.x(), 3.5);
  EXPECT_DOUBLE_EQ(out.temperature, 3.5);
  EXPECT_DOUBLE_EQ(out.pressure, 4.0);
  // The onboard filters and the increments never see the output filtering (3.1.8).
  EXPECT_DOUBLE_EQ(out.nav_gyro.x(), 4.0);
  EXPECT_DOUBLE_EQ(out.delta_theta.x(), 4.0 / 800.0);
}

}  // namespace
}  // namespace vn::sim
