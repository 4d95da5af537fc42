#include "vn/sim/serial_link.h"

#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace vn::sim {
namespace {

SerialLink makeLink(const char* tag) {
  auto pty = PtyPort::open("/tmp/vn_link_test_" + std::string(tag) + "_" + std::to_string(::getpid()));
  EXPECT_TRUE(pty.ok()) << pty.message();
  return SerialLink(std::move(*pty), 115200);
}

TEST(SerialLink, OutputBufferHolds2048CharactersAndDropsWholeMessages) {
  SerialLink link = makeLink("buffer");
  std::vector<std::uint8_t> message(1000, 'x');
  EXPECT_TRUE(link.send(message));
  EXPECT_TRUE(link.send(message));
  EXPECT_FALSE(link.send(message));  // 3000 > 2048: Output Buffer Overflow
  EXPECT_EQ(link.messagesDropped(), 1u);
}

TEST(SerialLink, AMessageLongerThanTheBufferGoesOutWhenItIsEmpty) {
  SerialLink link = makeLink("long");
  std::vector<std::uint8_t> raw_meas(7152, 0xFA);  // RawMeas with 255 satellites
  EXPECT_TRUE(link.send(raw_meas));
  EXPECT_FALSE(link.send(std::string_view("$VNYPR,...")));
}

TEST(SerialLink, SendsNoFasterThanTheLineRate) {
  SerialLink link = makeLink("rate");
  std::vector<std::uint8_t> message(1000, 'y');
  ASSERT_TRUE(link.send(message));
  link.flush(0.0);  // 2 ms lookahead at 11520 B/s: 23 bytes
  EXPECT_EQ(link.bytesSent(), 23u);
  link.flush(0.05);  // the backlog kept the line busy: 52 ms in all
  EXPECT_EQ(link.bytesSent(), 599u);
}

// A host program that has the port open and does not read it.
int openWithoutReading(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK);
  EXPECT_GE(fd, 0) << path;
  return fd;
}

// Feeds `total` bytes (a counting pattern) through the line at 115200 baud,
// 20 ms of simulated time per step, nobody reading.  Returns the bytes sent.
std::uint64_t pushWithoutReading(SerialLink& link, std::size_t total) {
  std::size_t queued = 0;
  double now = 0;
  while (queued < total || link.bytesSent() < queued) {
    std::vector<std::uint8_t> message(200);
    for (std::size_t i = 0; i < message.size(); ++i) message[i] = static_cast<std::uint8_t>((queued + i) % 251);
    if (queued < total && link.send(message)) queued += message.size();
    link.flush(now);
    now += 0.02;
  }
  return link.bytesSent();
}

// Everything waiting on the host side of the pty, reading as a host would.
std::vector<std::uint8_t> drainAsHost(SerialLink& link, const std::string& path, double now) {
  int fd = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK);
  EXPECT_GE(fd, 0);
  std::vector<std::uint8_t> got;
  for (int idle = 0; idle < 20;) {
    link.flush(now);  // moves what waits in the host buffer into the pty
    std::uint8_t buf[4096];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      got.insert(got.end(), buf, buf + n);
      idle = 0;
    } else {
      ++idle;
      ::usleep(1000);
    }
  }
  ::close(fd);
  return got;
}

TEST(SerialLink, HostBufferIsAHostTtyBufferScaledByTheSpeedUp) {
  EXPECT_EQ(SerialLink::kHostTtyBuffer, 65536u);  // Linux's tty flip-buffer limit
  EXPECT_EQ(SerialLink::hostBufferFor(1), 65536u);
  EXPECT_EQ(SerialLink::hostBufferFor(0.5), 65536u);
  EXPECT_EQ(SerialLink::hostBufferFor(4), 4u * 65536u);
  EXPECT_EQ(SerialLink::hostBufferFor(0), 64u * 65536u);
}

TEST(SerialLink, BytesThePtyRefusesWaitInTheHostBufferAndArriveInOrder) {
  const std::string path = "/tmp/vn_link_test_hostbuf_" + std::to_string(::getpid());
  auto pty = PtyPort::open(path);
  ASSERT_TRUE(pty.ok()) << pty.message();
  SerialLink link(std::move(*pty), 115200);
  const int host = openWithoutReading(path);
  // 60 kB: more than the pty holds (about 18 kB), less than it plus the buffer.
  const std::uint64_t sent = pushWithoutReading(link, 60'000);
  EXPECT_EQ(link.bytesUndelivered(), 0u);
  EXPECT_EQ(link.overruns(), 0u);
  EXPECT_GT(link.hostBufferPeak(), 0u) << "the pty alone cannot hold 60 kB";
  const std::vector<std::uint8_t> got = drainAsHost(link, path, 1000.0);
  ::close(host);
  ASSERT_EQ(got.size(), sent);
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], i % 251) << "byte " << i;
}

