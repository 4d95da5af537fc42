#include "vn/protocol/register_value.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace vn::protocol {
namespace {

// ---- messages -----------------------------------------------------------------

std::string registerLabel(const RegisterSpec& spec) {
  std::string s = "register ";
  s += std::to_string(spec.id);
  s += " (";
  s += spec.name;
  s += ")";
  return s;
}

std::string fieldLabel(const RegisterSpec& spec, const FieldSpec& field) {
  std::string s = registerLabel(spec);
  s += " field ";
  s += field.name;
  return s;
}

RegisterStatus invalid(const RegisterSpec& spec, const FieldSpec& field, std::string what) {
  return RegisterStatus::Error(ErrorCode::kInvalidParameter, fieldLabel(spec, field) + ": " + what);
}

std::string quoted(std::string_view text) {
  std::string s = "\"";
  s += text;
  s += "\"";
  return s;
}

// The names of the fields, "BaudRate[, SerialPort]" or "AsyncMode, RateDivisor, OutputGroup, OutputField..."
std::string fieldList(const RegisterSpec& spec) {
  std::string s;
  for (std::size_t i = 0; i < spec.fields.size(); ++i) {
    const FieldSpec& f = spec.fields[i];
    if (i) s += f.optional ? "[, " : ", ";
    else if (f.optional) s += "[";
    s += f.name;
    if (f.optional) s += "]";
    if (spec.repeats_last && i + 1 == spec.fields.size()) s += "...";
  }
  return s;
}

// ---- integer ranges ---------------------------------------------------------------

struct Range {
  std::int64_t lo, hi;
};
Range typeRange(FieldType type) {
  switch (type) {
    case FieldType::kU8:
    case FieldType::kHex8: return {0, 0xFF};
    case FieldType::kU16:
    case FieldType::kHex16: return {0, 0xFFFF};
    case FieldType::kU32:
    case FieldType::kHex32: return {0, 0xFFFFFFFFll};
    case FieldType::kS8: return {-128, 127};
    case FieldType::kS16: return {-32768, 32767};
    case FieldType::kS32: return {-2147483648ll, 2147483647ll};
    default: return {0, 0};
  }
}

bool isHex(FieldType type) {
  return type == FieldType::kHex8 || type == FieldType::kHex16 || type == FieldType::kHex32;
}

std::string rangeText(FieldType type) {
  Range r = typeRange(type);
  std::string s = std::string(fieldTypeName(type)) + ", ";
  if (isHex(type)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "hexadecimal 0..%llX", static_cast<unsigned long long>(r.hi));
    return s + buf;
  }
  return s + std::to_string(r.lo) + ".." + std::to_string(r.hi);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// ---- parsing one field ---------------------------------------------------------------

RegisterStatus parseInteger(const RegisterSpec& spec, const FieldSpec& field, std::string_view raw, std::int64_t& out) {
  std::string_view text = trim(raw);
  Range range = typeRange(field.type);
  const char* first = text.data();
  const char* last = text.data() + text.size();
  std::from_chars_result r{};
  std::int64_t v = 0;
  if (isHex(field.type)) {
    if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) first += 2;
    std::uint64_t u = 0;
    r = first == last ? std::from_chars_result{first, std::errc::invalid_argument} : std::from_chars(first, last, u, 16);
    if (r.ec == std::errc() && u > static_cast<std::uint64_t>(range.hi)) r.ec = std::errc::result_out_of_range;
    v = static_cast<std::int64_t>(u);
  } else {
    if (first != last && *first == '+') ++first;
    if (first != last && *first == '+') first = last;  // "++5"
    r = first == last ? std::from_chars_result{first, std::errc::invalid_argument} : std::from_chars(first, last, v, 10);
    if (r.ec == std::errc() && (v < range.lo || v > range.hi)) r.ec = std::errc::result_out_of_range;
  }
  if (r.ec == std::errc::result_out_of_range)
    return invalid(spec, field, quoted(text) + " is out of range (" + rangeText(field.type) + ")");
  if (r.ec != std::errc() || r.ptr != last)
    return invalid(spec, field, quoted(text) + " is not " + (isHex(field.type) ? "a hexadecimal" : "an") +
                                    " integer (" + rangeText(field.type) + ")");
  out = v;
  return RegisterStatus::Ok();
}

