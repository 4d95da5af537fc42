// vn-driver as a process against vn-sim, seen through LCM as a tool sees
// it: start-up with the device at a wrong baud, the full configuration read
// back over VN200_REG_REQ, a device error, refused and invalid writes, and a
// device reset mid-stream after which the driver configures it again.
#include <lcm/lcm-cpp.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "../ctl/run_program.h"
#include "sim_process.h"
#include "vn/driver/driver_config.h"
#include "vn/protocol/binary_output_config.h"
#include "vn/reg_reply_t.hpp"
#include "vn/reg_request_t.hpp"
#include "vn/status_t.hpp"

namespace vn::driver {
namespace {

using namespace std::chrono_literals;
using testing::Process;
using Clock = testing::Clock;

const std::string kSim = VN_BINARY_DIR "/tools/vn-sim";
const std::string kDriver = VN_BINARY_DIR "/driver/vn-driver";

// What the default configuration sends, packets per second: 400 + 5 + 50.
constexpr double kDefaultPacketRate = 455;

class Bus {
 public:
  explicit Bus(const std::string& url) : lcm_(url) {
    lcm_.subscribe("VN200_STATUS", &Bus::onStatus, this);
    lcm_.subscribe("VN200_REG_REPLY", &Bus::onReply, this);
  }
  bool good() { return lcm_.good(); }
  // The first status within `timeout` for which `pred` holds.
  template <typename Pred>
  std::optional<status_t> awaitStatus(Pred pred, std::chrono::milliseconds timeout) {
    auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      status_.reset();
      lcm_.handleTimeout(100);
      if (status_ && pred(*status_)) return status_;
    }
    return std::nullopt;
  }
  std::optional<reg_reply_t> request(reg_request_t r, std::chrono::milliseconds timeout = 5s) {
    r.request_id = ++next_id_;
    r.client = "driver_process_test";
    r.n_values = static_cast<std::int16_t>(r.values.size());
    lcm_.publish("VN200_REG_REQ", &r);
    auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      lcm_.handleTimeout(50);
      if (auto it = replies_.find(r.request_id); it != replies_.end()) return it->second;
    }
    return std::nullopt;
  }
  std::optional<reg_reply_t> read(int reg) {
    reg_request_t r{};
    r.op = reg_request_t::OP_READ;
    r.register_id = reg;
    return request(r);
  }
  std::optional<reg_reply_t> write(int reg, std::vector<std::string> values) {
    reg_request_t r{};
    r.op = reg_request_t::OP_WRITE;
    r.register_id = reg;
    r.values = std::move(values);
    return request(r);
  }

 private:
  void onStatus(const lcm::ReceiveBuffer*, const std::string&, const status_t* s) { status_ = *s; }
  void onReply(const lcm::ReceiveBuffer*, const std::string&, const reg_reply_t* r) { replies_[r->request_id] = *r; }
  lcm::LCM lcm_;
  std::optional<status_t> status_;
  std::map<std::int64_t, reg_reply_t> replies_;
  std::int64_t next_id_ = 1000;
};

struct Rig {
  Rig(const std::string& tag, int offset, const std::string& nvm_text, std::vector<std::string> driver_flags = {})
      : port(testing::uniquePath(tag)), nvm(testing::uniquePath(tag + "_nvm")), url(testing::uniqueLcm(offset)) {
    std::vector<std::string> sim_args = testing::simArgs(port, offset);
    if (!nvm_text.empty()) {
      std::ofstream(nvm) << nvm_text;
      sim_args.insert(sim_args.end(), {"--nvm", nvm});
    }
    sim = std::make_unique<Process>(kSim, sim_args);
    ready = testing::waitForPath(port, 10s);
    bus = std::make_unique<Bus>(url);
    std::vector<std::string> args = {"--port", port, "--lcm-url", url};
    args.insert(args.end(), driver_flags.begin(), driver_flags.end());
    driver = std::make_unique<Process>(kDriver, args, false);
  }
  ~Rig() {
    if (driver) {
      EXPECT_EQ(driver->stop(), 0) << "vn-driver exits 0 on SIGTERM";
    }
    sim.reset();
    std::filesystem::remove(nvm);
  }
  std::optional<status_t> awaitStreaming(std::chrono::milliseconds timeout = 15s) {
    return bus->awaitStatus([](const status_t& s) { return s.link_state == status_t::LINK_STREAMING; }, timeout);
  }
  std::string port, nvm, url;
  std::unique_ptr<Process> sim;
  std::unique_ptr<Bus> bus;
  std::unique_ptr<Process> driver;
  bool ready = false;
};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

