#include "vn/protocol/stream_parser.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <functional>
#include <new>
#include <string>
#include <vector>

#include "../support/stream_samples.h"
#include "vn/protocol/binary_layout.h"

#include "../support/allocation_counter.h"

namespace vn::protocol {
namespace {

using samples::Bytes;
using samples::Expected;
using samples::Garbage;
using samples::toBytes;

struct Parsed {
  std::vector<Expected> messages;
  StreamStats stats;
  std::size_t pending = 0;
};

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// Feeds `stream` in chunks of the sizes `chunk` returns, checking after every
// call that each byte taken is accounted for exactly once.
Parsed parse(const Bytes& stream, const std::function<std::size_t()>& chunk,
             const StreamParserOptions& options = {}) {
  Result<StreamParser> created = StreamParser::create(options);
  EXPECT_TRUE(created.ok()) << created.message();
  StreamParser parser = std::move(created).value();
  Parsed out;
  std::size_t offset = 0;
  std::uint64_t taken = 0;
  while (offset < stream.size()) {
    std::size_t n = std::min(chunk(), stream.size() - offset);
    std::span<const std::uint8_t> rest(stream.data() + offset, n);
    while (std::optional<Message> m = parser.next(rest)) {
      out.messages.push_back({m->kind, m->integrity, Bytes(m->bytes.begin(), m->bytes.end())});
      const StreamStats& s = parser.stats();
      EXPECT_EQ(s.bytes_received, taken + (n - rest.size()));
      EXPECT_EQ(s.bytes_received, s.bytes_in_messages + s.bytes_discarded + parser.pendingBytes());
    }
    EXPECT_TRUE(rest.empty());
    taken += n;
    offset += n;
    const StreamStats& s = parser.stats();
    EXPECT_EQ(s.bytes_received, taken);
    EXPECT_EQ(s.bytes_received, s.bytes_in_messages + s.bytes_discarded + parser.pendingBytes());
    EXPECT_LT(parser.pendingBytes(), binary::kMaxPacketSize);
  }
  out.pending = parser.pendingBytes();
  out.stats = parser.stats();
  return out;
}

Parsed parseChunked(const Bytes& stream, std::size_t size, const StreamParserOptions& options = {}) {
  return parse(stream, [size] { return size; }, options);
}

void expectSameStats(const StreamStats& a, const StreamStats& b) {
  EXPECT_EQ(a.bytes_received, b.bytes_received);
  EXPECT_EQ(a.bytes_in_messages, b.bytes_in_messages);
  EXPECT_EQ(a.bytes_discarded, b.bytes_discarded);
  EXPECT_EQ(a.binary_crc_failures, b.binary_crc_failures);
  EXPECT_EQ(a.ascii_checksum_failures, b.ascii_checksum_failures);
  EXPECT_EQ(a.resyncs, b.resyncs);
  EXPECT_EQ(a.messages, b.messages);
}

std::uint64_t countKind(const std::vector<Expected>& list, MessageKind kind) {
  std::uint64_t n = 0;
  for (const Expected& e : list) n += e.kind == kind;
  return n;
}

std::uint64_t totalBytes(const std::vector<Expected>& list) {
  std::uint64_t n = 0;
  for (const Expected& e : list) n += e.bytes.size();
  return n;
}

// What the generator put in, against what was found: messages in order, and
// every counter an ideal parser can be held to for this kind of garbage.
void expectMatchesStream(const samples::MixedStream& s, const Parsed& p, bool failures_exact) {
  ASSERT_EQ(p.messages.size(), s.messages.size());
  for (std::size_t i = 0; i < s.messages.size(); ++i) ASSERT_EQ(p.messages[i], s.messages[i]) << "message " << i;
  EXPECT_EQ(p.pending, 0u);
  EXPECT_EQ(p.stats.bytes_received, s.bytes.size());
  EXPECT_EQ(p.stats.bytes_discarded, s.discarded);
  EXPECT_EQ(p.stats.bytes_in_messages, totalBytes(s.messages));
  EXPECT_EQ(p.stats.resyncs, s.runs);
  for (MessageKind kind : {MessageKind::kBinary, MessageKind::kAsciiVn, MessageKind::kNmea, MessageKind::kTss1})
    EXPECT_EQ(p.stats.messageCount(kind), countKind(s.messages, kind)) << messageKindName(kind);
  if (failures_exact) {
    EXPECT_EQ(p.stats.binary_crc_failures, s.crc_failures);
    EXPECT_EQ(p.stats.ascii_checksum_failures, s.checksum_failures);
  }
}

constexpr std::size_t kChunkSizes[] = {1, 2, 3, 7, 64, 4096, 65536};

// Zeros after a test stream: no start byte among them, and enough of them to
// decide any false start before them (no candidate is longer).
const Bytes kPadding(binary::kMaxPacketSize, 0);

// ---------------------------------------------------------------------------
// The manual's own examples.

TEST(StreamParser, FindsTheManualExamples) {
  // 3.5.1 response (8-bit checksum), register 2 reply with a CRC (Crc16.ManualAsciiExamples),
  // 7.3.2 GGA, 7.3.10 PASHR, 7.3.6 HDT, 7.3.11 TSS1 with the heave sign restored, 4.3.7 binary example 1.
  const Bytes ypr = toBytes("$VNRRG,08,-114.314,+000.058,-001.773*5F\r\n");
  const Bytes model = toBytes("$VNRRG,02,3*9472\r\n");
  const Bytes gga =
      toBytes("$GPGGA,193144.00,3253.508483,N,09642.202932,W,2,10,0.83,185.976,M,-25.278,M,,0000*6A\r\n");
  const Bytes pashr = toBytes("$PASHR,193144.00,88.01,T,+0.14,-0.49,,0.088,0.088,19.922,1*27\r\n");
  const Bytes hdt = toBytes("$GPHDT,307.84,T*0D\r\n");  // 7.3.6; its table says "$GPTH"
  const Bytes tss1 = toBytes(":00FFFF  0000F 0014 -0048\r\n");
  const Bytes packet = {0xFA, 0x01, 0x08, 0x00, 0x93, 0x50, 0x2E, 0x42, 0x83,
                        0x3E, 0xF1, 0x3F, 0x48, 0xB5, 0x04, 0xBB, 0x92, 0x88};
  ASSERT_EQ(tss1.size(), 27u);  // "Fixed length of 27 characters"
  Parsed p = parseChunked(concat({ypr, model, gga, pashr, hdt, tss1, packet}), 4096);
  std::vector<Expected> want = {{MessageKind::kAsciiVn, Integrity::kChecksum8, ypr},
                                {MessageKind::kAsciiVn, Integrity::kCrc16, model},
                                {MessageKind::kNmea, Integrity::kChecksum8, gga},
                                {MessageKind::kNmea, Integrity::kChecksum8, pashr},
                                {MessageKind::kNmea, Integrity::kChecksum8, hdt},
                                {MessageKind::kTss1, Integrity::kNone, tss1},
                                {MessageKind::kBinary, Integrity::kCrc16, packet}};
  EXPECT_EQ(p.messages, want);
  EXPECT_EQ(p.stats.bytes_discarded, 0u);
  EXPECT_EQ(p.stats.resyncs, 0u);
}

TEST(StreamParser, ThsExampleVerifiesOnlyWithItsLostS) {
  // 7.3.7 prints "$GPTH,88.01,A*36"; XOR("GPTHS,88.01,A") is 0x36 (docs/manual-errata.md).
  Parsed printed = parseChunked(toBytes("$GPTH,88.01,A*36\r\n"), 64);
  EXPECT_TRUE(printed.messages.empty());
  EXPECT_EQ(printed.stats.ascii_checksum_failures, 1u);
  Parsed fixed = parseChunked(toBytes("$GPTHS,88.01,A*36\r\n"), 64);
  ASSERT_EQ(fixed.messages.size(), 1u);
  EXPECT_EQ(fixed.messages[0].kind, MessageKind::kNmea);
}

TEST(StreamParser, Tss1SampleAsPrintedIsOneCharacterShort) {
  // The printed sample lost the space that is the heave's sign: 26 bytes, the
  // status flag lands in the heave digits.  The manual says 27.
  Parsed p = parseChunked(concat({toBytes(":00FFFF 0000F 0014 -0048\r\n"), Bytes(32, 0)}), 64);
  EXPECT_TRUE(p.messages.empty());
  EXPECT_EQ(p.stats.bytes_discarded, 26u + 32u);
}

// ---------------------------------------------------------------------------
// Mixed random streams.

TEST(StreamParser, CleanGarbageEveryCounterExact) {
  // No start bytes outside the messages: failures are known exactly too.
  samples::MixedStream s = samples::mixedStream(1, 3000, Garbage::kNoStartBytes, 8, 0);
  ASSERT_GT(s.crc_failures, 20u);
  ASSERT_GT(s.checksum_failures, 20u);
  for (std::size_t size : kChunkSizes) {
    SCOPED_TRACE("chunk size " + std::to_string(size));
    expectMatchesStream(s, parseChunked(s.bytes, size), true);
  }
}

TEST(StreamParser, RandomGarbageSameResultForEveryChunking) {
  samples::MixedStream s = samples::mixedStream(2, 3000, Garbage::kAnyByte, 5, 5);
  Parsed reference = parseChunked(s.bytes, 65536);
  expectMatchesStream(s, reference, false);
  for (std::size_t size : kChunkSizes) {
    SCOPED_TRACE("chunk size " + std::to_string(size));
    Parsed p = parseChunked(s.bytes, size);
    expectMatchesStream(s, p, false);
    expectSameStats(p.stats, reference.stats);
  }
  samples::Rng rng(3);
  Parsed random = parse(s.bytes, [&] { return std::size_t{1} + rng.below(300); });
  expectMatchesStream(s, random, false);
  expectSameStats(random.stats, reference.stats);
}

TEST(StreamParser, ManySeedsRandomChunks) {
  for (std::uint64_t seed = 10; seed < 30; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    samples::MixedStream s = samples::mixedStream(seed, 300, Garbage::kAnyByte, 10, 10);
    samples::Rng rng(seed);
    Parsed whole = parseChunked(s.bytes, 65536);
    expectMatchesStream(s, whole, false);
    Parsed random = parse(s.bytes, [&] { return std::size_t{1} + rng.below(2000); });
    expectMatchesStream(s, random, false);
    expectSameStats(random.stats, whole.stats);
  }
}

// ---------------------------------------------------------------------------
// False starts and truncation.

TEST(StreamParser, TruncatedMessageThenValidOnesAtEveryCut) {
  samples::Rng rng(4);
  const Bytes packet = samples::encodePacket(samples::imuSelections()[0], rng);
  const Bytes line = samples::asciiLine("VNYPR,+010.071,+000.278,-002.026", false);
  const Bytes tss1 = samples::tss1Line(rng);
  const Bytes after = concat({samples::encodePacket(samples::imuSelections()[1], rng),
                              samples::asciiLine("VNRRG,02,3", true), samples::tss1Line(rng)});
  for (const Bytes* cut_one : {&packet, &line, &tss1}) {
    for (std::size_t cut = 1; cut < cut_one->size(); ++cut) {
      SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(cut_one->size()));
      Bytes stream(cut_one->begin(), cut_one->begin() + static_cast<std::ptrdiff_t>(cut));
      stream = concat({stream, after, kPadding});
      for (std::size_t size : {std::size_t{1}, std::size_t{65536}}) {
        Parsed p = parseChunked(stream, size);
        ASSERT_EQ(p.messages.size(), 3u);
        EXPECT_EQ(p.stats.bytes_discarded, cut + kPadding.size());
        EXPECT_EQ(p.stats.bytes_in_messages, after.size());
        EXPECT_EQ(p.stats.resyncs, 2u);
      }
    }
  }
}

TEST(StreamParser, SyncByteInsideAsciiLine) {
  samples::Rng rng(5);
  const Bytes good = samples::asciiLine("VNYPR,+010.071,+000.278,-002.026", false);
  const Bytes packet = samples::encodePacket(samples::imuSelections()[2], rng);
  // A line hit by a stray 0xFA, and one with a plausible header inside (FA 01 08 00:
  // Common/YawPitchRoll, 18 bytes) that swallows the line's end and the next message.
  Bytes stray = good;
  stray.insert(stray.begin() + 10, 0xFA);
  Bytes header = good;
  header.insert(header.begin() + 10, {0xFA, 0x01, 0x08, 0x00});
  for (const Bytes* broken : {&stray, &header}) {
    const Bytes stream = concat({*broken, good, packet, good, kPadding});
    for (std::size_t size : kChunkSizes) {
      Parsed p = parseChunked(stream, size);
      std::vector<Expected> want = {{MessageKind::kAsciiVn, Integrity::kChecksum8, good},
                                    {MessageKind::kBinary, Integrity::kCrc16, packet},
                                    {MessageKind::kAsciiVn, Integrity::kChecksum8, good}};
      EXPECT_EQ(p.messages, want) << "chunk size " << size;
      EXPECT_EQ(p.stats.bytes_discarded, broken->size() + kPadding.size());
      EXPECT_EQ(p.stats.resyncs, 2u);
    }
  }
}

TEST(StreamParser, SyncByteJustBeforeALineIsAFalseStart) {
  // FA 01 08 00 announces an 18-byte packet that takes the line's first 14 bytes.
  const Bytes line = samples::asciiLine("VNRRG,08,-114.314,+000.058,-001.773", false);
  Parsed p = parseChunked(concat({Bytes{0xFA, 0x01, 0x08, 0x00}, line}), 1);
  ASSERT_EQ(p.messages.size(), 1u);
  EXPECT_EQ(p.messages[0].bytes, line);
  EXPECT_EQ(p.stats.binary_crc_failures, 1u);
  EXPECT_EQ(p.stats.bytes_discarded, 4u);
}

TEST(StreamParser, MessagesInsideAnIntactPacketAreNotReported) {
  samples::Rng rng(6);
  // Common/Imu is 24 payload bytes: room for "$VNRRG,8*4B\r\n" (13) or half a TSS1 line.
  binary::OutputSelection selection;
  selection.set(binary::Group::kCommon, binary::common::kImu).set(binary::Group::kCommon, binary::common::kPosition);
  Bytes packet = samples::encodePacket(selection, rng);
  ASSERT_EQ(packet.size(), 1u + 3u + 48u + 2u);
  // Zeros around the embedded messages, so no other byte can start anything.
  std::fill(packet.begin() + 4, packet.end() - 2, 0);
  const Bytes inner = toBytes("$VNRRG,8*4B\r\n");
  const Bytes tss1 = toBytes(":00FFFF  0000F 0014 -0048\r\n");
  std::copy(inner.begin(), inner.end(), packet.begin() + 6);
  std::copy(tss1.begin(), tss1.end(), packet.begin() + 20);
  std::uint16_t crc = samples::referenceCrc(packet.data() + 1, packet.size() - 3);
  packet[packet.size() - 2] = static_cast<std::uint8_t>(crc >> 8);
  packet[packet.size() - 1] = static_cast<std::uint8_t>(crc & 0xFF);

  Parsed intact = parseChunked(packet, 7);
  ASSERT_EQ(intact.messages.size(), 1u);
  EXPECT_EQ(intact.messages[0].bytes, packet);
  EXPECT_EQ(intact.stats.bytes_discarded, 0u);

  // With its CRC broken the packet is a false start, and what it carried is
  // found: the search goes on one byte after its sync byte.
  Bytes broken = packet;
  broken.back() ^= 0x01;
  broken = concat({broken, Bytes(64, 0)});  // decides a start byte among the CRC bytes
  for (std::size_t size : kChunkSizes) {
    Parsed p = parseChunked(broken, size);
    std::vector<Expected> want = {{MessageKind::kAsciiVn, Integrity::kChecksum8, inner},
                                  {MessageKind::kTss1, Integrity::kNone, tss1}};
    EXPECT_EQ(p.messages, want) << "chunk size " << size;
    EXPECT_EQ(p.stats.binary_crc_failures, 1u);
    EXPECT_EQ(p.stats.bytes_discarded, broken.size() - inner.size() - tss1.size());
    EXPECT_EQ(p.stats.resyncs, 3u);  // before, between and after the two
  }
}

TEST(StreamParser, DollarInsidePayloads) {
  // Every payload byte '$' (and the CRC whatever it comes to): each packet is
  // found whole, no '$' is judged.
  samples::Rng rng(7);
  Bytes stream;
  std::vector<Expected> want;
  for (const binary::OutputSelection& selection : samples::imuSelections()) {
    Bytes packet = samples::encodePacket(selection, rng);
    std::size_t header = 1 + binary::writeHeader(selection, Bytes(32).data());
    for (std::size_t i = header; i + 2 < packet.size(); ++i) packet[i] = '$';
    std::uint16_t crc = samples::referenceCrc(packet.data() + 1, packet.size() - 3);
    packet[packet.size() - 2] = static_cast<std::uint8_t>(crc >> 8);
    packet[packet.size() - 1] = static_cast<std::uint8_t>(crc & 0xFF);
    stream.insert(stream.end(), packet.begin(), packet.end());
    want.push_back({MessageKind::kBinary, Integrity::kCrc16, packet});
  }
  for (std::size_t size : kChunkSizes) {
    Parsed p = parseChunked(stream, size);
    EXPECT_EQ(p.messages, want);
    EXPECT_EQ(p.stats.bytes_discarded, 0u);
  }
}

// ---------------------------------------------------------------------------
// Sizes at the limits.

// Everything the VN-200 defines, from the manual's field sizes (4.3.6, group 5
// read as in docs/manual-errata.md): fixed parts 198 + 59 + 110 + 156 + 136 +
// 130 = 789 bytes; header: sync, group byte, one word per group and a second
// for GNSS (RawMeas is bit 15) = 1 + 1 + 7 * 2 = 16; CRC 2; 255 SatInfo
// elements of 8 and 255 RawMeas elements of 28 bytes = 9180.
constexpr std::size_t kLargestPacket = 789 + 16 + 2 + 255 * (8 + 28);

binary::OutputSelection everyField() {
  binary::OutputSelection all;
  for (int g = 0; g < binary::kGroupCount; ++g)
    for (int bit = 0; bit < 16; ++bit)
      if (binary::fieldInfo(static_cast<binary::Group>(g), bit)) all.set(static_cast<binary::Group>(g), bit);
  return all;
}

TEST(StreamParser, LargestPossiblePacket) {
  // No header can announce more than kLargestPacket < kMaxPacketSize bytes, so
  // the buffer always holds a whole candidate.
  static_assert(kLargestPacket < binary::kMaxPacketSize);
  samples::Rng rng(8);
  const Bytes big = samples::encodePacket(everyField(), rng, 255, 255);
  ASSERT_EQ(big.size(), kLargestPacket);
  const Bytes line = samples::asciiLine("VNRRG,08,-114.314,+000.058,-001.773", true);
  for (std::size_t size : kChunkSizes) {
    Parsed p = parseChunked(concat({line, big, line, big}), size);
    ASSERT_EQ(p.messages.size(), 4u);
    EXPECT_EQ(p.messages[1].bytes, big);
    EXPECT_EQ(p.messages[3].bytes, big);
    EXPECT_EQ(p.stats.bytes_discarded, 0u);
  }
}

TEST(StreamParser, HeaderAnnouncingTheLargestPacketThenValidMessages) {
  // The start of the largest packet - header, fields up to and including the
  // RawMeas count, payload zeroed - then not the rest of it but real
  // messages: the parser waits for all 9987 bytes, the CRC fails, and every
  // message behind the false start is still found.
  samples::Rng rng(9);
  Bytes big = samples::encodePacket(everyField(), rng, 255, 255);
  // Offsets from the manual's sizes: header 16, Common 198, Time 59, IMU 110,
  // GNSS fields before SatInfo 142; SatInfo 2 + 255 * 8; RawMeas count at 10.
  constexpr std::size_t kSatInfo = 16 + 198 + 59 + 110 + 142;
  constexpr std::size_t kRawCount = kSatInfo + 2 + 255 * 8 + 10;
  ASSERT_EQ(big[kSatInfo], 255);
  ASSERT_EQ(big[kRawCount], 255);
  Bytes start(big.begin(), big.begin() + kRawCount + 1);
  std::fill(start.begin() + 16, start.end(), 0);
  start[kSatInfo] = 255;
  start[kRawCount] = 255;
  samples::MixedStream s = samples::mixedStream(11, 400, Garbage::kNoStartBytes, 0, 0);
  ASSERT_GT(start.size() + s.bytes.size() - kPadding.size(), kLargestPacket);
  const Bytes stream = concat({start, s.bytes});
  for (std::size_t size : {std::size_t{1}, std::size_t{7}, std::size_t{65536}}) {
    Parsed p = parseChunked(stream, size);
    EXPECT_EQ(p.messages, s.messages);
    EXPECT_EQ(p.stats.binary_crc_failures, 1u);
    EXPECT_EQ(p.stats.bytes_discarded, s.discarded + start.size());
    EXPECT_EQ(p.pending, 0u);
  }
}

TEST(StreamParser, PendingStaysBelowOnePacket) {
  samples::Rng rng(10);
  const Bytes big = samples::encodePacket(everyField(), rng, 255, 255);
  StreamParser parser;
  std::span<const std::uint8_t> rest(big.data(), big.size() - 1);
  EXPECT_FALSE(parser.next(rest).has_value());
  EXPECT_EQ(parser.pendingBytes(), big.size() - 1);
  rest = std::span<const std::uint8_t>(big.data() + big.size() - 1, 1);
  std::optional<Message> m = parser.next(rest);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(Bytes(m->bytes.begin(), m->bytes.end()), big);
  EXPECT_EQ(parser.pendingBytes(), 0u);
}

// ---------------------------------------------------------------------------
// ASCII details and options.

TEST(StreamParser, AsciiTrailers) {
  const Bytes lower = toBytes("$VNRRG,08,-114.314,+000.058,-001.773*5f\r\n");
  const Bytes bypass2 = toBytes("$VNRRG,1*XX\r\n");  // manual 3.8.1
  const Bytes bypass4 = toBytes("$VNWRG,75,2,4,1,8*XXXX\r\n");
  const Bytes nmea_crc = samples::asciiLine("GPZDA,193144.00,26,01,2016,00,00", true);
  Parsed p = parseChunked(concat({lower, bypass2, bypass4, nmea_crc}), 3);
  std::vector<Expected> want = {{MessageKind::kAsciiVn, Integrity::kChecksum8, lower},
                                {MessageKind::kAsciiVn, Integrity::kBypassed, bypass2},
                                {MessageKind::kAsciiVn, Integrity::kBypassed, bypass4},
                                {MessageKind::kNmea, Integrity::kCrc16, nmea_crc}};
  EXPECT_EQ(p.messages, want);
}

TEST(StreamParser, MalformedTrailersAreRejected) {
  for (const char* text : {"$VNRRG,1*X5\r\n", "$VNRRG,1*4\r\n", "$VNRRG,1*4B3\r\n", "$VNRRG,1*4B\n",
                           "$VNRRG,1*4B\r\r\n", "$VNRRG,1*4B3F1\r\n", "$GPHDT,307.84,T*XX\r\n", "$V,1*XX\r\n",
                           "$VNRRG,1\r\n", "$VNR\x01G,1*XX\r\n", "$vnrrg,1*XX\r\n"}) {
    SCOPED_TRACE(text);
    const Bytes bytes = toBytes(text);
    Parsed p = parseChunked(concat({bytes, Bytes(300, 0)}), 1);
    EXPECT_TRUE(p.messages.empty());
    EXPECT_EQ(p.stats.bytes_discarded, bytes.size() + 300);
    EXPECT_EQ(p.stats.ascii_checksum_failures, 0u);
  }
}

TEST(StreamParser, ChecksumFailuresCountedOncePerLine) {
  Parsed p = parseChunked(toBytes("$VNRRG,8*4C\r\n$VNRRG,02,3*9473\r\n$VNRRG,8*4B\r\n"), 1);
  ASSERT_EQ(p.messages.size(), 1u);
  EXPECT_EQ(p.stats.ascii_checksum_failures, 2u);
  EXPECT_EQ(p.stats.bytes_discarded, 13u + 18u);
  EXPECT_EQ(p.stats.resyncs, 1u);
}

TEST(StreamParser, BypassCanBeRefused) {
  StreamParserOptions options;
  options.accept_bypassed_checksum = false;
  Parsed p = parseChunked(toBytes("$VNRRG,1*XX\r\n$VNRRG,8*4B\r\n"), 64, options);
  ASSERT_EQ(p.messages.size(), 1u);
  EXPECT_EQ(p.messages[0].integrity, Integrity::kChecksum8);
  EXPECT_EQ(p.stats.bytes_discarded, 13u);
}

TEST(StreamParser, UncheckedLinesOnlyWhenAsked) {
  const Bytes plain = toBytes("$VNYPR,+010.071,+000.278,-002.026\r\n");
  const Bytes nmea = toBytes("$GPHDT,307.84,T\r\n");
  const Bytes stream = concat({plain, nmea});
  Parsed off = parseChunked(stream, 64);
  EXPECT_TRUE(off.messages.empty());
  StreamParserOptions options;
  options.accept_unchecked_ascii = true;
  Parsed on = parseChunked(stream, 5, options);
  std::vector<Expected> want = {{MessageKind::kAsciiVn, Integrity::kNone, plain}};
  EXPECT_EQ(on.messages, want);  // NMEA always needs its checksum
  EXPECT_EQ(on.stats.bytes_discarded, nmea.size());
}

TEST(StreamParser, MaxAsciiLengthIsInclusive) {
  // 256 bytes from '$' through "\r\n": body of 256 - 1 - 5 = 250 characters.
  std::string body = "VNRRG,99,";
  while (body.size() < 250) body += '7';
  const Bytes longest = samples::asciiLine(body, false);
  ASSERT_EQ(longest.size(), 256u);
  const Bytes too_long = samples::asciiLine(body + "7", false);
  for (std::size_t size : {std::size_t{1}, std::size_t{65536}}) {
    Parsed p = parseChunked(concat({too_long, longest}), size);
    ASSERT_EQ(p.messages.size(), 1u);
    EXPECT_EQ(p.messages[0].bytes, longest);
    EXPECT_EQ(p.stats.bytes_discarded, too_long.size());
  }
  StreamParserOptions options;
  options.max_ascii_length = 300;
  EXPECT_EQ(parseChunked(too_long, 64, options).messages.size(), 1u);
}

TEST(StreamParser, OptionsAreChecked) {
  for (std::size_t bad : {std::size_t{0}, std::size_t{7}, binary::kMaxPacketSize + 1}) {
    StreamParserOptions options;
    options.max_ascii_length = bad;
    Result<StreamParser> parser = StreamParser::create(options);
    ASSERT_FALSE(parser.ok());
    EXPECT_NE(parser.message().find("max_ascii_length is " + std::to_string(bad)), std::string::npos)
        << parser.message();
    EXPECT_NE(parser.message().find("[8, 16384]"), std::string::npos) << parser.message();
  }
  StreamParserOptions edge;
  edge.max_ascii_length = 8;
  Result<StreamParser> smallest = StreamParser::create(edge);
  ASSERT_TRUE(smallest.ok());
  // XOR("VN") = 0x18 fits in 8 bytes; XOR("VNX") = 0x40 would need 9.
  Parsed p = parseChunked(toBytes("$VN*18\r\n$VNX*40\r\n"), 1, edge);
  ASSERT_EQ(p.messages.size(), 1u);
  EXPECT_EQ(p.messages[0].bytes, toBytes("$VN*18\r\n"));
}

TEST(StreamParser, KindsCanBeSwitchedOff) {
  const Bytes gga = toBytes("$GPHDT,307.84,T*0D\r\n");
  const Bytes tss1 = toBytes(":00FFFF  0000F 0014 -0048\r\n");
  const Bytes vn = toBytes("$VNRRG,8*4B\r\n");
  const Bytes stream = concat({gga, tss1, vn});
  StreamParserOptions options;
  options.detect_nmea = false;
  options.detect_tss1 = false;
  Parsed p = parseChunked(stream, 2, options);
  std::vector<Expected> want = {{MessageKind::kAsciiVn, Integrity::kChecksum8, vn}};
  EXPECT_EQ(p.messages, want);
  EXPECT_EQ(p.stats.bytes_discarded, gga.size() + tss1.size());
  EXPECT_EQ(p.stats.resyncs, 1u);
}

TEST(StreamParser, Tss1Fields) {
  // Status flags and signs as the manual describes them; anything else in a
  // fixed position breaks the line.
  EXPECT_EQ(parseChunked(toBytes(":0A1B2C -1234h 0000 -9999\r\n"), 1).messages.size(), 1u);
  for (const char* text : {":00FFFF  0000X 0014 -0048\r\n", ":00FFFF +0000F 0014 -0048\r\n",
                           ":00FGFF  0000F 0014 -0048\r\n", ":00FFFF  0000F 0014 -0048\n\n",
                           ":00FFFF  0000F 0014  -048\r\n", ":00FFFF_ 0000F 0014 -0048\r\n"}) {
    SCOPED_TRACE(text);
    EXPECT_TRUE(parseChunked(toBytes(text), 1).messages.empty());
  }
}

// ---------------------------------------------------------------------------
// Housekeeping.

TEST(StreamParser, ResetDiscardsPendingBytes) {
  samples::Rng rng(12);
  const Bytes packet = samples::encodePacket(samples::imuSelections()[0], rng);
  StreamParser parser;
  std::span<const std::uint8_t> half(packet.data(), packet.size() / 2);
  EXPECT_FALSE(parser.next(half).has_value());
  EXPECT_EQ(parser.pendingBytes(), packet.size() / 2);
  parser.reset();
  EXPECT_EQ(parser.pendingBytes(), 0u);
  EXPECT_EQ(parser.stats().bytes_discarded, packet.size() / 2);
  EXPECT_EQ(parser.stats().resyncs, 1u);
  // The rest of the old packet is garbage now, the next packet is found.
  Bytes more(packet.begin() + static_cast<std::ptrdiff_t>(packet.size() / 2), packet.end());
  more = concat({more, packet, kPadding});
  std::vector<Bytes> found;
  parser.feed(more, [&](const Message& m) { found.emplace_back(m.bytes.begin(), m.bytes.end()); });
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0], packet);
  EXPECT_EQ(parser.stats().resyncs, 3u);  // the reset, the old half, the padding
}

