// The stream-health counters of VN200_STATUS (docs/channels.md):
// packets_undecodable from PacketGate's verdict on a CRC-valid packet whose
// header announces more payload than it carries (CRC computed by the
// reference implementation, not the library's), packets_unframed from the
// stream parser's framing rule on the byte pattern of the StreamParser test
// (a packet that swallowed the next sync byte), and both summed over
// connections the way the runtime sums them.
#include "vn/driver/stream_health.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "../support/stream_samples.h"
#include "vn/protocol/binary_layout.h"
#include "vn/protocol/binary_output.h"
#include "vn/protocol/stream_parser.h"

namespace vn::driver {
namespace {

namespace bin = vn::protocol::binary;
namespace samples = vn::protocol::samples;
using samples::Bytes;

// Appends the CRC-16 of everything after the sync byte, high byte first
// (manual 4.4.2), computed by the test's reference implementation.
Bytes withCrc(Bytes packet) {
  const std::uint16_t crc = samples::referenceCrc(packet.data() + 1, packet.size() - 1);
  packet.push_back(static_cast<std::uint8_t>(crc >> 8));
  packet.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  return packet;
}

// Common group, TimeStartup only (manual 4.2: group byte 0x01, field word
// 0x0001 little-endian), then the 8-byte TimeStartup.
Bytes timeStartupPacket(std::uint64_t startup_ns) {
  Bytes p = {0xFA, 0x01, 0x01, 0x00};
  for (int i = 0; i < 8; ++i) p.push_back(static_cast<std::uint8_t>(startup_ns >> (8 * i)));
  return withCrc(p);
}

std::vector<OutputRequest> timeStartupOutput() {
  OutputRequest o;
  o.register_id = 75;
  o.config.selection.set(bin::Group::kCommon, bin::common::kTimeStartup);
  o.config.async_mode = 0;  // polled: no time grid to check
  return {o};
}

TEST(PacketGate, ACrcValidPacketWhoseHeaderDisagreesWithItsLengthIsUndecodable) {
  // The header announces TimeStartup (8 bytes); the payload carries 4.
  const Bytes packet = withCrc({0xFA, 0x01, 0x01, 0x00, 0x10, 0x20, 0x30, 0x40});
  ASSERT_EQ(packet.size(), 10u);
  ASSERT_EQ(samples::referenceCrc(packet.data() + 1, packet.size() - 1), 0) << "the fixture's CRC must verify";
  PacketGate gate;
  bin::BinaryOutput out;
  EXPECT_EQ(gate.admit(packet, timeStartupOutput(), out), PacketVerdict::kUndecodable);

  vn::status_t status{};
  countVerdict(PacketVerdict::kUndecodable, status);
  EXPECT_EQ(status.packets_undecodable, 1);
  EXPECT_EQ(status.packets_unexpected, 0);
  EXPECT_EQ(status.packets_implausible, 0);
}

TEST(PacketGate, TheSamePacketAtItsRightLengthIsPublishedOnlyForAConfiguredSelection) {
  const Bytes packet = timeStartupPacket(1'234'567'890);
  PacketGate gate;
  bin::BinaryOutput out;
  ASSERT_EQ(gate.admit(packet, timeStartupOutput(), out), PacketVerdict::kPublish);
  EXPECT_EQ(out.time.startup_ns, 1'234'567'890u);
  // No output selects TimeStartup alone: the packet is unexpected.
  std::vector<OutputRequest> other = timeStartupOutput();
  other[0].config.selection.set(bin::Group::kCommon, bin::common::kYawPitchRoll);
  EXPECT_EQ(gate.admit(timeStartupPacket(1'234'567'891), other, out), PacketVerdict::kUnexpected);
}

// The runtime hands the gate the parser's Message: its header, found while
// framing, is the one the CRC was checked against, and the packet decodes
// from it without a second scan - to the TimeStartup the bytes carry
// (written by the fixture, little-endian, manual 4.2).
TEST(PacketGate, AParsedPacketDecodesFromTheParsersHeaderToTheSameValue) {
  Bytes stream = timeStartupPacket(0x0102030405060708ull);
  const Bytes second = timeStartupPacket(42);
  stream.insert(stream.end(), second.begin(), second.end());
  protocol::StreamParser parser;
  std::span<const std::uint8_t> rest(stream);
  std::vector<std::uint64_t> seen;
  while (auto m = parser.next(rest)) {
    PacketGate gate;  // a fresh time line each: only the decode is under test
    ASSERT_EQ(m->kind, protocol::MessageKind::kBinary);
    EXPECT_EQ(m->header.header_size, 4u) << "sync, group byte, one field word";
    EXPECT_TRUE(m->header.selection.has(bin::Group::kCommon, bin::common::kTimeStartup));
    bin::BinaryOutput out;
    ASSERT_EQ(gate.admit(*m, timeStartupOutput(), out), PacketVerdict::kPublish);
    seen.push_back(out.time.startup_ns);
  }
  // The second packet completes only when the byte after it arrives (the
  // framing rule) or the stream is known to end there: it may still be pending.
  ASSERT_GE(seen.size(), 1u);
  EXPECT_EQ(seen[0], 0x0102030405060708ull);
  if (seen.size() > 1) {
    EXPECT_EQ(seen[1], 42u);
  }
}

// A header that is not the packet's is refused, never read past: here the
// header of a 4-byte-header packet against a 5-byte buffer, and an empty one.
TEST(PacketGate, AHeaderThatDoesNotFitThePacketIsRefusedNotReadPast) {
  const Bytes packet = timeStartupPacket(7);
  bin::HeaderInfo header;
  header.header_size = 4;
  header.selection.set(bin::Group::kCommon, bin::common::kTimeStartup);
  bin::BinaryOutput out;
  EXPECT_TRUE(bin::decodeVerifiedPacket(packet, header, out).ok());
  EXPECT_FALSE(bin::decodeVerifiedPacket(std::span<const std::uint8_t>(packet).first(5), header, out).ok());
  EXPECT_FALSE(bin::decodeVerifiedPacket(packet, bin::HeaderInfo{}, out).ok());
  bin::HeaderInfo wider = header;  // announces a second field the payload does not carry
  wider.selection.set(bin::Group::kCommon, bin::common::kTimeGps);
  EXPECT_FALSE(bin::decodeVerifiedPacket(packet, wider, out).ok());
}

TEST(PacketGate, EachDroppedVerdictCountsInItsOwnMember) {
  vn::status_t status{};
  countVerdict(PacketVerdict::kPublish, status);
  countVerdict(PacketVerdict::kUnexpected, status);
  countVerdict(PacketVerdict::kImplausible, status);
  countVerdict(PacketVerdict::kImplausible, status);
  countVerdict(PacketVerdict::kUndecodable, status);
  countVerdict(PacketVerdict::kUndecodable, status);
  countVerdict(PacketVerdict::kUndecodable, status);
  EXPECT_EQ(status.packets_unexpected, 1);
  EXPECT_EQ(status.packets_implausible, 2);
  EXPECT_EQ(status.packets_undecodable, 3);
  EXPECT_EQ(status.packets_unframed, 0);
  EXPECT_EQ(status.packets_binary, 0) << "packets_binary is the runtime's, counted before the verdict";
}

// As in StreamParser.APacketThatSwallowedTheNextSyncByteIsRejectedAndTheNextPacketFound:
// an intact packet ending in 0xFA stands for one that lost a payload byte
// and swallowed the next packet's sync byte.
Bytes packetEndingInSync(std::uint64_t seed) {
  samples::Rng rng(seed);
  for (int i = 0; i < 100000; ++i) {
    Bytes p = samples::encodePacket(samples::imuSelections()[0], rng);
    if (p.back() == bin::kSyncByte) return p;
  }
  ADD_FAILURE() << "no packet found";
  return {};
}

struct UnframedStream {
  Bytes bytes;
  std::size_t discarded = 0;  // the suspect packet but its last byte, and the padding
};

UnframedStream unframedStream() {
  const Bytes swallowed = packetEndingInSync(41);
  samples::Rng rng(42);
  const Bytes next = samples::encodePacket(samples::imuSelections()[1], rng);
  const Bytes line = samples::asciiLine("VNRRG,02,3", true);
  const Bytes padding(bin::kMaxPacketSize, 0);
  UnframedStream s;
  s.bytes = swallowed;
  s.bytes.insert(s.bytes.end(), next.begin() + 1, next.end());
  s.bytes.insert(s.bytes.end(), line.begin(), line.end());
  s.bytes.insert(s.bytes.end(), padding.begin(), padding.end());
  s.discarded = swallowed.size() - 1 + padding.size();
  return s;
}

protocol::StreamStats parseAll(const Bytes& bytes, int* messages) {
  protocol::StreamParser parser;
  std::span<const std::uint8_t> rest(bytes);
  *messages = 0;
  while (parser.next(rest)) ++*messages;
  return parser.stats();
}

TEST(StreamHealth, AnUnframedPacketIsCountedInStatus) {
  const UnframedStream s = unframedStream();
  ASSERT_FALSE(s.bytes.empty());
  int messages = 0;
  const protocol::StreamStats stats = parseAll(s.bytes, &messages);
  ASSERT_EQ(messages, 2) << "the next packet and the line";
  vn::status_t status{};
  fillStreamCounters({}, stats, status);
  EXPECT_EQ(status.packets_unframed, 1);
  EXPECT_EQ(status.crc_failures, 0) << "the suspect's CRC verified";
  EXPECT_EQ(status.bytes_received, static_cast<std::int64_t>(s.bytes.size()));
  EXPECT_EQ(status.bytes_discarded, static_cast<std::int64_t>(s.discarded));
}

TEST(StreamHealth, CountersSumOverConnections) {
  // Two connections that each saw the stream once: the first closed (summed
  // into the totals), the second open.
  const UnframedStream s = unframedStream();
  int messages = 0;
  const protocol::StreamStats first = parseAll(s.bytes, &messages);
  const protocol::StreamStats second = parseAll(s.bytes, &messages);
  protocol::StreamStats totals;
  addStreamStats(totals, first);
  vn::status_t status{};
  fillStreamCounters(totals, second, status);
  EXPECT_EQ(status.packets_unframed, 2);
  EXPECT_EQ(status.bytes_received, 2 * static_cast<std::int64_t>(s.bytes.size()));
  EXPECT_EQ(status.bytes_discarded, 2 * static_cast<std::int64_t>(s.discarded));
  EXPECT_EQ(status.crc_failures, 0);
}

}  // namespace
}  // namespace vn::driver
