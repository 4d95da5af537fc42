// SerialPort against a pty pair this test owns: raw bytes both ways, the
// exclusive lock, the baud rates termios can set, and the hang-up when the
// other end goes away.
#include "vn/driver/serial_port.h"
#include "vn/driver/custom_baud.h"

#include <fcntl.h>
#include <pty.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstring>
#include <string>

namespace vn::driver {
namespace {

using namespace std::chrono_literals;

class PtyPair {
 public:
  PtyPair() {
    char name[256] = {};
    if (::openpty(&master_, &slave_, name, nullptr, nullptr) == 0) path_ = name;
    // Only the master is needed: the SerialPort opens the slave by path.
    if (slave_ >= 0) ::close(slave_);
  }
  ~PtyPair() { closeMaster(); }
  void closeMaster() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
  }
  int master() const { return master_; }
  const std::string& path() const { return path_; }

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string path_;
};

TEST(SerialPort, MissingPathNamesThePathAndTheErrno) {
  auto port = SerialPort::open("/tmp/vn_no_such_port_for_test", 115200);
  ASSERT_FALSE(port.ok());
  EXPECT_NE(port.message().find("/tmp/vn_no_such_port_for_test"), std::string::npos) << port.message();
  EXPECT_NE(port.message().find(std::strerror(ENOENT)), std::string::npos) << port.message();
}

TEST(SerialPort, NotATtyIsRefused) {
  auto port = SerialPort::open("/dev/null", 115200);
  ASSERT_FALSE(port.ok());
  EXPECT_NE(port.message().find("/dev/null"), std::string::npos) << port.message();
}

TEST(SerialPort, BytesCrossBothWays) {
  PtyPair pty;
  ASSERT_FALSE(pty.path().empty());
  auto port = SerialPort::open(pty.path(), 921600);
  ASSERT_TRUE(port.ok()) << port.message();
  EXPECT_EQ(port->baud(), 921600u);
  ASSERT_TRUE(port->write(std::string_view("$VNRRG,01*XX\r\n")).ok());
  std::array<char, 64> got{};
  ssize_t n = 0;
  for (int i = 0; i < 100 && n <= 0; ++i) {
    n = ::read(pty.master(), got.data(), got.size());
    if (n <= 0) ::usleep(10000);
  }
  // Raw mode: nothing translated (CR LF stays CR LF, no echo).
  EXPECT_EQ(std::string(got.data(), static_cast<std::size_t>(std::max<ssize_t>(n, 0))), "$VNRRG,01*XX\r\n");
  const char reply[] = "\xFA\x01\r\n$";
  ASSERT_EQ(::write(pty.master(), reply, 5), 5);
  std::array<std::uint8_t, 16> in{};
  auto r = port->read(in, 500ms);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(*r, 5u);
  EXPECT_EQ(in[0], 0xFA);
  EXPECT_EQ(in[2], '\r');
  EXPECT_EQ(in[3], '\n');
  // Nothing more: a bounded wait returns 0.
  auto none = port->read(in, 50ms);
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(*none, 0u);
}

TEST(SerialPort, SecondOpenIsRefusedWhileTheFirstHoldsIt) {
  PtyPair pty;
  auto first = SerialPort::open(pty.path(), 115200);
  ASSERT_TRUE(first.ok()) << first.message();
  auto second = SerialPort::open(pty.path(), 115200);
  ASSERT_FALSE(second.ok());
  EXPECT_NE(second.message().find(pty.path()), std::string::npos) << second.message();
  first->close();
  auto third = SerialPort::open(pty.path(), 115200);
  EXPECT_TRUE(third.ok()) << third.message();
}

TEST(SerialPort, EveryAcceptedBaudCanBeSet) {
  PtyPair pty;
  auto port = SerialPort::open(pty.path(), 9600);
  ASSERT_TRUE(port.ok()) << port.message();
  // Manual register 5's rates (ARCHITECTURE.md lists them).
  for (std::uint32_t baud : {9600u, 19200u, 38400u, 57600u, 115200u, 230400u, 460800u, 921600u}) {
    EXPECT_TRUE(port->setBaud(baud).ok()) << baud;
    EXPECT_EQ(port->baud(), baud);
  }
  // 128000 has no termios constant: termios2/BOTHER.  A pty ignores the rate
  // but keeps it, so the kernel's own view (TCGETS2 on the fd, and
  // cfgetospeed's BOTHER through <termios.h>) shows what was set.
  EXPECT_TRUE(termiosSupportsBaud(128000));
  Status custom = port->setBaud(128000);
  ASSERT_TRUE(custom.ok()) << custom.message();
  EXPECT_EQ(port->baud(), 128000u);
  std::uint32_t kernel = 0;
  ASSERT_EQ(readCustomBaud(port->fd(), kernel), 0);
  EXPECT_EQ(kernel, 128000u);
  // And back to a standard rate through plain termios.
  ASSERT_TRUE(port->setBaud(921600).ok());
  ASSERT_EQ(readCustomBaud(port->fd(), kernel), 0);
  EXPECT_EQ(kernel, 921600u);
  // A rate register 5 does not accept stays refused.
  Status bad = port->setBaud(12345);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("12345"), std::string::npos) << bad.message();
  EXPECT_EQ(port->baud(), 921600u);
  EXPECT_FALSE(termiosSupportsBaud(12345));
  EXPECT_FALSE(SerialPort::open(pty.path(), 12345).ok());
}

