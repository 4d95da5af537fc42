#include "vn/protocol/ascii_message.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "vn/protocol/checksum.h"

namespace vn::protocol::ascii {
namespace {

constexpr char kHexDigits[] = "0123456789ABCDEF";

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

std::string hex(unsigned value, int digits) {
  std::string out(static_cast<std::size_t>(digits), '0');
  for (int i = digits - 1; i >= 0; --i, value >>= 4) out[static_cast<std::size_t>(i)] = kHexDigits[value & 0xF];
  return out;
}

// How a byte looks in an error message: printable as itself, else as 0xHH.
std::string show(char c) {
  auto u = static_cast<unsigned char>(c);
  if (u >= 0x20 && u < 0x7F) return std::string("'") + c + "'";
  return "byte 0x" + hex(u, 2);
}

ParseResult<Line> fail(ErrorCode code, std::string message) {
  return ParseResult<Line>(code, Status::Error(std::move(message)));
}

bool headerChar(char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); }
// Printable ASCII that does not take part in the framing ($ , * are framing).
bool fieldChar(char c) { return c >= 0x20 && c < 0x7F && c != '$' && c != '*' && c != ','; }

}  // namespace

std::string_view checksumName(Checksum checksum) {
  switch (checksum) {
    case Checksum::kNone: return "none";
    case Checksum::k8Bit: return "8-bit checksum";
    case Checksum::kCrc16: return "16-bit CRC";
    case Checksum::kBypass8: return "checksum bypass XX";
    case Checksum::kBypass16: return "checksum bypass XXXX";
  }
  return "unknown";
}

bool checksumFromRegister30(unsigned serial_checksum, Checksum& checksum) {
  switch (serial_checksum) {
    case 0: checksum = Checksum::kNone; return true;
    case 1: checksum = Checksum::k8Bit; return true;
    case 3: checksum = Checksum::kCrc16; return true;
    default: return false;
  }
}

FieldList::FieldList(std::initializer_list<std::string_view> fields) {
  for (std::string_view f : fields) {
    if (!push_back(f)) break;
  }
}

bool operator==(const FieldList& a, const FieldList& b) {
  return std::ranges::equal(a.view(), b.view());
}

