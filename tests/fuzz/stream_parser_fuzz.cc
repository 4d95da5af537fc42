// Fuzzes StreamParser.  Input: byte 0 picks the options, byte 1 the chunking,
// the rest is the serial stream.  The stream is parsed twice - in chunks and
// in one piece - and every invariant the parser promises is checked:
//   - after every call, received == in messages + discarded + pending, and
//     pending < kMaxPacketSize;
//   - each message is the stream's bytes at the position the counters say,
//     so nothing is reported that is not there, out of order or overlapping;
//   - each message is well formed for its kind (binary CRC residue 0 and the
//     length scanPacket gives; ASCII '$'..."\r\n" within max_ascii_length;
//     TSS1 27 bytes ':'..."\r\n");
//   - chunked and whole parsing report the same messages and counters,
//     unless the whole parse used the framing rule (a CRC-valid packet
//     ending in a start byte with a non-start byte after it, rejected only
//     when that byte is already received: chunks can then differ).
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "../support/stream_samples.h"
#include "fuzz_runner.h"
#include "vn/protocol/binary_layout.h"
#include "vn/protocol/checksum.h"
#include "vn/protocol/stream_parser.h"

namespace {

using vn::protocol::Integrity;
using vn::protocol::Message;
using vn::protocol::MessageKind;
using vn::protocol::StreamParser;
using vn::protocol::StreamParserOptions;
using vn::protocol::StreamStats;
namespace binary = vn::protocol::binary;

void require(bool condition) {
  if (!condition) std::abort();
}

StreamParserOptions optionsFrom(std::uint8_t b) {
  StreamParserOptions options;
  options.accept_bypassed_checksum = !(b & 1);
  options.accept_unchecked_ascii = b & 2;
  options.detect_nmea = !(b & 4);
  options.detect_tss1 = !(b & 8);
  // 0 keeps the default 256; otherwise short limits, to reach the edge often.
  if (b >> 4) options.max_ascii_length = 8 + static_cast<std::size_t>(b >> 4) * 9;
  return options;
}

struct Seen {
  MessageKind kind;
  Integrity integrity;
  std::uint64_t offset;
  std::size_t length;
  bool operator==(const Seen&) const = default;
};

void checkWellFormed(const Message& m, const StreamParserOptions& options) {
  const std::span<const std::uint8_t> b = m.bytes;
  switch (m.kind) {
    case MessageKind::kBinary: {
      require(m.integrity == Integrity::kCrc16);
      require(b.size() >= 5 && b[0] == binary::kSyncByte);
      const binary::PacketScan scan = binary::scanPacket(b);
      require(scan.state == binary::Scan::kComplete && scan.length == b.size());
      require(vn::protocol::crc16(b.subspan(1)) == 0);
      break;
    }
    case MessageKind::kAsciiVn:
    case MessageKind::kNmea:
      require(b.size() >= 5 && b.size() <= options.max_ascii_length);
      require(b[0] == '$' && b[b.size() - 2] == '\r' && b[b.size() - 1] == '\n');
      require((m.kind == MessageKind::kAsciiVn) == (b[1] == 'V' && b[2] == 'N'));
      require(m.kind == MessageKind::kAsciiVn || options.detect_nmea);
      if (m.integrity == Integrity::kNone) require(options.accept_unchecked_ascii && m.kind == MessageKind::kAsciiVn);
      if (m.integrity == Integrity::kBypassed) require(options.accept_bypassed_checksum);
      break;
    case MessageKind::kTss1:
      require(options.detect_tss1 && m.integrity == Integrity::kNone);
      require(b.size() == 27 && b[0] == ':' && b[25] == '\r' && b[26] == '\n');
      break;
  }
}

// Parses `stream` in chunks from `chunk_seed` (0: one piece), checking the
// invariants after every call; returns what was found.
std::vector<Seen> run(std::span<const std::uint8_t> stream, const StreamParserOptions& options,
                      std::uint8_t chunk_seed, StreamStats& stats, std::size_t& pending) {
  auto created = StreamParser::create(options);
  require(created.ok());
  StreamParser parser = std::move(created).value();
  std::vector<Seen> seen;
  static constexpr std::size_t kLimits[] = {1, 2, 3, 16, 64, 512, 4096, 65536};
  const std::size_t limit = chunk_seed == 0 ? stream.size() + 1 : kLimits[chunk_seed & 7];
  std::uint32_t x = 0x9E3779B9u ^ chunk_seed;
  std::size_t offset = 0;
  while (offset < stream.size()) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    const std::size_t n = std::min<std::size_t>(1 + x % limit, stream.size() - offset);
    std::span<const std::uint8_t> rest = stream.subspan(offset, n);
    while (std::optional<Message> m = parser.next(rest)) {
      const StreamStats& s = parser.stats();
      require(s.bytes_received == s.bytes_in_messages + s.bytes_discarded + parser.pendingBytes());
      // Everything before the message is judged, so it starts here:
      const std::uint64_t start = s.bytes_in_messages - m->bytes.size() + s.bytes_discarded;
      require(start + m->bytes.size() <= offset + n);
      require(std::memcmp(stream.data() + start, m->bytes.data(), m->bytes.size()) == 0);
      checkWellFormed(*m, options);
      seen.push_back({m->kind, m->integrity, start, m->bytes.size()});
    }
    require(rest.empty());
    offset += n;
    const StreamStats& s = parser.stats();
    require(s.bytes_received == offset);
    require(s.bytes_received == s.bytes_in_messages + s.bytes_discarded + parser.pendingBytes());
    require(parser.pendingBytes() < binary::kMaxPacketSize);
  }
  std::uint64_t per_kind = 0;
  for (std::uint64_t n : parser.stats().messages) per_kind += n;
  require(per_kind == seen.size());
  pending = parser.pendingBytes();
  stats = parser.stats();
  parser.reset();
  require(parser.pendingBytes() == 0);
  require(parser.stats().bytes_received == parser.stats().bytes_in_messages + parser.stats().bytes_discarded);
  return seen;
}

