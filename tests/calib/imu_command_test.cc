// `vn-calib imu` as a process: flags, bad input, the Xsens text files, and a
// simulated recording through an LCM log of vn.imu_t (the --log path).
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "../driver/sim_process.h"
#include "multi_position_sim.h"
#include "vn/calibration_t.hpp"
#include "vn/calib/calibration_result.h"
#include "vn/calib/scale_misalignment.h"
#include "vn/imu_t.hpp"

namespace vn::calib {
namespace {

const std::string kCalib = VN_BINARY_DIR "/calib/vn-calib";
const std::string kData = VN_SOURCE_DIR "/tests/data/imu_tk/";

struct CalibRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs vn-calib with a 120 s bound (coreutils timeout), capturing its output.
CalibRun runCalib(const std::string& args) {
  CalibRun r;
  FILE* p = ::popen(("timeout -k 5 120 " + kCalib + " " + args + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string tempDir(const std::string& tag) {
  const std::string d = ::testing::TempDir() + "vn_calimu_" + tag + "_" + std::to_string(::getpid());
  std::filesystem::create_directories(d);
  return d;
}

TEST(ImuCommand, HelpNamesEveryFlagAndTheExitCodes) {
  const CalibRun r = runCalib("imu --help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* flag : {"--log", "--prefix", "--accel", "--gyro", "--gravity", "--out", "--plots",
                           "--threshold-multiple", "--initial-static", "--window", "--min-interval",
                           "--bias-all-intervals", "--publish", "--lcm-url", "--accel-nominal-scale", "--gyro-nominal-offset", "Exit codes",
                           "--apply", "--save", "--force", "--recorded-with-factory", "--recorded-with-current",
                           "--output-prefix", "3 --apply refused", "4 --apply failed"}) {
    EXPECT_NE(r.output.find(flag), std::string::npos) << flag;
  }
}

TEST(ImuCommand, BadInvocationsExitOneWithTheReason) {
  const std::string dir = tempDir("bad");
  CalibRun r = runCalib("imu --out " + dir + "/r.yaml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("give --log FILE.lcm, or --accel FILE.txt and --gyro FILE.txt"), std::string::npos) << r.output;

  r = runCalib("imu --accel " + kData + "xsens_acc.mat --out " + dir + "/r.yaml");  // --gyro missing
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--gyro"), std::string::npos) << r.output;

  {
    std::ofstream f(dir + "/broken.txt");
    f << "0.0 1 2 3\n0.01 1 2\n";
  }
  r = runCalib("imu --accel " + dir + "/broken.txt --gyro " + dir + "/broken.txt --out " + dir + "/r.yaml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(dir + "/broken.txt:2: expected 4 finite numbers"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/r.yaml"));

  // An --out that is not a calibration file is not overwritten.
  {
    std::ofstream f(dir + "/notes.yaml");
    f << "shopping: [milk]\n";
  }
  r = runCalib("imu --accel " + kData + "xsens_acc.mat --gyro " + kData + "xsens_gyro.mat --out " + dir + "/notes.yaml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("is not a calibration file"), std::string::npos) << r.output;
  std::ifstream f(dir + "/notes.yaml");
  std::string content((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(content, "shopping: [milk]\n");
}

TEST(ImuCommand, XsensTextFilesKeepAMagResultAndDrawPlots) {
  const std::string dir = tempDir("xsens");
  const std::string out = dir + "/result.yaml";
  CalibrationFile before;
  CompensationResult mag;
  mag.kind = SensorKind::kMag;
  mag.B = Eigen::Vector3d(0.1, -0.2, 0.3);
  mag.verdict = Verdict::kAccept;
  before.mag = mag;
  ASSERT_TRUE(writeCalibrationFile(out, before).ok());

  const CalibRun r = runCalib("imu --accel " + kData + "xsens_acc.mat --gyro " + kData + "xsens_gyro.mat --gravity 9.81744 --out " +
                         out + " --plots " + dir + "/plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("accelerometer (register 25)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gyro (register 84)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("verdict: accept"), std::string::npos) << r.output;
  auto file = readCalibrationFile(out);
  ASSERT_TRUE(file.ok()) << file.message();
  ASSERT_TRUE(file->mag && file->accel && file->gyro);
  EXPECT_EQ(file->mag->B, mag.B);
  EXPECT_LE(file->accel->residual_rms_after, 0.0075);
  EXPECT_GE(file->accel->n_samples, 35);
  EXPECT_DOUBLE_EQ(file->accel->reference_norm, 9.81744);
  EXPECT_GT(file->gyro->n_samples, 30);
  for (const char* png : {"/plots/accel_norm_error.png", "/plots/gyro_rotation_error.png"}) {
    ASSERT_TRUE(std::filesystem::exists(dir + png)) << png;
    EXPECT_GT(std::filesystem::file_size(dir + png), 1000u) << png;
  }
}

TEST(ImuCommand, PublishesBothResultsOnCalibration) {
  const std::string url = vn::driver::testing::uniqueLcm(120);
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  struct Sink {
    std::vector<vn::calibration_t> got;
    void on(const lcm::ReceiveBuffer*, const std::string&, const vn::calibration_t* m) { got.push_back(*m); }
  } sink;
  lcm.subscribe("CALIBRATION", &Sink::on, &sink);
  const std::string dir = tempDir("publish");
  const CalibRun r = runCalib("imu --accel " + kData + "xsens_acc.mat --gyro " + kData +
                              "xsens_gyro.mat --gravity 9.81744 --publish --lcm-url '" + url + "' --out " + dir + "/r.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The datagrams wait in the socket; drain them with a bounded wait.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (sink.got.size() < 2 && std::chrono::steady_clock::now() < deadline) lcm.handleTimeout(100);
  ASSERT_EQ(sink.got.size(), 2u);
  auto file = readCalibrationFile(dir + "/r.yaml");
  ASSERT_TRUE(file.ok()) << file.message();
  const vn::calibration_t& acc = sink.got[0];
  const vn::calibration_t& gyr = sink.got[1];
  EXPECT_EQ(acc.kind, vn::calibration_t::KIND_ACCEL);
  EXPECT_EQ(acc.register_id, 25);
  EXPECT_EQ(gyr.kind, vn::calibration_t::KIND_GYRO);
  EXPECT_EQ(gyr.register_id, 84);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(acc.b[i], file->accel->B(i));
    EXPECT_DOUBLE_EQ(gyr.b[i], file->gyro->B(i));
    for (int j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(gyr.c[i][j], file->gyro->C(i, j));
  }
  EXPECT_DOUBLE_EQ(acc.residual_rms_after, file->accel->residual_rms_after);
  EXPECT_EQ(acc.verdict, vn::calibration_t::VERDICT_ACCEPT);
  EXPECT_EQ(acc.first_time_startup_ns, 29'840'000);  // the first line's 2.984e-02 s
}

TEST(ImuCommand, LcmLogOfASimulatedRecording) {
  // The simulated device's uncompensated accel/gyro in m/s^2 and rad/s,
  // written as vn.imu_t on VN200_IMU like vn-driver publishes them.
  testing::SimOptions so;
  so.gravity = 9.80665;
  const auto truth = testing::defaultTruth();
  const auto rec = testing::simulateMultiPosition(truth, so);
  const std::string dir = tempDir("log");
  const std::string log_path = dir + "/imu.lcm";
  {
    lcm::LogFile log(log_path, "w");
    ASSERT_TRUE(log.good());
    std::vector<std::uint8_t> buf;
    for (std::size_t k = 0; k < rec.accel.size(); ++k) {
      vn::imu_t m{};
      m.utime = 1'700'000'000'000'000 + static_cast<std::int64_t>(k) * 10'000;
      m.time.has_time_startup = true;
      m.time.time_startup_ns = static_cast<std::int64_t>(std::llround(rec.accel.time[k] * 1e9));
      m.has_uncomp_accel = m.has_uncomp_gyro = true;
      for (int i = 0; i < 3; ++i) {
        m.uncomp_accel_mps2[i] = static_cast<float>(rec.accel.value[k](i));
        m.uncomp_gyro_radps[i] = static_cast<float>(rec.gyro.value[k](i));
      }
      buf.resize(static_cast<std::size_t>(m.getEncodedSize()));
      ASSERT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
      lcm::LogEvent e{};
      e.eventnum = static_cast<int64_t>(k);
      e.timestamp = m.utime;
      e.channel = "TEST_IMU";
      e.datalen = static_cast<int32_t>(buf.size());
      e.data = buf.data();
      ASSERT_EQ(log.writeEvent(&e), 0);
    }
  }
  const std::string out = dir + "/result.yaml";
  CalibRun r = runCalib("imu --log " + log_path + " --out " + out);  // default prefix VN200: no messages
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no messages on channel VN200_IMU"), std::string::npos) << r.output;

  r = runCalib("imu --log " + log_path + " --prefix TEST --initial-static 20 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto file = readCalibrationFile(out);
  ASSERT_TRUE(file.ok()) << file.message();
  ASSERT_TRUE(file->accel && file->gyro);
  // Same targets as the library test (the float32 message adds ~1e-6 relative).
  const auto est_a = decomposeScaleMisalignment(file->accel->C), tru_a = decomposeScaleMisalignment(rec.accel_C);
  const auto est_g = decomposeScaleMisalignment(file->gyro->C), tru_g = decomposeScaleMisalignment(rec.gyro_C);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(est_a.scale(i) / tru_a.scale(i), 1.0, 1e-3);
    EXPECT_NEAR(est_g.scale(i) / tru_g.scale(i), 1.0, 1e-3);
    EXPECT_LT(std::abs((rec.accel_C * (file->accel->B - rec.accel_B))(i)), 9.80665e-3);
    EXPECT_LT(std::abs((rec.gyro_C * (file->gyro->B - rec.gyro_B))(i)), 0.01 * std::numbers::pi / 180.0);
    for (int j = 0; j < 3; ++j) {
      if (i == j) continue;
      EXPECT_NEAR(est_a.misalignment_deg(i, j), tru_a.misalignment_deg(i, j), 0.05);
      EXPECT_NEAR(est_g.misalignment_deg(i, j), tru_g.misalignment_deg(i, j), 0.05);
    }
  }
}

// --output-prefix renames the channel for a second device: DEV2_CALIBRATION, nothing on CALIBRATION.
TEST(ImuCommand, OutputPrefixPublishesOnPrefixedCalibration) {
  const std::string url = vn::driver::testing::uniqueLcm(121);
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  struct Sink {
    std::vector<std::string> channels;
    void on(const lcm::ReceiveBuffer*, const std::string& channel, const vn::calibration_t*) { channels.push_back(channel); }
  } sink;
  lcm.subscribe(".*CALIBRATION", &Sink::on, &sink);
  const std::string dir = tempDir("prefix");
  const CalibRun r = runCalib("imu --accel " + kData + "xsens_acc.mat --gyro " + kData +
                              "xsens_gyro.mat --gravity 9.81744 --publish --output-prefix DEV2 --lcm-url '" + url +
                              "' --out " + dir + "/r.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (sink.channels.size() < 2 && std::chrono::steady_clock::now() < deadline) lcm.handleTimeout(100);
  ASSERT_EQ(sink.channels.size(), 2u);
  EXPECT_EQ(sink.channels[0], "DEV2_CALIBRATION");
  EXPECT_EQ(sink.channels[1], "DEV2_CALIBRATION");
}

}  // namespace
}  // namespace vn::calib
