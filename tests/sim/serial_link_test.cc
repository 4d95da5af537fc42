#include "vn/sim/serial_link.h"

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

}  // namespace
}  // namespace vn::sim