TEST(StreamParser, FeedingAllocatesNothing) {
  samples::MixedStream s = samples::mixedStream(13, 2000, Garbage::kAnyByte, 5, 5);
  StreamParser parser;
  std::uint64_t seen = 0;
  const long before = vn::test::allocations();
  for (std::size_t size : {std::size_t{1}, std::size_t{3}, std::size_t{4096}}) {
    for (std::size_t offset = 0; offset < s.bytes.size(); offset += size) {
      std::span<const std::uint8_t> rest(s.bytes.data() + offset, std::min(size, s.bytes.size() - offset));
      while (std::optional<Message> m = parser.next(rest)) seen += m->bytes.size();
    }
  }
  EXPECT_EQ(vn::test::allocations() - before, 0);
  EXPECT_EQ(seen, 3 * totalBytes(s.messages));
}

// ---------------------------------------------------------------------------
// The framing rule: after an intact packet comes a start byte.

// A random intact packet of `selection` whose last byte (the CRC's low byte)
// satisfies `pred`: found by drawing payloads until one does.
Bytes packetEndingIn(const std::function<bool(std::uint8_t)>& pred, std::uint64_t seed, int selection = 0) {
  samples::Rng rng(seed);
  for (int i = 0; i < 100000; ++i) {
    Bytes p = samples::encodePacket(samples::imuSelections()[static_cast<std::size_t>(selection)], rng);
    if (pred(p.back())) return p;
  }
  ADD_FAILURE() << "no packet found";
  return {};
}

