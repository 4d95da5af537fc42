// vn-sim's i2Nav/KF-GINS export (vn/sim/i2nav_export.h, vn-sim --export-i2nav):
// the time base, the combined increments, and the program's files and refusals.
#include "vn/sim/i2nav_export.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <filesystem>
#include <string>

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
