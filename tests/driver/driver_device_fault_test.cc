// vn-driver as a process against vn-sim with an injected device fault
// (vn-sim --fault, manual 3.7), seen on VN200_STATUS as a monitor sees it:
// the device's error is the status's last device error (docs/channels.md:
// last_device_error_code / last_device_error_name), and after a fault's
// restart the driver configures the device again and streams on.
#include <lcm/lcm-cpp.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>

#include "sim_process.h"
#include "vn/status_t.hpp"

namespace vn::driver {
namespace {

using namespace std::chrono_literals;
using testing::Process;

const std::string kSim = VN_BINARY_DIR "/tools/vn-sim";
const std::string kDriver = VN_BINARY_DIR "/driver/vn-driver";
// The default configuration's packets per second (400 + 5 + 50), and its baud.
constexpr double kPacketRate = 455;
constexpr int kDriverBaud = 921600;
// Simulated seconds (vn-sim runs in real time here) before the fault: time
// for the driver to be streaming first.
constexpr const char* kFaultAt = "15";

// vn-sim with `fault` and the driver on their own pty and LCM URL (offsets
// 390-399 of sim_process.h's scheme), and the driver's status as it comes.
class FaultRig {
 public:
  FaultRig(const std::string& tag, int offset, const std::string& fault, const std::string& nvm_text = "")
      : port_(testing::uniquePath("fault_" + tag)), nvm_(port_ + "_nvm"), lcm_(testing::uniqueLcm(offset)) {
    std::vector<std::string> sim_args = testing::simArgs(port_, offset);
    sim_args.insert(sim_args.end(), {"--fault", fault + ":" + kFaultAt});
    if (!nvm_text.empty()) {
      std::ofstream(nvm_) << nvm_text;
      sim_args.insert(sim_args.end(), {"--nvm", nvm_});
    }
    lcm_.subscribe("VN200_STATUS", &FaultRig::onStatus, this);
    sim_ = std::make_unique<Process>(kSim, sim_args);
    ready_ = testing::waitForPath(port_, 10s) && lcm_.good();
    driver_ = std::make_unique<Process>(
        kDriver, std::vector<std::string>{"--port", port_, "--lcm-url", testing::uniqueLcm(offset)}, false);
  }
  ~FaultRig() {
    if (driver_) {
      EXPECT_EQ(driver_->stop(), 0) << "vn-driver exits 0 on SIGTERM";
    }
    sim_.reset();
    std::filesystem::remove(nvm_);
  }
  bool ready() const { return ready_; }
  // The first status within `timeout` for which `pred` holds.
  template <typename Pred>
  std::optional<status_t> awaitStatus(Pred pred, std::chrono::milliseconds timeout) {
    const auto deadline = testing::Clock::now() + timeout;
    while (testing::Clock::now() < deadline) {
      status_.reset();
      lcm_.handleTimeout(100);
      if (status_ && pred(*status_)) return status_;
    }
    return std::nullopt;
  }
  // Streaming at the configured baud and packet rate.
  std::optional<status_t> awaitFullStream(std::chrono::milliseconds timeout) {
    return awaitStatus(
        [](const status_t& s) {
          return s.link_state == status_t::LINK_STREAMING && s.baud == kDriverBaud && s.n_rates > 0 &&
                 std::abs(s.rates_hz[0] - kPacketRate) < 0.1 * kPacketRate;
        },
        timeout);
  }

 private:
  void onStatus(const lcm::ReceiveBuffer*, const std::string&, const status_t* s) { status_ = *s; }
  std::string port_, nvm_;
  lcm::LCM lcm_;
  std::unique_ptr<Process> sim_, driver_;
  std::optional<status_t> status_;
  bool ready_ = false;
};

auto lastDeviceError(int code) {
  return [code](const status_t& s) { return s.last_device_error_code == code; };
}

TEST(DriverDeviceFault, HardFaultMidStreamIsReportedAndTheDeviceIsConfiguredAgain) {
  FaultRig rig("hard", 390, "hard");
  ASSERT_TRUE(rig.ready());
  auto before = rig.awaitFullStream(14s);
  ASSERT_TRUE(before) << "not streaming before the fault";
  EXPECT_EQ(before->last_device_error_code, 0);
  // $VNERR,01 comes at the driver's baud, before the restart.
  auto seen = rig.awaitStatus(lastDeviceError(0x01), 15s);
  ASSERT_TRUE(seen) << "VN200_STATUS never carried the hard fault (01) as its last device error";
  EXPECT_EQ(seen->last_device_error_name, "Hard Fault");
  EXPECT_GE(seen->device_errors, 1);
  // The restarted unit is at its factory settings (115200, $VNINS, binary
  // outputs off): the driver must find it and configure it again.
  auto again = rig.awaitFullStream(30s);
  ASSERT_TRUE(again) << "not streaming at the configured rate after the restart";
  std::printf("full stream again %.1f s after the status that carried the error (wall clock)\n",
              static_cast<double>(again->utime - seen->utime) * 1e-6);
}

TEST(DriverDeviceFault, WatchdogResetIsReportedByTheRestartedUnitAndStreamingResumes) {
  // Stored at the driver's baud, so the restarted unit's $VNERR,0A (sent at
  // the stored baud) reaches the driver intact.
  FaultRig rig("watchdog", 391, "watchdog", "5@1,921600\n");
  ASSERT_TRUE(rig.ready());
  ASSERT_TRUE(rig.awaitFullStream(14s)) << "not streaming before the fault";
  auto seen = rig.awaitStatus(lastDeviceError(0x0A), 15s);
  ASSERT_TRUE(seen) << "VN200_STATUS never carried the watchdog reset (0A) as its last device error";
  EXPECT_EQ(seen->last_device_error_name, "Watchdog Reset");
  auto again = rig.awaitFullStream(30s);
  ASSERT_TRUE(again) << "not streaming at the configured rate after the restart";
  std::printf("full stream again %.1f s after the status that carried the error (wall clock)\n",
              static_cast<double>(again->utime - seen->utime) * 1e-6);
}

TEST(DriverDeviceFault, ErrorBufferOverflowIsReportedAndStreamingGoesOn) {
  FaultRig rig("overflow", 392, "error-overflow");
  ASSERT_TRUE(rig.ready());
  ASSERT_TRUE(rig.awaitFullStream(14s)) << "not streaming before the fault";
  auto seen = rig.awaitStatus(lastDeviceError(0xFF), 15s);
  ASSERT_TRUE(seen) << "VN200_STATUS never carried the error buffer overflow (FF) as its last device error";
  EXPECT_EQ(seen->last_device_error_name, "Error Buffer Overflow");
  EXPECT_EQ(seen->link_state, status_t::LINK_STREAMING) << "no restart: nothing to reconfigure";
  auto after = rig.awaitFullStream(5s);
  ASSERT_TRUE(after);
  EXPECT_EQ(after->reconnects, 0);
}

}  // namespace
}  // namespace vn::driver
