// vn-estimator live must take in every IMU message the driver publishes,
// also when it is not scheduled for a while (a loaded machine): in the 10x
// demo, LCM's default 30-message subscription queue and the kernel's 208 KiB
// socket buffer dropped about one IMU message in seven, and each lost message
// took its increments - rotation, velocity change, distance - with it
// (horizontal RMS 10-14 m, yaw 4-8 deg instead of ~1 m).
//
// vn-sim drive at --speed 4 with the white GNSS noise, vn-driver,
// vn-estimator --record; every 2 s the estimator is stopped for 150 ms
// (SIGSTOP/SIGCONT: 600 datagrams of the bus pile up meanwhile).  A recorder
// in this test (4 MiB buffer, deep queue) logs the bus; every IMU message it
// saw must also be in what the estimator recorded, and the live solution must
// be the one `vn-estimator --log` computes from the bus log (live = offline).
// (Accuracy against the truth is not asserted here: at --speed 4 the
// estimator starts while the car already drives, and how well the navigator
// aligns in motion is its own test's business.)
#include <lcm/lcm-cpp.hpp>
#include <signal.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <thread>

#include "../driver/sim_process.h"
#include "../support/bus_recorder.h"
#include "vn/imu_t.hpp"
#include "vn/ins_state_t.hpp"
#include "vn/nav/wgs84.h"

