// Splits the serial byte stream of a VN-200 into the messages it carries:
// binary output packets (manual chapter 4), VectorNav ASCII messages
// (`$VN...*hh\r\n` / `*hhhh\r\n`, manual 3.5 and 3.8), NMEA sentences
// (manual 7.3) and TSS1 lines (manual 7.3.11), with garbage in between.
//
// Usage (pull API): hand each chunk read from the port to next() until it
// returns nothing; the chunk is consumed from the front.
//
//   StreamParser parser;
//   std::span<const std::uint8_t> rest(chunk, n);
//   while (std::optional<Message> m = parser.next(rest)) handle(*m);
//
// m->bytes points into the chunk or into the parser's own buffer and stays
// valid until the next call to next() or reset().  After next() returns
// nothing the whole chunk has been taken (`rest` is empty): the bytes of a
// message cut by the chunk's end are kept inside the parser.
//
// Every decision depends only on the bytes, never on where the chunks were
// cut: at each stream position the parser waits until the bytes from there
// on either form an intact message (reported, and the search resumes after
// it) or cannot (that one byte is discarded and the search resumes at the
// next byte).  So a false start - a stray 0xFA, '$' or ':' - never hides an
// intact message behind it, and a message inside an intact message is not
// reported on its own.
//
// One rule looks past a message: a CRC-valid binary packet whose last byte is
// a start byte (0xFA, '$', ':' with TSS1 on) while the byte after it, where
// that byte has already been received, is not a start byte, is rejected
// (StreamStats::binary_unframed).  The device sends its messages back to back
// (or idles between them), so after an intact packet comes a start byte.  A
// packet that lost a byte inside its payload runs one byte into the next
// message and ends on that message's start byte; the CRC-16 over the
// shifted bytes still matches once in 65536 such packets, and this rule
// catches it (the next message then parses from that byte).  An intact packet
// whose follower was corrupted ends on its own CRC, a start byte only two
// times in 256, so it is kept in all other cases: one corrupted byte costs at
// most the message it hit.  The rule never waits: when the follower has not
// arrived yet the packet is reported at once (the driver's plausibility check
// is the next defence).  So this one decision can depend on where a chunk
// ended; every other decision depends only on the bytes.
//
// No allocation after construction: one buffer of 2 * binary::kMaxPacketSize
// bytes.  Decoding never reads outside the bytes it was given.  Cost: each
// byte is looked at once, except after a false start, whose bytes are looked
// at again from the byte after it - at most binary::kMaxPacketSize bytes per
// false start (a stray 0xFA whose "header" announces a long packet).
//
// A moved-from parser may only be destroyed or assigned to.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>

#include "vn/protocol/binary_layout.h"
#include "vn/protocol/status.h"

namespace vn::protocol {

enum class MessageKind : std::uint8_t {
  kBinary = 0,   // sync byte 0xFA, header, payload, CRC16
  kAsciiVn = 1,  // `$VN...` (register replies, async outputs, $VNERR)
  kNmea = 2,     // any other `$` sentence: $GPRMC, $GPGGA, $PASHR, ...
  kTss1 = 3,     // `:` fixed-width heave/attitude line, no checksum
};
inline constexpr int kMessageKindCount = 4;
std::string_view messageKindName(MessageKind kind);  // "binary", "ascii", "nmea", "tss1"

// What vouches for a message's bytes.
enum class Integrity : std::uint8_t {
  kCrc16 = 0,      // binary packet, or ASCII with a 4-hex-digit CRC trailer
  kChecksum8 = 1,  // ASCII with a 2-hex-digit XOR checksum trailer
  kBypassed = 2,   // `$VN...*XX` or `*XXXX` (manual 3.8.1): nothing checked
  kNone = 3,       // TSS1, or a `$VN` line without any `*` trailer: nothing checked
};

struct Message {
  MessageKind kind = MessageKind::kBinary;
  Integrity integrity = Integrity::kCrc16;
  // The whole message: from the sync byte through the CRC, or from '$' / ':'
  // through "\r\n".  Valid until the next call to next() or reset().
  std::span<const std::uint8_t> bytes;
  // kBinary: the header the parser sized the packet with and verified its
  // CRC over, so binary::decodeVerifiedPacket can decode `bytes` without a
  // second header scan and CRC.  Other kinds: header_size 0.
  binary::HeaderInfo header{};
};

struct StreamParserOptions {
  // Longest ASCII line accepted, counted from '$' through "\r\n".  The VN-200
  // has a 256-character serial input buffer (manual 3.7, error 0x02), and no
  // message it prints is longer.  A '$' with no complete line within this many
  // bytes is a false start.  Must lie in [8, binary::kMaxPacketSize].
  std::size_t max_ascii_length = 256;

  // Accept `$VN` lines whose checksum digits are all 'X' (`*XX`, `*XXXX`,
  // manual 3.8.1); they are reported with Integrity::kBypassed.  Never applies
  // to NMEA sentences.
  bool accept_bypassed_checksum = true;

  // Accept `$VN` lines that end in "\r\n" with no `*` trailer at all, as sent
  // when the serial checksum is turned off (manual 3.8).  Off by default: such
  // a line carries no integrity check.  Never applies to NMEA sentences.
  bool accept_unchecked_ascii = false;

