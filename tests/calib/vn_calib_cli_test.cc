// vn-calib as a program: --help, flag errors, and the documented exit codes
// on text input (no device needed), and --apply refusals.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "../ctl/run_program.h"
#include "../driver/sim_process.h"
#include <lcm/lcm-cpp.hpp>

#include "vn/calib/calibration_result.h"
#include "vn/imu_t.hpp"

namespace vn::calib {
namespace {

using namespace std::chrono_literals;
using vn::driver::testing::Process;
const std::string kCalib = VN_BINARY_DIR "/calib/vn-calib";

int run(std::vector<std::string> args, std::chrono::seconds timeout = 30s) {
  Process p(kCalib, std::move(args));
  return p.waitExit(timeout);
}

// `time x y z` of a distorted 0.47 G field; level_only: directions in one plane.
std::string writeInput(const std::string& tag, bool level_only) {
  const std::string path = vn::driver::testing::uniquePath(tag) + ".txt";
  std::ofstream f(path);
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    double x = g(rng), y = g(rng), z = level_only ? 0.3 : g(rng);
    const double n = std::sqrt(x * x + y * y + z * z);
    x = 0.47 * x / n, y = 0.47 * y / n, z = 0.47 * z / n;
    f << i * 0.01 << ' ' << 1.2 * x + 0.1 * y + 0.2 << ' ' << 0.1 * x + 0.9 * y - 0.1 << ' ' << 1.05 * z + 0.05
      << '\n';
  }
  return path;
}

TEST(VnCalibCli, HelpAndFlagErrors) {
  EXPECT_EQ(run({"--help"}), 0);
  EXPECT_EQ(run({"mag", "--help"}), 0);
  EXPECT_EQ(run({}), 1) << "a subcommand is required";
  EXPECT_EQ(run({"mag", "--out", "/tmp/x.yaml"}), 1) << "a source is required";
  EXPECT_EQ(run({"mag", "--live", "--log", "/etc/hostname", "--out", "/tmp/x.yaml"}), 1) << "only one source";
  EXPECT_EQ(run({"mag", "--live", "--out", "/tmp/x.yaml", "--save"}), 1) << "--save needs --apply";
  const std::string input = writeInput("cli_flags", false);
  EXPECT_EQ(run({"mag", "--input", input, "--out", "/tmp/x.yaml"}), 1) << "no field strength and no position";
  EXPECT_EQ(run({"mag", "--input", input, "--continuous", "--field-strength", "0.47", "--out", "/tmp/x.yaml"}), 1)
      << "--continuous needs --live";
  std::filesystem::remove(input);
}

TEST(VnCalibCli, TextInputAcceptedWritesTheResult) {
  const std::string input = writeInput("cli_good", false);
  const std::string out = vn::driver::testing::uniquePath("cli_good") + ".yaml";
  const std::string plots = vn::driver::testing::uniquePath("cli_good_plots");
  EXPECT_EQ(run({"mag", "--input", input, "--field-strength", "0.47", "--out", out, "--plots", plots, "--lcm-url",
                 vn::driver::testing::uniqueLcm(81)}),
            0);
  auto file = readCalibrationFile(out);
  ASSERT_TRUE(file.ok()) << file.message();
  ASSERT_TRUE(file->mag.has_value());
  EXPECT_EQ(file->mag->verdict, Verdict::kAccept);
  // The distortion written above: M = S m + B with B = (0.2, -0.1, 0.05).
  EXPECT_NEAR(file->mag->B.x(), 0.2, 1e-6);
  EXPECT_NEAR(file->mag->B.y(), -0.1, 1e-6);
  EXPECT_NEAR(file->mag->B.z(), 0.05, 1e-6);
  EXPECT_TRUE(std::filesystem::exists(plots + "/mag_calibration.gp"));
  std::filesystem::remove(input);
  std::filesystem::remove(out);
  std::filesystem::remove_all(plots);
}

// --lat/--lon/--alt/--date: the reference is WMM2025's total intensity, here
// checked against NOAA's test value (data/wmm/WMM2025_TEST_VALUES.csv row 1:
// 2025.0, 28 km, 89 N 121 W, F = 56214.419888 nT).
TEST(VnCalibCli, FieldStrengthFromWmm) {
  const std::string input = writeInput("cli_wmm", false);
  const std::string out = vn::driver::testing::uniquePath("cli_wmm") + ".yaml";
  run({"mag", "--input", input, "--lat", "89", "--lon", "-121", "--alt", "28000", "--date", "2025.0", "--out", out,
       "--lcm-url", vn::driver::testing::uniqueLcm(86)});
  auto file = readCalibrationFile(out);
  ASSERT_TRUE(file.ok()) << file.message();
  EXPECT_NEAR(file->mag->reference_norm, 56214.419888e-5, 1e-6);
  EXPECT_EQ(run({"mag", "--input", input, "--lat", "45", "--lon", "7", "--date", "2026-13-01", "--out", out}), 1);
  EXPECT_EQ(run({"mag", "--input", input, "--lat", "45", "--lon", "7", "--date", "2026-12-14x", "--out", out}), 1);
  std::filesystem::remove(input);
  std::filesystem::remove(out);
}

TEST(VnCalibCli, OnePlaneOfDirectionsExitsThreeAndApplyIsRefused) {
  const std::string input = writeInput("cli_plane", true);
  const std::string out = vn::driver::testing::uniquePath("cli_plane") + ".yaml";
  const std::string url = vn::driver::testing::uniqueLcm(82);
  EXPECT_EQ(run({"mag", "--input", input, "--field-strength", "0.47", "--out", out, "--lcm-url", url}), 3);
  auto file = readCalibrationFile(out);
  ASSERT_TRUE(file.ok()) << file.message();
  EXPECT_NE(file->mag->verdict, Verdict::kAccept);
  // --apply refuses before asking anything of the driver (there is none: it would time out, exit 4).
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(run({"mag", "--input", input, "--field-strength", "0.47", "--out", out, "--apply", "--lcm-url", url}), 3);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 4s);
  std::filesystem::remove(input);
  std::filesystem::remove(out);
}