RegisterStatus parseReal(const RegisterSpec& spec, const FieldSpec& field, std::string_view raw, double& out) {
  std::string_view text = trim(raw);
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+' && last - first > 1 && first[1] != '-' && first[1] != '+') ++first;
  double v = 0;
  auto r = first == last ? std::from_chars_result{first, std::errc::invalid_argument}
                         : std::from_chars(first, last, v, std::chars_format::general);
  const char* kind = field.type == FieldType::kFloat ? "a decimal number (float)" : "a decimal number (double)";
  if (r.ec != std::errc() || r.ptr != last || !std::isfinite(v))
    return invalid(spec, field, quoted(text) + " is not " + kind);
  if (field.type == FieldType::kFloat && std::fabs(v) > static_cast<double>(std::numeric_limits<float>::max()))
    return invalid(spec, field, quoted(text) + " is out of float range (+/-3.4e38)");
  out = field.type == FieldType::kFloat ? static_cast<double>(static_cast<float>(v)) : v;
  return RegisterStatus::Ok();
}

RegisterStatus parseField(RegisterValue& value, std::size_t i, std::string_view text) {
  const FieldSpec& field = value.field(i);
  if (field.type == FieldType::kChars) {
    value.setText(text);
    return RegisterStatus::Ok();
  }
  if (isReal(field.type)) {
    double v = 0;
    RegisterStatus s = parseReal(value.spec(), field, text, v);
    if (s) value.setReal(i, v);
    return s;
  }
  std::int64_t v = 0;
  RegisterStatus s = parseInteger(value.spec(), field, text, v);
  if (s) value.setInteger(i, v);
  return s;
}

// ---- formatting -------------------------------------------------------------------------

class Writer {
 public:
  explicit Writer(std::span<char> out) : out_(out) {}
  void put(std::string_view s) {
    if (failed_ || s.size() > out_.size() - pos_) {
      failed_ = true;
      return;
    }
    std::memcpy(out_.data() + pos_, s.data(), s.size());
    pos_ += s.size();
  }
  template <typename... Args>
  void print(const char* format, Args... args) {
    char buf[400];
    int n = std::snprintf(buf, sizeof buf, format, args...);
    if (n < 0 || static_cast<std::size_t>(n) >= sizeof buf) {
      failed_ = true;
      return;
    }
    put({buf, static_cast<std::size_t>(n)});
  }
  std::size_t size() const { return failed_ ? 0 : pos_; }

 private:
  std::span<char> out_;
  std::size_t pos_ = 0;
  bool failed_ = false;
};

void formatField(const RegisterValue& value, std::size_t i, Writer& w) {
  const FieldSpec& f = value.field(i);
  const AsciiFormat& fmt = f.format;
  const int width = fmt.width;
  const int precision = fmt.precision;
  switch (fmt.style) {
    case AsciiFormat::Style::kText: w.put(value.text()); return;
    case AsciiFormat::Style::kInteger: w.print("%0*lld", width, static_cast<long long>(value.integer(i))); return;
    case AsciiFormat::Style::kHex:
      w.print("%0*llX", width, static_cast<unsigned long long>(value.integer(i)));
      return;
    case AsciiFormat::Style::kFixed:
      w.print(fmt.sign ? "%+0*.*f" : "%0*.*f", width, precision, value.real(i));
      return;
    case AsciiFormat::Style::kScientific: w.print("%.*E", precision, value.real(i)); return;
    case AsciiFormat::Style::kShortest: {
      char buf[64];
      std::to_chars_result r = f.type == FieldType::kFloat
                                   ? std::to_chars(buf, buf + sizeof buf, static_cast<float>(value.real(i)))
                                   : std::to_chars(buf, buf + sizeof buf, value.real(i));
      w.put({buf, static_cast<std::size_t>(r.ptr - buf)});
      return;
    }
  }
}

// ---- binary ---------------------------------------------------------------------------

void putLe(std::uint8_t* p, std::uint64_t v, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) p[k] = static_cast<std::uint8_t>(v >> (8 * k));
}
std::uint64_t getLe(const std::uint8_t* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t k = 0; k < n; ++k) v |= static_cast<std::uint64_t>(p[k]) << (8 * k);
  return v;
}

bool isSigned(FieldType type) { return type == FieldType::kS8 || type == FieldType::kS16 || type == FieldType::kS32; }

