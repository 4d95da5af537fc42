// DeviceSession against vn-sim over its pty: autobaud from a wrong rate,
// baud switch, identity, binary output configuration verified by read-back
// and by the packet rates that then arrive, the baud-capacity refusal, and
// device errors.
#include "vn/driver/device_session.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "sim_process.h"
#include "vn/driver/driver_config.h"
#include "vn/protocol/binary_output.h"

namespace vn::driver {
namespace {

using namespace std::chrono_literals;
using testing::Process;
using Clock = testing::Clock;

const std::string kSim = VN_BINARY_DIR "/tools/vn-sim";

// vn-sim with an NVM file holding serial port 1 at `baud` (vn-sim's
// register file format: <id>@<port>,<parameters>).  ASCII async output is
// off in it: at 9600 baud the factory 40 Hz $VNINS (~5 kB/s) overruns the
// line and vn-sim queues without bound, so no command would be answered.
struct SimAtBaud {
  SimAtBaud(const std::string& tag, int lcm_offset, std::uint32_t baud)
      : port(testing::uniquePath(tag)), nvm(testing::uniquePath(tag + "_nvm")) {
    std::ofstream(nvm) << "5@1," << baud << "\n6@1,0\n";
    auto args = testing::simArgs(port, lcm_offset);
    args.insert(args.end(), {"--nvm", nvm});
    sim = std::make_unique<Process>(kSim, args);
    ready = testing::waitForPath(port, 10s);
  }
  ~SimAtBaud() {
    sim.reset();
    std::filesystem::remove(nvm);
  }
  std::string port, nvm;
  std::unique_ptr<Process> sim;
  bool ready = false;
};

DeviceSession open(const std::string& path, std::uint32_t baud) {
  auto port = SerialPort::open(path, baud);
  EXPECT_TRUE(port.ok()) << port.message();
  return DeviceSession(std::move(*port));
}

TEST(DeviceSession, AutobaudFindsTheDeviceAtAWrongRateThenSwitches) {
  SimAtBaud sim("autobaud", 1, 9600);
  ASSERT_TRUE(sim.ready);
  DeviceSession session = open(sim.port, 921600);
  auto found = session.autobaud(921600);
  ASSERT_TRUE(found.ok()) << found.message();
  EXPECT_EQ(*found, 9600u);
  ASSERT_TRUE(session.pauseAsync().ok());
  Status s = session.switchBaud(921600);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(session.port().baud(), 921600u);
  Exchange r = session.readRegister(5);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.values.size(), 1u);
  EXPECT_EQ(r.values[0], "921600");
}

TEST(DeviceSession, IdentityAndDeviceErrors) {
  SimAtBaud sim("ident", 2, 115200);
  ASSERT_TRUE(sim.ready);
  DeviceSession session = open(sim.port, 115200);
  ASSERT_TRUE(session.autobaud(115200).ok());
  auto id = session.readIdentity();
  ASSERT_TRUE(id.ok()) << id.message();
  EXPECT_NE(id->model.find("VN-200"), std::string::npos) << id->model;
  // Register 4 prints major.minor.feature.hotfix (manual 5.2.4).
  EXPECT_EQ(std::count(id->firmware.begin(), id->firmware.end(), '.'), 3) << id->firmware;
  EXPECT_FALSE(id->serial_number.empty());
  // Manual 3.7: an unknown register is Invalid Register (8), a read-only write Unauthorized Access (9).
  Exchange bad = session.readRegister(250);
  EXPECT_EQ(bad.outcome, Exchange::Outcome::kDeviceError) << bad.message;
  EXPECT_EQ(bad.error_number, 0x08);
  Exchange ro = session.writeRegister(1, {"X"});
  EXPECT_EQ(ro.outcome, Exchange::Outcome::kDeviceError) << ro.message;
  EXPECT_EQ(ro.error_number, 0x09);
  EXPECT_EQ(session.deviceErrors(), 2u);
}

TEST(DeviceSession, RefusesOutputsTheBaudCannotCarryNamingTheMinimum) {
  SimAtBaud sim("capacity", 3, 115200);
  ASSERT_TRUE(sim.ready);
  DeviceSession session = open(sim.port, 115200);
  ASSERT_TRUE(session.autobaud(115200).ok());
  auto outputs = outputRequests(DriverConfig{});
  ASSERT_TRUE(outputs.ok()) << outputs.message();
  // The default IMU packet alone: 1 sync + 5 header + 139 payload + 2 CRC =
  // 147 B at 400 Hz = 58800 B/s > 115200/10; 921600/10 = 92160 carries all three.
  Status s = session.writeOutputs(*outputs);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("921600"), std::string::npos) << s.message();
  // Nothing was written: register 75 still reads its factory "0,0,00".
  Exchange r = session.readRegister(75);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_GE(r.values.size(), 2u);
  EXPECT_EQ(r.values[0], "0");
}

TEST(DeviceSession, DefaultOutputsAreVerifiedAndArriveAtTheirRates) {
  SimAtBaud sim("outputs", 4, 115200);
  ASSERT_TRUE(sim.ready);
  DeviceSession session = open(sim.port, 921600);
  ASSERT_TRUE(session.autobaud(921600).ok());
  ASSERT_TRUE(session.pauseAsync().ok());
  ASSERT_TRUE(session.switchBaud(921600).ok());
  ASSERT_TRUE(session.writeRegister(6, {"0"}).ok());  // no ASCII async output
  auto outputs = outputRequests(DriverConfig{});
  ASSERT_TRUE(outputs.ok());
  Status s = session.writeOutputs(*outputs);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(session.resumeAsync().ok());
  // Count packets per output by their group mask.
  std::map<std::uint8_t, int> counts;
  std::uint64_t failures = 0;
  session.setMessageHandler([&](const protocol::Message& m) {
    if (m.kind == protocol::MessageKind::kBinary) ++counts[m.bytes[1]];
  });
  auto settle = Clock::now() + 300ms;
  while (Clock::now() < settle) ASSERT_TRUE(session.pump(20ms).ok());
  counts.clear();
  auto end = Clock::now() + 2s;
  while (Clock::now() < end) ASSERT_TRUE(session.pump(20ms).ok());
  failures = session.parser().stats().binary_crc_failures;
  EXPECT_EQ(failures, 0u);
  // Group masks: IMU output = Time|IMU (0x06), GNSS = Time|GNSS (0x0A), INS = Time|Attitude|INS (0x32).
  EXPECT_NEAR(counts[0x06], 800, 80);
  EXPECT_NEAR(counts[0x0A], 10, 2);
  EXPECT_NEAR(counts[0x32], 100, 10);
}

}  // namespace
}  // namespace vn::driver
