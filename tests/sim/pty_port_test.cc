#include "vn/sim/pty_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace vn::sim {
namespace {

std::string uniqueLink(const char* tag) {
  return "/tmp/vn_pty_test_" + std::string(tag) + "_" + std::to_string(::getpid());
}

// Opens the link as a serial program would: raw mode at a given speed.
int openClient(const std::string& path, speed_t speed) {
  int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY);
  if (fd < 0) return -1;
  termios tio{};
  ::tcgetattr(fd, &tio);
  ::cfmakeraw(&tio);
  ::cfsetspeed(&tio, speed);
  ::tcsetattr(fd, TCSANOW, &tio);
  return fd;
}

std::vector<std::uint8_t> readFor(auto&& reader, std::size_t want, std::chrono::milliseconds timeout) {
  std::vector<std::uint8_t> got;
  auto deadline = std::chrono::steady_clock::now() + timeout;
  while (got.size() < want && std::chrono::steady_clock::now() < deadline) {
    std::uint8_t buf[256];
    std::size_t n = reader(buf, sizeof buf);
    got.insert(got.end(), buf, buf + n);
    if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return got;
}

TEST(PtyPort, ClientSeesExactlyTheDeviceBytesBothWays) {
  std::string link = uniqueLink("bytes");
  auto port = PtyPort::open(link);
  ASSERT_TRUE(port.ok()) << port.message();
  int client = openClient(link, B921600);
  ASSERT_GE(client, 0);

  // Every byte value, including CR, LF, 0x00, 0x03 (^C), 0x11/0x13
  // (XON/XOFF) and 0xFA, must pass unchanged in both directions.
  std::vector<std::uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<std::uint8_t>(i);
  ASSERT_EQ(port->write(all), all.size());
  auto at_client = readFor([&](std::uint8_t* b, std::size_t n) {
    pollfd p{client, POLLIN, 0};
    if (::poll(&p, 1, 1) <= 0) return std::size_t{0};
    ssize_t r = ::read(client, b, n);
    return r > 0 ? static_cast<std::size_t>(r) : std::size_t{0};
  }, all.size(), std::chrono::seconds(2));
  EXPECT_EQ(at_client, all);

  ASSERT_EQ(::write(client, all.data(), all.size()), 256);
  auto at_device = readFor([&](std::uint8_t* b, std::size_t n) { return port->read(std::span(b, n)); },
                           all.size(), std::chrono::seconds(2));
  EXPECT_EQ(at_device, all);
  EXPECT_EQ(port->hostBaud(), 921600);
  ::close(client);
}

TEST(PtyPort, ReportsTheHostBaudSetting) {
  std::string link = uniqueLink("baud");
  auto port = PtyPort::open(link);
  ASSERT_TRUE(port.ok()) << port.message();
  int client = openClient(link, B9600);
  ASSERT_GE(client, 0);
  EXPECT_EQ(port->hostBaud(), 9600);
  termios tio{};
  ::tcgetattr(client, &tio);
  ::cfsetspeed(&tio, B460800);
  ::tcsetattr(client, TCSANOW, &tio);
  EXPECT_EQ(port->hostBaud(), 460800);
  ::close(client);
}

// The VN-200's 128000 baud has no termios constant: a host sets it through
// termios2 with BOTHER, and cfgetospeed then reports BOTHER, not a rate.
TEST(PtyPort, ReportsA128000BaudTermios2HostSetting) {
  std::string link = uniqueLink("baud128k");
  auto port = PtyPort::open(link);
  ASSERT_TRUE(port.ok()) << port.message();
  int client = openClient(link, B115200);
  ASSERT_GE(client, 0);
  ASSERT_EQ(termios2SetBaud(client, 128000), 0);
  EXPECT_EQ(termios2OutputBaud(client), 128000) << "the kernel keeps the BOTHER rate";
  EXPECT_EQ(port->hostBaud(), 128000);
  // Back to a rate with a constant: reported as its number, as before.
  termios tio{};
  ::tcgetattr(client, &tio);
  ::cfsetspeed(&tio, B921600);
  ::tcsetattr(client, TCSANOW, &tio);
  EXPECT_EQ(port->hostBaud(), 921600);
  ::close(client);
}

// The simulator must know when a host program has the port open (a closed
// serial port receives nothing); its own hold on the slave does not count.
TEST(PtyPort, KnowsWhetherAHostHasThePortOpen) {
  std::string link = uniqueLink("hostopen");
  auto port = PtyPort::open(link);
  ASSERT_TRUE(port.ok()) << port.message();
  EXPECT_FALSE(port->hostOpen()) << "nobody opened it yet";
  const int a = openClient(link, B115200);
  ASSERT_GE(a, 0);
  EXPECT_TRUE(port->hostOpen());
  const int b = ::open(link.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK);
  ASSERT_GE(b, 0);
  ::close(a);
  EXPECT_TRUE(port->hostOpen()) << "one of two host descriptors is still open";
  // Bytes written now wait for b; closing b discards them.
  const std::uint8_t bytes[3] = {1, 2, 3};
  ASSERT_EQ(port->write(bytes), 3u);
  ::close(b);
  EXPECT_FALSE(port->hostOpen());
  const int c = ::open(link.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK);
  ASSERT_GE(c, 0);
  EXPECT_TRUE(port->hostOpen());
  std::uint8_t buf[8];
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_LE(::read(c, buf, sizeof buf), 0) << "the closed port's unread bytes reached the next host";
  ::close(c);
}

TEST(PtyPort, CloseRemovesLinkAndReopenReplacesIt) {
  std::string link = uniqueLink("relink");
  {
    auto port = PtyPort::open(link);
    ASSERT_TRUE(port.ok()) << port.message();
    EXPECT_TRUE(std::filesystem::is_symlink(link));
    auto again = PtyPort::open(link);  // takes over a stale link
    ASSERT_TRUE(again.ok()) << again.message();
    EXPECT_EQ(std::filesystem::read_symlink(link).string(), again->slavePath());
  }
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(link)));
}

TEST(PtyPort, RefusesToReplaceARegularFile) {
  std::string path = uniqueLink("file");
  { std::FILE* f = std::fopen(path.c_str(), "w"); ASSERT_NE(f, nullptr); std::fclose(f); }
  auto port = PtyPort::open(path);
  EXPECT_FALSE(port.ok());
  EXPECT_NE(port.message().find("not a symlink"), std::string::npos) << port.message();
  std::filesystem::remove(path);
}

TEST(PtyPort, DropsRatherThanBlocksWhenNobodyReads) {
  auto port = PtyPort::open(uniqueLink("full"));
  ASSERT_TRUE(port.ok()) << port.message();
  std::vector<std::uint8_t> chunk(4096, 0x55);
  std::size_t accepted = 0;
  for (int i = 0; i < 64; ++i) accepted += port->write(chunk);  // must return, not block
  EXPECT_LT(accepted, chunk.size() * 64);
}

}  // namespace
}  // namespace vn::sim