// ---- rules ------------------------------------------------------------------------------

std::string allowedText(std::span<const std::int64_t> allowed) {
  std::string s;
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(allowed[i]);
  }
  return s;
}

std::string hexText(std::int64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%llX", static_cast<unsigned long long>(v));
  return buf;
}

RegisterStatus checkField(const RegisterValue& value, std::size_t i) {
  const RegisterSpec& spec = value.spec();
  const FieldSpec& f = value.field(i);
  if (f.type == FieldType::kChars) {
    for (char c : value.text()) {
      auto u = static_cast<unsigned char>(c);
      if (u < 0x20 || u > 0x7E || c == '$' || c == ',' || c == '*') {
        char code[8];
        std::snprintf(code, sizeof code, "0x%02X", u);
        return invalid(spec, f, std::string("character ") + code +
                                    " is not allowed; use printable ASCII 0x20-0x7E except '$', ',' and '*'");
      }
    }
    return RegisterStatus::Ok();
  }
  if (isReal(f.type)) {
    if (!std::isfinite(value.real(i))) return invalid(spec, f, "must be a finite number");
    return RegisterStatus::Ok();
  }
  std::int64_t v = value.integer(i);
  Range r = typeRange(f.type);
  if (v < r.lo || v > r.hi) return invalid(spec, f, std::to_string(v) + " is out of range (" + rangeText(f.type) + ")");
  if (!f.allowed.empty() && std::find(f.allowed.begin(), f.allowed.end(), v) == f.allowed.end()) {
    return invalid(spec, f, std::to_string(v) + " is not accepted; allowed: " + allowedText(f.allowed));
  }
  if (f.valid_bits != 0 && (static_cast<std::uint64_t>(v) & ~static_cast<std::uint64_t>(f.valid_bits)) != 0) {
    return invalid(spec, f, hexText(v) + " sets reserved bits " +
                                hexText(static_cast<std::int64_t>(static_cast<std::uint64_t>(v) & ~static_cast<std::uint64_t>(f.valid_bits))) +
                                "; allowed bits " + hexText(f.valid_bits));
  }
  if (f.min < f.max && (v < f.min || v > f.max)) {
    return invalid(spec, f, std::to_string(v) + " is outside " + std::to_string(f.min) + ".." + std::to_string(f.max));
  }
  return RegisterStatus::Ok();
}

// Register 26: the device refuses a C that is not a rotation (manual 6.2.4).
RegisterStatus checkRotation(const RegisterValue& value) {
  constexpr double kTolerance = 1e-5;
  double c[3][3];
  for (std::size_t i = 0; i < 9; ++i) {
    c[i / 3][i % 3] = value.real(i);
    if (c[i / 3][i % 3] > 1.0 || c[i / 3][i % 3] < -1.0)
      return invalid(value.spec(), value.field(i), "elements of the rotation must lie in [-1, 1]");
  }
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      double dot = c[a][0] * c[b][0] + c[a][1] * c[b][1] + c[a][2] * c[b][2];
      if (std::fabs(dot - (a == b ? 1.0 : 0.0)) > kTolerance) {
        return RegisterStatus::Error(ErrorCode::kInvalidParameter,
                                     registerLabel(value.spec()) + ": C must be orthonormal within 1e-5 (row " +
                                         std::to_string(a) + " . row " + std::to_string(b) + " = " +
                                         std::to_string(dot) + ")");
      }
    }
  }
  double det = c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) - c[0][1] * (c[1][0] * c[2][2] - c[1][2] * c[2][0]) +
               c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0]);
  if (std::fabs(det - 1.0) > kTolerance) {
    return RegisterStatus::Error(ErrorCode::kInvalidParameter, registerLabel(value.spec()) +
                                                                   ": C must be right-handed (determinant +1, got " +
                                                                   std::to_string(det) + ")");
  }
  return RegisterStatus::Ok();
}

// Registers 101/102: messages derived from GNSS data only run at 1 or 5 Hz.
RegisterStatus checkNmeaRate(const RegisterValue& value) {
  constexpr std::uint32_t kGnssMessages = (1u << 0) | (1u << 2) | (1u << 4) | (1u << 6) | (1u << 7) | (1u << 11) | (1u << 13);
  std::int64_t rate = value.integer(1);
  auto selection = static_cast<std::uint32_t>(value.integer(4));
  if ((selection & kGnssMessages) && rate != 0 && rate != 1 && rate != 5) {
    return invalid(value.spec(), value.field(1),
                   std::to_string(rate) + " Hz is too fast for the selected GNSS messages (" + hexText(selection & kGnssMessages) +
                       "); allowed: 0, 1, 5");
  }
  return RegisterStatus::Ok();
}

