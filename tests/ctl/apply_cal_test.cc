// `vnctl apply-cal` and the composition hazard: a mag fit is relative to the
// register 23 (and 26) the recording was made with, because UncompMag
// carries them (manual 4.6.2); accel/gyro fits only to register 26
// (UncompAccel/UncompGyro carry neither 25 nor 84).  apply-cal composes
// through calib/vn/calib/register_value.h, as vn-calib --apply does.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <random>

#include "fake_device.h"
#include "vn/calib/calibration_result.h"
#include "vn/ctl/commands.h"

namespace vn::ctl {
namespace {

using testing::FakeDevice;

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("vn_applycal_" + std::to_string(::getpid()) + "_" + name)).string();
}

// A mag fit X = C_fit (U - B_fit) of samples recorded with register 23 = (C0, B0).
calib::CompensationResult magFit() {
  calib::CompensationResult r;
  r.kind = calib::SensorKind::kMag;
  r.C << 0.96, 0.02, 0, 0.02, 1.05, 0.01, 0, 0.01, 1.0;
  r.B << 0.04, -0.03, 0.02;
  r.verdict = calib::Verdict::kAccept;
  return r;
}

Eigen::Matrix3d matrixOf(const protocol::RegisterValue& v) {
  Eigen::Matrix3d m;
  for (std::size_t i = 0; i < 9; ++i) m(static_cast<int>(i / 3), static_cast<int>(i % 3)) = v.real(i);
  return m;
}
Eigen::Vector3d offsetOf(const protocol::RegisterValue& v) {
  return {v.real(std::size_t{9}), v.real(std::size_t{10}), v.real(std::size_t{11})};
}

// The device's Mag output with register 23 = (C, B) and 26 = identity is
// C (M - B); the fit on UncompMag U = C0 (M - B0) promised C_fit (U - B_fit).
void expectSameOutput(const Eigen::Matrix3d& C, const Eigen::Vector3d& B, const Eigen::Matrix3d& C0,
                      const Eigen::Vector3d& B0, const calib::CompensationResult& fit) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 0.5);
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d M(n(rng), n(rng), n(rng));
    const Eigen::Vector3d want = fit.C * (C0 * (M - B0) - fit.B);
    EXPECT_LE((C * (M - B) - want).norm(), 2e-6) << "float registers; sample " << i;
  }
}

TEST(ApplyCal, MagFitIsComposedWithTheRegister23ItWasRecordedWith) {
  FakeDevice device;
  Client client(device);
  // The device now holds something else again (e.g. reset to factory): the
  // recording's registers, not today's, decide.
  Eigen::Matrix3d C0;
  C0 << 1.2, 0.05, 0, 0.05, 0.85, 0, 0, 0, 1.1;
  const Eigen::Vector3d B0(0.1, -0.05, 0.2);
  calib::CompensationResult fit = magFit();
  calib::RecordingRegisters rec;
  rec.C = C0;
  rec.B = B0;
  fit.recorded_with = rec;
  calib::CalibrationFile file;
  file.mag = fit;
  const std::string path = tempPath("composed.yaml");
  ASSERT_TRUE(calib::writeCalibrationFile(path, file).ok());
  Outcome o = applyCalibration(client, path);
  ASSERT_EQ(o.exit, Exit::kOk) << o.message;
  const auto& v = device.registers.at(23);
  expectSameOutput(matrixOf(v), offsetOf(v), C0, B0, fit);
  // Written as-is (the old apply-cal) it would be wrong by the whole C0.
  EXPECT_GT((matrixOf(v) - fit.C).cwiseAbs().maxCoeff(), 0.1);
  std::filesystem::remove(path);
}

TEST(ApplyCal, UnknownRecordingRegistersAreRefusedBeforeAnythingIsSent) {
  FakeDevice device;
  Client client(device);
  calib::CalibrationFile file;
  file.mag = magFit();  // no recorded_with (a file from before, or a text recording)
  const std::string path = tempPath("unknown.yaml");
  ASSERT_TRUE(calib::writeCalibrationFile(path, file).ok());
  Outcome o = applyCalibration(client, path);
  EXPECT_EQ(o.exit, Exit::kUsage);
  EXPECT_NE(o.message.find("recorded_with"), std::string::npos) << o.message;
  EXPECT_NE(o.message.find("registers 23 and 26"), std::string::npos) << o.message;
  EXPECT_NE(o.message.find("--recorded-with-current"), std::string::npos) << o.message;
  EXPECT_TRUE(device.requests.empty());
  std::filesystem::remove(path);
}

TEST(ApplyCal, RecordedWithCurrentComposesWithTheDevicesRegistersNow) {
  FakeDevice device;
  Client client(device);
  device.set(23, "1.25,0,0,0,1,0,0,0,0.75,0.03125,0,-0.0625");  // exact in float
  Eigen::Matrix3d C0 = Eigen::Vector3d(1.25, 1.0, 0.75).asDiagonal();
  const Eigen::Vector3d B0(0.03125, 0, -0.0625);
  calib::CalibrationFile file;
  file.mag = magFit();
  const std::string path = tempPath("current.yaml");
  ASSERT_TRUE(calib::writeCalibrationFile(path, file).ok());
  Outcome o = applyCalibration(client, path, {.recorded_with_current = true});
  ASSERT_EQ(o.exit, Exit::kOk) << o.message;
  EXPECT_NE(o.text.find("as the device holds them now"), std::string::npos) << o.text;
  const auto& v = device.registers.at(23);
  expectSameOutput(matrixOf(v), offsetOf(v), C0, B0, *file.mag);
  std::filesystem::remove(path);
}

TEST(ApplyCal, GyroFitIsTheRegisterValueWhateverRegister84HeldWhileRecording) {
  FakeDevice device;
  Client client(device);
  calib::CompensationResult fit = magFit();
  fit.kind = calib::SensorKind::kGyro;
  fit.B << 0.001, -0.002, 0.0005;
  calib::RecordingRegisters rec;  // register 84 was not identity, 26 was
  rec.C = Eigen::Matrix3d::Identity() * 1.1;
  rec.B << 0.01, 0.01, 0.01;
  fit.recorded_with = rec;
  calib::CalibrationFile file;
  file.gyro = fit;
  const std::string path = tempPath("gyro.yaml");
  ASSERT_TRUE(calib::writeCalibrationFile(path, file).ok());
  Outcome o = applyCalibration(client, path);
  ASSERT_EQ(o.exit, Exit::kOk) << o.message;
  const auto& v = device.registers.at(84);
  EXPECT_LE((matrixOf(v) - fit.C).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LE((offsetOf(v) - fit.B).cwiseAbs().maxCoeff(), 1e-9);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace vn::ctl
