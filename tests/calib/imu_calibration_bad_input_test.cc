// Accelerometer and gyro fits refuse input they cannot solve, naming what was
// wrong and what would be right.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "multi_position_sim.h"
#include "vn/calib/imu_calibration.h"
#include "vn/calib/scale_misalignment.h"

namespace vn::calib {
namespace {

void expectError(const Status& s, const std::string& part) {
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(part), std::string::npos) << s.message();
}

std::vector<Eigen::Vector3d> cubeCorners() {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 3; ++i) {
    for (double s : {-1.0, 1.0}) {
      Eigen::Vector3d a = Eigen::Vector3d::Zero();
      a(i) = 9.8 * s;
      v.push_back(a);
    }
  }
  return v;
}

TEST(AccelCalibrationBadInput, TooFewPositions) {
  auto r = calibrateAccelerometer(cubeCorners());
  expectError(r.status(), "6 static positions");
  expectError(r.status(), "at least 9");
}

TEST(AccelCalibrationBadInput, PositionsInOnePlane) {
  std::vector<Eigen::Vector3d> v;
  for (int k = 0; k < 12; ++k) v.emplace_back(9.8 * std::cos(k * 0.5), 9.8 * std::sin(k * 0.5), 0.0);
  auto r = calibrateAccelerometer(v);
  expectError(r.status(), "needs more orientations");
}

TEST(AccelCalibrationBadInput, GravityAndNonFiniteMeans) {
  std::vector<Eigen::Vector3d> v = cubeCorners();
  for (int k = 0; k < 6; ++k) v.push_back(Eigen::Vector3d(1, 2, 3).normalized() * 9.8 * (k % 2 ? 1 : -1));
  AccelCalibrationOptions o;
  o.gravity = 0.0;
  expectError(calibrateAccelerometer(v, o).status(), "must be a positive magnitude");
  v[3](1) = NAN;
  expectError(calibrateAccelerometer(v).status(), "static mean 3 is not finite");
  std::vector<Eigen::Vector3d> same(12, Eigen::Vector3d(0, 0, 9.8));
  expectError(calibrateAccelerometer(same).status(), "every static mean is the same");
}

TEST(AccelCalibrationBadInput, DisturbedIntervalsAreRejected) {
  // Eighteen good positions, with the norm off by 5 % of g: no C fits that.
  std::vector<Eigen::Vector3d> v = cubeCorners();
  for (int k = 0; k < 12; ++k) {
    Eigen::Vector3d d(std::cos(k), std::sin(k), std::cos(2.0 * k));
    v.push_back(d.normalized() * 9.8 * (k % 2 ? 1.05 : 0.95));
  }
  AccelCalibrationOptions o;
  o.gravity = 9.8;
  auto r = calibrateAccelerometer(v, o);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->result.verdict, Verdict::kReject) << r->result.reason;
  EXPECT_NE(r->result.reason.find("disturbed"), std::string::npos) << r->result.reason;
}

TEST(AccelCalibrationVerdict, FewPositionsAreMarginalEvenWhenTheyFit) {
  // Ten exact means of a known C, B: the fit is perfect, but ten positions
  // are below the 12 the verdict asks for.
  const Eigen::Matrix3d C = testing::tedaldiC({1.01, 0.99, 1.02}, 0.01, 0.0, -0.01, 0, 0, 0);
  const Eigen::Vector3d B(0.2, -0.1, 0.3);
  std::vector<Eigen::Vector3d> v;
  for (int k = 0; k < 10; ++k) {
    const Eigen::Vector3d d = Eigen::Vector3d(std::cos(1.7 * k), std::sin(2.3 * k), std::cos(0.9 * k + 1.0)).normalized();
    v.push_back(C.inverse() * (9.8 * d) + B);
  }
  AccelCalibrationOptions o;
  o.gravity = 9.8;
  auto r = calibrateAccelerometer(v, o);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_LT(r->result.residual_rms_after, 1e-6);
  EXPECT_EQ(r->result.verdict, Verdict::kMarginal) << r->result.reason;
  EXPECT_NE(r->result.reason.find("needs more orientations"), std::string::npos) << r->result.reason;
}