bool isBinaryOutput(const RegisterSpec& spec) { return spec.repeats_last; }

}  // namespace

// ---- RegisterValue ------------------------------------------------------------------------

RegisterValue::RegisterValue(const RegisterSpec& spec) : spec_(&spec), size_(spec.requiredFields()) {}

bool RegisterValue::resize(std::size_t fields) {
  if (fields < spec_->requiredFields() || fields > spec_->maxFields() || fields > kMaxFields) return false;
  for (std::size_t i = size_; i < fields; ++i) {
    integers_[i] = 0;
    reals_[i] = 0;
  }
  size_ = fields;
  return true;
}

const FieldSpec& RegisterValue::field(std::size_t i) const {
  std::size_t last = spec_->fields.size() - 1;
  return spec_->fields[std::min(i, last)];
}

std::uint16_t RegisterValue::offset(std::size_t i) const {
  std::size_t last = spec_->fields.size() - 1;
  if (spec_->repeats_last && i >= last)
    return static_cast<std::uint16_t>(spec_->fields[last].offset + 2 * (i - last));
  return spec_->fields[i].offset;
}

std::int64_t RegisterValue::integer(std::string_view name) const {
  int i = fieldIndex(*spec_, name);
  assert(i >= 0);
  return integers_[static_cast<std::size_t>(i)];
}

double RegisterValue::real(std::string_view name) const {
  int i = fieldIndex(*spec_, name);
  assert(i >= 0);
  return reals_[static_cast<std::size_t>(i)];
}

void RegisterValue::setInteger(std::string_view name, std::int64_t v) {
  int i = fieldIndex(*spec_, name);
  assert(i >= 0);
  setInteger(static_cast<std::size_t>(i), v);
}

void RegisterValue::setReal(std::string_view name, double v) {
  int i = fieldIndex(*spec_, name);
  assert(i >= 0);
  setReal(static_cast<std::size_t>(i), v);
}

void RegisterValue::setReal(std::size_t i, double v) {
  reals_[i] = field(i).type == FieldType::kFloat ? static_cast<double>(static_cast<float>(v)) : v;
}

void RegisterValue::setText(std::string_view text) {
  std::size_t limit = kMaxText;
  for (const FieldSpec& f : spec_->fields)
    if (f.type == FieldType::kChars && f.length != 0) limit = std::min<std::size_t>(limit, f.length);
  text_size_ = std::min(text.size(), limit);
  std::memcpy(text_.data(), text.data(), text_size_);
}

bool operator==(const RegisterValue& a, const RegisterValue& b) {
  if (a.spec_ != b.spec_ || a.size_ != b.size_ || a.text() != b.text()) return false;
  for (std::size_t i = 0; i < a.size_; ++i) {
    FieldType t = a.field(i).type;
    if (isReal(t) && a.reals_[i] != b.reals_[i]) return false;
    if (isInteger(t) && a.integers_[i] != b.integers_[i]) return false;
  }
  return true;
}

// ---- ASCII --------------------------------------------------------------------------------

