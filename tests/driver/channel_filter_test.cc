// The kernel-side LCM channel filter: datagrams built by hand after LCM's
// documented UDP multicast protocol (small message: "LC02", sequence number,
// channel, NUL, payload), sent over loopback to a socket carrying the
// filter; only the requested channel must arrive.
#include "vn/driver/channel_filter.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

namespace vn::driver {
namespace {

std::string smallMessage(const std::string& channel, const std::string& payload, const char* magic = "LC02") {
  std::string d(magic, 4);
  d += std::string("\x00\x00\x00\x07", 4);  // sequence number
  d += channel;
  d.push_back('\0');
  d += payload;
  return d;
}

class ChannelFilterLoopback : public ::testing::Test {
 protected:
  void SetUp() override {
    rx_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    tx_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    ASSERT_GE(rx_, 0);
    ASSERT_GE(tx_, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    ASSERT_EQ(::bind(rx_, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
    socklen_t len = sizeof(addr_);
    ASSERT_EQ(::getsockname(rx_, reinterpret_cast<sockaddr*>(&addr_), &len), 0);
  }
  void TearDown() override {
    if (rx_ >= 0) ::close(rx_);
    if (tx_ >= 0) ::close(tx_);
  }
  void send(const std::string& datagram) {
    ASSERT_EQ(::sendto(tx_, datagram.data(), datagram.size(), 0, reinterpret_cast<sockaddr*>(&addr_), sizeof(addr_)),
              static_cast<ssize_t>(datagram.size()));
  }
  // The next datagram within 300 ms, or empty.
  std::string receive() {
    pollfd p{rx_, POLLIN, 0};
    if (::poll(&p, 1, 300) <= 0) return {};
    char buf[2048];
    const ssize_t n = ::recv(rx_, buf, sizeof(buf), 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }
  std::uint16_t port() const { return ntohs(addr_.sin_port); }

  int rx_ = -1, tx_ = -1;
  sockaddr_in addr_{};
};

TEST_F(ChannelFilterLoopback, OnlyTheChannelsSmallMessagesPass) {
  auto filtered = keepOnlyLcmChannel(port(), "VN200_REG_REQ");
  ASSERT_TRUE(filtered) << filtered.message();
  EXPECT_EQ(*filtered, 1);  // the receiving socket; the unbound sender has another port

  // Each rejected datagram is followed by an accepted marker, so "nothing
  // but the marker arrived" proves the rejection without waiting on silence.
  const std::string wanted = smallMessage("VN200_REG_REQ", "request bytes");
  for (const std::string& unwanted :
       {smallMessage("VN200_IMU", "imu"), smallMessage("VN200_REG_REQX", "longer name"),
        smallMessage("VN200_REG_RE", "shorter name"), smallMessage("vn200_reg_req", "other case"),
        smallMessage("VN200_REG_REQ", "a fragment", "LC03"), std::string("LC02\0\0\0\7VN200_REG", 17),
        std::string("LC0")}) {
    send(unwanted);
    send(wanted);
    EXPECT_EQ(receive(), wanted) << "this datagram passed the filter: " << unwanted;
  }
  send(wanted);
  EXPECT_EQ(receive(), wanted);
}

TEST_F(ChannelFilterLoopback, EveryNameLengthIsComparedWhole) {
  // Names ending on each 4/2/1-byte load boundary, against one byte more or less.
  for (const std::string name : {"A", "AB", "ABC", "ABCD", "ABCDE", "ABCDEF", "ABCDEFG", "VN200_STATUS"}) {
    int rx = ::socket(AF_INET, SOCK_DGRAM, 0);
    ASSERT_GE(rx, 0);
    std::swap(rx, rx_);
    ::close(rx);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::bind(rx_, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
    socklen_t len = sizeof(addr_);
    ASSERT_EQ(::getsockname(rx_, reinterpret_cast<sockaddr*>(&addr_), &len), 0);
    auto filtered = keepOnlyLcmChannel(port(), name);
    ASSERT_TRUE(filtered) << filtered.message();
    const std::string wanted = smallMessage(name, "x");
    for (const std::string& other : {smallMessage(name + "Z", "x"), smallMessage(name.substr(0, name.size() - 1), "x")}) {
      send(other);
      send(wanted);
      EXPECT_EQ(receive(), wanted) << "name '" << name << "': passed " << other;
    }
  }
}

TEST_F(ChannelFilterLoopback, SocketsThatExistedBeforeAreLeftAlone) {
  // As a parent's LCM socket inherited through fork: filtering it would filter the parent.
  const auto existing = udpSocketsBoundTo(port());
  ASSERT_EQ(existing.size(), 1u);
  auto filtered = keepOnlyLcmChannel(port(), "VN200_REG_REQ", existing);
  ASSERT_FALSE(filtered);
  EXPECT_NE(filtered.message().find("before LCM started"), std::string::npos) << filtered.message();
  const std::string other = smallMessage("VN200_IMU", "imu");
  send(other);
  EXPECT_EQ(receive(), other);
}

TEST(ChannelFilter, NoSocketOnThePortIsAnError) {
  auto filtered = keepOnlyLcmChannel(1, "VN200_REG_REQ");  // port 1: nothing of ours is bound there
  ASSERT_FALSE(filtered);
  EXPECT_NE(filtered.message().find("port 1"), std::string::npos) << filtered.message();
}

TEST(ChannelFilter, BadChannelNamesAreRefused) {
  EXPECT_FALSE(lcmChannelFilter(""));
  auto too_long = lcmChannelFilter(std::string(201, 'A'));
  ASSERT_FALSE(too_long);
  EXPECT_NE(too_long.message().find("at most 200"), std::string::npos) << too_long.message();
  EXPECT_TRUE(lcmChannelFilter(std::string(200, 'A')));
}

TEST(ChannelFilter, UdpPortOfAnLcmUrl) {
  EXPECT_EQ(lcmUdpPort("udpm://239.255.76.67:7599?ttl=0"), 7599);
  EXPECT_EQ(lcmUdpPort("udpm://239.255.76.67:7400"), 7400);
  EXPECT_EQ(lcmUdpPort("udpm://239.255.76.67"), 7667);  // LCM's default port
  EXPECT_EQ(lcmUdpPort("udpm://239.255.76.67?ttl=1"), 7667);
  EXPECT_EQ(lcmUdpPort("memq://"), std::nullopt);
  EXPECT_EQ(lcmUdpPort("file:///tmp/x.lcm?mode=w"), std::nullopt);
  EXPECT_EQ(lcmUdpPort("udpm://239.255.76.67:99999"), std::nullopt);
  ::setenv("LCM_DEFAULT_URL", "udpm://239.255.76.67:7123?ttl=0", 1);
  EXPECT_EQ(lcmUdpPort(""), 7123);
  ::unsetenv("LCM_DEFAULT_URL");
  EXPECT_EQ(lcmUdpPort(""), 7667);
}

}  // namespace
}  // namespace vn::driver
