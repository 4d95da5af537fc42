// The result file (calibration_result.h): what vn-calib writes and
// `vnctl apply-cal` / `vn-calib --apply` read.
#include "vn/calib/calibration_result.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace vn::calib {
namespace {

std::string tempPath(const std::string& tag) {
  return (std::filesystem::temp_directory_path() / ("vn_calres_" + tag + "_" + std::to_string(::getpid()) + ".yaml"))
      .string();
}

CompensationResult sampleMag() {
  CompensationResult r;
  r.kind = SensorKind::kMag;
  r.C << 0.98, 0.01, -0.02, 0.01, 1.03, 0.005, -0.02, 0.005, 0.99;
  r.B << 0.021, -0.0147, 0.0101;
  r.reference_norm = 0.4733;
  r.n_samples = 12345;
  r.residual_rms_before = 0.031;
  r.residual_rms_after = 0.0014;
  r.residual_max_before = 0.07;
  r.residual_max_after = 0.006;
  r.coverage = 0.93;
  r.condition_number = 15.5;
  r.verdict = Verdict::kAccept;
  r.reason = "good: 0.30 % of the field";
  return r;
}

TEST(CalibrationResult, RegistersAndNamesAreTheManuals) {
  // Manual 6.2.1, 6.2.2, 6.2.3 (Magnetometer/Accelerometer/Gyro Compensation).
  EXPECT_EQ(compensationRegister(SensorKind::kMag), 23);
  EXPECT_EQ(compensationRegister(SensorKind::kAccel), 25);
  EXPECT_EQ(compensationRegister(SensorKind::kGyro), 84);
  EXPECT_STREQ(sensorKey(SensorKind::kMag), "mag");
  EXPECT_STREQ(sensorKey(SensorKind::kAccel), "accel");
  EXPECT_STREQ(sensorKey(SensorKind::kGyro), "gyro");
  EXPECT_STREQ(verdictName(Verdict::kAccept), "accept");
  EXPECT_STREQ(verdictName(Verdict::kMarginal), "marginal");
  EXPECT_STREQ(verdictName(Verdict::kReject), "reject");
}

TEST(CalibrationResult, WriteThenReadRoundTripsEveryField) {
  const std::string path = tempPath("roundtrip");
  CalibrationFile file;
  file.mag = sampleMag();
  CompensationResult gyro = sampleMag();
  gyro.kind = SensorKind::kGyro;
  gyro.B << 1e-4, -2e-4, 3e-5;
  gyro.verdict = Verdict::kMarginal;
  file.gyro = gyro;
  ASSERT_TRUE(writeCalibrationFile(path, file).ok());
  EXPECT_FALSE(std::filesystem::exists(path + ".partial")) << "the partial file is renamed away";
  auto back = readCalibrationFile(path);
  ASSERT_TRUE(back.ok()) << back.message();
  ASSERT_TRUE(back->mag && back->gyro);
  EXPECT_FALSE(back->accel.has_value());
  const CompensationResult& m = *back->mag;
  EXPECT_EQ(m.kind, SensorKind::kMag);
  EXPECT_EQ(m.C, file.mag->C);  // 17 digits: exact
  EXPECT_EQ(m.B, file.mag->B);
  EXPECT_EQ(m.reference_norm, 0.4733);
  EXPECT_EQ(m.n_samples, 12345);
  EXPECT_EQ(m.residual_rms_before, 0.031);
  EXPECT_EQ(m.residual_rms_after, 0.0014);
  EXPECT_EQ(m.residual_max_before, 0.07);
  EXPECT_EQ(m.residual_max_after, 0.006);
  EXPECT_EQ(m.coverage, 0.93);
  EXPECT_EQ(m.condition_number, 15.5);
  EXPECT_EQ(m.verdict, Verdict::kAccept);
  EXPECT_EQ(m.reason, "good: 0.30 % of the field");
  EXPECT_EQ(back->gyro->kind, SensorKind::kGyro);
  EXPECT_EQ(back->gyro->B, gyro.B);
  EXPECT_EQ(back->gyro->verdict, Verdict::kMarginal);
  std::filesystem::remove(path);
}

TEST(CalibrationResult, FileLayoutIsRegisterFieldOrder) {
  // C row-major as register 23's fields c00 c01 c02 c10 ..., then B.
  const std::string text =
      "mag:\n  register: 23\n  C: [[1, 2, 3], [4, 5, 6], [7, 8, 9]]\n  B: [0.1, 0.2, 0.3]\n  verdict: accept\n";
  auto f = parseCalibrationYaml(text);
  ASSERT_TRUE(f.ok()) << f.message();
  EXPECT_EQ(f->mag->C(0, 1), 2.0);
  EXPECT_EQ(f->mag->C(1, 0), 4.0);
  EXPECT_EQ(f->mag->C(2, 2), 9.0);
  EXPECT_EQ(f->mag->B(2), 0.3);
}

TEST(CalibrationResult, MissingVerdictIsMarginal) {
  auto f = parseCalibrationYaml("accel:\n  C: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n  B: [0, 0, 0]\n");
  ASSERT_TRUE(f.ok()) << f.message();
  EXPECT_EQ(f->accel->verdict, Verdict::kMarginal);
}

void expectError(const std::string& text, const std::string& fragment) {
  auto f = parseCalibrationYaml(text, "test.yaml");
  ASSERT_FALSE(f.ok()) << text;
  EXPECT_NE(f.message().find(fragment), std::string::npos) << f.message();
  EXPECT_NE(f.message().find("test.yaml"), std::string::npos) << "names the file: " << f.message();
}

TEST(CalibrationResult, RefusalsNameTheKeyAndWhatIsExpected) {
  const std::string C = "  C: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n";
  const std::string B = "  B: [0, 0, 0]\n";
  expectError("mag:\n  C: [[1, 0, 0], [0, 1, 0]]\n" + B, "3 rows of 3 numbers");
  expectError("mag:\n  C: [[1, 0, 0], [0, 1], [0, 0, 1]]\n" + B, "row 1");
  expectError("mag:\n" + C + "  B: [0, 0]\n", "B: must be 3 numbers");
  expectError("mag:\n  C: [[1, 0, 0], [0, x, 0], [0, 0, 1]]\n" + B, "C[1][1]");
  expectError("mag:\n  C: [[1, 0, 0], [0, .nan, 0], [0, 0, 1]]\n" + B, "finite");
  expectError("mag:\n" + C + B + "  register: 25\n", "expected 23");
  expectError("mag:\n" + C + B + "  verdict: great\n", "accept, marginal, reject");
  expectError("mag:\n" + C + B + "  colour: red\n", "unknown key 'colour'");
  expectError("magnetometer:\n" + C + B, "expected mag, accel or gyro");
  expectError("mag: [1, 2]\n", "expected a mapping with C and B");
  expectError("- 1\n- 2\n", "expected a mapping");
  expectError("mag: {C: [[1, 0, 0]\n", "not valid YAML");
  expectError("{}\n", "no mag, accel or gyro");
}

TEST(CalibrationResult, FileErrors) {
  auto missing = readCalibrationFile("/nonexistent/dir/cal.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("/nonexistent/dir/cal.yaml"), std::string::npos);
  CalibrationFile empty;
  auto s = writeCalibrationFile(tempPath("empty"), empty);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("nothing to write"), std::string::npos);
  CalibrationFile one;
  one.mag = sampleMag();
  auto bad_dir = writeCalibrationFile("/nonexistent/dir/cal.yaml", one);
  ASSERT_FALSE(bad_dir.ok());
  EXPECT_NE(bad_dir.message().find("folder"), std::string::npos) << bad_dir.message();
}

TEST(CalibrationResult, IndexingBySensorKind) {
  CalibrationFile f;
  f[SensorKind::kAccel] = sampleMag();
  EXPECT_TRUE(f.accel.has_value());
  EXPECT_FALSE(f.mag.has_value());
  const CalibrationFile& cf = f;
  EXPECT_TRUE(cf[SensorKind::kAccel].has_value());
  EXPECT_FALSE(cf[SensorKind::kGyro].has_value());
}

}  // namespace
}  // namespace vn::calib