// A packet that lost one payload byte runs one byte into the next packet and
// ends on its sync byte.  Where the CRC-16 over those bytes matches by chance
// (one in 65536), the packet looks intact: here, an intact packet of the same
// length ending in 0xFA stands for it, followed by what the next packet left
// after its swallowed sync byte.
TEST(StreamParser, APacketThatSwallowedTheNextSyncByteIsRejectedAndTheNextPacketFound) {
  const Bytes swallowed = packetEndingIn([](std::uint8_t b) { return b == binary::kSyncByte; }, 41);
  samples::Rng rng(42);
  const Bytes next = samples::encodePacket(samples::imuSelections()[1], rng);
  const Bytes third = samples::asciiLine("VNRRG,02,3", true);
  ASSERT_FALSE(swallowed.empty());
  // The stream: the suspect packet, the next packet without its sync byte
  // (which the suspect's last byte is), a line.
  const Bytes stream = concat({swallowed, Bytes(next.begin() + 1, next.end()), third, kPadding});
  for (std::size_t size : kChunkSizes) {
    SCOPED_TRACE("chunk size " + std::to_string(size));
    // A chunk that ends with the packet brings no follower: see the next test.
    if (swallowed.size() % size == 0) continue;
    Parsed p = parseChunked(stream, size);
    ASSERT_EQ(p.messages.size(), 2u);
    EXPECT_EQ(p.messages[0].bytes, next) << "the next packet parses from the suspect's last byte";
    EXPECT_EQ(p.messages[1].bytes, third);
    EXPECT_EQ(p.stats.binary_unframed, 1u);
    EXPECT_EQ(p.stats.bytes_discarded, swallowed.size() - 1 + kPadding.size());
  }
}