ParseResult<Line> parseLine(std::string_view text, const ParseOptions& options) {
  if (text.empty()) return fail(ErrorCode::kInvalidCommand, "empty line: a message starts with '$'");
  if (text.size() > kMaxLineLength) {
    return fail(ErrorCode::kSerialBufferOverflow, "line of " + std::to_string(text.size()) +
                                                      " characters: the device's input buffer holds " +
                                                      std::to_string(kMaxLineLength));
  }
  // One terminator is allowed; serial terminals send a lone CR or LF.
  if (text.ends_with("\r\n")) {
    text.remove_suffix(2);
  } else if (text.ends_with('\r') || text.ends_with('\n')) {
    text.remove_suffix(1);
  }
  if (text.empty() || text.front() != '$') {
    return fail(ErrorCode::kInvalidCommand,
                "line starts with " + (text.empty() ? std::string("its terminator") : show(text.front())) +
                    ": a message starts with '$'");
  }

  Line line;
  std::string_view rest = text.substr(1);
  const std::size_t star = rest.find('*');
  if (star == std::string_view::npos) {
    if (!options.checksum_optional) {
      return fail(ErrorCode::kInvalidChecksum,
                  "no '*' before the end of the line: expected *<2 hex digits> (8-bit checksum) or *<4 hex "
                  "digits> (CRC16); a line without one is only valid with register 30's SerialChecksum off");
    }
    line.body = rest;
    line.checksum = Checksum::kNone;
  } else {
    line.body = rest.substr(0, star);
    const std::string_view digits = rest.substr(star + 1);
    if (digits == "XX" || digits == "XXXX") {
      if (!options.accept_bypass) {
        return fail(ErrorCode::kInvalidChecksum, "checksum bypass *" + std::string(digits) +
                                                     " is only accepted from a host; expected the " +
                                                     (digits.size() == 2 ? "8-bit checksum *" +
                                                                               hex(checksum8(line.body), 2)
                                                                         : "CRC16 *" + hex(crc16(line.body), 4)));
      }
      line.checksum = digits.size() == 2 ? Checksum::kBypass8 : Checksum::kBypass16;
    } else {
      if (digits.size() != 2 && digits.size() != 4) {
        return fail(ErrorCode::kInvalidChecksum, "checksum field '*" + std::string(digits.substr(0, 16)) +
                                                     "' has " + std::to_string(digits.size()) +
                                                     " characters: expected 2 hex digits (8-bit checksum), 4 "
                                                     "(CRC16) or the bypass XX/XXXX, then the line end");
      }
      unsigned value = 0;
      for (char c : digits) {
        const int v = hexValue(c);
        if (v < 0) {
          return fail(ErrorCode::kInvalidChecksum,
                      "checksum '*" + std::string(digits) + "' contains " + show(c) + ": expected hex digits 0-9 A-F");
        }
        value = value << 4 | static_cast<unsigned>(v);
      }
      if (digits.size() == 2) {
        const unsigned expected = checksum8(line.body);
        if (value != expected) {
          return fail(ErrorCode::kInvalidChecksum, "8-bit checksum *" + std::string(digits) +
                                                       " does not match the line: its XOR is " + hex(expected, 2));
        }
        line.checksum = Checksum::k8Bit;
      } else {
        const unsigned expected = crc16(line.body);
        if (value != expected) {
          return fail(ErrorCode::kInvalidChecksum, "CRC16 *" + std::string(digits) +
                                                       " does not match the line: its CRC is " + hex(expected, 4));
        }
        line.checksum = Checksum::kCrc16;
      }
    }
  }

  // Split the body into header and fields, checking every byte once.
  std::size_t start = 0;
  bool in_header = true;
  for (std::size_t i = 0; i <= line.body.size(); ++i) {
    const bool end = i == line.body.size();
    const char c = end ? ',' : line.body[i];
    if (c == ',') {
      const std::string_view piece = line.body.substr(start, i - start);
      if (in_header) {
        if (piece.empty()) return fail(ErrorCode::kInvalidCommand, "empty header: expected e.g. $VNRRG");
        line.header = piece;
        in_header = false;
      } else if (!line.fields.push_back(piece)) {
        return fail(ErrorCode::kTooManyParameters,
                    "more than " + std::to_string(kMaxFields) + " fields after the header");
      }
      start = i + 1;
      continue;
    }
    if (in_header ? !headerChar(c) : !fieldChar(c)) {
      const std::string where = " at position " + std::to_string(i + 1);
      if (in_header) {
        return fail(ErrorCode::kInvalidCommand,
                    "header contains " + show(c) + where + ": a header is uppercase letters and digits");
      }
      return fail(ErrorCode::kInvalidParameter, "field contains " + show(c) + where +
                                                    ": fields are printable ASCII without '$' or '*'");
    }
  }
  return line;
}

LineWriter::LineWriter(std::span<char> out) : out_(out) {}

bool LineWriter::reserve(std::size_t n) {
  if (error_) return false;
  if (finished_) {
    fail("field written after finish()");
    return false;
  }
  if (!started_) {
    fail("field written before header()");
    return false;
  }
  if (size_ + n > out_.size()) {
    fail("output buffer too small for the line");
    return false;
  }
  return true;
}

void LineWriter::fail(const char* what) {
  if (!error_) error_ = what;
}

void LineWriter::header(std::string_view header) {
  size_ = 0;
  finished_ = false;
  error_ = nullptr;
  started_ = true;
  if (header.empty() || !std::ranges::all_of(header, headerChar)) {
    fail("header must be uppercase letters and digits, e.g. VNRRG");
    return;
  }
  if (!reserve(1 + header.size())) return;
  out_[size_++] = '$';
  for (char c : header) out_[size_++] = c;
}