TEST(SerialLink, WhatOverflowsTheHostBufferIsCountedAsUndelivered) {
  const std::string path = "/tmp/vn_link_test_overrun_" + std::to_string(::getpid());
  auto pty = PtyPort::open(path);
  ASSERT_TRUE(pty.ok()) << pty.message();
  SerialLink link(std::move(*pty), 115200);
  link.setHostBuffer(1000);
  const int host = openWithoutReading(path);
  const std::uint64_t sent = pushWithoutReading(link, 60'000);
  EXPECT_GT(link.bytesUndelivered(), 30'000u);
  // One stall of the reader; the kernel moves pty bytes to the line
  // discipline asynchronously, so the run may break where it made room.
  EXPECT_GE(link.overruns(), 1u);
  ASSERT_EQ(link.overrunLog().size(), link.overruns());
  std::uint64_t logged = 0;
  for (const auto& o : link.overrunLog()) logged += o.bytes;
  EXPECT_EQ(logged, link.bytesUndelivered());
  EXPECT_GT(link.overrunLog().front().start_s, 0.5) << "the pty and the buffer held the first ~19 kB (1.6 s)";
  EXPECT_EQ(link.hostBufferPeak(), 1000u);
  // Every byte sent is either read by the host or counted undelivered.
  const std::vector<std::uint8_t> got = drainAsHost(link, path, 1000.0);
  ::close(host);
  EXPECT_EQ(got.size() + link.bytesUndelivered(), sent);
}

// Sends `message` and moves it onto the line (115200 baud: 1 s is plenty).
void sendAndFlush(SerialLink& link, const std::vector<std::uint8_t>& message, double& now) {
  ASSERT_TRUE(link.send(message));
  for (int i = 0; i < 50; ++i) {
    link.flush(now);
    now += 0.02;
  }
}

std::vector<std::uint8_t> pattern(std::size_t n, std::uint8_t first) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(first + i);
  return v;
}

// A real serial port that no program has open receives nothing: a program
// that opens it later sees only what the device sends after that, never a
// backlog from before.
TEST(SerialLink, AClosedPortReceivesNothingAndALaterHostSeesOnlyWhatFollows) {
  const std::string path = "/tmp/vn_link_test_closed_" + std::to_string(::getpid());
  auto pty = PtyPort::open(path);
  ASSERT_TRUE(pty.ok()) << pty.message();
  SerialLink link(std::move(*pty), 115200);
  double now = 0;
  const std::vector<std::uint8_t> before = pattern(1500, 0);
  sendAndFlush(link, before, now);
  EXPECT_EQ(link.bytesSent(), before.size());
  EXPECT_EQ(link.bytesUndelivered(), before.size()) << "nobody had the port open";
  EXPECT_EQ(link.overruns(), 1u) << "one closed stretch is one overrun";

  const int host = openWithoutReading(path);
  const std::vector<std::uint8_t> after = pattern(700, 100);
  sendAndFlush(link, after, now);
  const std::vector<std::uint8_t> got = drainAsHost(link, path, now);
  ::close(host);
  EXPECT_EQ(got, after);
  EXPECT_EQ(link.bytesUndelivered(), before.size());
}

// Closing the port discards what the host left unread (in the pty and in the
// host buffer behind it): the next program to open it starts clean.
TEST(SerialLink, WhatTheLastHostLeftUnreadIsGoneWhenItCloses) {
  const std::string path = "/tmp/vn_link_test_reopen_" + std::to_string(::getpid());
  auto pty = PtyPort::open(path);
  ASSERT_TRUE(pty.ok()) << pty.message();
  SerialLink link(std::move(*pty), 115200);
  int host = openWithoutReading(path);
  double now = 0;
  const std::vector<std::uint8_t> unread = pattern(1200, 7);
  sendAndFlush(link, unread, now);
  EXPECT_EQ(link.bytesUndelivered(), 0u) << "the host had it open";
  ::close(host);
  link.flush(now);  // learns of the close

  host = openWithoutReading(path);
  const std::vector<std::uint8_t> fresh = pattern(300, 200);
  sendAndFlush(link, fresh, now);
  const std::vector<std::uint8_t> got = drainAsHost(link, path, now);
  ::close(host);
  EXPECT_EQ(got, fresh) << "the first host's unread bytes must not reach the second";
}

}  // namespace
}  // namespace vn::sim
