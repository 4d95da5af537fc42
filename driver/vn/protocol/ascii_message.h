// Framing of one serial ASCII message (manual 3.5.1, 3.8):
//   $<header>,<field>,...,<field>*<checksum>\r\n
// Parsing yields a non-owning view into the caller's text (no allocation on
// success); formatting writes into a caller buffer.  Both sides of the link use
// this: the driver reads device output, vn-sim reads host commands.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "vn/protocol/error_code.h"
#include "vn/protocol/status.h"

namespace vn::protocol::ascii {

// The device's serial input buffer (manual 3.7, Serial Buffer Overflow): a
// line longer than this, terminator included, cannot reach the parser whole.
inline constexpr std::size_t kMaxLineLength = 256;
// Header plus fields one line may hold.  Far above any message the manual
// defines (the longest, GPS with T and S appended, has 18); a line with more
// gets Too Many Parameters.
inline constexpr std::size_t kMaxFields = 40;

// How a line is protected, as parsed or as chosen for formatting.
enum class Checksum : std::uint8_t {
  kNone,      // no "*..." at all: register 30 SerialChecksum turned off
  k8Bit,      // "*hh": XOR of the bytes between '$' and '*' (3.8.2)
  kCrc16,     // "*hhhh": CRC16-CCITT of the same bytes (3.8.3)
  kBypass8,   // "*XX": checksum not computed (3.8.1); only a host may send it
  kBypass16,  // "*XXXX"
};
std::string_view checksumName(Checksum checksum);

// Register 30's SerialChecksum value for a mode: 0 off, 1 8-bit, 3 CRC16.
// Returns false for a value the register does not define.
bool checksumFromRegister30(unsigned serial_checksum, Checksum& checksum);

// A Result<T> that also says which of the device's error codes the failure
// maps to: the code vn-sim answers a bad host command with ($VNERR,<code>).
template <typename T>
class [[nodiscard]] ParseResult {
 public:
  ParseResult(T value) : result_(std::move(value)) {}  // NOLINT: implicit by design
  ParseResult(ErrorCode code, Status error) : result_(std::move(error)), code_(code) {}

  bool ok() const { return result_.ok(); }
  explicit operator bool() const { return ok(); }
  const Status& status() const { return result_.status(); }
  const std::string& message() const { return result_.message(); }
  // Meaningful only when !ok().
  ErrorCode errorCode() const { return code_; }

  const T& value() const& { return result_.value(); }
  T& value() & { return result_.value(); }
  const T& operator*() const& { return result_.value(); }
  T& operator*() & { return result_.value(); }
  const T* operator->() const { return &result_.value(); }
  T* operator->() { return &result_.value(); }

 private:
  Result<T> result_;
  ErrorCode code_ = ErrorCode::kInvalidCommand;
};

// Fixed-capacity list of field views; push_back fails (returns false) when full.
class FieldList {
 public:
  static constexpr std::size_t kCapacity = kMaxFields;

  FieldList() = default;
  FieldList(std::initializer_list<std::string_view> fields);  // at most kCapacity; the rest is dropped

  bool push_back(std::string_view field) {
    if (size_ == kCapacity) return false;
    items_[size_++] = field;
    return true;
  }
  void clear() { size_ = 0; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::string_view operator[](std::size_t i) const { return items_[i]; }
  std::span<const std::string_view> view() const { return {items_.data(), size_}; }
  const std::string_view* begin() const { return items_.data(); }
  const std::string_view* end() const { return items_.data() + size_; }
  // The fields from `first` on (empty if first >= size()).
  std::span<const std::string_view> from(std::size_t first) const {
    return first >= size_ ? std::span<const std::string_view>() : view().subspan(first);
  }

  friend bool operator==(const FieldList& a, const FieldList& b);

 private:
  std::array<std::string_view, kCapacity> items_{};
  std::size_t size_ = 0;
};

// One parsed line.  Every view points into the text given to parseLine.
struct Line {
  std::string_view header;  // "VNRRG": between '$' and the first ',' or '*'
  FieldList fields;         // the comma-separated fields after the header (may be empty strings)
  std::string_view body;    // what the checksum covers: header and fields with their commas
  Checksum checksum = Checksum::kNone;
};

struct ParseOptions {
  // Accept a line without "*<checksum>".  Only right when register 30's
  // SerialChecksum is 0 (off) on the sending side.  Default: a checksum is required.
  bool checksum_optional = false;
  // Accept "XX"/"XXXX" in place of the checksum.  The device accepts them from
  // a host (3.8.1); a host reading device output should not.  Default: refused.
  bool accept_bypass = false;