TEST(SerialPort, OtherEndClosingIsReportedAsLost) {
  PtyPair pty;
  auto port = SerialPort::open(pty.path(), 115200);
  ASSERT_TRUE(port.ok()) << port.message();
  EXPECT_FALSE(port->lost());
  pty.closeMaster();
  std::array<std::uint8_t, 16> in{};
  auto r = port->read(in, 500ms);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(port->lost());
  EXPECT_NE(r.message().find(pty.path()), std::string::npos) << r.message();
}


// The reader thread's mode: read() itself waits (VMIN 0, VTIME 1) - a silent
// line returns nothing after the 100 ms VTIME, never at once; bytes that are
// there come back; writes still go out; the termios speed (here 128000
// through termios2) is kept; 0 goes back to non-blocking.
TEST(SerialPort, BlockingReadsWaitOneVtimeOnASilentLineAndKeepTheSpeed) {
  PtyPair pty;
  auto port = SerialPort::open(pty.path(), 921600);
  ASSERT_TRUE(port.ok()) << port.message();
  ASSERT_TRUE(port->setBaud(128000).ok());
  ASSERT_TRUE(port->setBlockingReads(100ms).ok());
  EXPECT_TRUE(port->blockingReads());
  EXPECT_EQ(::fcntl(port->fd(), F_GETFL) & O_NONBLOCK, 0);
  std::uint32_t kernel = 0;
  ASSERT_EQ(readCustomBaud(port->fd(), kernel), 0);
  EXPECT_EQ(kernel, 128000u) << "VMIN/VTIME set through termios must not drop the termios2 speed";

  std::array<std::uint8_t, 16> in{};
  const auto t0 = std::chrono::steady_clock::now();
  auto silent = port->readBlocking(in);
  const auto waited = std::chrono::steady_clock::now() - t0;
  ASSERT_TRUE(silent.ok()) << silent.message();
  EXPECT_EQ(*silent, 0u);
  EXPECT_GE(waited, 80ms) << "VTIME 1 is 100 ms: the read must have slept in the kernel";
  EXPECT_LT(waited, 2s);

  ASSERT_EQ(::write(pty.master(), "abc", 3), 3);
  auto got = port->readBlocking(in);
  ASSERT_TRUE(got.ok()) << got.message();
  ASSERT_EQ(*got, 3u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(in.data()), 3), "abc");

  ASSERT_TRUE(port->write(std::string_view("$VNRRG,01*72\r\n"), 500ms).ok());
  std::array<char, 32> out{};
  ASSERT_EQ(::read(pty.master(), out.data(), out.size()), 14);

  ASSERT_TRUE(port->setBlockingReads(0ms).ok());
  EXPECT_FALSE(port->blockingReads());
  EXPECT_NE(::fcntl(port->fd(), F_GETFL) & O_NONBLOCK, 0);
}

// Unplugged while the reader sleeps in read(): the hang-up ends the read
// with an error naming the port, and lost() says so (the runtime reconnects).
TEST(SerialPort, OtherEndClosingEndsABlockingReadAsLost) {
  PtyPair pty;
  auto port = SerialPort::open(pty.path(), 115200);
  ASSERT_TRUE(port.ok()) << port.message();
  ASSERT_TRUE(port->setBlockingReads(100ms).ok());
  pty.closeMaster();
  std::array<std::uint8_t, 16> in{};
  Result<std::size_t> r = std::size_t{0};
  // A read that started before the hang-up may still end with nothing; the next one fails.
  for (int i = 0; i < 3 && r.ok(); ++i) r = port->readBlocking(in);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(port->lost());
  EXPECT_NE(r.message().find(pty.path()), std::string::npos) << r.message();
}

}  // namespace
}  // namespace vn::driver