TEST(DriverProcess, StartsWithTheDeviceAtAWrongBaudAndVerifiesTheConfiguration) {
  // The device stored 9600 baud (and no ASCII output); the driver wants 921600.
  Rig rig("wrongbaud", 11, "5@1,9600\n6@1,0\n");
  ASSERT_TRUE(rig.ready && rig.bus->good());
  auto s = rig.awaitStreaming();
  ASSERT_TRUE(s) << "no STREAMING status";
  EXPECT_EQ(s->baud, 921600);
  EXPECT_NE(s->model.find("VN-200"), std::string::npos) << s->model;
  EXPECT_EQ(s->port, rig.port);
  // A second later the packets flow at the configured rates.
  auto later = rig.bus->awaitStatus([&](const status_t& x) { return x.packets_binary > s->packets_binary + 400; }, 5s);
  ASSERT_TRUE(later);
  ASSERT_EQ(later->n_rates, 7);
  EXPECT_EQ(later->rate_names[0], "binary packets");
  EXPECT_NEAR(later->rates_hz[0], kDefaultPacketRate, 0.1 * kDefaultPacketRate);
  // The default outputs: raw IMU at 400 Hz, GNSS at 5 Hz, INS at 50 Hz, each
  // published on its own channel (docs/channels.md).
  std::map<std::string, float> rate;
  for (int i = 0; i < later->n_rates; ++i) rate[later->rate_names[i]] = later->rates_hz[i];
  EXPECT_NEAR(rate["VN200_IMU"], 400, 40);
  EXPECT_NEAR(rate["VN200_GNSS"], 5, 1.5);
  EXPECT_NEAR(rate["VN200_INS"], 50, 6);
  EXPECT_EQ(later->crc_failures, 0);
  // The new stream counters travel in VN200_STATUS; a clean stream has none.
  EXPECT_EQ(later->packets_unframed, 0);
  EXPECT_EQ(later->packets_undecodable, 0);
  EXPECT_EQ(later->packets_unexpected, 0);

  // Read back over LCM: what the driver wrote is what the default config asks for.
  auto expected = outputRequests(DriverConfig{});
  ASSERT_TRUE(expected.ok());
  for (const auto& o : *expected) {
    auto r = rig.bus->read(o.register_id);
    ASSERT_TRUE(r) << "no reply for register " << int(o.register_id);
    ASSERT_TRUE(r->ok) << r->message;
    auto back = protocol::binary::parseBinaryOutputConfig(joined(r->values));
    ASSERT_TRUE(back.ok()) << back.message();
    EXPECT_TRUE(*back == o.config) << "register " << int(o.register_id) << " = " << joined(r->values);
    ASSERT_EQ(r->field_names.size(), r->values.size());
    EXPECT_EQ(r->field_names[0], "AsyncMode");
  }
  auto baud = rig.bus->read(5);
  ASSERT_TRUE(baud && baud->ok);
  EXPECT_EQ(baud->values.at(0), "921600");
  auto ador = rig.bus->read(6);
  ASSERT_TRUE(ador && ador->ok);
  EXPECT_EQ(ador->values.at(0), "0");
}

TEST(DriverProcess, RegisterRequestsDeviceErrorAndRefusedWrites) {
  Rig rig("regs", 12, "");
  ASSERT_TRUE(rig.ready && rig.bus->good());
  ASSERT_TRUE(rig.awaitStreaming());
  // Manual 3.7: a register the device does not have is Invalid Register (0x08).
  auto bad = rig.bus->read(250);
  ASSERT_TRUE(bad);
  EXPECT_FALSE(bad->ok);
  EXPECT_EQ(bad->result, reg_reply_t::RESULT_DEVICE_ERROR);
  EXPECT_EQ(bad->error_code, 0x08);
  EXPECT_EQ(bad->error_name, "Invalid Register");
  EXPECT_NE(bad->sent_utime, 0);
  // No --allow-writes: refused before sending.
  auto refused = rig.bus->write(0, {"TRUCK_7"});
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->result, reg_reply_t::RESULT_INVALID_REQUEST);
  EXPECT_NE(refused->message.find("--allow-writes"), std::string::npos) << refused->message;
  EXPECT_EQ(refused->sent_utime, 0);
  auto tag = rig.bus->read(0);
  ASSERT_TRUE(tag && tag->ok) << (tag ? tag->message : "no reply");
  EXPECT_EQ(tag->values.at(0).find("TRUCK_7"), std::string::npos);
  auto status = rig.bus->awaitStatus([](const status_t& s) { return s.requests_handled >= 3; }, 3s);
  ASSERT_TRUE(status);
  EXPECT_GE(status->requests_failed, 2);
  EXPECT_GE(status->device_errors, 1);
}

