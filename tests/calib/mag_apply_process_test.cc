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
#include "vn/calibration_t.hpp"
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
  const std::string nvm = dir + "/nvm.txt";
  Process sim(kSim, {"--port", port, "--config", dir + "/sim.yaml", "--speed", "5", "--lcm-url", url, "--nvm", nvm});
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
                         dir + "/result.yaml", "--apply", "--save", "--lcm-url", url},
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
  // --live read registers 23 and 26 before recording (factory: identity, zero) and stored them.
  ASSERT_TRUE(result->mag->recorded_with.has_value());
  EXPECT_TRUE(result->mag->recorded_with->C.isIdentity(0.0)) << result->mag->recorded_with->C;
  EXPECT_TRUE(result->mag->recorded_with->B.isZero(0.0));
  EXPECT_TRUE(result->mag->recorded_with->rotation.isIdentity(0.0));
  // The default pre-averaging, with the raw-sample figure beside it.
  EXPECT_EQ(result->mag->samples_per_block, 8);
  EXPECT_GT(result->mag->residual_rms_after_raw, result->mag->residual_rms_after);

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
  // --save: Write Settings stored register 23 as read back ("<id>,<values>" lines of the sim's NVM file).
  std::ifstream nvm_file(nvm);
  std::string line, saved;
  while (std::getline(nvm_file, line)) {
    if (line.rfind("23,", 0) == 0) saved = line.substr(3);
  }
  std::string expected;
  for (const auto& v : *reg) expected += (expected.empty() ? "" : ",") + v;
  EXPECT_EQ(saved, expected);

  collect(3s);
  ASSERT_GT(watch.mag_norm.size(), 20u);
  const double after = rmsError(watch.mag_norm, F);
  // Noise 1.5 mG per axis is 0.3 % of the field; the distortion is gone.
  EXPECT_LE(after / F, 0.006) << "before " << before / F;

  driver.stop();
  sim.stop();
  std::filesystem::remove_all(dir);
}

struct CalibrationWatch {
  std::vector<vn::calibration_t> updates;
  std::optional<vn::sim_truth_t> truth;
  void onCalibration(const lcm::ReceiveBuffer*, const std::string&, const vn::calibration_t* c) { updates.push_back(*c); }
  void onTruth(const lcm::ReceiveBuffer*, const std::string&, const vn::sim_truth_t* t) { truth = *t; }
};

// --live --continuous publishes CALIBRATION at every update, and the last
// ones are the sim's distortion.
TEST(MagApplyProcess, ContinuousModePublishesConvergingUpdates) {
  const std::string port = vn::driver::testing::uniquePath("calmag_cont");
  const std::string url = vn::driver::testing::uniqueLcm(85);
  const std::string dir = vn::driver::testing::uniquePath("calmag_cont_dir");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/sim.yaml") << "seed: 6\n"
                                      "scenario: {name: calibration, duration: 400,\n"
                                      "  calibration: {hold_time: 3, move_time: 1, tumble_time: 40, tumble_rate: 30}}\n"
                                      "mag: {noise: 0.0015, hard_iron: [-0.25, 0.1, 0.3],\n"
                                      "  soft_iron: [0.9, -0.05, 0.02, -0.05, 1.15, 0.0, 0.02, 0.0, 0.95]}\n";
  std::ofstream(dir + "/driver.yaml") << "outputs:\n  - name: imu\n    rate_hz: 50\n"
                                         "    fields: [Time.TimeStartup, Imu.UncompMag]\n";
  Process sim(kSim, {"--port", port, "--config", dir + "/sim.yaml", "--speed", "5", "--lcm-url", url});
  ASSERT_TRUE(vn::driver::testing::waitForPath(port, 10s));
  Process driver(kDriver, {"--port", port, "--config", dir + "/driver.yaml", "--lcm-url", url});
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  CalibrationWatch watch;
  lcm.subscribe("CALIBRATION", &CalibrationWatch::onCalibration, &watch);
  lcm.subscribe("SIM_TRUTH", &CalibrationWatch::onTruth, &watch);
  for (auto deadline = Clock::now() + 10s; !watch.truth && Clock::now() < deadline;) lcm.handleTimeout(50);
  ASSERT_TRUE(watch.truth.has_value());
  const double F = Eigen::Vector3d(watch.truth->mag_body_gauss[0], watch.truth->mag_body_gauss[1],
                                   watch.truth->mag_body_gauss[2]).norm();
  char field[32];
  std::snprintf(field, sizeof field, "%.6f", F);
  Process calib(kCalib, {"mag", "--live", "--continuous", "--duration", "200", "--field-strength", field, "--out",
                         dir + "/result.yaml", "--lcm-url", url});
  for (auto deadline = Clock::now() + 150s; Clock::now() < deadline;) {
    lcm.handleTimeout(100);
    if (watch.truth->scenario_time_s > 100.0) break;
  }
  calib.signal(SIGINT);
  int code = -1;
  for (auto deadline = Clock::now() + 30s; code < 0 && Clock::now() < deadline;) {
    lcm.handleTimeout(50);
    code = calib.waitExit(50ms);
  }
  EXPECT_EQ(code, 0);
  ASSERT_GE(watch.updates.size(), 5u) << "one CALIBRATION per update, and the final one";
  const vn::calibration_t& last = watch.updates.back();
  EXPECT_EQ(last.verdict, vn::calibration_t::VERDICT_ACCEPT) << last.reason;
  EXPECT_EQ(last.register_id, 23);
  EXPECT_EQ(last.kind, vn::calibration_t::KIND_MAG);
  EXPECT_EQ(last.source, "live");
  EXPECT_NEAR(last.reference_norm, F, 1e-6);
  EXPECT_GT(last.last_time_startup_ns, last.first_time_startup_ns);
  Eigen::Matrix3d M, C;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = watch.truth->mag_soft_iron[r][c], C(r, c) = last.c[r][c];
  const Eigen::Vector3d B(last.b[0], last.b[1], last.b[2]);
  const Eigen::Vector3d B_true(watch.truth->mag_hard_iron_gauss[0], watch.truth->mag_hard_iron_gauss[1],
                               watch.truth->mag_hard_iron_gauss[2]);
  EXPECT_LE((C - M.inverse()).cwiseAbs().maxCoeff(), 0.01) << C;
  EXPECT_LE((B - B_true).norm(), 0.002) << B.transpose();
  driver.stop();
  sim.stop();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vn::calib