RegisterResult<RegisterValue> parseAsciiFields(const RegisterSpec& spec, std::span<const std::string_view> fields) {
  RegisterValue value(spec);
  if (spec.dotted) {
    // Register 4 prints its four numbers as one parameter: "2.0.0.1".
    if (fields.empty())
      return RegisterStatus::Error(ErrorCode::kNotEnoughParameters,
                                   registerLabel(spec) + " takes 1 parameter (Major.Minor.Feature.HotFix); got 0");
    if (fields.size() > 1)
      return RegisterStatus::Error(ErrorCode::kTooManyParameters, registerLabel(spec) +
                                                                      " takes 1 parameter (Major.Minor.Feature.HotFix); got " +
                                                                      std::to_string(fields.size()));
    std::string_view rest = trim(fields[0]);
    for (std::size_t i = 0; i < spec.fields.size(); ++i) {
      std::size_t dot = rest.find('.');
      bool last = i + 1 == spec.fields.size();
      if (last != (dot == std::string_view::npos)) {
        return invalid(spec, spec.fields[0],
                       quoted(trim(fields[0])) + " is not 4 dot-separated numbers (Major.Minor.Feature.HotFix)");
      }
      RegisterStatus s = parseField(value, i, rest.substr(0, dot));
      if (!s) return s;
      if (!last) rest.remove_prefix(dot + 1);
    }
    return value;
  }
  std::size_t required = spec.requiredFields();
  std::size_t most = std::min(spec.maxFields(), RegisterValue::kMaxFields);
  if (fields.size() < required || fields.size() > most) {
    std::string count = required == most ? std::to_string(required)
                                         : std::to_string(required) + " to " + std::to_string(most);
    std::string message = registerLabel(spec) + " takes " + count + " parameter" + (most == 1 ? "" : "s") + " (" +
                          fieldList(spec) + "); got " + std::to_string(fields.size());
    return RegisterStatus::Error(
        fields.size() < required ? ErrorCode::kNotEnoughParameters : ErrorCode::kTooManyParameters, message);
  }
  value.resize(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    RegisterStatus s = parseField(value, i, fields[i]);
    if (!s) return s;
  }
  return value;
}

RegisterResult<RegisterValue> parseAsciiFields(const RegisterSpec& spec, std::string_view parameters) {
  std::array<std::string_view, RegisterValue::kMaxFields + 1> parts;
  std::size_t n = 0;
  bool text_register = !spec.fields.empty() && spec.fields[0].type == FieldType::kChars;
  if (!parameters.empty() || text_register) {
    for (;;) {
      std::size_t comma = parameters.find(',');
      if (n == parts.size()) {
        // More than any register takes: count the rest only for the message.
        std::size_t total = n + static_cast<std::size_t>(std::count(parameters.begin(), parameters.end(), ',')) + 1;
        return RegisterStatus::Error(ErrorCode::kTooManyParameters, registerLabel(spec) + " takes at most " +
                                                                        std::to_string(spec.maxFields()) +
                                                                        " parameters; got " + std::to_string(total));
      }
      parts[n++] = parameters.substr(0, comma);
      if (comma == std::string_view::npos) break;
      parameters.remove_prefix(comma + 1);
    }
  }
  return parseAsciiFields(spec, std::span<const std::string_view>(parts.data(), n));
}

std::size_t formatAsciiFields(const RegisterValue& value, std::span<char> out) {
  Writer w(out);
  const char* separator = value.spec().dotted ? "." : ",";
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (i) w.put(separator);
    formatField(value, i, w);
  }
  return w.size();
}

std::string formatAsciiFields(const RegisterValue& value) {
  std::array<char, 8192> buf;
  std::size_t n = formatAsciiFields(value, buf);
  return std::string(buf.data(), n);
}

// ---- binary ------------------------------------------------------------------------------

std::size_t binarySize(const RegisterValue& value) {
  const RegisterSpec& spec = value.spec();
  std::size_t size = spec.binary_size;
  if (spec.repeats_last) size += 2 * (value.size() - (spec.fields.size() - 1));
  return size;
}

Result<std::size_t> encodeBinary(const RegisterValue& value, std::span<std::uint8_t> out) {
  std::size_t size = binarySize(value);
  if (out.size() < size) {
    return Status::Error(registerLabel(value.spec()) + " needs " + std::to_string(size) +
                         " bytes of output; got " + std::to_string(out.size()));
  }
  std::fill(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(size), std::uint8_t{0});
  for (std::size_t i = 0; i < value.size(); ++i) {
    const FieldSpec& f = value.field(i);
    std::uint16_t at = value.offset(i);
    if (at == kAsciiOnly) continue;
    std::uint8_t* p = out.data() + at;
    switch (f.type) {
      case FieldType::kChars: std::memcpy(p, value.text().data(), value.text().size()); break;
      case FieldType::kFloat: putLe(p, std::bit_cast<std::uint32_t>(static_cast<float>(value.real(i))), 4); break;
      case FieldType::kDouble: putLe(p, std::bit_cast<std::uint64_t>(value.real(i)), 8); break;
      default: putLe(p, static_cast<std::uint64_t>(value.integer(i)), fieldTypeSize(f.type)); break;
    }
  }
  return size;
}

