// RegisterService without LCM: requests in, replies out.  Refusals need no
// device; reads, a baud write and a timeout run against vn-sim or a silent pty.
#include "vn/driver/register_service.h"

#include <pty.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "sim_process.h"
#include "vn/protocol/register_catalogue.h"

namespace vn::driver {
namespace {

using namespace std::chrono_literals;
using testing::Process;

reg_request_t makeRequest(std::int64_t id, std::int8_t op, int reg, std::vector<std::string> values = {}) {
  reg_request_t r{};
  r.request_id = id;
  r.op = op;
  r.register_id = reg;
  r.values = std::move(values);
  r.n_values = static_cast<std::int16_t>(r.values.size());
  return r;
}

TEST(RegisterService, WritesAreRefusedWithoutAllowWritesBeforeAnythingIsSent) {
  RegisterService service;
  for (std::int8_t op : {reg_request_t::OP_WRITE, reg_request_t::OP_WRITE_SETTINGS, reg_request_t::OP_RESET,
                         reg_request_t::OP_RESTORE_FACTORY, reg_request_t::OP_SET_GYRO_BIAS}) {
    reg_reply_t r = service.serve(makeRequest(7, op, 0, {"TAG"}), nullptr);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.result, reg_reply_t::RESULT_INVALID_REQUEST) << int(op);
    EXPECT_EQ(r.request_id, 7);
    EXPECT_EQ(r.sent_utime, 0);
    EXPECT_NE(r.message.find("--allow-writes"), std::string::npos) << r.message;
  }
  // A raw read is harmless; without a link it is answered as not connected.
  reg_request_t raw = makeRequest(8, reg_request_t::OP_RAW, 0);
  raw.raw_command = "VNRRG,5";
  EXPECT_EQ(service.serve(raw, nullptr).result, reg_reply_t::RESULT_NOT_CONNECTED);
  EXPECT_EQ(service.handled(), 6u);
  EXPECT_EQ(service.failed(), 6u);
}

TEST(RegisterService, WriteValuesAreValidatedAgainstTheCatalogue) {
  RegisterService service({.allow_writes = true});
  // Register 1 (Model Number) is read-only (manual 5.2.1).
  reg_reply_t ro = service.serve(makeRequest(1, reg_request_t::OP_WRITE, 1, {"X"}), nullptr);
  EXPECT_EQ(ro.result, reg_reply_t::RESULT_INVALID_REQUEST);
  EXPECT_NE(ro.message.find("register 1"), std::string::npos) << ro.message;
  // 12345 is no accepted baud (manual 5.2.5).
  reg_reply_t baud = service.serve(makeRequest(2, reg_request_t::OP_WRITE, 5, {"12345"}), nullptr);
  EXPECT_EQ(baud.result, reg_reply_t::RESULT_INVALID_REQUEST);
  EXPECT_NE(baud.message.find("921600"), std::string::npos) << baud.message;
  // No register 199 exists.
  reg_reply_t none = service.serve(makeRequest(3, reg_request_t::OP_WRITE, 199, {"1"}), nullptr);
  EXPECT_EQ(none.result, reg_reply_t::RESULT_INVALID_REQUEST);
  // A valid write with no link: not connected, not refused.
  reg_reply_t ok = service.serve(makeRequest(4, reg_request_t::OP_WRITE, 0, {"TRUCK_7"}), nullptr);
  EXPECT_EQ(ok.result, reg_reply_t::RESULT_NOT_CONNECTED);
  // Arguments of KMD are 0-1 (manual 8.1.1).
  reg_reply_t kmd = service.serve(makeRequest(5, reg_request_t::OP_KNOWN_MAG_DISTURBANCE, 0, {"2"}), nullptr);
  EXPECT_EQ(kmd.result, reg_reply_t::RESULT_INVALID_REQUEST);
  reg_reply_t op = service.serve(makeRequest(6, 42, 0), nullptr);
  EXPECT_EQ(op.result, reg_reply_t::RESULT_INVALID_REQUEST);
}

TEST(RegisterService, QueueServesInOrderAndRefusesWhenFull) {
  RegisterService service({.max_queue = 2});
  EXPECT_FALSE(service.submit(makeRequest(1, reg_request_t::OP_READ, 5)));
  EXPECT_FALSE(service.submit(makeRequest(2, reg_request_t::OP_READ, 6)));
  auto full = service.submit(makeRequest(3, reg_request_t::OP_READ, 7));
  ASSERT_TRUE(full);
  EXPECT_EQ(full->request_id, 3);
  EXPECT_EQ(full->result, reg_reply_t::RESULT_INVALID_REQUEST);
  EXPECT_EQ(service.serveOne(nullptr)->request_id, 1);
  EXPECT_EQ(service.serveOne(nullptr)->request_id, 2);
  EXPECT_FALSE(service.serveOne(nullptr));
}

TEST(RegisterService, SilentDeviceTimesOutAfterTheRetries) {
  int master = -1, slave = -1;
  char name[256] = {};
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  ::close(slave);
  auto port = SerialPort::open(name, 115200);
  ASSERT_TRUE(port.ok()) << port.message();
  DeviceSession session(std::move(*port));
  RegisterService service({.default_timeout = 50ms, .retries = 2});
  auto start = testing::Clock::now();
  reg_reply_t r = service.serve(makeRequest(9, reg_request_t::OP_READ, 5), &session);
  auto took = testing::Clock::now() - start;
  EXPECT_EQ(r.result, reg_reply_t::RESULT_TIMEOUT);
  EXPECT_NE(r.sent_utime, 0);
  EXPECT_NE(r.message.find("3 attempts"), std::string::npos) << r.message;
  EXPECT_GE(took, 150ms);
  EXPECT_LT(took, 1s);
  // Three identical commands reached the port.  Checksum: the manual's
  // $VNRRG,5*46 with one more '0' (0x30) in the body: 0x46 ^ 0x30 = 0x76.
  char buf[256] = {};
  ssize_t n = ::read(master, buf, sizeof buf);
  EXPECT_EQ(std::string(buf, static_cast<std::size_t>(std::max<ssize_t>(n, 0))),
            "$VNRRG,05*76\r\n$VNRRG,05*76\r\n$VNRRG,05*76\r\n");
  ::close(master);
}

TEST(RegisterService, ReadsAndABaudWriteTheLinkFollows) {
  std::string path = testing::uniquePath("service");
  Process sim(VN_BINARY_DIR "/tools/vn-sim", testing::simArgs(path, 21));
  ASSERT_TRUE(testing::waitForPath(path, 10s));
  auto port = SerialPort::open(path, 115200);
  ASSERT_TRUE(port.ok()) << port.message();
  DeviceSession session(std::move(*port));
  ASSERT_TRUE(session.autobaud(115200).ok());
  RegisterService service({.allow_writes = true});
  std::vector<std::pair<int, std::vector<std::string>>> written;
  service.setWrittenHook([&](int id, const std::vector<std::string>& v) { written.emplace_back(id, v); });
  reg_reply_t read = service.serve(makeRequest(1, reg_request_t::OP_READ, 5), &session);
  ASSERT_TRUE(read.ok) << read.message;
  ASSERT_EQ(read.values.size(), 1u);
  EXPECT_EQ(read.values[0], "115200");  // vn-sim's factory baud, manual 5.2.5 default
  ASSERT_EQ(read.field_names.size(), 1u);
  EXPECT_EQ(read.field_names[0], protocol::findRegister(5)->fields[0].name);
  EXPECT_EQ(read.response.substr(0, 9), "VNRRG,05,");
  reg_reply_t w = service.serve(makeRequest(2, reg_request_t::OP_WRITE, 5, {"230400"}), &session);
  ASSERT_TRUE(w.ok) << w.message;
  EXPECT_EQ(session.port().baud(), 230400u);
  reg_reply_t again = service.serve(makeRequest(3, reg_request_t::OP_READ, 5), &session);
  ASSERT_TRUE(again.ok) << again.message;
  EXPECT_EQ(again.values.at(0), "230400");
  ASSERT_EQ(written.size(), 1u);
  EXPECT_EQ(written[0].first, 5);
  reg_reply_t err = service.serve(makeRequest(4, reg_request_t::OP_READ, 250), &session);
  EXPECT_EQ(err.result, reg_reply_t::RESULT_DEVICE_ERROR);
  EXPECT_EQ(err.error_code, 0x08);
  EXPECT_EQ(err.error_name, "Invalid Register");
}

}  // namespace
}  // namespace vn::driver
