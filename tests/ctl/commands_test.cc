// vnctl's commands against an in-process device (fake_device.h): verified
// writes, the exit code of every way a request can fail, load's diff and
// dry run, apply-cal's verdict rule, and info's decoded outputs.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "fake_device.h"
#include "vn/calib/calibration_result.h"
#include "vn/ctl/commands.h"
#include "vn/ctl/config_file.h"

namespace vn::ctl {
namespace {

using testing::FakeDevice;

const std::vector<std::string> kMagValues = {"1.5", "0", "0", "0", "1", "0", "0", "0", "1", "0.1", "0", "0"};

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("vn_ctl_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(Commands, WriteIsSentThenReadBack) {
  FakeDevice device;
  Client client(device);
  Outcome o = writeRegister(client, "MagnetometerCompensation", kMagValues);
  ASSERT_EQ(o.exit, Exit::kOk) << o.message;
  ASSERT_EQ(device.requests.size(), 2u);
  EXPECT_EQ(device.requests[0].op, reg_request_t::OP_WRITE);
  EXPECT_EQ(device.requests[0].register_id, 23);
  EXPECT_EQ(device.requests[0].values, kMagValues);
  EXPECT_EQ(device.requests[1].op, reg_request_t::OP_READ);
  EXPECT_EQ(device.registers.at(23).real(std::size_t{0}), 1.5);
  EXPECT_NE(o.text.find("1.5"), std::string::npos) << o.text;
}

TEST(Commands, AReadBackThatDiffersIsExit4) {
  FakeDevice device;
  device.corrupt_register = 23;
  Client client(device);
  Outcome o = writeRegister(client, "23", kMagValues);
  EXPECT_EQ(o.exit, Exit::kMismatch);
  EXPECT_EQ(exitCode(o.exit), 4);
  EXPECT_NE(o.message.find("reads back"), std::string::npos) << o.message;
  EXPECT_NE(o.message.find("c00 1.5 -> 2.5"), std::string::npos) << o.message;
}

TEST(Commands, InvalidValuesSendNothing) {
  FakeDevice device;
  Client client(device);
  EXPECT_EQ(writeRegister(client, "23", std::vector<std::string>{"1"}).exit, Exit::kUsage);
  EXPECT_EQ(writeRegister(client, "ModelNumber", std::vector<std::string>{"x"}).exit, Exit::kUsage);
  EXPECT_EQ(writeRegister(client, "24", std::vector<std::string>{"1"}).exit, Exit::kUsage);
  EXPECT_EQ(writeRegister(client, "SerialBaudRate", std::vector<std::string>{"1000"}).exit, Exit::kUsage);
  EXPECT_EQ(knownMagneticDisturbance(client, "2").exit, Exit::kUsage);
  EXPECT_EQ(readRegister(client, "NoSuchRegister").exit, Exit::kUsage);
  EXPECT_TRUE(device.requests.empty());
}

TEST(Commands, EveryFailureHasItsExitCode) {
  FakeDevice device;
  Client client(device);
  device.refuse_writes = true;
  Outcome refused = writeRegister(client, "23", kMagValues);
  EXPECT_EQ(refused.exit, Exit::kUsage);
  EXPECT_NE(refused.message.find("restart vn-driver with --allow-writes"), std::string::npos) << refused.message;
  EXPECT_EQ(device.registers.at(23).real(std::size_t{0}), 1.0) << "nothing changed";
  device.refuse_writes = false;

  device.device_error = 0x07;
  Outcome error = readRegister(client, "23");
  EXPECT_EQ(error.exit, Exit::kDeviceError);
  EXPECT_EQ(exitCode(error.exit), 3);
  // Manual 3.7: 7 is Invalid Parameter.
  EXPECT_NE(error.message.find("0x07 Invalid Parameter"), std::string::npos) << error.message;
  device.device_error = 0;

  device.silent = true;
  device.attempts = 0;
  Outcome none = info(client);
  EXPECT_EQ(none.exit, Exit::kNoDevice);
  EXPECT_EQ(exitCode(none.exit), 2);
  EXPECT_EQ(device.attempts, 1) << "info stops at the first unanswered request (each would wait its timeout)";
  device.attempts = 0;
  EXPECT_EQ(dump(client).exit, Exit::kNoDevice);
  EXPECT_EQ(device.attempts, 1) << "so does dump";
  device.attempts = 0;
  const std::string missing_path = tempPath("none.yaml");
  std::ofstream(missing_path) << "registers:\n  AsyncDataOutputFrequency: {Adof: 10}\n  AsyncDataOutputType: {Ador: 0}\n";
  EXPECT_EQ(load(client, missing_path).exit, Exit::kNoDevice);
  EXPECT_EQ(device.attempts, 1) << "and load";
  std::filesystem::remove(missing_path);
}

TEST(Commands, InfoDecodesTheConfiguredOutputs) {
  FakeDevice device;
  device.set(6, "0");
  // Manual 4.2: group 1 (Common) bit 0 TimeStartup and bit 3 YawPitchRoll; 800/16 = 50 Hz.
  device.set(75, "1,16,01,0009");
  Client client(device);
  Outcome o = info(client);
  ASSERT_EQ(o.exit, Exit::kOk) << o.message;
  EXPECT_NE(o.text.find("VN-200"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("ASCII async output off"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("serial port 1 at 50 Hz (800/16): Common.TimeStartup, Common.YawPitchRoll"), std::string::npos)
      << o.text;
  EXPECT_NE(o.text.find("Binary output 2 (76):   off"), std::string::npos) << o.text;
}

TEST(Commands, LoadWritesOnlyWhatDiffersAndDryRunWritesNothing) {
  FakeDevice device;
  Client client(device);
  // The file: the device's dump with two registers changed.
  Outcome dumped = dump(client);
  ASSERT_EQ(dumped.exit, Exit::kOk) << dumped.message;
  std::string yaml = dumped.text;
  auto at = yaml.find("  MagnetometerCompensation:");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(yaml.find("c00: 1", at), 6, "c00: 1.5");
  at = yaml.find("  AsyncDataOutputFrequency:");
  yaml.replace(yaml.find("Adof: 40", at), 8, "Adof: 10");
  const std::string path = tempPath("load.yaml");
  std::ofstream(path) << yaml;

  device.requests.clear();
  Outcome plan = load(client, path, {.dry_run = true});
  ASSERT_EQ(plan.exit, Exit::kOk) << plan.message;
  EXPECT_EQ(device.writes(), 0);
  EXPECT_NE(plan.text.find("would write 7 AsyncDataOutputFrequency"), std::string::npos) << plan.text;
  EXPECT_NE(plan.text.find("Adof 40 -> 10"), std::string::npos) << plan.text;
  EXPECT_NE(plan.text.find("c00 1 -> 1.5"), std::string::npos) << plan.text;
  EXPECT_NE(plan.text.find("2 registers differ"), std::string::npos) << plan.text;
  EXPECT_NE(plan.text.find("dry run: nothing written"), std::string::npos);

  Outcome done = load(client, path);
  ASSERT_EQ(done.exit, Exit::kOk) << done.message;
  EXPECT_EQ(device.writes(), 2);
  EXPECT_EQ(device.registers.at(23).real(std::size_t{0}), 1.5);
  EXPECT_EQ(device.registers.at(7).integer(std::size_t{0}), 10);
  // Loading again finds nothing to do.
  device.requests.clear();
  Outcome again = load(client, path);
  EXPECT_EQ(again.exit, Exit::kOk);
  EXPECT_EQ(device.writes(), 0);
  EXPECT_NE(again.text.find("0 registers differ"), std::string::npos) << again.text;
  std::filesystem::remove(path);
}

TEST(Commands, LoadOfABadFileSendsNothing) {
  FakeDevice device;
  Client client(device);
  const std::string path = tempPath("bad.yaml");
  std::ofstream(path) << "registers:\n  AsyncDataOutputFrequency:\n    Adof: 10\n  SerialBaudRate:\n    BaudRate: 12345\n";
  Outcome o = load(client, path);
  EXPECT_EQ(o.exit, Exit::kUsage);
  EXPECT_NE(o.message.find(path + " line 4"), std::string::npos) << o.message;
  EXPECT_TRUE(device.requests.empty()) << "the valid register before the bad one is not written either";
  std::filesystem::remove(path);
}

calib::CompensationResult magResult(calib::Verdict verdict) {
  calib::CompensationResult r;
  r.kind = calib::SensorKind::kMag;
  r.C << 1.02, 0.01, 0, 0.01, 0.98, 0, 0, 0, 1.0;
  r.B << 0.05, -0.02, 0.1;
  r.verdict = verdict;
  r.reason = verdict == calib::Verdict::kAccept ? "" : "coverage 40 %: rotate through more orientations";
  r.recorded_with = calib::RecordingRegisters{};  // recorded at the factory compensation
  return r;
}

TEST(Commands, ApplyCalWritesTheRegisterAndRefusesAVerdictThatIsNotAccept) {
  FakeDevice device;
  Client client(device);
  const std::string path = tempPath("cal.yaml");
  calib::CalibrationFile file;
  file.mag = magResult(calib::Verdict::kMarginal);
  ASSERT_TRUE(calib::writeCalibrationFile(path, file).ok());

  Outcome refused = applyCalibration(client, path);
  EXPECT_EQ(refused.exit, Exit::kUsage);
  EXPECT_NE(refused.message.find("mag verdict is marginal"), std::string::npos) << refused.message;
  EXPECT_NE(refused.message.find("--force"), std::string::npos);
  EXPECT_TRUE(device.requests.empty());

  Outcome forced = applyCalibration(client, path, {.save = true, .force = true});
  ASSERT_EQ(forced.exit, Exit::kOk) << forced.message;
  const auto& v = device.registers.at(23);
  // Register 23 holds C row-major then B (manual 6.2.1), as floats.
  EXPECT_EQ(v.real(std::size_t{0}), static_cast<double>(1.02f));
  EXPECT_EQ(v.real(std::size_t{1}), static_cast<double>(0.01f));
  EXPECT_EQ(v.real(std::size_t{4}), static_cast<double>(0.98f));
  EXPECT_EQ(v.real(std::size_t{9}), static_cast<double>(0.05f));
  EXPECT_EQ(v.real(std::size_t{11}), static_cast<double>(0.1f));
  EXPECT_EQ(device.requests.back().op, reg_request_t::OP_WRITE_SETTINGS) << "--save ends with Write Settings";
  EXPECT_NE(forced.text.find("23 MagnetometerCompensation"), std::string::npos) << forced.text;

  file.mag = magResult(calib::Verdict::kAccept);
  file.mag->kind = calib::SensorKind::kMag;
  file.gyro = magResult(calib::Verdict::kAccept);
  file.gyro->kind = calib::SensorKind::kGyro;
  file.gyro->B << 0.001, 0.002, -0.003;
  ASSERT_TRUE(calib::writeCalibrationFile(path, file).ok());
  device.requests.clear();
  Outcome accepted = applyCalibration(client, path);
  ASSERT_EQ(accepted.exit, Exit::kOk) << accepted.message;
  EXPECT_EQ(device.registers.at(84).real(std::size_t{11}), static_cast<double>(-0.003f));
  EXPECT_NE(device.requests.back().op, reg_request_t::OP_WRITE_SETTINGS) << "no --save, no Write Settings";
  std::filesystem::remove(path);
}

TEST(Commands, ApplyCalOfAMissingFileSaysSo) {
  FakeDevice device;
  Client client(device);
  Outcome o = applyCalibration(client, tempPath("missing.yaml"));
  EXPECT_EQ(o.exit, Exit::kUsage);
  EXPECT_NE(o.message.find("missing.yaml"), std::string::npos) << o.message;
  EXPECT_TRUE(device.requests.empty());
}

}  // namespace
}  // namespace vn::ctl