namespace vn::estimator {
namespace {

using namespace std::chrono_literals;
using vn::driver::testing::Clock;
using vn::driver::testing::Process;
using vn::driver::testing::uniqueLcm;
using vn::driver::testing::uniquePath;
using vn::driver::testing::waitForPath;

const std::string kSim = VN_BINARY_DIR "/tools/vn-sim";
const std::string kDriver = VN_BINARY_DIR "/driver/vn-driver";
const std::string kEstimator = VN_BINARY_DIR "/estimator/vn-estimator";
constexpr double kDegToRad = std::numbers::pi / 180.0;

struct Logged {
  std::set<std::int64_t> imu;  // TimeStartup of every VN200_IMU
  std::vector<vn::ins_state_t> ins;
};

Logged readLog(const std::string& path) {
  Logged r;
  lcm::LogFile log(path, "r");
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    if (e->channel == "VN200_IMU") {
      vn::imu_t m;
      if (m.decode(e->data, 0, e->datalen) >= 0) r.imu.insert(m.time.time_startup_ns);
    } else if (e->channel == "INS_STATE") {
      vn::ins_state_t m;
      if (m.decode(e->data, 0, e->datalen) >= 0) r.ins.push_back(m);
    }
  }
  return r;
}

TEST(EstimatorLiveLoss, PausedEstimatorLosesNoImuMessageAndEqualsOffline) {
  const std::string port = uniquePath("est_loss");
  const std::string url = uniqueLcm(137);
  const std::string dir = uniquePath("est_loss_dir");
  std::filesystem::create_directories(dir);
  const std::string sim_yaml = dir + "/sim.yaml", est_yaml = dir + "/est.yaml", bus_log = dir + "/bus.lcm",
                    own_log = dir + "/estimator.lcm";
  std::ofstream(sim_yaml) << "gnss: {horizontal_sigma: 1.5, vertical_sigma: 3.0, position_correlation_time: 0.001, "
                             "velocity_noise: 0.05}\n";
  std::ofstream(est_yaml) << "output_divisor: 8\n";  // 200 Hz device time, as the demo
  auto bus = std::make_unique<vn::test_support::BusRecorder>(url, bus_log);
  ASSERT_TRUE(bus->good());
  // The estimator with its default receive settings (what this test is about).
  Process estimator(kEstimator, {"--lcm-url", url, "--config", est_yaml, "--record", own_log});
  std::this_thread::sleep_for(1s);
  Process sim(kSim, {"--port", port, "--scenario", "drive", "--config", sim_yaml, "--speed", "4", "--lcm-url", url,
                     "--duration", "400", "--seed", "3"});
  ASSERT_TRUE(waitForPath(port, 10s));
  Process driver(kDriver, {"--port", port, "--lcm-url", url});
  // 50 s of streaming (200 s of device time), the estimator paused 150 ms every 2 s.
  const auto end = Clock::now() + 50s;
  int pauses = 0;
  while (Clock::now() < end) {
    std::this_thread::sleep_for(1850ms);
    estimator.signal(SIGSTOP);
    std::this_thread::sleep_for(150ms);
    estimator.signal(SIGCONT);
    ++pauses;
  }
  EXPECT_EQ(driver.stop(), 0);
  std::this_thread::sleep_for(1s);  // the estimator drains its queue
  EXPECT_EQ(estimator.stop(), 0);
  bus->stop();

  const Logged seen = readLog(bus_log);
  const Logged own = readLog(own_log);
  ASSERT_GT(seen.imu.size(), 40000u) << "about 1600 IMU messages/s for 50 s on the bus";
  std::size_t missed = 0;
  for (std::int64_t t : seen.imu) missed += own.imu.count(t) == 0;
  std::size_t gaps = 0;
  for (auto it = seen.imu.begin(); std::next(it) != seen.imu.end(); ++it) gaps += *std::next(it) - *it > 3'000'000;
  std::printf("%d pauses of 150 ms; bus log: %zu IMU (%zu gaps upstream of LCM or in the log itself); estimator "
              "received %zu IMU, missed %zu the bus log has\n",
              pauses, seen.imu.size(), gaps, own.imu.size(), missed);
  EXPECT_EQ(missed, 0u) << "IMU messages on the bus the estimator never received";

  // Live must equal offline: the same bus log through `vn-estimator --log`
  // (no real-time loss there) gives the solution at every INS_STATE time.
  // Lost increments would pull the live solution away from it.
  const std::string replay_log = dir + "/replay.lcm";
  Process replay(kEstimator, {"--log", bus_log, "--out", replay_log, "--config", est_yaml});
  ASSERT_EQ(replay.waitExit(120s), 0);
  const Logged offline = readLog(replay_log);
  std::map<std::int64_t, const vn::ins_state_t*> offline_at;
  for (const auto& m : offline.ins) offline_at[m.time_startup_ns] = &m;
  double sum_d2 = 0.0, worst_d = 0.0, sum_yaw2 = 0.0;
  std::size_t n = 0;
  for (const auto& m : own.ins) {
    if ((m.ins_status & vn::ins_state_t::INS_MODE_MASK) != vn::ins_state_t::INS_MODE_TRACKING) continue;
    auto it = offline_at.find(m.time_startup_ns);
    if (it == offline_at.end()) continue;
    const vn::ins_state_t& o = *it->second;
    const double lat = o.lat_deg * kDegToRad;
    const double dn = (m.lat_deg - o.lat_deg) * kDegToRad * (nav::meridianRadius(lat) + o.alt_m);
    const double de = (m.lon_deg - o.lon_deg) * kDegToRad * (nav::primeVerticalRadius(lat) + o.alt_m) * std::cos(lat);
    const double d2 = dn * dn + de * de;
    const double dyaw = std::remainder(m.ypr_deg[0] - o.ypr_deg[0], 360.0);
    sum_d2 += d2;
    sum_yaw2 += dyaw * dyaw;
    worst_d = std::max(worst_d, std::sqrt(d2));
    ++n;
  }
  ASSERT_GT(n, 5000u) << "live INS_STATE in Tracking with an offline one at the same device time";
  const double rms_d = std::sqrt(sum_d2 / static_cast<double>(n)), rms_yaw = std::sqrt(sum_yaw2 / static_cast<double>(n));
  std::printf("%zu tracking INS_STATE, live vs offline on the bus log: horizontal RMS %.4f m (worst %.4f m), yaw RMS "
              "%.5f deg\n", n, rms_d, worst_d, rms_yaw);
  // Not bit-identical: the estimator may have received a message the bus log lacks.
  EXPECT_LT(rms_d, 0.05) << "live against offline, horizontal RMS [m]";
  EXPECT_LT(rms_yaw, 0.01) << "live against offline, yaw RMS [deg]";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vn::estimator