bool sameStats(const StreamStats& a, const StreamStats& b) {
  return a.bytes_received == b.bytes_received && a.bytes_in_messages == b.bytes_in_messages &&
         a.bytes_discarded == b.bytes_discarded && a.binary_crc_failures == b.binary_crc_failures &&
         a.ascii_checksum_failures == b.ascii_checksum_failures && a.resyncs == b.resyncs &&
         a.messages == b.messages;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const StreamParserOptions options = optionsFrom(data[0]);
  const std::span<const std::uint8_t> stream(data + 2, size - 2);
  StreamStats chunked_stats, whole_stats;
  std::size_t chunked_pending = 0, whole_pending = 0;
  const std::vector<Seen> chunked = run(stream, options, data[1] == 0 ? 1 : data[1], chunked_stats, chunked_pending);
  const std::vector<Seen> whole = run(stream, options, 0, whole_stats, whole_pending);
  if (whole_stats.binary_unframed == 0) {
    // Every packet the whole parse accepted is accepted in chunks too (a
    // missing follower only ever accepts), so nothing can differ.
    require(chunked == whole);
    require(sameStats(chunked_stats, whole_stats));
    require(chunked_stats.binary_unframed == 0);
    require(chunked_pending == whole_pending);
  }
  return 0;
}

// Mixed streams of every kind, some cut short and corrupted, under several
// option and chunking bytes; plus the edges: nothing, lone start bytes, the
// largest packet, a header announcing it with nothing behind.
std::vector<std::vector<std::uint8_t>> vnFuzzSeeds() {
  namespace samples = vn::protocol::samples;
  std::vector<std::vector<std::uint8_t>> seeds;
  auto add = [&](std::uint8_t opts, std::uint8_t chunks, const samples::Bytes& stream) {
    std::vector<std::uint8_t> seed = {opts, chunks};
    seed.insert(seed.end(), stream.begin(), stream.end());
    seeds.push_back(std::move(seed));
  };
  for (std::uint64_t i = 0; i < 24; ++i) {
    samples::MixedStream s = samples::mixedStream(
        100 + i, 10 + static_cast<int>(i % 5) * 10,
        i % 3 == 0 ? samples::Garbage::kNoStartBytes : samples::Garbage::kAnyByte, 10, 10);
    s.bytes.resize(s.bytes.size() - binary::kMaxPacketSize + 64);  // the long zero tail adds nothing here
    add(static_cast<std::uint8_t>(i % 16), static_cast<std::uint8_t>(1 + i), s.bytes);
  }
  add(0, 1, {});
  add(0, 1, {0xFA});
  add(0, 1, {'$'});
  add(0, 1, {':'});
  add(0, 2, samples::toBytes("$VNRRG,1*XX\r\n$VNYPR,+010.071,+000.278,-002.026\r\n:00FFFF  0000F 0014 -0048\r\n"));
  add(2, 3, samples::toBytes("$VNYPR,+010.071,+000.278,-002.026\r\n$GPHDT,307.84,T*0D\r\n$VNRRG,02,3*9472\r\n"));
  samples::Rng rng(7);
  binary::OutputSelection all;
  for (int g = 0; g < binary::kGroupCount; ++g)
    for (int bit = 0; bit < 16; ++bit)
      if (binary::fieldInfo(static_cast<binary::Group>(g), bit)) all.set(static_cast<binary::Group>(g), bit);
  samples::Bytes big = samples::encodePacket(all, rng, 40, 20);
  add(0, 6, big);
  big.resize(big.size() / 2);
  add(0, 7, big);
  return seeds;
}