RegisterResult<RegisterValue> decodeBinary(const RegisterSpec& spec, std::span<const std::uint8_t> bytes) {
  RegisterValue value(spec);
  std::size_t expected = spec.binary_size;
  if (spec.repeats_last && bytes.size() >= spec.binary_size) {
    std::size_t words = (bytes.size() - spec.binary_size) / 2;
    if ((bytes.size() - spec.binary_size) % 2 != 0 || words > kMaxOutputFieldWords) {
      return RegisterStatus::Error(ErrorCode::kInvalidParameter,
                                   registerLabel(spec) + " binary payload of " + std::to_string(bytes.size()) +
                                       " bytes is not 6 bytes plus up to " + std::to_string(kMaxOutputFieldWords) +
                                       " 2-byte OutputField words");
    }
    value.resize(value.size() + words);
    expected = bytes.size();
  }
  if (bytes.size() != expected) {
    return RegisterStatus::Error(
        bytes.size() < expected ? ErrorCode::kNotEnoughParameters : ErrorCode::kTooManyParameters,
        registerLabel(spec) + " binary payload is " + std::to_string(bytes.size()) + " bytes; expected " +
            std::to_string(expected));
  }
  for (std::size_t i = 0; i < value.size(); ++i) {
    const FieldSpec& f = value.field(i);
    std::uint16_t at = value.offset(i);
    if (at == kAsciiOnly) continue;
    const std::uint8_t* p = bytes.data() + at;
    switch (f.type) {
      case FieldType::kChars: {
        std::size_t n = 0;
        while (n < f.length && p[n] != 0) ++n;
        value.setText({reinterpret_cast<const char*>(p), n});
        break;
      }
      case FieldType::kFloat: value.setReal(i, static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(getLe(p, 4))))); break;
      case FieldType::kDouble: value.setReal(i, std::bit_cast<double>(getLe(p, 8))); break;
      default: {
        std::size_t n = fieldTypeSize(f.type);
        std::uint64_t u = getLe(p, n);
        std::int64_t v = static_cast<std::int64_t>(u);
        if (isSigned(f.type) && (u >> (8 * n - 1)) & 1u) v -= static_cast<std::int64_t>(1ull << (8 * n));
        value.setInteger(i, v);
        break;
      }
    }
  }
  return value;
}

// ---- rules --------------------------------------------------------------------------------

RegisterStatus validate(const RegisterValue& value) {
  const RegisterSpec& spec = value.spec();
  if (value.size() < spec.requiredFields())
    return RegisterStatus::Error(ErrorCode::kNotEnoughParameters, registerLabel(spec) + " is missing fields");
  for (std::size_t i = 0; i < value.size(); ++i) {
    RegisterStatus s = checkField(value, i);
    if (!s) return s;
  }
  switch (spec.id) {
    case 26: return checkRotation(value);
    case 101:
    case 102: return checkNmeaRate(value);
    default: break;
  }
  if (isBinaryOutput(spec)) {
    RegisterResult<BinaryOutputConfig> config = binaryOutputConfig(value);
    if (!config) return config.error();
  }
  return RegisterStatus::Ok();
}

RegisterStatus checkWritable(const RegisterSpec& spec) {
  if (spec.writable()) return RegisterStatus::Ok();
  return RegisterStatus::Error(ErrorCode::kUnauthorizedAccess, registerLabel(spec) + " is read-only");
}

RegisterResult<const RegisterSpec*> lookupRegister(int id) {
  const RegisterSpec* spec = findRegister(id);
  if (spec) return spec;
  return RegisterStatus::Error(ErrorCode::kInvalidRegister,
                               "register " + std::to_string(id) + " does not exist on the VN-200");
}

RegisterResult<RegisterValue> parseWrite(const RegisterSpec& spec, std::span<const std::string_view> fields) {
  RegisterStatus writable = checkWritable(spec);
  if (!writable) return writable;
  RegisterResult<RegisterValue> value = parseAsciiFields(spec, fields);
  if (!value) return value;
  RegisterStatus valid = validate(*value);
  if (!valid) return valid;
  return value;
}

RegisterResult<RegisterValue> parseWrite(const RegisterSpec& spec, std::string_view parameters) {
  RegisterStatus writable = checkWritable(spec);
  if (!writable) return writable;
  RegisterResult<RegisterValue> value = parseAsciiFields(spec, parameters);
  if (!value) return value;
  RegisterStatus valid = validate(*value);
  if (!valid) return valid;
  return value;
}