namespace vn::calib {
namespace {

TEST(CalibrationResult, RecordingRegistersAndBlockFiguresRoundTrip) {
  const std::string path = tempPath("recorded");
  CalibrationFile file;
  file.mag = sampleMag();
  RecordingRegisters rec;
  rec.C << 1.1, 0.02, 0, 0.02, 0.9, 0, 0, 0, 1.0;
  rec.B << 0.1, -0.2, 0.3;
  rec.rotation << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  file.mag->recorded_with = rec;
  file.mag->samples_per_block = 8;
  file.mag->residual_rms_after_raw = 0.0018;
  file.accel = sampleMag();
  file.accel->kind = SensorKind::kAccel;  // no recorded_with: stays unknown
  ASSERT_TRUE(writeCalibrationFile(path, file).ok());
  auto back = readCalibrationFile(path);
  ASSERT_TRUE(back.ok()) << back.message();
  ASSERT_TRUE(back->mag->recorded_with.has_value());
  EXPECT_EQ(back->mag->recorded_with->C, rec.C);
  EXPECT_EQ(back->mag->recorded_with->B, rec.B);
  EXPECT_EQ(back->mag->recorded_with->rotation, rec.rotation);
  EXPECT_EQ(back->mag->samples_per_block, 8);
  EXPECT_EQ(back->mag->residual_rms_after_raw, 0.0018);
  EXPECT_FALSE(back->accel->recorded_with.has_value());
  EXPECT_EQ(back->accel->samples_per_block, 1);
  EXPECT_EQ(back->accel->residual_rms_after_raw, back->accel->residual_rms_after) << "no blocks: the same figure";
  std::filesystem::remove(path);
}

TEST(CalibrationResult, BadRecordingRegistersNameTheKey) {
  auto f = parseCalibrationYaml("mag:\n  C: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n  B: [0, 0, 0]\n"
                                "  recorded_with: {C: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], B: [0, 0, 0], rotation: [1, 2]}\n");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.message().find("mag.recorded_with.rotation"), std::string::npos) << f.message();
  f = parseCalibrationYaml("mag:\n  C: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n  B: [0, 0, 0]\n  recorded_with: {R: 1}\n");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.message().find("unknown key 'R'"), std::string::npos) << f.message();
}

}  // namespace
}  // namespace vn::calib
