// vn-sim's i2Nav/KF-GINS export (vn/sim/i2nav_export.h, vn-sim --export-i2nav):
// the time base, the combined increments, and the program's files and refusals.
#include "vn/sim/i2nav_export.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "../ctl/run_program.h"
#include "vn/estimator/i2nav_format.h"

namespace vn::sim {
namespace {

using namespace std::chrono_literals;

SimConfig driveConfig(double duration, std::uint64_t seed) {
  auto config = simConfigFromYamlText("{}");
  SimConfig c = *config;
  c.scenario = "drive";
  c.scenario_options.duration = duration;
  c.scenario_options.seed = seed;
  return c;
}

// 2026-01-01 00:00:00 UTC is GPS 2026-01-01 00:00:18: 16 861 days and 18 s
// after 1980-01-06, week 2399 and 345 618 s (computed apart from the code).
TEST(I2navExport, StartsAtTheScenariosGpsTime) {
  SimConfig c = driveConfig(1.0, 1);
  c.scenario_options.decimal_year = 2026.0;
  int week = 0;
  double tow = 0.0;
  scenarioGpsStart(c, week, tow);
  EXPECT_EQ(week, 2399);
  EXPECT_DOUBLE_EQ(tow, 345618.0);
}

// A record at 200 Hz is the four 800 Hz increments it spans: rotations
// composed (here with Eigen's angle-axis, not the code's own conversion) and
// each velocity increment rotated into the body at the record's start.
TEST(I2navExport, CombinedRecordsAreTheirIncrementsComposed) {
  const SimConfig c = driveConfig(20.0, 5);
  I2navExportOptions every, fourth;
  every.imu_divisor = 1;
  fourth.imu_divisor = 4;
  auto fine = exportI2nav(c, VN_DATA_DIR, every);
  auto coarse = exportI2nav(c, VN_DATA_DIR, fourth);
  ASSERT_TRUE(fine) << fine.message();
  ASSERT_TRUE(coarse) << coarse.message();
  ASSERT_EQ(fine->imu.size(), 4 * coarse->imu.size());
  auto rotation = [](const Eigen::Vector3d& v) {
    const double a = v.norm();
    return a > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(a, v / a)) : Eigen::Quaterniond::Identity();
  };
  double worst_angle = 0.0, worst_dv = 0.0;
  for (std::size_t k = 0; k < coarse->imu.size(); ++k) {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Eigen::Vector3d dv = Eigen::Vector3d::Zero();
    for (std::size_t i = 4 * k; i < 4 * k + 4; ++i) {
      dv += q * fine->imu[i].delta_v;
      q = q * rotation(fine->imu[i].delta_theta);
    }
    const auto& r = coarse->imu[k];
    ASSERT_DOUBLE_EQ(r.time, fine->imu[4 * k + 3].time);
    ASSERT_NEAR(r.dt, 0.005, 1e-12);
    worst_angle = std::max(worst_angle, (q.conjugate() * rotation(r.delta_theta)).vec().norm() * 2.0);
    worst_dv = std::max(worst_dv, (dv - r.delta_v).norm());
  }
  EXPECT_LT(worst_angle, 1e-12) << "rad";
  EXPECT_LT(worst_dv, 1e-12) << "m/s";
  // Positions only, each fix once, with the receiver's sigmas.
  ASSERT_NEAR(static_cast<double>(coarse->gnss.size()), 100.0, 1.0);
  for (const auto& g : coarse->gnss) {
    EXPECT_FALSE(g.has_velocity);
    EXPECT_GT(g.position_sigma.minCoeff(), 0.0);
  }
  EXPECT_EQ(coarse->truth.size(), coarse->imu.size());
}

TEST(I2navExport, RefusesADivisorBelowOne) {
  I2navExportOptions o;
  o.imu_divisor = 0;
  auto r = exportI2nav(driveConfig(1.0, 1), VN_DATA_DIR, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.message().find("divisor must be 1 or more"), std::string::npos) << r.message();
}

std::string uniqueFolder(const std::string& tag) {
  return "/tmp/vn_i2nav_export_test_" + tag + "_" + std::to_string(::getpid());
}

TEST(I2navExport, VnSimWritesTheThreeFilesAndExits) {
  using vn::ctl::testing::runProgram;
  const std::string dir = uniqueFolder("files");
  std::filesystem::create_directories(dir);
  const auto r = runProgram(VN_BINARY_DIR "/tools/vn-sim",
                            {"--export-i2nav", dir, "--scenario", "drive", "--duration", "5", "--seed", "3",
                             "--date", "2026.0", "--export-rate", "100"},
                            60s);
  ASSERT_EQ(r.exit, 0) << r.err;
  auto imu = estimator::readI2navImuFile(dir + "/imu.txt");
  auto gnss = estimator::readI2navGnssFile(dir + "/gnss.pos");
  auto truth = estimator::readI2navNavFile(dir + "/truth.nav");
  ASSERT_TRUE(imu) << imu.message();
  ASSERT_TRUE(gnss) << gnss.message();
  ASSERT_TRUE(truth) << truth.message();
  EXPECT_EQ(imu->size(), 500u);  // 5 s at 100 Hz
  EXPECT_NEAR(static_cast<double>(gnss->size()), 25.0, 1.0);
  for (const auto& g : *gnss) EXPECT_FALSE(g.has_velocity);
  ASSERT_EQ(truth->size(), imu->size());
  EXPECT_EQ(truth->front().week, 2399);
  EXPECT_NEAR(imu->front().time, 345618.01, 1e-6);  // the first 100 Hz record ends at 10 ms
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator{}), 3)
      << "the three files and nothing else (no .partial left)";
  std::filesystem::remove_all(dir);
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