TEST(DriverProcess, WritesWhenAllowedAndValidatesBeforeSending) {
  Rig rig("writes", 13, "", {"--allow-writes"});
  ASSERT_TRUE(rig.ready && rig.bus->good());
  ASSERT_TRUE(rig.awaitStreaming());
  auto w = rig.bus->write(0, {"TRUCK_7"});
  ASSERT_TRUE(w);
  EXPECT_TRUE(w->ok) << w->message;
  auto r = rig.bus->read(0);
  ASSERT_TRUE(r && r->ok);
  EXPECT_EQ(r->values.at(0), "TRUCK_7");
  // 12345 is no baud register 5 accepts (manual 5.2.5): refused, never sent.
  auto baud = rig.bus->write(5, {"12345"});
  ASSERT_TRUE(baud);
  EXPECT_EQ(baud->result, reg_reply_t::RESULT_INVALID_REQUEST);
  EXPECT_EQ(baud->sent_utime, 0);
  EXPECT_NE(baud->message.find("921600"), std::string::npos) << baud->message;
  // 115200 is accepted by the device but cannot carry the default outputs.
  auto slow = rig.bus->write(5, {"115200"});
  ASSERT_TRUE(slow);
  EXPECT_EQ(slow->result, reg_reply_t::RESULT_INVALID_REQUEST);
  EXPECT_NE(slow->message.find("921600"), std::string::npos) << slow->message;
  // A new register 77 (INS output at 25 Hz instead of 50) is written, read back and keeps streaming.
  auto ins = rig.bus->read(77);
  ASSERT_TRUE(ins && ins->ok);
  std::vector<std::string> values = ins->values;
  values.at(1) = "32";
  auto w77 = rig.bus->write(77, values);
  ASSERT_TRUE(w77);
  EXPECT_TRUE(w77->ok) << w77->message;
  auto s = rig.bus->awaitStatus(
      [](const status_t& x) { return x.link_state == status_t::LINK_STREAMING && std::abs(x.rates_hz[0] - 430) < 20; },
      5s);
  EXPECT_TRUE(s) << "rate did not settle at 400 + 5 + 25 packets/s";
}

TEST(DriverProcess, DeviceResetMidStreamIsReconfigured) {
  Rig rig("reset", 14, "", {"--allow-writes"});
  ASSERT_TRUE(rig.ready && rig.bus->good());
  auto first = rig.awaitStreaming();
  ASSERT_TRUE(first);
  reg_request_t reset{};
  reset.op = reg_request_t::OP_RESET;
  auto r = rig.bus->request(reset);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->ok) << r->message;
  // After a reset the device is back at factory settings (115200, ASCII
  // $VNINS, binary outputs off); the driver must notice and configure it again.
  auto left = rig.bus->awaitStatus([](const status_t& s) { return s.link_state != status_t::LINK_STREAMING; }, 5s);
  EXPECT_TRUE(left) << "the driver never noticed the reset";
  auto again = rig.bus->awaitStatus(
      [](const status_t& s) {
        return s.link_state == status_t::LINK_STREAMING && s.baud == 921600 &&
               std::abs(s.rates_hz[0] - kDefaultPacketRate) < 0.1 * kDefaultPacketRate;
      },
      20s);
  ASSERT_TRUE(again) << "not streaming at the configured rate after the reset";
  EXPECT_FALSE(again->last_error.empty());
  auto back = rig.bus->read(75);
  ASSERT_TRUE(back && back->ok);
  EXPECT_EQ(back->values.at(0), "1");
}

TEST(DriverProcess, PortVanishingIsNoticedAndTheDriverReconnects) {
  Rig rig("vanish", 15, "");
  ASSERT_TRUE(rig.ready && rig.bus->good());
  ASSERT_TRUE(rig.awaitStreaming());
  rig.sim.reset();  // the cable is pulled: vn-sim removes its pty
  auto gone = rig.bus->awaitStatus([](const status_t& s) { return s.link_state == status_t::LINK_DISCONNECTED; }, 5s);
  ASSERT_TRUE(gone) << "no DISCONNECTED status after the port vanished";
  EXPECT_FALSE(gone->last_error.empty());
  rig.sim = std::make_unique<Process>(kSim, testing::simArgs(rig.port, 15));
  auto back = rig.awaitStreaming(20s);
  ASSERT_TRUE(back) << "not streaming again after the port came back";
  EXPECT_GE(back->reconnects, 1);
  auto flowing = rig.bus->awaitStatus(
      [](const status_t& s) { return std::abs(s.rates_hz[0] - kDefaultPacketRate) < 0.1 * kDefaultPacketRate; }, 5s);
  EXPECT_TRUE(flowing);
}