void LineWriter::field(std::string_view text) {
  if (!std::ranges::all_of(text, fieldChar)) {
    fail("field text must be printable ASCII without '$', ',' or '*'");
    return;
  }
  if (!reserve(1 + text.size())) return;
  out_[size_++] = ',';
  for (char c : text) out_[size_++] = c;
}

void LineWriter::fieldUnsigned(std::uint64_t value, int min_digits) {
  char digits[24];
  auto [end, ec] = std::to_chars(digits, digits + sizeof digits, value);
  const auto n = static_cast<std::size_t>(end - digits);
  const std::size_t pad = min_digits > static_cast<int>(n) ? static_cast<std::size_t>(min_digits) - n : 0;
  if (!reserve(1 + pad + n)) return;
  out_[size_++] = ',';
  for (std::size_t i = 0; i < pad; ++i) out_[size_++] = '0';
  for (std::size_t i = 0; i < n; ++i) out_[size_++] = digits[i];
}

void LineWriter::fieldHex(std::uint64_t value, int digits) {
  if (digits < 1 || digits > 16 || (digits < 16 && (value >> (4 * digits)) != 0)) {
    fail("value does not fit the hexadecimal field width");
    return;
  }
  if (!reserve(1 + static_cast<std::size_t>(digits))) return;
  out_[size_++] = ',';
  for (int i = digits - 1; i >= 0; --i) out_[size_++] = kHexDigits[(value >> (4 * i)) & 0xF];
}

void LineWriter::fieldFixed(double value, int width, int precision, bool sign) {
  if (!std::isfinite(value)) {
    fail("a non-finite number has no fixed-point text");
    return;
  }
  char digits[64];
  auto [end, ec] = std::to_chars(digits, digits + sizeof digits, value, std::chars_format::fixed, precision);
  if (ec != std::errc()) {
    fail("number too large for a fixed-point field");
    return;
  }
  const bool negative = digits[0] == '-';
  const char* magnitude = digits + (negative ? 1 : 0);
  const auto n = static_cast<std::size_t>(end - magnitude);
  const std::size_t sign_chars = (negative || sign) ? 1 : 0;
  const std::size_t pad =
      static_cast<std::size_t>(width) > n + sign_chars ? static_cast<std::size_t>(width) - n - sign_chars : 0;
  if (!reserve(1 + sign_chars + pad + n)) return;
  out_[size_++] = ',';
  if (sign_chars) out_[size_++] = negative ? '-' : '+';
  for (std::size_t i = 0; i < pad; ++i) out_[size_++] = '0';
  for (std::size_t i = 0; i < n; ++i) out_[size_++] = magnitude[i];
}

void LineWriter::fieldScientific(double value, int precision) {
  if (!std::isfinite(value)) {
    fail("a non-finite number has no scientific text");
    return;
  }
  char digits[48];
  auto [end, ec] = std::to_chars(digits, digits + sizeof digits, value, std::chars_format::scientific, precision);
  if (ec != std::errc()) {
    fail("number does not fit a scientific field");
    return;
  }
  const auto n = static_cast<std::size_t>(end - digits);
  if (!reserve(1 + n)) return;
  out_[size_++] = ',';
  for (std::size_t i = 0; i < n; ++i) out_[size_++] = digits[i] == 'e' ? 'E' : digits[i];
}

void LineWriter::fieldCount(std::uint32_t count) {
  char digits[12];
  auto [end, ec] = std::to_chars(digits, digits + sizeof digits, count);
  const auto n = static_cast<std::size_t>(end - digits);
  if (!reserve(2 + n)) return;
  out_[size_++] = ',';
  out_[size_++] = 'T';
  for (std::size_t i = 0; i < n; ++i) out_[size_++] = digits[i];
}

void LineWriter::fieldStatus(std::uint16_t status) {
  if (!reserve(6)) return;
  out_[size_++] = ',';
  out_[size_++] = 'S';
  for (int i = 3; i >= 0; --i) out_[size_++] = kHexDigits[(status >> (4 * i)) & 0xF];
}