  // Look for NMEA sentences and TSS1 lines.  With either off, such bytes are
  // discarded like garbage.  TSS1 has no checksum, so a host that never enables
  // it on the device may turn it off to rule out false TSS1 matches.
  bool detect_nmea = true;
  bool detect_tss1 = true;

  // OK, or which option is out of range and what would be accepted.
  Status check() const;
};

// Counters since construction.  Every byte taken from a chunk is, at any time,
// in exactly one of: a reported message, the discarded bytes, or pending:
//   bytes_received == bytes_in_messages + bytes_discarded + StreamParser::pendingBytes()
struct StreamStats {
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_in_messages = 0;
  std::uint64_t bytes_discarded = 0;  // belonged to no intact message
  // Complete candidates whose integrity check failed.  Every stream position
  // is judged once, so a corrupted packet counts once.
  std::uint64_t binary_crc_failures = 0;
  std::uint64_t ascii_checksum_failures = 0;  // 8-bit checksum or CRC16 of a '$' line
  // CRC-valid binary packets rejected because they swallowed the next
  // message's start byte (see the framing rule above).
  std::uint64_t binary_unframed = 0;
  // Runs of discarded bytes: how often the parser had to search for the start
  // of the next message (garbage at the very start counts as one).
  std::uint64_t resyncs = 0;
  std::array<std::uint64_t, kMessageKindCount> messages{};  // indexed by MessageKind

  std::uint64_t messageCount(MessageKind kind) const { return messages[static_cast<int>(kind)]; }
  std::uint64_t totalMessages() const;
};

class StreamParser {
 public:
  // Default options (always valid).
  StreamParser();
  // Checks the options first; the error names the option that is out of range.
  static Result<StreamParser> create(const StreamParserOptions& options);

  StreamParser(StreamParser&&) noexcept = default;
  StreamParser& operator=(StreamParser&&) noexcept = default;
  StreamParser(const StreamParser&) = delete;
  StreamParser& operator=(const StreamParser&) = delete;
  ~StreamParser() = default;

  // Takes bytes from the front of `input` until a message is complete, and
  // returns it; `input` then holds the bytes after it.  Returns nothing once
  // `input` is used up (it is then empty).  The message bytes stay valid until
  // the next call to next() or reset().
  std::optional<Message> next(std::span<const std::uint8_t>& input);

  // Convenience: every message in `chunk`, in order, to `on_message(const Message&)`.
  template <typename OnMessage>
  void feed(std::span<const std::uint8_t> chunk, OnMessage&& on_message) {
    while (std::optional<Message> m = next(chunk)) on_message(*m);
  }

  // Bytes taken but not yet judged: the start of a message cut by the end of
  // the last chunk.  Never more than binary::kMaxPacketSize - 1.
  std::size_t pendingBytes() const { return tail_ - head_; }

  // Drops the pending bytes (counted as discarded), e.g. after reopening the
  // port; the counters are kept.
  void reset();

  const StreamStats& stats() const { return stats_; }
  const StreamParserOptions& options() const { return options_; }

 private:
  explicit StreamParser(const StreamParserOptions& options);

  enum class Verdict : std::uint8_t { kMessage, kNeedMore, kReject };
  enum class Reject : std::uint8_t { kStructure, kBinaryCrc, kAsciiChecksum };
  struct Judgement {
    Verdict verdict = Verdict::kReject;
    Reject reason = Reject::kStructure;
    MessageKind kind = MessageKind::kBinary;
    Integrity integrity = Integrity::kNone;
    std::size_t length = 0;  // kMessage: message length; kNeedMore: bytes worth waiting for
    binary::HeaderInfo header{};  // kMessage, kBinary: the verified packet's header
  };

  // The judgement of the bytes starting at `bytes[0]` (a start byte); kNeedMore
  // only when a longer prefix could change it.
  Judgement judge(std::span<const std::uint8_t> bytes) const;
  Judgement judgeBinary(std::span<const std::uint8_t> bytes) const;
  Judgement judgeAscii(std::span<const std::uint8_t> bytes) const;
  Judgement judgeTss1(std::span<const std::uint8_t> bytes) const;

  // Scans `bytes` from `pos`.  Returns true with `found` set when a message
  // starts at `pos` after discarding bytes; false when the scan stopped at
  // `pos` == end or at a kNeedMore candidate (`wait` then says how many bytes
  // are worth waiting for from `pos`).
  // `beyond`: the byte right after `bytes` when it has been received, else null.
  bool scan(std::span<const std::uint8_t> bytes, std::size_t& pos, Judgement& found, std::size_t& wait,
            const std::uint8_t* beyond);
  bool isStart(std::uint8_t b) const;
  void discard(std::size_t count);
  Message take(const Judgement& j, const std::uint8_t* start);

  StreamParserOptions options_;
  std::unique_ptr<std::uint8_t[]> buffer_;
  std::size_t head_ = 0;  // first pending byte in buffer_
  std::size_t tail_ = 0;  // one past the last
  bool discarding_ = false;  // the last byte judged was discarded
  StreamStats stats_;
};

}  // namespace vn::protocol