TEST(StreamParser, ThePacketIsReportedAtOnceWhenItsFollowerHasNotArrived) {
  // The rule never waits: the bytes received so far end with the packet.
  const Bytes swallowed = packetEndingIn([](std::uint8_t b) { return b == binary::kSyncByte; }, 41);
  StreamParser parser;
  std::span<const std::uint8_t> chunk(swallowed);
  std::optional<Message> m = parser.next(chunk);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(Bytes(m->bytes.begin(), m->bytes.end()), swallowed);
  EXPECT_EQ(parser.stats().binary_unframed, 0u);
}

TEST(StreamParser, AnIntactPacketWhoseFollowerWasCorruptedIsKept) {
  // Its last byte is its own CRC, not a start byte: the follower lost its sync
  // byte (dropped, or flipped), and only the follower is lost.
  const Bytes intact = packetEndingIn([](std::uint8_t b) { return !samples::isStartByte(b); }, 43);
  samples::Rng rng(44);
  Bytes flipped = samples::encodePacket(samples::imuSelections()[1], rng);
  flipped[0] = static_cast<std::uint8_t>(flipped[0] ^ 0x10);
  Bytes dropped = samples::encodePacket(samples::imuSelections()[1], rng);
  dropped.erase(dropped.begin());
  const Bytes last = samples::encodePacket(samples::imuSelections()[0], rng);
  for (const Bytes* follower : {&flipped, &dropped}) {
    const Bytes stream = concat({intact, *follower, last, kPadding});
    for (std::size_t size : kChunkSizes) {
      SCOPED_TRACE("chunk size " + std::to_string(size));
      Parsed p = parseChunked(stream, size);
      ASSERT_EQ(p.messages.size(), 2u);
      EXPECT_EQ(p.messages[0].bytes, intact);
      EXPECT_EQ(p.messages[1].bytes, last);
      EXPECT_EQ(p.stats.binary_unframed, 0u);
    }
  }
}