RegisterValue factoryDefault(const RegisterSpec& spec) {
  if (spec.factory_default.empty()) return RegisterValue(spec);
  RegisterResult<RegisterValue> value = parseAsciiFields(spec, spec.factory_default);
  assert(value.ok() && "factory default in the register table must parse");
  return value.ok() ? *value : RegisterValue(spec);
}

// ---- binary output registers ----------------------------------------------------------------

RegisterResult<BinaryOutputConfig> binaryOutputConfig(const RegisterValue& value) {
  const RegisterSpec& spec = value.spec();
  if (!isBinaryOutput(spec)) {
    return RegisterStatus::Error(ErrorCode::kInvalidRegister, registerLabel(spec) + " is not a binary output register (75-77)");
  }
  BinaryOutputConfig config;
  config.async_mode = static_cast<std::uint16_t>(value.integer(0));
  config.rate_divisor = static_cast<std::uint16_t>(value.integer(1));
  const FieldSpec& group_field = value.field(2);
  std::int64_t groups = value.integer(2);
  std::size_t words = value.size() - 3;
  if (groups < 0 || groups > 0x3F) {
    return invalid(spec, group_field, hexText(groups) +
                                          " selects group 7 or sets the extension bit, which the VN-200 reserves; allowed bits 0-5 (0x01-0x3F)");
  }
  if (groups == 0) {
    if (words != 0)
      return invalid(spec, value.field(3), "no output group is selected, so no OutputField words may follow; got " +
                                               std::to_string(words));
    return config;
  }
  // Same bytes as a packet header, so binary_layout's extension-bit rules apply.
  std::array<std::uint8_t, 2 + 2 * kMaxOutputFieldWords> header{};
  header[0] = binary::kSyncByte;
  header[1] = static_cast<std::uint8_t>(groups);
  for (std::size_t w = 0; w < words; ++w) {
    auto word = static_cast<std::uint16_t>(value.integer(3 + w));
    header[2 + 2 * w] = static_cast<std::uint8_t>(word & 0xFF);
    header[3 + 2 * w] = static_cast<std::uint8_t>(word >> 8);
  }
  binary::HeaderInfo info;
  binary::Scan scan = binary::parseHeader(std::span(header.data(), 2 + 2 * words), info);
  int active = std::popcount(static_cast<unsigned>(groups));
  if (scan == binary::Scan::kNeedMore) {
    return invalid(spec, value.field(3), "OutputGroup " + hexText(groups) + " selects " + std::to_string(active) +
                                             " group(s), which need more OutputField words than the " +
                                             std::to_string(words) + " given (a word with bit 15 set continues its group)");
  }
  if (scan == binary::Scan::kInvalid) {
    return invalid(spec, value.field(3), "the words for OutputGroup " + hexText(groups) +
                                             " select an empty group, a reserved field or more than 2 words per group; "
                                             "each active group needs a non-zero word of defined fields (manual 4.2.2)");
  }
  std::size_t used = (info.header_size - 2) / 2;
  if (used != words) {
    return invalid(spec, value.field(3), "OutputGroup " + hexText(groups) + " with its extension bits takes " +
                                             std::to_string(used) + " OutputField word(s); got " + std::to_string(words));
  }
  config.selection = info.selection;
  return config;
}

RegisterValue binaryOutputValue(const RegisterSpec& spec, const BinaryOutputConfig& config) {
  RegisterValue value(spec);
  assert(spec.repeats_last);
  value.setInteger(0, config.async_mode);
  value.setInteger(1, config.rate_divisor);
  if (config.selection.empty()) return value;
  // writeHeader emits up to three words per group for a 32-bit mask.
  std::array<std::uint8_t, 1 + 6 * binary::kGroupCount> header{};
  std::size_t n = binary::writeHeader(config.selection, header.data());
  std::size_t words = std::min((n - 1) / 2, kMaxOutputFieldWords);
  value.resize(3 + words);
  value.setInteger(2, header[0]);
  for (std::size_t w = 0; w < words; ++w)
    value.setInteger(3 + w, header[1 + 2 * w] | (header[2 + 2 * w] << 8));
  return value;
}

}  // namespace vn::protocol