int entries(const std::string& dir) {
  return static_cast<int>(
      std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator{}));
}

// The files streamed record by record are the bytes the in-memory export
// writes (writeI2navExport of exportI2nav's result), at 200 and 800 Hz.
TEST(I2navExport, StreamedFilesAreTheInMemoryExportsBytes) {
  for (int divisor : {4, 1}) {
    const SimConfig c = driveConfig(20.0, 7);
    I2navExportOptions o;
    o.imu_divisor = divisor;
    scenarioGpsStart(c, o.gps_week, o.tow_at_start);
    const std::string memory = uniqueFolder("memory"), streamed = uniqueFolder("streamed");
    std::filesystem::create_directories(memory);
    std::filesystem::create_directories(streamed);
    auto data = exportI2nav(c, VN_DATA_DIR, o);
    ASSERT_TRUE(data) << data.message();
    ASSERT_TRUE(writeI2navExport(*data, memory));
    auto counts = exportI2navFiles(c, VN_DATA_DIR, o, streamed);
    ASSERT_TRUE(counts) << counts.message();
    EXPECT_EQ(counts->imu, data->imu.size());
    EXPECT_EQ(counts->gnss, data->gnss.size());
    EXPECT_EQ(counts->truth, data->truth.size());
    for (const char* name : {"/imu.txt", "/gnss.pos", "/truth.nav"}) {
      const std::string a = slurp(memory + name), b = slurp(streamed + name);
      EXPECT_GT(a.size(), 1000u) << name;
      EXPECT_TRUE(a == b) << name << " differs at divisor " << divisor << " (" << a.size() << " and " << b.size()
                          << " bytes)";
    }
    EXPECT_EQ(entries(streamed), 3) << "no .partial left";
    std::filesystem::remove_all(memory);
    std::filesystem::remove_all(streamed);
  }
}

// A stop half way (vn-sim's Ctrl-C) ends the export with an error, no file
// renamed and no partial file left: a previous export in the folder is as it was.
TEST(I2navExport, AStopHalfWayLeavesThePreviousExportAsItWas) {
  const std::string dir = uniqueFolder("stopped");
  std::filesystem::create_directories(dir);
  I2navExportOptions o;
  ASSERT_TRUE(exportI2navFiles(driveConfig(2.0, 1), VN_DATA_DIR, o, dir));
  const std::string imu = slurp(dir + "/imu.txt"), gnss = slurp(dir + "/gnss.pos"), truth = slurp(dir + "/truth.nav");
  std::atomic<bool> stop{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop = true;
  });
  // 3600 s takes some 15 s of CPU: stopped long before its end.
  auto r = exportI2navFiles(driveConfig(3600.0, 1), VN_DATA_DIR, o, dir, &stop);
  stopper.join();
  ASSERT_FALSE(r);
  EXPECT_NE(r.message().find("stopped at scenario time"), std::string::npos) << r.message();
  EXPECT_EQ(slurp(dir + "/imu.txt"), imu);
  EXPECT_EQ(slurp(dir + "/gnss.pos"), gnss);
  EXPECT_EQ(slurp(dir + "/truth.nav"), truth);
  EXPECT_EQ(entries(dir), 3) << "a .partial was left";
  std::filesystem::remove_all(dir);
}