TEST(StreamParser, PacketsBackToBackAreKeptWhateverTheirLastByte) {
  // Ending in 0xFA or '$' is harmless when a start byte follows, as it does
  // from the device: back to back, or idle then the next message.
  for (std::uint8_t end : {binary::kSyncByte, static_cast<std::uint8_t>('$')}) {
    const Bytes a = packetEndingIn([end](std::uint8_t b) { return b == end; }, 45);
    samples::Rng rng(46);
    const Bytes b = samples::encodePacket(samples::imuSelections()[1], rng);
    const Bytes line = samples::asciiLine("VNYPR,+010.071,+000.278,-002.026", false);
    const Bytes stream = concat({a, b, a, line, a});  // the last one ends the capture
    for (std::size_t size : kChunkSizes) {
      SCOPED_TRACE("chunk size " + std::to_string(size));
      Parsed p = parseChunked(stream, size);
      ASSERT_EQ(p.messages.size(), 5u);
      EXPECT_EQ(p.messages[0].bytes, a);
      EXPECT_EQ(p.messages[1].bytes, b);
      EXPECT_EQ(p.messages[2].bytes, a);
      EXPECT_EQ(p.messages[3].bytes, line);
      EXPECT_EQ(p.messages[4].bytes, a);
      EXPECT_EQ(p.stats.binary_unframed, 0u);
      EXPECT_EQ(p.stats.bytes_discarded, 0u);
    }
  }
}

TEST(StreamParser, KindNames) {
  EXPECT_EQ(messageKindName(MessageKind::kBinary), "binary");
  EXPECT_EQ(messageKindName(MessageKind::kAsciiVn), "ascii");
  EXPECT_EQ(messageKindName(MessageKind::kNmea), "nmea");
  EXPECT_EQ(messageKindName(MessageKind::kTss1), "tss1");
}

}  // namespace
}  // namespace vn::protocol