std::string_view LineWriter::body() const {
  const std::size_t end = finished_ ? body_end_ : size_;
  return end == 0 ? std::string_view() : std::string_view(out_.data() + 1, end - 1);
}

Result<std::string_view> LineWriter::finish(Checksum checksum) {
  if (!started_) fail("finish() before header()");
  if (error_) return Status::Error(error_);
  const std::string_view body_text = body();
  body_end_ = size_;
  finished_ = true;
  char tail[8];
  std::size_t n = 0;
  switch (checksum) {
    case Checksum::kNone: break;
    case Checksum::k8Bit: {
      const unsigned v = checksum8(body_text);
      tail[n++] = '*';
      tail[n++] = kHexDigits[v >> 4];
      tail[n++] = kHexDigits[v & 0xF];
      break;
    }
    case Checksum::kCrc16: {
      const unsigned v = crc16(body_text);
      tail[n++] = '*';
      for (int i = 3; i >= 0; --i) tail[n++] = kHexDigits[(v >> (4 * i)) & 0xF];
      break;
    }
    case Checksum::kBypass8:
    case Checksum::kBypass16:
      tail[n++] = '*';
      for (int i = checksum == Checksum::kBypass8 ? 2 : 4; i > 0; --i) tail[n++] = 'X';
      break;
  }
  tail[n++] = '\r';
  tail[n++] = '\n';
  if (size_ + n > out_.size()) return Status::Error("output buffer too small for the line");
  for (std::size_t i = 0; i < n; ++i) out_[size_++] = tail[i];
  if (size_ > kMaxLineLength) {
    return Status::Error("line of " + std::to_string(size_) + " characters exceeds the device's " +
                         std::to_string(kMaxLineLength) + "-character input buffer");
  }
  return std::string_view(out_.data(), size_);
}

Result<std::size_t> formatLine(std::string_view body, Checksum checksum, std::span<char> out) {
  const std::size_t comma = body.find(',');
  LineWriter writer(out);
  writer.header(body.substr(0, comma));
  if (comma != std::string_view::npos) {
    std::string_view rest = body.substr(comma + 1);
    while (true) {
      const std::size_t next = rest.find(',');
      writer.field(rest.substr(0, next));
      if (next == std::string_view::npos) break;
      rest.remove_prefix(next + 1);
    }
  }
  auto line = writer.finish(checksum);
  if (!line) return line.status();
  return line->size();
}

bool parseUnsigned(std::string_view text, std::uint64_t max, std::uint64_t& value) {
  if (text.empty() || text.size() > 20) return false;
  value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    const auto d = static_cast<std::uint64_t>(c - '0');
    if (value > max / 10) return false;
    value *= 10;
    if (d > max - value) return false;
    value += d;
  }
  return true;
}

bool parseHex(std::string_view text, std::uint64_t max, std::uint64_t& value) {
  if (text.empty() || text.size() > 16) return false;
  value = 0;
  for (char c : text) {
    const int d = hexValue(c);
    if (d < 0) return false;
    if (value > max / 16) return false;
    value *= 16;
    if (static_cast<std::uint64_t>(d) > max - value) return false;
    value += static_cast<std::uint64_t>(d);
  }
  return true;
}

bool parseReal(std::string_view text, double& value) {
  // from_chars takes no '+'; the device prints one on every signed field.
  const bool plus = !text.empty() && text.front() == '+';
  if (plus) text.remove_prefix(1);
  if (text.empty() || (plus && text.front() == '-')) return false;
  // Digits or a point must start the number: no "nan", "inf", no second sign.
  const char* first = text.data() + (text.front() == '-' ? 1 : 0);
  if (first == text.data() + text.size() || !((*first >= '0' && *first <= '9') || *first == '.')) return false;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, std::chars_format::general);
  return ec == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

}  // namespace vn::protocol::ascii