TEST(ScaleMisalignment, DecomposesTedaldisProduct) {
  // T K with T's off-diagonals sin(angle) of known angles: the decomposition
  // returns K and the angles.
  const double a = std::sin(0.3 * std::numbers::pi / 180.0), b = std::sin(-0.7 * std::numbers::pi / 180.0);
  Eigen::Matrix3d t;
  t << 1, a, 0, b, 1, a, 0, 0, 1;
  const Eigen::Vector3d k(2e-4, 3e-4, 5e-4);
  const ScaleMisalignment d = decomposeScaleMisalignment(t * k.asDiagonal());
  EXPECT_NEAR((d.scale - k).norm(), 0.0, 1e-18);
  EXPECT_NEAR(d.misalignment_deg(0, 1), 0.3, 1e-12);
  EXPECT_NEAR(d.misalignment_deg(1, 0), -0.7, 1e-12);
  EXPECT_NEAR(d.misalignment_deg(1, 2), 0.3, 1e-12);
  EXPECT_EQ(d.misalignment_deg(2, 0), 0.0);
}

class GyroBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::SimOptions so;
    so.positions = 12;
    rec_ = testing::simulateMultiPosition(testing::defaultTruth(), so);
    ImuCalibrationOptions o;
    o.detector.initial_static_duration = 20.0;
    auto c = calibrateAccelOnly(rec_.accel, o);
    ASSERT_TRUE(c.ok()) << c.message();
    poses_ = c->poses;
  }
  testing::SimRecording rec_;
  std::vector<StaticPose> poses_;
};

TEST_F(GyroBadInput, TooFewPoses) {
  poses_.resize(5);
  expectError(calibrateGyro(rec_.gyro, poses_).status(), "give 4 movements");
}

TEST_F(GyroBadInput, PosesOutOfOrder) {
  std::swap(poses_[2], poses_[3]);
  expectError(calibrateGyro(rec_.gyro, poses_).status(), "poses must be in time order");
}

TEST_F(GyroBadInput, PosesOutsideTheGyroRecord) {
  poses_.back().end_time += 100.0;
  expectError(calibrateGyro(rec_.gyro, poses_).status(), "accel and gyro must be the same recording");
}

TEST_F(GyroBadInput, NoRotationBetweenPoses) {
  // Every pose sees the same gravity direction: no turn to fit the scale to.
  for (auto& p : poses_) p.gravity = Eigen::Vector3d::UnitZ();
  expectError(calibrateGyro(rec_.gyro, poses_).status(), "turns the gravity direction by 20 deg");
}

TEST_F(GyroBadInput, NoGyroSamplesInTheRestUsedForTheBias) {
  Vector3Series gyro;
  for (std::size_t k = 0; k < rec_.gyro.size(); ++k) {
    if (rec_.gyro.time[k] > poses_[0].end_time || rec_.gyro.time[k] == rec_.gyro.time.front()) {
      gyro.push_back(rec_.gyro.time[k], rec_.gyro.value[k]);
    }
  }
  poses_[0].start_time = gyro.time.front() + 1e-6;
  expectError(calibrateGyro(gyro, poses_).status(), "no gyro samples inside the static pose");
}

TEST(ImuCalibrationBadInput, EmptyThresholdList) {
  testing::SimOptions so;
  so.positions = 12;
  const auto rec = testing::simulateMultiPosition(testing::defaultTruth(), so);
  ImuCalibrationOptions o;
  o.threshold_multiples.clear();
  expectError(calibrateImu(rec.accel, rec.gyro, o).status(), "threshold_multiples is empty");
}

}  // namespace
}  // namespace vn::calib
