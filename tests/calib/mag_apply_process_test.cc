// End to end: vn-sim (calibration scenario, strongly distorted magnetometer)
// -> vn-driver --allow-writes -> vn-calib mag --live --apply -> the device's
// compensated magnetometer (VN200_IMU mag_gauss) is undistorted, judged
// against SIM_TRUTH (|mag_body_gauss|, and C = M^-1, B of its sensor model).
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>
#include <vector>

#include "../driver/sim_process.h"
#include "vn/calib/calibration_result.h"
#include "vn/calib/register_client.h"
#include "vn/imu_t.hpp"
#include "vn/sim_truth_t.hpp"

namespace vn::calib {
namespace {

using namespace std::chrono_literals;
using vn::driver::testing::Process;
using Clock = std::chrono::steady_clock;

const std::string kSim = VN_BINARY_DIR "/tools/vn-sim";
const std::string kDriver = VN_BINARY_DIR "/driver/vn-driver";
const std::string kCalib = VN_BINARY_DIR "/calib/vn-calib";

struct Watch {
  std::optional<vn::sim_truth_t> truth;
  std::vector<double> mag_norm, uncomp_norm;
  bool recording = false;
  void onTruth(const lcm::ReceiveBuffer*, const std::string&, const vn::sim_truth_t* t) { truth = *t; }
  void onImu(const lcm::ReceiveBuffer*, const std::string&, const vn::imu_t* m) {
    if (!recording || !m->has_mag) return;
    mag_norm.push_back(Eigen::Vector3d(m->mag_gauss[0], m->mag_gauss[1], m->mag_gauss[2]).norm());
  }
};

double rmsError(const std::vector<double>& norms, double F) {
  double sum = 0;
  for (double n : norms) sum += (n - F) * (n - F);
  return std::sqrt(sum / static_cast<double>(norms.size()));
}

TEST(MagApplyProcess, LiveCalibrationAppliedUndistortsTheDeviceMagnetometer) {
  const std::string port = vn::driver::testing::uniquePath("calmag_e2e");
  const std::string url = vn::driver::testing::uniqueLcm(80);
  const std::string dir = vn::driver::testing::uniquePath("calmag_e2e_dir");
  std::filesystem::create_directories(dir);
  {
    // Shorter holds and a faster tumble than the defaults: the first tumble ends near 97 s.
    std::ofstream(dir + "/sim.yaml") << "seed: 5\n"
                                        "scenario: {name: calibration, duration: 400,\n"
                                        "  calibration: {hold_time: 3, move_time: 1, tumble_time: 40, tumble_rate: 30}}\n"
                                        "mag: {noise: 0.0015, hard_iron: [0.3, -0.2, 0.15],\n"
                                        "  soft_iron: [1.2, 0.1, -0.05, 0.1, 0.8, 0.08, -0.05, 0.08, 1.05]}\n";
    // A light output (50 Hz, the fields the test needs) so the sim can run 5x real time.
    std::ofstream(dir + "/driver.yaml") << "outputs:\n"
                                           "  - name: imu\n"
                                           "    rate_hz: 50\n"
                                           "    fields: [Time.TimeStartup, Imu.UncompMag, Imu.UncompAccel, Imu.Mag]\n";
  }
  Process sim(kSim, {"--port", port, "--config", dir + "/sim.yaml", "--speed", "5", "--lcm-url", url});
  ASSERT_TRUE(vn::driver::testing::waitForPath(port, 10s));
  Process driver(kDriver, {"--port", port, "--config", dir + "/driver.yaml", "--allow-writes", "--lcm-url", url});

  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  Watch watch;
  lcm.subscribe("SIM_TRUTH", &Watch::onTruth, &watch);
  lcm.subscribe("VN200_IMU", &Watch::onImu, &watch);
  RegisterClientOptions ro;
  ro.reply_timeout = 2s;
  RegisterClient client(lcm, ro);

  // The driver is up once a register read answers.
  bool connected = false;
  for (auto deadline = Clock::now() + 30s; !connected && Clock::now() < deadline;) {
    connected = client.read(23).ok();
    if (!connected) std::this_thread::sleep_for(200ms);
  }
  ASSERT_TRUE(connected) << "vn-driver never answered a register read";
  // The onboard HSI estimator (register 44, factory 1,3,5) would also
  // correct mag_gauss; off and not applied, mag_gauss shows register 23 alone.
  ASSERT_TRUE(client.write(44, {"0", "1", "5"}).ok());

  auto collect = [&](std::chrono::seconds how_long) {
    watch.mag_norm.clear();
    watch.recording = true;
    for (auto end = Clock::now() + how_long; Clock::now() < end;) lcm.handleTimeout(50);
    watch.recording = false;
  };
  collect(2s);
  ASSERT_TRUE(watch.truth.has_value());
  const double F = Eigen::Vector3d(watch.truth->mag_body_gauss[0], watch.truth->mag_body_gauss[1],
                                   watch.truth->mag_body_gauss[2]).norm();
  ASSERT_GT(watch.mag_norm.size(), 20u);
  const double before = rmsError(watch.mag_norm, F);
  EXPECT_GT(before / F, 0.05) << "the distortion should show before";

  char field[32];
  std::snprintf(field, sizeof field, "%.6f", F);
  Process calib(kCalib, {"mag", "--live", "--duration", "200", "--field-strength", field, "--out",
                         dir + "/result.yaml", "--apply", "--lcm-url", url},
                false);
  // Record until the first tumble is over (sim time), then Ctrl-C: vn-calib fits and applies.
  for (auto deadline = Clock::now() + 150s; Clock::now() < deadline;) {
    lcm.handleTimeout(100);
    if (watch.truth && watch.truth->scenario_time_s > 100.0) break;
  }
  ASSERT_GT(watch.truth->scenario_time_s, 100.0) << "the sim did not reach the end of the tumble";
  calib.signal(SIGINT);
  int code = -1;
  for (auto deadline = Clock::now() + 60s; code < 0 && Clock::now() < deadline;) {
    lcm.handleTimeout(50);
    code = calib.waitExit(50ms);
  }
  ASSERT_EQ(code, 0) << "vn-calib mag exit code (3 = verdict not accept, 4 = apply failed)";

  auto result = readCalibrationFile(dir + "/result.yaml");
  ASSERT_TRUE(result.ok()) << result.message();
  ASSERT_TRUE(result->mag.has_value());
  EXPECT_EQ(result->mag->verdict, Verdict::kAccept) << result->mag->reason;

  // Register 23 against the sim's model: C = M^-1, B = the hard iron (M symmetric here).
  auto reg = client.read(23);
  ASSERT_TRUE(reg.ok()) << reg.message();
  auto written = parseCompensationValues(*reg);
  ASSERT_TRUE(written.ok());
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = watch.truth->mag_soft_iron[r][c];
  const Eigen::Vector3d B_true(watch.truth->mag_hard_iron_gauss[0], watch.truth->mag_hard_iron_gauss[1],
                               watch.truth->mag_hard_iron_gauss[2]);
  EXPECT_LE((written->first - M.inverse()).cwiseAbs().maxCoeff(), 0.01) << written->first;
  EXPECT_LE((written->second - B_true).norm(), 0.002) << written->second.transpose();

  collect(3s);
  ASSERT_GT(watch.mag_norm.size(), 20u);
  const double after = rmsError(watch.mag_norm, F);
  // Noise 1.5 mG per axis is 0.3 % of the field; the distortion is gone.
  EXPECT_LE(after / F, 0.006) << "before " << before / F;

  driver.stop();
  sim.stop();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vn::calib