// A folder or a regular file as --port was retried with back-off for ever
// ("cannot open /tmp/x: Is a directory" at info level); a port that is not
// there yet still is (the adapter or vn-sim may come later).  A URL LCM
// refuses gets the form of a right one.
TEST(DriverProcess, APortThatCannotBeASerialPortExits3AndABadLcmUrlSaysWhatOneIs) {
  using vn::ctl::testing::runProgram;
  const std::string dir = testing::uniquePath("notaport");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/capture.bin") << "x";
  const std::string lcm = testing::uniqueLcm(48);
  auto r = runProgram(kDriver, {"--port", dir, "--lcm-url", lcm}, 10s);
  EXPECT_EQ(r.exit, 3) << r.err;
  EXPECT_NE(r.err.find(dir + " is a folder, not a serial port"), std::string::npos) << r.err;
  r = runProgram(kDriver, {"--port", dir + "/capture.bin", "--lcm-url", lcm}, 10s);
  EXPECT_EQ(r.exit, 3) << r.err;
  EXPECT_NE(r.err.find("is not a character device, not a serial port"), std::string::npos) << r.err;
  r = runProgram(kDriver, {"--port", dir + "/ttyUSB9", "--lcm-url", "239.255.76.67:7667"}, 10s);
  EXPECT_EQ(r.exit, 2) << r.err;
  EXPECT_NE(r.err.find("an LCM URL is udpm://GROUP:PORT?ttl=N"), std::string::npos) << r.err;
  // Missing: waits for it (killed at the bound, never exited on its own).
  r = runProgram(kDriver, {"--port", dir + "/ttyUSB9", "--lcm-url", lcm}, 1500ms);
  EXPECT_EQ(r.exit, -1) << r.err;
  std::filesystem::remove_all(dir);
}

// An unplugged device's port was logged at info on every try (one line per
// back-off, 720 an hour at the longest).  Now the first failure is a warning
// with the reason, the same failure is not repeated (within the 60 s of
// --help), and getting the device back is one info line.
TEST(DriverProcess, AMissingPortIsOneWarningAndItsRecoveryOneLine) {
  using vn::ctl::testing::runProgram;
  const std::string port = testing::uniquePath("quietport");
  std::thread later([&] {
    std::this_thread::sleep_for(3s);  // tries at 0, 0.25, 0.75, 1.75 s fail; 3.75 s (or 7.75 s) finds the pty
    Process sim(kSim, testing::simArgs(port, 16));
    std::this_thread::sleep_for(9s);
  });
  const auto r = runProgram(kDriver, {"--port", port, "--lcm-url", testing::uniqueLcm(16)}, 11s);
  later.join();
  int failure_lines = 0, recovery_lines = 0;
  std::istringstream lines(r.err);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("cannot open " + port) != std::string::npos && line.find("connected after") == std::string::npos) {
      ++failure_lines;
      EXPECT_NE(line.find("[warning] cannot open " + port + ": No such file or directory; retrying"), std::string::npos)
          << line;
    }
    if (line.find("connected after ") != std::string::npos) {
      ++recovery_lines;
      EXPECT_NE(line.find("[info] connected after "), std::string::npos) << line;
      EXPECT_NE(line.find(" attempts that failed over "), std::string::npos) << "4 or 5 of them: " << line;
    }
  }
  EXPECT_EQ(failure_lines, 1) << r.err;
  EXPECT_EQ(recovery_lines, 1) << r.err;
  EXPECT_NE(r.err.find("configured "), std::string::npos) << "it streamed after all: " << r.err;
}

TEST(DriverProcess, HelpDocumentsExitCodesAndBadConfigExits3) {
  std::string text;
  if (FILE* help = ::popen((kDriver + " --help").c_str(), "r")) {
    char buf[512];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, help)) text.append(buf, n);
    EXPECT_EQ(::pclose(help), 0);
  }
  for (const char* documented : {"Exit codes", "--port", "--baud", "--config", "--prefix", "--lcm-url",
                                 "--allow-writes", "--raw-log"})
    EXPECT_NE(text.find(documented), std::string::npos) << documented;
  std::string cfg = testing::uniquePath("badcfg") + ".yaml";
  std::ofstream(cfg) << "port: /tmp/x\nbaudrate: 9600\n";
  Process bad(kDriver, {"--config", cfg});
  EXPECT_EQ(bad.waitExit(5s), 3);
  std::filesystem::remove(cfg);
  // Outputs the baud cannot carry: refused at start with the minimum named.
  Process slow(kDriver, {"--port", "/tmp/x", "--baud", "115200"});
  EXPECT_EQ(slow.waitExit(5s), 3);
}

}  // namespace
}  // namespace vn::driver