TEST(VnCalibCli, ApplyWithoutADriverExitsFour) {
  const std::string input = writeInput("cli_nodriver", false);
  const std::string out = vn::driver::testing::uniquePath("cli_nodriver") + ".yaml";
  EXPECT_EQ(run({"mag", "--input", input, "--field-strength", "0.47", "--out", out, "--recorded-with-factory",
                 "--apply", "--lcm-url", vn::driver::testing::uniqueLcm(83)}),
            4);
  std::filesystem::remove(input);
  std::filesystem::remove(out);
}

// An LCM log as lcm-logger writes it: VN200_IMU with UncompMag (and other
// channels, which are skipped).
TEST(VnCalibCli, LogInput) {
  const std::string log_path = vn::driver::testing::uniquePath("cli_log") + ".lcm";
  {
    lcm::LogFile log(log_path, "w");
    ASSERT_TRUE(log.good());
    std::mt19937 rng(9);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<std::uint8_t> buf;
    for (int i = 0; i < 1500; ++i) {
      vn::imu_t m{};
      m.utime = 1'700'000'000'000'000 + i * 10'000;
      m.time.has_time_startup = true;
      m.time.time_startup_ns = i * 10'000'000LL;
      m.has_uncomp_mag = true;
      double x = g(rng), y = g(rng), z = g(rng);
      const double n = std::sqrt(x * x + y * y + z * z) / 0.5;
      m.uncomp_mag_gauss[0] = static_cast<float>(0.8 * x / n + 0.1);
      m.uncomp_mag_gauss[1] = static_cast<float>(1.1 * y / n - 0.2);
      m.uncomp_mag_gauss[2] = static_cast<float>(z / n + 0.3);
      buf.resize(static_cast<std::size_t>(m.getEncodedSize()));
      m.encode(buf.data(), 0, static_cast<int>(buf.size()));
      for (const char* channel : {"VN200_IMU", "OTHER"}) {
        lcm::LogEvent e{};
        e.eventnum = 2 * i;
        e.timestamp = m.utime;
        e.channel = channel;
        e.datalen = static_cast<std::int32_t>(buf.size());
        e.data = buf.data();
        ASSERT_EQ(log.writeEvent(&e), 0);
      }
    }
  }
  const std::string out = vn::driver::testing::uniquePath("cli_log") + ".yaml";
  EXPECT_EQ(run({"mag", "--log", log_path, "--field-strength", "0.5", "--out", out, "--lcm-url",
                 vn::driver::testing::uniqueLcm(84)}),
            0);
  auto file = readCalibrationFile(out);
  ASSERT_TRUE(file.ok()) << file.message();
  // Floats carry ~1e-7 G: the centre within a few of those.
  EXPECT_NEAR(file->mag->B.x(), 0.1, 1e-5);
  EXPECT_NEAR(file->mag->B.y(), -0.2, 1e-5);
  EXPECT_NEAR(file->mag->B.z(), 0.3, 1e-5);
  EXPECT_NEAR(file->mag->C(0, 0), 1.0 / 0.8, 1e-4);
  EXPECT_EQ(file->mag->n_samples, 1500);
  // The wrong prefix finds no samples.
  EXPECT_EQ(run({"mag", "--log", log_path, "--prefix", "VN201", "--field-strength", "0.5", "--out", out}), 2);
  std::filesystem::remove(log_path);
  std::filesystem::remove(out);
}

