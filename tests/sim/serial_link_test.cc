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
  // 60 kB: more than the pty holds (about 18 kB), less than it plus the buffer.
  const std::uint64_t sent = pushWithoutReading(link, 60'000);
  EXPECT_EQ(link.bytesUndelivered(), 0u);
  EXPECT_EQ(link.overruns(), 0u);
  EXPECT_GT(link.hostBufferPeak(), 0u) << "the pty alone cannot hold 60 kB";
  const std::vector<std::uint8_t> got = drainAsHost(link, path, 1000.0);
  ASSERT_EQ(got.size(), sent);
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], i % 251) << "byte " << i;
}

TEST(SerialLink, WhatOverflowsTheHostBufferIsCountedAsUndelivered) {
  const std::string path = "/tmp/vn_link_test_overrun_" + std::to_string(::getpid());
  auto pty = PtyPort::open(path);
  ASSERT_TRUE(pty.ok()) << pty.message();
  SerialLink link(std::move(*pty), 115200);
  link.setHostBuffer(1000);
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
  EXPECT_EQ(got.size() + link.bytesUndelivered(), sent);
}

}  // namespace
}  // namespace vn::sim
