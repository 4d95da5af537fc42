// The assembled physical simulation: synthetic scenarios and replay.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "vn/sim/physics.h"

namespace vn::sim {
namespace {

TEST(PhysicsSimulation, StaticRunDeliversImuAtEightHundredAndGnssAtFiveHertz) {
  auto c = simConfigFromYamlText("scenario: {name: static, duration: 4}\n");
  ASSERT_TRUE(c.ok()) << c.message();
  auto sim = PhysicsSimulation::create(*c, VN_DATA_DIR);
  ASSERT_TRUE(sim.ok()) << sim.message();
  int imu = 0, gnss = 0;
  double mean_accel_z = 0;
  while (!sim->done()) {
    const PhysicsSample& s = sim->step();
    ++imu;
    mean_accel_z += s.imu.accel.z();
    EXPECT_TRUE(s.truth.truth.valid);
    EXPECT_TRUE(s.has_mag_baro);
    if (s.gnss) ++gnss;
  }
  EXPECT_EQ(imu, 3200);
  EXPECT_EQ(gnss, 20);  // epochs 0.0 .. 3.8 s, each delivered 50 ms later
  // Level at rest: the accelerometer reads about -g (bias and scale errors are mg-level).
  EXPECT_NEAR(mean_accel_z / imu, -9.806, 0.05);
  SimTruthRecord r;
  sim->fillTruth(r);
  EXPECT_TRUE(r.valid);
  EXPECT_NEAR(r.time, 4.0, 1e-9);
  EXPECT_GT(std::abs(r.mag_ned[0]), 0.1);  // Gauss: WMM horizontal field at 45 N
}

TEST(PhysicsSimulation, ReplayFeedsTheRecordsAsTheSensorOutputWithoutTruth) {
  const std::string dir = ::testing::TempDir();
  const std::string imu_path = dir + "/vn_sim_replay_imu.txt";
  const std::string gnss_path = dir + "/vn_sim_replay_gnss.pos";
  {
    std::ofstream imu(imu_path);
    imu.precision(12);
    for (int i = 0; i < 400; ++i) {
      imu << 1000.0 + i * 0.005 << " 1e-6 2e-6 3e-6 0.0 0.0 -0.049\n";
    }
    std::ofstream gnss(gnss_path);
    gnss << "1000.5 30.5 114.4 20.0 0.02 0.02 0.05\n1001.5 30.5 114.4 20.1 0.02 0.02 0.05\n";
  }
  SimConfig c;
  c.scenario = "replay";
  c.replay_imu_path = imu_path;
  c.replay_gnss_path = gnss_path;
  auto sim = PhysicsSimulation::create(c, VN_DATA_DIR);
  ASSERT_TRUE(sim.ok()) << sim.message();
  int n = 0, fixes = 0;
  while (!sim->done()) {
    const PhysicsSample& s = sim->step();
    EXPECT_FALSE(s.truth.truth.valid);
    EXPECT_FALSE(s.has_mag_baro);
    EXPECT_DOUBLE_EQ(s.imu.delta_theta.z(), 3e-6);  // untouched by any error model
    EXPECT_DOUBLE_EQ(s.imu.delta_v.z(), -0.049);
    if (s.gnss) {
      ++fixes;
      EXPECT_NEAR(s.gnss->time, fixes == 1 ? 0.5 : 1.5, 1e-9);
    }
    ++n;
  }
  EXPECT_EQ(n, 400);
  EXPECT_EQ(fixes, 2);
  SimTruthRecord r;
  sim->fillTruth(r);
  EXPECT_FALSE(r.valid);
  std::remove(imu_path.c_str());
  std::remove(gnss_path.c_str());
}

TEST(PhysicsSimulation, ReportsAMissingReplayFile) {
  SimConfig c;
  c.scenario = "replay";
  c.replay_imu_path = "/nonexistent/imu.txt";
  auto sim = PhysicsSimulation::create(c, VN_DATA_DIR);
  ASSERT_FALSE(sim.ok());
  EXPECT_NE(sim.message().find("/nonexistent/imu.txt"), std::string::npos) << sim.message();
}

}  // namespace
}  // namespace vn::sim