// --out was first tried after the solve - for --live after the whole
// recording (120 s by default, lost): now before anything is read.
TEST(VnCalibCli, AnOutThatCannotBeWrittenIsRefusedBeforeRecording) {
  using vn::ctl::testing::runProgram;
  const std::string dir = vn::driver::testing::uniquePath("cli_out");
  std::filesystem::create_directories(dir);
  const std::string lcm = vn::driver::testing::uniqueLcm(47);
  const auto start = std::chrono::steady_clock::now();
  auto r = runProgram(kCalib, {"mag", "--live", "--duration", "60", "--field-strength", "0.47", "--lcm-url", lcm,
                               "--out", dir},
                      30s);
  EXPECT_EQ(r.exit, 2) << r.err;
  EXPECT_NE(r.err.find("--out: " + dir + " is a folder; give a file name"), std::string::npos) << r.err;
  EXPECT_LT(std::chrono::steady_clock::now() - start, 20s) << "it recorded first";
  r = runProgram(kCalib, {"mag", "--live", "--duration", "60", "--field-strength", "0.47", "--lcm-url", lcm, "--out",
                          dir + "/no/cal.yaml"},
                 30s);
  EXPECT_EQ(r.exit, 2) << r.err;
  EXPECT_NE(r.err.find("its folder " + dir + "/no does not exist"), std::string::npos) << r.err;
  r = runProgram(kCalib, {"imu", "--accel", "/etc/hostname", "--gyro", "/etc/hostname", "--out", dir}, 30s);
  EXPECT_EQ(r.exit, 1) << r.err;
  EXPECT_NE(r.err.find("--out: " + dir + " is a folder"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

// An existing --out that is not a calibration file (here a driver config given
// by mistake) was replaced after the solve with only a warning: the user's file
// was lost.  Now refused at once (exit 2), before a --live recording, naming
// the file and what it holds; an empty file or a previous calibration file
// is still replaced, keeping that file's other results.
TEST(VnCalibCli, AnOutThatIsNotACalibrationFileIsRefusedAndKept) {
  using vn::ctl::testing::runProgram;
  using vn::ctl::testing::slurp;
  const std::string dir = vn::driver::testing::uniquePath("cli_notcal");
  std::filesystem::create_directories(dir);
  const std::string config = dir + "/driver.yaml";
  const std::string text = "port: /dev/ttyUSB0\nbaud: 921600\n";
  std::ofstream(config) << text;
  const std::string lcm = vn::driver::testing::uniqueLcm(89);
  const auto start = std::chrono::steady_clock::now();
  auto r = runProgram(kCalib, {"mag", "--live", "--duration", "60", "--field-strength", "0.47", "--lcm-url", lcm,
                               "--out", config},
                      90s);
  EXPECT_EQ(r.exit, 2) << r.err;
  EXPECT_LT(std::chrono::steady_clock::now() - start, 20s) << "it recorded first";
  EXPECT_NE(r.err.find("--out: " + config + " exists but is not a calibration file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown top-level key 'port'"), std::string::npos) << "what it holds: " << r.err;
  EXPECT_NE(r.err.find("give another --out, or move " + config + " away"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("recording"), std::string::npos) << "nothing recorded: " << r.err;
  EXPECT_EQ(slurp(config), text);

  // Text input (solved at once): refused the same way, the file untouched, no partial file beside it.
  const std::string input = writeInput("cli_notcal", false);
  r = runProgram(kCalib, {"mag", "--input", input, "--field-strength", "0.47", "--lcm-url", lcm, "--out", config});
  EXPECT_EQ(r.exit, 2) << r.err;
  EXPECT_EQ(slurp(config), text);
  const std::string not_yaml = dir + "/notes.txt";
  std::ofstream(not_yaml) << "{ unbalanced\n";
  r = runProgram(kCalib, {"mag", "--input", input, "--field-strength", "0.47", "--lcm-url", lcm, "--out", not_yaml});
  EXPECT_EQ(r.exit, 2) << r.err;
  EXPECT_NE(r.err.find("not valid YAML"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(not_yaml), "{ unbalanced\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator{}), 2)
      << "nothing else written in " << dir;

  // An empty file is replaced; so is a previous calibration file, its accel result kept.
  const std::string empty = dir + "/empty.yaml";
  std::ofstream{empty};
  r = runProgram(kCalib, {"mag", "--input", input, "--field-strength", "0.47", "--lcm-url", lcm, "--out", empty});
  EXPECT_EQ(r.exit, 0) << r.err;
  auto written = readCalibrationFile(empty);
  ASSERT_TRUE(written.ok()) << written.message();
  EXPECT_TRUE(written->mag.has_value());
  CalibrationFile previous;
  previous.accel = CompensationResult{};
  previous.accel->kind = SensorKind::kAccel;
  previous.accel->reference_norm = 9.80665;
  const std::string cal = dir + "/cal.yaml";
  ASSERT_TRUE(writeCalibrationFile(cal, previous).ok());
  r = runProgram(kCalib, {"mag", "--input", input, "--field-strength", "0.47", "--lcm-url", lcm, "--out", cal});
  EXPECT_EQ(r.exit, 0) << r.err;
  auto replaced = readCalibrationFile(cal);
  ASSERT_TRUE(replaced.ok()) << replaced.message();
  EXPECT_TRUE(replaced->mag.has_value());
  ASSERT_TRUE(replaced->accel.has_value()) << "the accel result of the previous file is kept";
  EXPECT_EQ(replaced->accel->reference_norm, 9.80665);
  std::filesystem::remove(input);
  std::filesystem::remove_all(dir);
}

TEST(VnCalibCli, UnreadableInputExitsTwo) {
  const std::string bad = vn::driver::testing::uniquePath("cli_bad") + ".txt";
  std::ofstream(bad) << "0 1 2\n";
  EXPECT_EQ(run({"mag", "--input", bad, "--field-strength", "0.47", "--out", "/tmp/never.yaml"}), 2);
  EXPECT_EQ(run({"mag", "--log", bad, "--field-strength", "0.47", "--out", "/tmp/never.yaml"}), 2);
  std::filesystem::remove(bad);
}

}  // namespace
}  // namespace vn::calib
