// decodeParsedPacket: a packet as StreamParser hands it over decodes with the
// parser's header to the same values as decodePacket's full scan, and a
// Message without that header still gets the full checks.
#include "vn/protocol/parsed_packet.h"

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "vn/protocol/checksum.h"

namespace vn::protocol {
namespace {

namespace bin = binary;
using Bytes = std::vector<std::uint8_t>;

// Common group, TimeStartup only (manual: group byte 0x01, field word 0x0001,
// a u64 in ns), followed by the CRC-16 of everything after the sync byte,
// big-endian.  Built by hand, not with the encoder under test's library.
Bytes timeStartupPacket(std::uint64_t startup_ns) {
  Bytes p = {0xFA, 0x01, 0x01, 0x00};
  for (int i = 0; i < 8; ++i) p.push_back(static_cast<std::uint8_t>(startup_ns >> (8 * i)));
  const std::uint16_t crc = crc16(std::span<const std::uint8_t>(p).subspan(1));
  p.push_back(static_cast<std::uint8_t>(crc >> 8));
  p.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  return p;
}

TEST(ParsedPacket, DecodesWithTheParsersHeaderAndWithoutItToTheSameValue) {
  Bytes stream = timeStartupPacket(0x0102030405060708ull);
  stream.push_back(0xFA);  // the next sync byte completes the first packet (framing rule)
  StreamParser parser;
  std::span<const std::uint8_t> rest(stream);
  auto m = parser.next(rest);
  ASSERT_TRUE(m.has_value());
  ASSERT_EQ(m->kind, MessageKind::kBinary);
  ASSERT_EQ(m->header.header_size, 4u);

  bin::BinaryOutput with_header, without_header;
  ASSERT_TRUE(decodeParsedPacket(*m, with_header).ok());
  EXPECT_EQ(with_header.time.startup_ns, 0x0102030405060708ull);
  EXPECT_TRUE(with_header.present.has(bin::Group::kCommon, bin::common::kTimeStartup));

  Message scanned = *m;
  scanned.header = {};
  ASSERT_TRUE(decodeParsedPacket(scanned, without_header).ok());
  EXPECT_EQ(without_header.time.startup_ns, with_header.time.startup_ns);
  EXPECT_TRUE(without_header.present == with_header.present);
}

TEST(ParsedPacket, WithoutTheParsersHeaderABadCrcIsStillFound) {
  Bytes packet = timeStartupPacket(99);
  packet[6] ^= 0x10;  // a payload bit flipped after the CRC was computed
  Message m;
  m.kind = MessageKind::kBinary;
  m.bytes = packet;
  bin::BinaryOutput out;
  const Status status = decodeParsedPacket(m, out);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("CRC"), std::string::npos) << status.message();
}

TEST(ParsedPacket, AnAsciiMessageIsRefusedByName) {
  const std::string line = "$VNRRG,01,VN-200*XX\r\n";
  Message m;
  m.kind = MessageKind::kAsciiVn;
  m.bytes = std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(line.data()), line.size());
  bin::BinaryOutput out;
  const Status status = decodeParsedPacket(m, out);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("not a binary packet"), std::string::npos) << status.message();
}

}  // namespace
}  // namespace vn::protocol
