// `vn-calib imu --apply` end to end: vn-sim -> vn-driver --allow-writes ->
// vn-calib imu (a simulated multi-position recording with known C, B, as
// text files in m/s^2 and rad/s) --apply writes registers 25 and 84 through
// the register service, reads them back, and Write Settings only with
// --save (checked in the simulator's NVM file).  Refusals send nothing.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "../driver/sim_process.h"
#include "multi_position_sim.h"
#include "vn/calib/calibration_result.h"
#include "vn/calib/register_client.h"

namespace vn::calib {
namespace {

using namespace std::chrono_literals;
using vn::driver::testing::Process;
using Clock = std::chrono::steady_clock;

const std::string kSim = VN_BINARY_DIR "/tools/vn-sim";
const std::string kDriver = VN_BINARY_DIR "/driver/vn-driver";
const std::string kCalib = VN_BINARY_DIR "/calib/vn-calib";

void writeSeries(const std::string& path, const Vector3Series& s) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  for (std::size_t k = 0; k < s.size(); ++k) {
    std::fprintf(f, "%.6f %.10g %.10g %.10g\n", s.time[k], s.value[k](0), s.value[k](1), s.value[k](2));
  }
  std::fclose(f);
}

// Runs vn-calib to its end (bounded) while this test's LCM keeps no state.
int runCalib(const std::vector<std::string>& args) {
  Process p(kCalib, args);
  int code = -1;
  for (auto deadline = Clock::now() + 120s; code < 0 && Clock::now() < deadline;) code = p.waitExit(100ms);
  return code;
}

std::string nvmLine(const std::string& nvm, const std::string& id) {
  std::ifstream f(nvm);
  std::string line, found;
  while (std::getline(f, line)) {
    if (line.rfind(id + ",", 0) == 0) found = line.substr(id.size() + 1);
  }
  return found;
}

TEST(ImuApplyProcess, WritesRegisters25And84ReadsThemBackAndSavesOnlyWhenAsked) {
  const std::string port = vn::driver::testing::uniquePath("calimu_apply");
  const std::string url = vn::driver::testing::uniqueLcm(87);
  const std::string dir = vn::driver::testing::uniquePath("calimu_apply_dir");
  std::filesystem::create_directories(dir);
  testing::SimOptions so;
  const testing::SimRecording rec = testing::simulateMultiPosition(testing::defaultTruth(), so);
  writeSeries(dir + "/acc.txt", rec.accel);
  writeSeries(dir + "/gyro.txt", rec.gyro);
  std::ofstream(dir + "/driver.yaml") << "outputs:\n  - name: imu\n    rate_hz: 20\n"
                                         "    fields: [Time.TimeStartup, Imu.UncompAccel]\n";
  const std::string nvm = dir + "/nvm.txt";
  Process sim(kSim, {"--port", port, "--scenario", "static", "--lcm-url", url, "--nvm", nvm});
  ASSERT_TRUE(vn::driver::testing::waitForPath(port, 10s));
  Process driver(kDriver, {"--port", port, "--config", dir + "/driver.yaml", "--allow-writes", "--lcm-url", url});
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  RegisterClientOptions ro;
  ro.reply_timeout = 2s;
  RegisterClient client(lcm, ro);
  bool connected = false;
  for (auto deadline = Clock::now() + 30s; !connected && Clock::now() < deadline;) {
    connected = client.read(25).ok();
    if (!connected) std::this_thread::sleep_for(200ms);
  }
  ASSERT_TRUE(connected) << "vn-driver never answered a register read";
  auto factory25 = client.read(25);
  ASSERT_TRUE(factory25.ok());

  const std::vector<std::string> common = {"imu", "--accel", dir + "/acc.txt", "--gyro", dir + "/gyro.txt",
                                           "--initial-static", "20", "--out", dir + "/result.yaml",
                                           "--lcm-url", url};
  // Unknown recording registers: refused before anything is written (exit 4, register 25 unchanged).
  std::vector<std::string> args = common;
  args.push_back("--apply");
  EXPECT_EQ(runCalib(args), 4);
  auto still = client.read(25);
  ASSERT_TRUE(still.ok());
  EXPECT_EQ(*still, *factory25);

  // Declared factory recording, applied without --save: written and read back, not in NVM.
  args = common;
  for (const char* a : {"--recorded-with-factory", "--apply"}) args.push_back(a);
  ASSERT_EQ(runCalib(args), 0);
  auto file = readCalibrationFile(dir + "/result.yaml");
  ASSERT_TRUE(file.ok()) << file.message();
  ASSERT_TRUE(file->accel && file->gyro);
  ASSERT_TRUE(file->accel->recorded_with.has_value()) << "--recorded-with-factory is stored";
  for (const auto* r : {&*file->accel, &*file->gyro}) {
    auto reg = client.read(compensationRegister(r->kind));
    ASSERT_TRUE(reg.ok()) << reg.message();
    auto value = parseCompensationValues(*reg);
    ASSERT_TRUE(value.ok());
    // Register 26 identity: the register is the fit itself, as the device's float.
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) EXPECT_EQ(value->first(i, j), static_cast<double>(static_cast<float>(r->C(i, j))));
      EXPECT_EQ(value->second(i), static_cast<double>(static_cast<float>(r->B(i))));
    }
  }
  // And the fit is the simulated truth (so the registers undo the recording's errors).
  EXPECT_LE((file->accel->C - rec.accel_C).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LE((file->gyro->C - rec.gyro_C).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_EQ(nvmLine(nvm, "25"), "") << "no --save: nothing stored";

  // --save: Write Settings stores both as read back.
  args.push_back("--save");
  ASSERT_EQ(runCalib(args), 0);
  for (const char* id : {"25", "84"}) {
    auto reg = client.read(std::stoi(id));
    ASSERT_TRUE(reg.ok());
    std::string expected;
    for (const auto& v : *reg) expected += (expected.empty() ? "" : ",") + v;
    EXPECT_EQ(nvmLine(nvm, id), expected) << "register " << id;
  }
  driver.stop();
  sim.stop();
  std::filesystem::remove_all(dir);
}

TEST(ImuApplyProcess, AVerdictThatIsNotAcceptIsRefusedBeforeAnythingIsSent) {
  const std::string url = vn::driver::testing::uniqueLcm(88);
  const std::string dir = vn::driver::testing::uniquePath("calimu_refuse_dir");
  std::filesystem::create_directories(dir);
  testing::SimOptions so;
  so.gyro_noise = 0.15;  // rad/s per sample: the turns' integrated rotation misses by over 1 deg (accept limit)
  const testing::SimRecording rec = testing::simulateMultiPosition(testing::defaultTruth(), so);
  writeSeries(dir + "/acc.txt", rec.accel);
  writeSeries(dir + "/gyro.txt", rec.gyro);
  // No driver at all: a refusal must come before any request (which would time out, exit 4).
  const auto start = Clock::now();
  const int code = runCalib({"imu", "--accel", dir + "/acc.txt", "--gyro", dir + "/gyro.txt", "--initial-static",
                             "20", "--out", dir + "/result.yaml", "--recorded-with-factory", "--apply",
                             "--lcm-url", url});
  auto file = readCalibrationFile(dir + "/result.yaml");
  ASSERT_TRUE(file.ok()) << file.message();
  const bool accepted = file->accel->verdict == Verdict::kAccept && file->gyro->verdict == Verdict::kAccept;
  ASSERT_FALSE(accepted) << "the recording was meant to be too thin: " << file->accel->reason;
  EXPECT_EQ(code, 3);
  EXPECT_LT(Clock::now() - start, 60s);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vn::calib
