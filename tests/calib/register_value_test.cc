// The fit -> register composition (register_value.h), checked against the
// device's pipeline as the manual describes it (4.6.2-4.6.4, 6.2.1-6.2.3):
// the compensated output R C (M - B) of the register written must equal the
// fit applied to the uncompensated output U the fit was made from, for raw
// readings M the composition never saw.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "vn/calib/register_value.h"

namespace vn::calib {
namespace {

struct Pipeline {
  Eigen::Matrix3d C0, R;
  Eigen::Vector3d B0;
};

Pipeline somePipeline() {
  Pipeline p;
  p.C0 << 1.1, 0.05, -0.02, 0.05, 0.93, 0.01, -0.02, 0.01, 1.04;
  p.B0 << 0.12, -0.07, 0.2;
  p.R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  return p;
}

CompensationResult someFit(SensorKind kind, const Pipeline& p) {
  CompensationResult fit;
  fit.kind = kind;
  fit.C << 0.97, 0.03, 0.01, 0.03, 1.06, -0.04, 0.01, -0.04, 0.99;
  fit.B << -0.03, 0.05, 0.01;
  RecordingRegisters rec;
  rec.C = p.C0;
  rec.B = p.B0;
  rec.rotation = p.R;
  fit.recorded_with = rec;
  return fit;
}

TEST(RegisterValue, MagnetometerComposesWithRegisters23And26AsUncompMagCarriesThem) {
  const Pipeline p = somePipeline();
  const CompensationResult fit = someFit(SensorKind::kMag, p);
  auto value = registerValueFor(fit);
  ASSERT_TRUE(value.ok()) << value.message();
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.5);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d M(n(rng), n(rng), n(rng));
    const Eigen::Vector3d U = p.R * p.C0 * (M - p.B0);  // UncompMag: register 23, then 26
    const Eigen::Vector3d want = fit.C * (U - fit.B);
    const Eigen::Vector3d got = p.R * value->C * (M - value->B);  // Mag with the new register 23
    EXPECT_LE((got - want).norm(), 1e-12) << i;
  }
}

TEST(RegisterValue, AccelAndGyroIgnoreRegisters25And84WhichTheUncompensatedOutputsDoNotCarry) {
  const Pipeline p = somePipeline();
  for (SensorKind kind : {SensorKind::kAccel, SensorKind::kGyro}) {
    const CompensationResult fit = someFit(kind, p);  // recorded_with.C, B = 25/84 as they were: not in U
    auto value = registerValueFor(fit);
    ASSERT_TRUE(value.ok()) << value.message();
    std::mt19937 rng(4);
    std::normal_distribution<double> n(0.0, 5.0);
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d M(n(rng), n(rng), n(rng));
      const Eigen::Vector3d U = p.R * M;  // UncompAccel / UncompGyro: register 26 only
      const Eigen::Vector3d want = fit.C * (U - fit.B);
      const Eigen::Vector3d got = p.R * value->C * (M - value->B);
      EXPECT_LE((got - want).norm(), 1e-11) << sensorKey(kind) << " " << i;
    }
  }
}

TEST(RegisterValue, FactoryRecordingGivesTheFitItself) {
  CompensationResult fit = someFit(SensorKind::kMag, somePipeline());
  fit.recorded_with = RecordingRegisters{};
  auto value = registerValueFor(fit);
  ASSERT_TRUE(value.ok());
  EXPECT_EQ(value->C, fit.C);
  EXPECT_EQ(value->B, fit.B);
}

TEST(RegisterValue, UnknownRecordingIsRefusedUnlessAssumed) {
  CompensationResult fit = someFit(SensorKind::kMag, somePipeline());
  fit.recorded_with.reset();
  auto refused = registerValueFor(fit);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("registers 23 and 26"), std::string::npos) << refused.message();
  EXPECT_NE(refused.message().find("--recorded-with-current"), std::string::npos) << refused.message();
  fit.kind = SensorKind::kGyro;
  auto gyro = registerValueFor(fit);
  ASSERT_FALSE(gyro.ok());
  EXPECT_NE(gyro.message().find("register 26"), std::string::npos) << gyro.message();
  EXPECT_NE(gyro.message().find("register 84"), std::string::npos) << gyro.message();
  // vn-calib imu has no --live (only mag does), and --recorded-with-factory is vn-calib's, not vnctl's.
  EXPECT_EQ(gyro.message().find("--live"), std::string::npos) << gyro.message();
  EXPECT_NE(gyro.message().find("solve it again with vn-calib --recorded-with-factory"), std::string::npos)
      << gyro.message();
  EXPECT_NE(refused.message().find("vn-calib mag --live"), std::string::npos) << refused.message();
  auto assumed = registerValueFor(fit, RecordingRegisters{});
  ASSERT_TRUE(assumed.ok());
  EXPECT_EQ(assumed->C, fit.C);
}

TEST(RegisterValue, SingularRecordingCompensationIsAnError) {
  CompensationResult fit = someFit(SensorKind::kMag, somePipeline());
  fit.recorded_with->C.setZero();
  auto value = registerValueFor(fit);
  ASSERT_FALSE(value.ok());
  EXPECT_NE(value.message().find("singular"), std::string::npos) << value.message();
}

}  // namespace
}  // namespace vn::calib