  // What vn-sim (a device reading host commands) uses.
  static ParseOptions fromHost() { return {.checksum_optional = false, .accept_bypass = true}; }
  // What the driver (a host reading device output) uses.
  static ParseOptions fromDevice() { return {.checksum_optional = false, .accept_bypass = false}; }
};

// Parses one line: '$', body, '*', 2 or 4 hex digits (either case) or the
// bypass, then optionally "\r\n" (or a lone "\r" or "\n").  Reads only inside
// `text`.  Errors, with the device code they map to:
//   empty, no leading '$', bad header            Invalid Command
//   longer than kMaxLineLength                   Serial Buffer Overflow
//   no '*', bad or wrong checksum, refused XX    Invalid Checksum
//   more than kMaxFields                         Too Many Parameters
//   control or non-ASCII byte, '$' inside        Invalid Parameter (Invalid Command in the header)
ParseResult<Line> parseLine(std::string_view text, const ParseOptions& options = {});
// The views would dangle: parse a string that outlives the result.
template <typename S>
  requires std::same_as<S, std::string>
ParseResult<Line> parseLine(S&& temporary, const ParseOptions& options = {}) = delete;

// Writes a line into a caller buffer, field by field, without allocating:
//   LineWriter w(buffer); w.header("VNRRG"); w.field("08"); auto line = w.finish(Checksum::k8Bit);
// A field that cannot be written (buffer full, a byte that would break the
// framing, a non-finite number) makes finish() return the error.
class LineWriter {
 public:
  explicit LineWriter(std::span<char> out);

  // Starts the line: "$" + header.  Resets anything written before.
  void header(std::string_view header);
  // ",text": text must be printable ASCII without '$', ',' or '*'.
  void field(std::string_view text);
  // Unsigned decimal, zero-padded to at least min_digits.
  void fieldUnsigned(std::uint64_t value, int min_digits = 1);
  // Uppercase hexadecimal with exactly `digits` digits (value must fit).
  void fieldHex(std::uint64_t value, int digits);
  // printf "%0<width>.<precision>f", with '+' for non-negative values when
  // `sign`: the device's fixed-point style, e.g. +010.071 is (8, 3, sign).
  void fieldFixed(double value, int width, int precision, bool sign);
  // printf "%.<precision>E": 2.00E-08.
  void fieldScientific(double value, int precision);
  // ",T<count>" and ",S<4 hex>": register 30's appended counter and status.
  void fieldCount(std::uint32_t count);
  void fieldStatus(std::uint16_t status);

  // Appends "*<checksum>\r\n" (just "\r\n" for Checksum::kNone) and returns
  // the whole line, a view into the buffer.
  Result<std::string_view> finish(Checksum checksum);

  // The body (between '$' and '*'), so far or as finished.
  std::string_view body() const;

 private:
  bool reserve(std::size_t n);
  void fail(const char* what);
  std::span<char> out_;
  std::size_t size_ = 0;
  std::size_t body_end_ = 0;  // size_ when finish() began
  bool started_ = false;
  bool finished_ = false;
  const char* error_ = nullptr;  // first failure, static text: no allocation while writing
};

// Formats an already-assembled body ("VNRRG,08") as a whole line.
// Returns the number of characters written.
Result<std::size_t> formatLine(std::string_view body, Checksum checksum, std::span<char> out);

// --- field text <-> numbers, shared by commands and async outputs -----------
// All return false (and leave `value` unspecified) unless the whole field is
// a number of the stated form that fits the type.
bool parseUnsigned(std::string_view text, std::uint64_t max, std::uint64_t& value);  // decimal digits only
bool parseHex(std::string_view text, std::uint64_t max, std::uint64_t& value);       // hex digits, either case
bool parseReal(std::string_view text, double& value);  // [+-]digits[.digits][E[+-]digits], finite

}  // namespace vn::protocol::ascii
