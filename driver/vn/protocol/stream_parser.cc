#include "vn/protocol/stream_parser.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "vn/protocol/binary_layout.h"
#include "vn/protocol/checksum.h"

namespace vn::protocol {
namespace {

constexpr std::uint8_t kDollar = '$';
constexpr std::uint8_t kColon = ':';
constexpr std::size_t kMinAsciiLength = 8;  // "$VN*hh\r\n"
// Two packets' worth, so pending bytes are moved to the front at most once per
// kMaxPacketSize bytes taken.
constexpr std::size_t kBufferSize = 2 * binary::kMaxPacketSize;

int hexValue(std::uint8_t c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool isAddressChar(std::uint8_t c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); }

// Inside a line: printable ASCII except the two characters that delimit it.
bool isBodyChar(std::uint8_t c) { return c >= 0x20 && c <= 0x7E && c != '$' && c != '*'; }

// TSS1 (manual 7.3.11): ':' AA BBBB ' ' sHHHH Q sRRRR ' ' sPPPP CR LF, 27 bytes.
// The manual's sample ":00FFFF 0000F 0014 -0048" lost the heave sign's space
// (docs/manual-errata.md).  H hex digit, S sign (' ' or '-'), D decimal digit,
// Q status letter; anything else is literal.
constexpr std::string_view kTss1Pattern = ":HHHHHH SDDDDQSDDDD SDDDD\r\n";

bool matchesTss1(char pattern, std::uint8_t c) {
  switch (pattern) {
    case 'H': return hexValue(c) >= 0;
    case 'S': return c == ' ' || c == '-';
    case 'D': return c >= '0' && c <= '9';
    // The manual names 'h' (heading aided, unstable) and 'F' (full aided,
    // stable); TSS1 defines U/G/H/F for the aiding modes, lower case unsettled.
    case 'Q': return std::string_view("UuGgHhFf").find(static_cast<char>(c)) != std::string_view::npos;
    default: return c == static_cast<std::uint8_t>(pattern);
  }
}

}  // namespace

std::string_view messageKindName(MessageKind kind) {
  switch (kind) {
    case MessageKind::kBinary: return "binary";
    case MessageKind::kAsciiVn: return "ascii";
    case MessageKind::kNmea: return "nmea";
    case MessageKind::kTss1: return "tss1";
  }
  return "unknown";
}

Status StreamParserOptions::check() const {
  if (max_ascii_length < kMinAsciiLength || max_ascii_length > binary::kMaxPacketSize) {
    return Status::Error("StreamParserOptions::max_ascii_length is " + std::to_string(max_ascii_length) +
                         "; it must lie in [" + std::to_string(kMinAsciiLength) + ", " +
                         std::to_string(binary::kMaxPacketSize) + "] (the shortest line \"$VN*hh\\r\\n\" " +
                         "has 8 bytes, the parser buffers at most kMaxPacketSize)");
  }
  return Status::Ok();
}

std::uint64_t StreamStats::totalMessages() const {
  std::uint64_t total = 0;
  for (std::uint64_t n : messages) total += n;
  return total;
}

StreamParser::StreamParser() : StreamParser(StreamParserOptions{}) {}

StreamParser::StreamParser(const StreamParserOptions& options)
    : options_(options), buffer_(std::make_unique_for_overwrite<std::uint8_t[]>(kBufferSize)) {}

Result<StreamParser> StreamParser::create(const StreamParserOptions& options) {
  if (Status status = options.check(); !status.ok()) return status;
  return StreamParser(options);
}

StreamParser::Judgement StreamParser::judge(std::span<const std::uint8_t> bytes) const {
  switch (bytes[0]) {
    case binary::kSyncByte: return judgeBinary(bytes);
    case kDollar: return judgeAscii(bytes);
    default: return judgeTss1(bytes);
  }
}

StreamParser::Judgement StreamParser::judgeBinary(std::span<const std::uint8_t> bytes) const {
  Judgement j;
  const binary::PacketScan scan = binary::scanPacket(bytes);
  switch (scan.state) {
    case binary::Scan::kInvalid:
      return j;
    case binary::Scan::kNeedMore: {
      j.verdict = Verdict::kNeedMore;
      std::size_t wait = bytes.size() + 1;
      if (scan.length > wait) wait = scan.length;
      // Header known but a variable field's count not yet: the packet is at
      // least its fixed part, so do not wait byte by byte for it.
      if (scan.length == 0 && scan.header.header_size != 0)
        wait = std::max(wait, scan.header.header_size + scan.header.selection.payloadSize(0) + 2);
      // Never wait for more than a packet can be: the buffer holds exactly that.
      j.length = std::min(wait, binary::kMaxPacketSize);
      return j;
    }
    case binary::Scan::kComplete:
      break;
  }
  // The CRC over everything after the sync byte, itself included, leaves 0 (manual 4.3.7).
  if (crc16(bytes.subspan(1, scan.length - 1)) != 0) {
    j.reason = Reject::kBinaryCrc;
    return j;
  }
  j.verdict = Verdict::kMessage;
  j.kind = MessageKind::kBinary;
  j.integrity = Integrity::kCrc16;
  j.length = scan.length;
  j.header = scan.header;
  return j;
}

StreamParser::Judgement StreamParser::judgeAscii(std::span<const std::uint8_t> bytes) const {
  Judgement j;  // reject unless said otherwise
  const std::size_t max_length = options_.max_ascii_length;
  const std::size_t n = std::min(bytes.size(), max_length);
  // Past the bytes there are: wait if the line may still end in time, else it is too long.
  auto cut = [&](std::size_t i) {
    if (i >= max_length) return j;
    Judgement more;
    more.verdict = Verdict::kNeedMore;
    more.length = max_length;
    return more;
  };

  // Address: "VNxxx" or an NMEA talker+sentence such as "GPGGA" / "PASHR".
  std::size_t i = 1;
  while (i < n && isAddressChar(bytes[i])) ++i;
  if (i >= n) return cut(i);
  if (i < 3) return j;
  const bool vn = bytes[1] == 'V' && bytes[2] == 'N';
  if (!vn && !options_.detect_nmea) return j;
  if (bytes[i] != ',' && bytes[i] != '*' && bytes[i] != '\r') return j;

  while (i < n && isBodyChar(bytes[i])) ++i;
  if (i >= n) return cut(i);
  const std::size_t star = i;
  const std::span<const std::uint8_t> body = bytes.subspan(1, star - 1);

  if (bytes[star] == '\r') {  // no trailer: only when the checksum is off
    if (!vn || !options_.accept_unchecked_ascii) return j;
    if (star + 1 >= n) return cut(star + 1);
    if (bytes[star + 1] != '\n') return j;
    j.verdict = Verdict::kMessage;
    j.kind = MessageKind::kAsciiVn;
    j.integrity = Integrity::kNone;
    j.length = star + 2;
    return j;
  }
  if (bytes[star] != '*') return j;

  // Two or four digits, all hex or all 'X', then CR LF.
  unsigned value = 0;
  std::size_t digits = 0;
  std::size_t x_count = 0;
  for (i = star + 1; i < star + 5; ++i) {
    if (i >= n) return cut(i);
    if (bytes[i] == '\r' && digits == 2) break;
    const int v = hexValue(bytes[i]);
    if (bytes[i] == 'X') {
      ++x_count;
    } else if (v < 0) {
      return j;
    } else {
      value = (value << 4) | static_cast<unsigned>(v);
    }
    ++digits;
  }
  if (x_count != 0 && x_count != digits) return j;
  if (i >= n) return cut(i);
  if (bytes[i] != '\r') return j;
  if (i + 1 >= n) return cut(i + 1);
  if (bytes[i + 1] != '\n') return j;

  j.kind = vn ? MessageKind::kAsciiVn : MessageKind::kNmea;
  if (x_count != 0) {
    if (!vn || !options_.accept_bypassed_checksum) return j;
    j.integrity = Integrity::kBypassed;
  } else if (digits == 2) {
    if (checksum8(body) != value) {
      j.reason = Reject::kAsciiChecksum;
      return j;
    }
    j.integrity = Integrity::kChecksum8;
  } else {
    if (crc16(body) != value) {
      j.reason = Reject::kAsciiChecksum;
      return j;
    }
    j.integrity = Integrity::kCrc16;
  }
  j.verdict = Verdict::kMessage;
  j.length = i + 2;
  return j;
}

StreamParser::Judgement StreamParser::judgeTss1(std::span<const std::uint8_t> bytes) const {
  Judgement j;
  const std::size_t n = std::min(bytes.size(), kTss1Pattern.size());
  for (std::size_t i = 1; i < n; ++i)
    if (!matchesTss1(kTss1Pattern[i], bytes[i])) return j;
  if (n < kTss1Pattern.size()) {
    j.verdict = Verdict::kNeedMore;
    j.length = kTss1Pattern.size();
    return j;
  }
  j.verdict = Verdict::kMessage;
  j.kind = MessageKind::kTss1;
  j.integrity = Integrity::kNone;
  j.length = kTss1Pattern.size();
  return j;
}

void StreamParser::discard(std::size_t count) {
  if (count == 0) return;
  stats_.bytes_discarded += count;
  if (!discarding_) ++stats_.resyncs;
  discarding_ = true;
}

Message StreamParser::take(const Judgement& j, const std::uint8_t* start) {
  stats_.bytes_in_messages += j.length;
  ++stats_.messages[static_cast<int>(j.kind)];
  discarding_ = false;
  return Message{j.kind, j.integrity, std::span<const std::uint8_t>(start, j.length),
                 j.kind == MessageKind::kBinary ? j.header : binary::HeaderInfo{}};
}

bool StreamParser::isStart(std::uint8_t b) const {
  return b == binary::kSyncByte || b == kDollar || (b == kColon && options_.detect_tss1);
}

bool StreamParser::scan(std::span<const std::uint8_t> bytes, std::size_t& pos, Judgement& found,
                        std::size_t& wait, const std::uint8_t* beyond) {
  const std::size_t begin = pos;
  const std::size_t end = bytes.size();
  const std::uint8_t* data = bytes.data();
  const bool tss1 = options_.detect_tss1;
  while (pos < end) {
    const std::uint8_t b = data[pos];
    if (b != binary::kSyncByte && b != kDollar && !(b == kColon && tss1)) {
      ++pos;
      continue;
    }
    const Judgement j = judge(bytes.subspan(pos));
    if (j.verdict == Verdict::kReject) {
      if (j.reason == Reject::kBinaryCrc) ++stats_.binary_crc_failures;
      if (j.reason == Reject::kAsciiChecksum) ++stats_.ascii_checksum_failures;
      ++pos;  // the false start was this one byte; look again right after it
      continue;
    }
    if (j.verdict == Verdict::kMessage && j.kind == MessageKind::kBinary && isStart(data[pos + j.length - 1])) {
      const std::size_t after = pos + j.length;
      const std::uint8_t* follower = after < end ? data + after : beyond;
      if (follower != nullptr && !isStart(*follower)) {
        ++stats_.binary_unframed;
        ++pos;
        continue;
      }
    }
    discard(pos - begin);
    if (j.verdict == Verdict::kMessage) {
      found = j;
      return true;
    }
    wait = j.length;
    return false;
  }
  discard(pos - begin);
  return false;
}

std::optional<Message> StreamParser::next(std::span<const std::uint8_t>& input) {
  // First the bytes kept from earlier chunks, topped up from `input` only as
  // far as the candidate at their front can use.
  while (head_ < tail_) {
    std::size_t pos = head_;
    Judgement j;
    std::size_t wait = 0;
    if (scan(std::span<const std::uint8_t>(buffer_.get(), tail_), pos, j, wait,
             input.empty() ? nullptr : input.data())) {
      head_ = pos + j.length;
      return take(j, buffer_.get() + pos);
    }
    head_ = pos;
    if (head_ == tail_) break;
    if (input.empty()) return std::nullopt;
    // The candidate at head_ waits for `wait` bytes in all (wait > tail_ - head_,
    // and wait <= kMaxPacketSize, so they fit once the front is free).
    const std::size_t count = std::min(wait - (tail_ - head_), input.size());
    if (tail_ + count > kBufferSize) {
      std::memmove(buffer_.get(), buffer_.get() + head_, tail_ - head_);
      tail_ -= head_;
      head_ = 0;
    }
    std::memcpy(buffer_.get() + tail_, input.data(), count);
    tail_ += count;
    stats_.bytes_received += count;
    input = input.subspan(count);
  }
  head_ = tail_ = 0;

  // Then straight from `input`, without copying, until a candidate runs past its end.
  std::size_t pos = 0;
  Judgement j;
  std::size_t wait = 0;
  if (scan(input, pos, j, wait, nullptr)) {
    const Message m = take(j, input.data() + pos);
    stats_.bytes_received += pos + j.length;
    input = input.subspan(pos + j.length);
    return m;
  }
  const std::size_t rest = input.size() - pos;  // < kMaxPacketSize: a candidate that needs more
  if (rest != 0) std::memcpy(buffer_.get(), input.data() + pos, rest);
  tail_ = rest;
  stats_.bytes_received += input.size();
  input = input.subspan(input.size());
  return std::nullopt;
}

void StreamParser::reset() {
  discard(tail_ - head_);
  head_ = tail_ = 0;
  discarding_ = false;
}

}  // namespace vn::protocol
