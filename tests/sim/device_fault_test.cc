// Injected device faults (manual 3.7: Hard Fault 01, Watchdog Reset 0A, Error
// Buffer Overflow FF): the flag/YAML forms, and the virtual VN-200 in this
// process, stepped as fast as possible and read through its pty as a host
// reads it, so what the host sees is timed in simulated seconds.  Expected
// messages are checksummed here from their text.
#include "vn/sim/device_fault.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "vn/protocol/checksum.h"
#include "vn/sim/sim_config.h"
#include "vn/sim/sim_device.h"

namespace vn::sim {
namespace {

using protocol::ErrorCode;

constexpr double kTick = 1.0 / 800.0;

std::string with8(std::string_view body) {
  char hex[3];
  std::snprintf(hex, sizeof hex, "%02X", protocol::checksum8(body));
  return "$" + std::string(body) + "*" + hex + "\r\n";
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(DeviceFault, ParsesEveryKindAndNamesWhatIsWrong) {
  auto hard = parseDeviceFault("hard:1.5");
  ASSERT_TRUE(hard.ok()) << hard.message();
  EXPECT_EQ(*hard, (DeviceFault{FaultKind::kHardFault, 1.5}));
  EXPECT_EQ(*parseDeviceFault("watchdog:0"), (DeviceFault{FaultKind::kWatchdogReset, 0.0}));
  EXPECT_EQ(*parseDeviceFault("error-overflow:30"), (DeviceFault{FaultKind::kErrorBufferOverflow, 30.0}));
  EXPECT_EQ(faultErrorCode(FaultKind::kHardFault), ErrorCode::kHardFault);
  EXPECT_EQ(faultErrorCode(FaultKind::kWatchdogReset), ErrorCode::kWatchdogReset);
  EXPECT_EQ(faultErrorCode(FaultKind::kErrorBufferOverflow), ErrorCode::kErrorBufferOverflow);
  EXPECT_TRUE(faultRestarts(FaultKind::kHardFault) && faultRestarts(FaultKind::kWatchdogReset));
  EXPECT_FALSE(faultRestarts(FaultKind::kErrorBufferOverflow));
  struct Bad {
    const char* text;
    const char* says;
  };
  for (const Bad& bad : {Bad{"hard", "KIND:START"}, Bad{"soft:1", "hard, watchdog or error-overflow"},
                         Bad{"hard:-1", ">= 0"}, Bad{"hard:x", "START"}, Bad{"watchdog:", "START"},
                         Bad{"hard:1:2", "START"}}) {
    auto r = parseDeviceFault(bad.text);
    ASSERT_FALSE(r.ok()) << bad.text;
    EXPECT_NE(r.message().find(bad.text), std::string::npos) << r.message();
    EXPECT_NE(r.message().find(bad.says), std::string::npos) << r.message();
  }
}

// vn-sim in this process on ptys of its own, and a host on the other end of
// each serial port at 115200 baud (the factory rate); port 1's records when
// each byte arrived.
void setSpeed(int fd, speed_t speed) {
  termios tio{};
  ::tcgetattr(fd, &tio);
  ::cfmakeraw(&tio);
  ::cfsetspeed(&tio, speed);
  ::tcsetattr(fd, TCSANOW, &tio);
}

// Opens a serial port as a host program does: raw, at 115200 baud.
int openHost(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  EXPECT_GE(fd, 0) << path;
  if (fd >= 0) setSpeed(fd, B115200);
  return fd;
}

class FaultRig {
 public:
  FaultRig(const std::string& tag, std::vector<DeviceFault> faults, const std::string& nvm_text = "")
      : path_("/tmp/vn_fault_test_" + tag + "_" + std::to_string(::getpid())), nvm_(path_ + ".nvm") {
    std::filesystem::remove(nvm_);
    if (!nvm_text.empty()) std::ofstream(nvm_) << nvm_text;
    auto config = simConfigFromYamlText("{}");
    EXPECT_TRUE(config.ok());
    config->scenario_options.duration = 30;
    config->faults = std::move(faults);
    SimDeviceOptions options;
    options.port_path = path_;
    options.port2_path = path_ + "_2";
    options.nvm_path = nvm_;
    options.data_dir = VN_DATA_DIR;
    options.speed = 0;
    auto device = SimDevice::create(*config, options);
    EXPECT_TRUE(device.ok()) << device.message();
    if (device) device_ = std::move(*device);
    host_ = openHost(path_);
    host2_ = openHost(options.port2_path);
  }
  ~FaultRig() {
    for (int fd : {host_, host2_})
      if (fd >= 0) ::close(fd);
    device_.reset();
    std::filesystem::remove(nvm_);
  }
  bool ok() const { return device_ && host_ >= 0 && host2_ >= 0; }
  SimDevice& device() { return *device_; }

  // Steps the device until simulated time `t`, reading the host end after
  // every tick.
  void runUntil(double t) {
    while (device_->simTime() < t - 1e-9 && device_->step()) {
      char buf[4096];
      ssize_t n = 0;
      while ((n = ::read(host_, buf, sizeof buf)) > 0) {
        text_.append(buf, static_cast<std::size_t>(n));
        arrived_.insert(arrived_.end(), static_cast<std::size_t>(n), device_->simTime());
      }
      while ((n = ::read(host2_, buf, sizeof buf)) > 0) text2_.append(buf, static_cast<std::size_t>(n));
    }
  }
  void hostBaud(speed_t speed) { setSpeed(host_, speed); }
  void hostSends(const std::string& bytes) { ASSERT_EQ(::write(host_, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size())); }
  // Everything the host received, and when each byte came [s simulated].
  const std::string& text() const { return text_; }
  const std::string& port2Text() const { return text2_; }
  double arrival(std::size_t i) const { return arrived_.at(i); }
  // The text received after simulated time t.
  std::string since(double t) const {
    std::size_t i = 0;
    while (i < arrived_.size() && arrived_[i] <= t) ++i;
    return text_.substr(i);
  }

 private:
  std::string path_, nvm_;
  std::unique_ptr<SimDevice> device_;
  int host_ = -1, host2_ = -1;
  std::string text_, text2_;
  std::vector<double> arrived_;
};

TEST(SimDeviceFault, HardFaultSendsError01ThenRestartsAfter50MsWithTheStoredSettings) {
  FaultRig rig("hard", {{FaultKind::kHardFault, 1.0}});
  ASSERT_TRUE(rig.ok());
  rig.runUntil(0.2);
  rig.hostSends("$VNWRG,07,10*XX\r\n");  // not saved: a restart forgets it
  rig.runUntil(0.5);
  ASSERT_NE(rig.text().find(with8("VNWRG,07,10")), std::string::npos);
  rig.runUntil(1.0 - kTick);
  EXPECT_EQ(rig.text().find("$VNERR"), std::string::npos);
  EXPECT_EQ(rig.device().resets(), 1u) << "the power-on only";

  rig.runUntil(1.0 + kFaultRestartDelay - kTick);
  EXPECT_TRUE(rig.device().restarting());
  EXPECT_EQ(rig.device().resets(), 1u);
  const std::string error = with8("VNERR,01");
  const auto at = rig.text().find(error);
  ASSERT_NE(at, std::string::npos) << "no $VNERR,01";
  EXPECT_EQ(rig.text().size(), at + error.size()) << "nothing may follow the error before the restart";
  rig.hostSends("$VNRRG,07*XX\r\n");  // to a processor that is not running: lost

  rig.runUntil(1.5);
  EXPECT_FALSE(rig.device().restarting());
  EXPECT_EQ(rig.device().resets(), 2u);
  EXPECT_EQ(rig.device().registers().get(7).integer(0), 40) << "register 7 back at its factory 40 Hz";
  EXPECT_EQ(count(rig.text(), "$VNRRG"), 0u) << "the read sent during the restart was answered";
  // The silence: from the error's last byte to the first byte after it.
  ASSERT_GT(rig.text().size(), at + error.size());
  const double silence = rig.arrival(at + error.size()) - rig.arrival(at + error.size() - 1);
  std::printf("silence on the line after $VNERR,01: %.2f ms (simulated)\n", silence * 1e3);
  EXPECT_GE(silence, kFaultRestartDelay - 3 * kTick) << "restarts 50 ms after the fault (line lookahead 2 ms)";
  EXPECT_LE(silence, kFaultRestartDelay + 1.0 / 40 + 3 * kTick) << "and outputs again within one 40 Hz period";
  const std::string after = rig.text().substr(at + error.size());
  EXPECT_EQ(after.rfind("$VNINS,", 0), 0u) << "the factory output resumes: " << after.substr(0, 40);
  EXPECT_LT(rig.device().snapshot().out.time.startup_ns, 600'000'000u) << "TimeStartup restarted";
  EXPECT_EQ(rig.device().errorCounts(SerialPort::kOne)[static_cast<std::size_t>(ErrorCode::kHardFault)], 1u);
  // The fault is the unit's: port 2 gets the error, and its output resumes after it.
  const auto at2 = rig.port2Text().find(error);
  ASSERT_NE(at2, std::string::npos) << "no $VNERR,01 on port 2";
  EXPECT_EQ(rig.port2Text().substr(at2 + error.size()).rfind("$VNINS,", 0), 0u);
  EXPECT_EQ(rig.device().errorCounts(SerialPort::kTwo)[static_cast<std::size_t>(ErrorCode::kHardFault)], 1u);
}

TEST(SimDeviceFault, TheRestartedUnitIsBackAtItsStoredBaud) {
  FaultRig rig("baud", {{FaultKind::kHardFault, 1.0}});
  ASSERT_TRUE(rig.ok());
  rig.runUntil(0.2);
  rig.hostSends("$VNWRG,05,921600*XX\r\n");
  rig.runUntil(0.3);
  ASSERT_NE(rig.text().find(with8("VNWRG,05,921600")), std::string::npos);
  rig.hostBaud(B921600);
  rig.runUntil(0.9);
  EXPECT_GE(count(rig.since(0.35), "$VNINS,"), 20u) << "the host follows the unit to 921600";
  rig.runUntil(1.5);
  EXPECT_EQ(rig.device().registers().get(5).integer(0), 115200);
  EXPECT_NE(rig.since(0.9).find(with8("VNERR,01")), std::string::npos) << "sent at 921600, before the restart";
  EXPECT_EQ(count(rig.since(1.0 + kFaultRestartDelay), "$VNINS,"), 0u)
      << "at 921600 the host reads none of the restarted unit's 115200 output, not even its first message";
  // The same after $VNRST (manual 5.1.5): its reply at 921600, then nothing
  // the host can read.
  rig.hostBaud(B115200);
  rig.hostSends("$VNWRG,05,921600*XX\r\n");
  rig.runUntil(1.6);
  rig.hostBaud(B921600);
  rig.runUntil(1.8);
  rig.hostSends("$VNRST*XX\r\n");
  rig.runUntil(2.2);
  const std::string reset = rig.since(1.8);
  const auto reply = reset.find(with8("VNRST"));
  ASSERT_NE(reply, std::string::npos) << "the reply leaves at the old baud";
  EXPECT_EQ(count(reset.substr(reply), "$VNINS,"), 0u) << "the reset unit is at 115200 at once";
  EXPECT_EQ(rig.device().resets(), 3u);
}

TEST(SimDeviceFault, WatchdogResetSilencesTheUnitAndTheRestartedUnitSends0A) {
  FaultRig rig("watchdog", {{FaultKind::kWatchdogReset, 1.0}});
  ASSERT_TRUE(rig.ok());
  rig.runUntil(1.0 + kFaultRestartDelay - kTick);
  EXPECT_TRUE(rig.device().restarting());
  EXPECT_EQ(rig.text().find("$VNERR"), std::string::npos) << "a hung processor reports nothing";
  EXPECT_EQ(rig.since(1.0 + 3 * kTick), "") << "the output stopped at the fault";
  rig.runUntil(1.3);
  EXPECT_EQ(rig.device().resets(), 2u);
  const std::string after = rig.since(1.0 + 3 * kTick);
  EXPECT_EQ(after.rfind(with8("VNERR,0A"), 0), 0u) << "the restarted unit reports the reset first: "
                                                      << after.substr(0, 40);
  EXPECT_EQ(count(rig.port2Text(), with8("VNERR,0A")), 1u) << "on port 2 too";
  rig.hostSends("$VNCMD*XX\r\nsystem errors\r\n");
  rig.runUntil(1.6);
  EXPECT_NE(rig.text().find("Input Error - Watchdog Reset     : 1\r\n"), std::string::npos) << rig.since(1.3);
  EXPECT_NE(rig.text().find("Hard Fault Exceptions      : 0\r\n"), std::string::npos);
}

TEST(SimDeviceFault, ErrorBufferOverflowSendsFFAndTheUnitRunsOn) {
  FaultRig rig("overflow", {{FaultKind::kErrorBufferOverflow, 0.5}});
  ASSERT_TRUE(rig.ok());
  rig.runUntil(1.0);
  EXPECT_EQ(count(rig.text(), with8("VNERR,FF")), 1u);
  EXPECT_EQ(rig.device().resets(), 1u) << "no restart";
  const std::string after = rig.since(0.5 + 3 * kTick);
  EXPECT_GE(count(after, "$VNINS,"), 18u) << "40 Hz output carries on";
  EXPECT_EQ(rig.device().errorCounts(SerialPort::kOne)[static_cast<std::size_t>(ErrorCode::kErrorBufferOverflow)], 1u);
}

TEST(SimDeviceFault, RestartsReloadTheStoredSettingsAndTheHardFaultCountSurvivesThem) {
  // Stored: register 7 at 20 Hz, ErrorMode 0 (errors counted, not sent).
  FaultRig rig("twice", {{FaultKind::kHardFault, 1.5}, {FaultKind::kHardFault, 1.0}},
               "7@1,20\n30,0,0,0,0,1,0,0\n");
  ASSERT_TRUE(rig.ok());
  rig.runUntil(0.2);
  rig.hostSends("$VNWRG,07,10*XX\r\n");
  rig.runUntil(0.5);
  ASSERT_EQ(rig.device().registers().get(7).integer(0), 10);
  rig.runUntil(1.7);
  EXPECT_EQ(rig.device().resets(), 3u);
  EXPECT_EQ(rig.device().registers().get(7).integer(0), 20) << "the stored value, as after a reset";
  EXPECT_EQ(rig.text().find("$VNERR"), std::string::npos) << "ErrorMode 0 sends no error";
  rig.hostSends("$VNCMD*XX\r\nsystem errors\r\n");
  rig.runUntil(2.0);
  EXPECT_NE(rig.text().find("Hard Fault Exceptions      : 2\r\n"), std::string::npos) << rig.since(1.7);
}

}  // namespace
}  // namespace vn::sim