// vn-sim run to its end in a child; its exit (128 + signal when killed) and
// peak resident set.  `sigint_after`: SIGINT it after that long.
struct SimRun {
  int exit = -1;
  long max_rss_kb = 0;
};
SimRun runSim(std::vector<std::string> args, std::chrono::milliseconds sigint_after = std::chrono::milliseconds(0)) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  if (sigint_after.count() > 0) {
    std::this_thread::sleep_for(sigint_after);
    ::kill(pid, SIGINT);
  }
  int status = 0;
  rusage usage{};
  SimRun run;
  if (::wait4(pid, &status, 0, &usage) != pid) return run;
  run.exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  run.max_rss_kb = usage.ru_maxrss;
  return run;
}

// The three files went to memory whole before being written: 19 MB of text
// per 360 s at 200 Hz (~190 MB an hour) on top of the records.  Streamed,
// the peak resident set no longer grows with the drive: measured 11.0 MB at
// 20 s and 34.2 MB at 200 s in memory (session 10, /usr/bin/time), 23 MB of
// growth; streamed the growth is below 2 MB.
TEST(I2navExport, VnSimsPeakMemoryDoesNotGrowWithTheDrive) {
  const std::string exe = VN_BINARY_DIR "/tools/vn-sim";
  const std::string dir = uniqueFolder("rss");
  std::filesystem::create_directories(dir);
  long rss[2] = {0, 0};
  int i = 0;
  for (const char* duration : {"20", "200"}) {
    const SimRun r = runSim({exe, "--export-i2nav", dir, "--scenario", "drive", "--duration", duration, "--seed", "11"});
    ASSERT_EQ(r.exit, 0) << duration << " s";
    rss[i++] = r.max_rss_kb;
  }
  std::printf("vn-sim --export-i2nav peak RSS: %ld KB at 20 s, %ld KB at 200 s\n", rss[0], rss[1]);
  EXPECT_LT(rss[1] - rss[0], 2048) << "KB more for 180 s more of drive: held in memory";
  std::filesystem::remove_all(dir);
}

// Ctrl-C during the export: the exit status says SIGINT, nothing is written.
// A write that fails half way (a file size limit: EFBIG, as a full disk's
// ENOSPC) exits 1 naming the file; the previous export stays as it was.
TEST(I2navExport, VnSimInterruptedOrFailingLeavesThePreviousExport) {
  const std::string exe = VN_BINARY_DIR "/tools/vn-sim";
  const std::string dir = uniqueFolder("interrupted");
  std::filesystem::create_directories(dir);
  const SimRun first = runSim({exe, "--export-i2nav", dir, "--duration", "2"});
  ASSERT_EQ(first.exit, 0);
  const std::string imu = slurp(dir + "/imu.txt"), truth = slurp(dir + "/truth.nav");
  const SimRun stopped =
      runSim({exe, "--export-i2nav", dir, "--duration", "3600"}, std::chrono::milliseconds(1500));
  EXPECT_EQ(stopped.exit, 128 + SIGINT);
  EXPECT_EQ(entries(dir), 3) << "a .partial was left";
  EXPECT_EQ(slurp(dir + "/imu.txt"), imu);

  using vn::ctl::testing::runProgram;
  // 200 blocks (100-200 KB as the shell counts them); imu.txt for 60 s is about 1.9 MB.
  const auto limited = runProgram(
      "/bin/sh", {"-c", "ulimit -f 200; trap '' XFSZ; exec '" + exe + "' --export-i2nav '" + dir + "' --duration 60"},
      60s);
  EXPECT_EQ(limited.exit, 1) << limited.err;
  EXPECT_NE(limited.err.find("writing " + dir + "/imu.txt.partial failed"), std::string::npos) << limited.err;
  EXPECT_EQ(entries(dir), 3) << "a .partial was left";
  EXPECT_EQ(slurp(dir + "/imu.txt"), imu);
  EXPECT_EQ(slurp(dir + "/truth.nav"), truth);
  std::filesystem::remove_all(dir);
}

TEST(I2navExport, VnSimRefusesARateThatDoesNotDivide800AndAMissingFolder) {
  using vn::ctl::testing::runProgram;
  const std::string exe = VN_BINARY_DIR "/tools/vn-sim";
  const std::string dir = uniqueFolder("refused");
  std::filesystem::create_directories(dir);
  auto rate = runProgram(exe, {"--export-i2nav", dir, "--export-rate", "300"}, 20s);
  EXPECT_EQ(rate.exit, 1);
  EXPECT_NE(rate.err.find("300 does not divide 800 Hz"), std::string::npos) << rate.err;
  auto missing = runProgram(exe, {"--export-i2nav", dir + "/none", "--duration", "1"}, 20s);
  EXPECT_EQ(missing.exit, 1);
  EXPECT_NE(missing.err.find(dir + "/none"), std::string::npos) << missing.err;
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "nothing written";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vn::sim
