#include "vn/protocol/nmea.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

#include "vn/protocol/checksum.h"

namespace vn::protocol::nmea {
namespace {

constexpr std::array<std::string_view, 6> kTalkerIds = {"GP", "GL", "GA", "GB", "GQ", "GN"};
constexpr std::array<std::string_view, 11> kSentenceNames = {"RMC", "GGA", "GLL", "GSA", "GSV", "HDG",
                                                             "HDT", "THS", "VTG", "ZDA", "PASHR"};
constexpr char kHexDigits[] = "0123456789ABCDEF";

std::string quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

// ---------------------------------------------------------------- writing

// Writes into a fixed buffer, counting past its end so the error can say how
// much room a sentence needs.  Range errors keep the first message only.
class Writer {
 public:
  Writer(std::span<char> out, std::string_view type) : out_(out), type_(type) {}

  void put(char c) {
    if (size_ < out_.size()) out_[size_] = c;
    ++size_;
  }
  void put(std::string_view text) {
    for (char c : text) put(c);
  }
  void comma() { put(','); }

  void begin(std::string_view address) {
    start_ = size_;
    put('$');
    put(address);
  }
  void begin(Talker talker, std::string_view type) {
    start_ = size_;
    put('$');
    put(talkerId(talker));
    put(type);
  }
  void end() {
    std::uint8_t sum = 0;
    if (size_ <= out_.size()) sum = checksum8(std::string_view(out_.data() + start_ + 1, size_ - start_ - 1));
    put('*');
    put(kHexDigits[sum >> 4]);
    put(kHexDigits[sum & 0xF]);
    put("\r\n");
  }

  void fail(std::string_view what, const std::string& message) {
    if (error_.empty()) error_ = std::string(type_) + " " + std::string(what) + " " + message;
  }
  bool check(double value, std::string_view what, double lo, double hi, bool hi_open = false) {
    if (!std::isfinite(value) || value < lo || value > hi || (hi_open && value >= hi)) {
      fail(what, "is " + std::to_string(value) + "; expected " + std::to_string(lo) + " to " +
                     std::to_string(hi) + (hi_open ? " (exclusive)" : ""));
      return false;
    }
    return true;
  }

  void digits(unsigned long long value, int width) {
    char buffer[24];
    int n = 0;
    do {
      buffer[n++] = static_cast<char>('0' + value % 10);
      value /= 10;
    } while (value != 0);
    while (n < width) buffer[n++] = '0';
    while (n > 0) put(buffer[--n]);
  }

  // Fixed point by integer rounding: exact digits, no "-0.00", no locale.
  void fixed(double value, int decimals, bool plus_sign = false) {
    static constexpr long long kScale[] = {1, 10, 100, 1000, 10000, 100000, 1000000};
    const long long scaled = std::llround(value * static_cast<double>(kScale[decimals]));
    const unsigned long long magnitude = static_cast<unsigned long long>(scaled < 0 ? -scaled : scaled);
    if (scaled < 0) put('-');
    else if (plus_sign) put('+');
    digits(magnitude / static_cast<unsigned long long>(kScale[decimals]), 1);
    if (decimals > 0) {
      put('.');
      digits(magnitude % static_cast<unsigned long long>(kScale[decimals]), decimals);
    }
  }
  void number(const std::optional<double>& value, int decimals, std::string_view what, double lo, double hi,
              bool plus_sign = false) {
    if (value && check(*value, what, lo, hi)) fixed(*value, decimals, plus_sign);
  }
  // [0, 360), and a value that rounds to 360.00 is written as 0.00.
  void heading(const std::optional<double>& value, std::string_view what) {
    if (!value || !check(*value, what, 0.0, 360.0, true)) return;
    fixed(std::llround(*value * 100.0) >= 36000 ? 0.0 : *value, 2);
  }
  void integer(const std::optional<unsigned>& value, int width, std::string_view what, unsigned lo, unsigned hi) {
    if (!value) return;
    if (*value < lo || *value > hi) {
      fail(what, "is " + std::to_string(*value) + "; expected " + std::to_string(lo) + " to " + std::to_string(hi));
      return;
    }
    digits(*value, width);
  }
  void hexDigit(const std::optional<std::uint8_t>& value, std::string_view what) {
    if (!value) return;
    if (*value > 15) {
      fail(what, "is " + std::to_string(*value) + "; expected 0 to 15 (one hex digit)");
      return;
    }
    put(kHexDigits[*value]);
  }

  void time(const std::optional<UtcTime>& t) {
    if (!t) return;
    if (t->hour > 23 || t->minute > 59 || !std::isfinite(t->second) || t->second < 0 || t->second >= 61) {
      fail("time", "is " + std::to_string(t->hour) + ":" + std::to_string(t->minute) + ":" +
                       std::to_string(t->second) + "; expected hour 0-23, minute 0-59, second [0, 61)");
      return;
    }
    digits(t->hour, 2);
    digits(t->minute, 2);
    // Rounding never carries into the minute, nor turns 59.999 into a leap second.
    long long centis = std::llround(t->second * 100.0);
    const long long top = t->second < 60.0 ? 5999 : 6099;
    if (centis > top) centis = top;
    digits(static_cast<unsigned long long>(centis / 100), 2);
    put('.');
    digits(static_cast<unsigned long long>(centis % 100), 2);
  }
  bool dateValid(const Date& d, unsigned min_year, unsigned max_year) {
    if (d.day < 1 || d.day > 31 || d.month < 1 || d.month > 12 || d.year < min_year || d.year > max_year) {
      fail("date", "is " + std::to_string(d.year) + "-" + std::to_string(d.month) + "-" + std::to_string(d.day) +
                       "; expected day 1-31, month 1-12, year " + std::to_string(min_year) + "-" +
                       std::to_string(max_year));
      return false;
    }
    return true;
  }

  // ddmm.mmmmmm,N (lat) or dddmm.mmmmmm,E (lon); "," when absent.  The
  // minutes are rounded as one integer so 59.9999999' carries into degrees.
  void angle(const std::optional<double>& degrees, bool latitude) {
    const double limit = latitude ? 90.0 : 180.0;
    if (degrees && check(*degrees, latitude ? "latitude" : "longitude", -limit, limit)) {
      const unsigned long long micro = static_cast<unsigned long long>(std::llround(std::fabs(*degrees) * 60e6));
      digits(micro / 60000000ULL, latitude ? 2 : 3);
      digits(micro % 60000000ULL / 1000000ULL, 2);
      put('.');
      digits(micro % 1000000ULL, 6);
      comma();
      put(latitude ? (*degrees < 0 ? 'S' : 'N') : (*degrees < 0 ? 'W' : 'E'));
    } else {
      comma();
    }
  }
  // x.xx,E / x.xx,W; "," when absent.
  void eastWest(const std::optional<double>& value, std::string_view what) {
    if (value && check(*value, what, -180.0, 180.0)) {
      fixed(std::fabs(*value), 2);
      comma();
      put(*value < 0 ? 'W' : 'E');
    } else {
      comma();
    }
  }

  Result<std::size_t> result() const {
    if (!error_.empty()) return Status::Error(error_);
    if (size_ > out_.size()) {
      return Status::Error("output buffer holds " + std::to_string(out_.size()) + " characters; the " +
                           std::string(type_) + " sentence needs " + std::to_string(size_));
    }
    return size_;
  }

 private:
  std::span<char> out_;
  std::string_view type_;
  std::size_t size_ = 0;
  std::size_t start_ = 0;
  std::string error_;
};

std::optional<unsigned> widen(const std::optional<std::uint8_t>& v) {
  return v ? std::optional<unsigned>(*v) : std::nullopt;
}
std::optional<unsigned> widen(const std::optional<std::uint16_t>& v) {
  return v ? std::optional<unsigned>(*v) : std::nullopt;
}

void writeGsaLine(Writer& w, const Gsa& s, std::size_t first) {
  w.begin(s.talker, "GSA");
  w.comma();
  w.put(static_cast<char>(s.selection));
  w.comma();
  w.integer(static_cast<unsigned>(s.fix), 1, "fix", 1, 3);
  for (std::size_t i = 0; i < kGsaIdsPerSentence; ++i) {
    w.comma();
    if (first + i < s.id_count) w.integer(s.ids[first + i], 2, "satellite ID", 1, 99);
  }
  w.comma();
  w.number(s.pdop, 2, "pDOP", 0.0, 9999.0);
  w.comma();
  w.number(s.hdop, 2, "hDOP", 0.0, 9999.0);
  w.comma();
  w.number(s.vdop, 2, "vDOP", 0.0, 9999.0);
  if (s.system_id) {
    w.comma();
    w.hexDigit(s.system_id, "system ID");
  }
  w.end();
}

void writeGsv(Writer& w, const Gsv& s) {
  if (s.sentence_count < 1 || s.sentence_count > 9 || s.sentence_number < 1 ||
      s.sentence_number > s.sentence_count) {
    w.fail("sentence number", "is " + std::to_string(s.sentence_number) + " of " +
                                  std::to_string(s.sentence_count) + "; expected 1 <= number <= count <= 9");
  }
  if (s.satellite_count > kGsvSatellitesPerSentence) {
    w.fail("satellite count", "is " + std::to_string(s.satellite_count) + "; a GSV sentence carries at most 4");
  }
  w.begin(s.talker, "GSV");
  w.comma();
  w.digits(s.sentence_count, 1);
  w.comma();
  w.digits(s.sentence_number, 1);
  w.comma();
  w.digits(s.satellites_in_view, 2);
  for (std::size_t i = 0; i < s.satellite_count && i < kGsvSatellitesPerSentence; ++i) {
    const SatelliteInView& sat = s.satellites[i];
    w.comma();
    w.integer(sat.id, 2, "satellite ID", 1, 255);
    w.comma();
    w.integer(widen(sat.elevation_deg), 2, "elevation", 0, 90);
    w.comma();
    w.integer(widen(sat.azimuth_deg), 3, "azimuth", 0, 359);
    w.comma();
    w.integer(widen(sat.snr_dbhz), 2, "SNR", 0, 99);
  }
  if (s.signal_id) {
    w.comma();
    w.hexDigit(s.signal_id, "signal ID");
  }
  w.end();
}

// ---------------------------------------------------------------- reading

constexpr std::size_t kMaxFields = 32;

struct Fields {
  std::string_view address;
  std::array<std::string_view, kMaxFields> data{};
  std::size_t count = 0;
};

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// Frames, checks and splits one sentence.
Result<Fields> split(std::string_view text) {
  if (text.ends_with("\r\n")) text.remove_suffix(2);
  else if (text.ends_with('\n')) text.remove_suffix(1);
  if (text.empty() || text.front() != '$') {
    return Status::Error("an NMEA sentence starts with '$'; this one starts with " +
                         (text.empty() ? std::string("nothing") : quoted(text.substr(0, 1))));
  }
  const std::size_t star = text.rfind('*');
  if (star == std::string_view::npos) {
    return Status::Error("sentence has no '*'; expected \"$...*hh\" with a two-digit hex checksum");
  }
  const std::string_view hex = text.substr(star + 1);
  if (hex.size() != 2 || hexValue(hex[0]) < 0 || hexValue(hex[1]) < 0) {
    return Status::Error("checksum " + quoted(hex) + " after '*' is not two hex digits (then CR LF)");
  }
  const std::string_view body = text.substr(1, star - 1);
  for (std::size_t i = 0; i < body.size(); ++i) {
    const char c = body[i];
    if (c < 0x20 || c > 0x7E || c == '$' || c == '*') {
      return Status::Error("character " + std::to_string(static_cast<unsigned char>(c)) + " at position " +
                           std::to_string(i + 1) + " is not allowed inside a sentence (printable ASCII, no $ or *)");
    }
  }
  const unsigned printed = static_cast<unsigned>(hexValue(hex[0]) * 16 + hexValue(hex[1]));
  const std::uint8_t computed = checksum8(body);
  if (printed != computed) {
    std::string want = "00";
    want[0] = kHexDigits[computed >> 4];
    want[1] = kHexDigits[computed & 0xF];
    return Status::Error("checksum is *" + std::string(hex) + " but the characters between '$' and '*' XOR to *" +
                         want);
  }
  Fields fields;
  std::size_t begin = 0;
  bool first = true;
  while (true) {
    const std::size_t comma = body.find(',', begin);
    const std::string_view field = body.substr(begin, comma == std::string_view::npos ? body.npos : comma - begin);
    if (first) {
      fields.address = field;
      first = false;
    } else {
      if (fields.count == kMaxFields) {
        return Status::Error("sentence has more than " + std::to_string(kMaxFields) + " fields");
      }
      fields.data[fields.count++] = field;
    }
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  return fields;
}

bool allDigits(std::string_view text) {
  if (text.empty()) return false;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

// [+-]digits[.digits] with at least one digit.
std::optional<double> toDecimal(std::string_view text) {
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) {
    const bool negative = text.front() == '-';
    auto magnitude = toDecimal(text.substr(1));
    if (!magnitude || text.size() < 2 || text[1] == '+' || text[1] == '-') return std::nullopt;
    return negative ? -*magnitude : *magnitude;
  }
  const std::size_t dot = text.find('.');
  const std::string_view whole = text.substr(0, dot);
  const std::string_view fraction = dot == text.npos ? std::string_view() : text.substr(dot + 1);
  if ((whole.empty() && fraction.empty()) || (!whole.empty() && !allDigits(whole)) ||
      (!fraction.empty() && !allDigits(fraction))) {
    return std::nullopt;
  }
  double value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value, std::chars_format::fixed);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::optional<unsigned> toUnsigned(std::string_view text) {
  if (!allDigits(text) || text.size() > 9) return std::nullopt;
  unsigned value = 0;
  std::from_chars(text.data(), text.data() + text.size(), value);
  return value;
}

// Reads the fields of one sentence, keeping the first error.  Field numbers
// in messages are the manual's: field 1 is the header, so data index i is
// field i + 2.
class Reader {
 public:
  Reader(const Fields& fields, std::string_view type) : f_(fields), type_(type) {}

  std::string_view at(std::size_t i) const { return i < f_.count ? f_.data[i] : std::string_view(); }
  bool ok() const { return error_.empty(); }
  Status status() const { return error_.empty() ? Status::Ok() : Status::Error(error_); }

  void fail(std::size_t i, std::string_view what, std::string_view expected) {
    if (!error_.empty()) return;
    error_ = std::string(type_) + " field " + std::to_string(i + 2) + " (" + std::string(what) + ") is " +
             quoted(at(i)) + "; expected " + std::string(expected);
  }

  bool fieldCount(std::initializer_list<std::size_t> accepted, std::string_view versions) {
    for (std::size_t n : accepted) {
      if (f_.count == n) return true;
    }
    error_ = std::string(type_) + " has " + std::to_string(f_.count) + " fields after the header; expected " +
             std::string(versions);
    return false;
  }

  void decimal(std::size_t i, std::string_view what, std::optional<double>& out, double lo, double hi,
               bool hi_open = false) {
    if (at(i).empty()) {
      out.reset();
      return;
    }
    auto value = toDecimal(at(i));
    if (!value || *value < lo || *value > hi || (hi_open && *value >= hi)) {
      fail(i, what, "a decimal number from " + trim(lo) + " to " + trim(hi) + (hi_open ? " (exclusive)" : ""));
      return;
    }
    out = value;
  }
  template <typename T>
  void integer(std::size_t i, std::string_view what, std::optional<T>& out, unsigned lo, unsigned hi) {
    if (at(i).empty()) {
      out.reset();
      return;
    }
    auto value = toUnsigned(at(i));
    if (!value || *value < lo || *value > hi) {
      fail(i, what, "an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
      return;
    }
    out = static_cast<T>(*value);
  }
  void hexDigit(std::size_t i, std::string_view what, std::optional<std::uint8_t>& out) {
    if (at(i).empty()) {
      out.reset();
      return;
    }
    if (at(i).size() != 1 || hexValue(at(i)[0]) < 0) {
      fail(i, what, "one hex digit");
      return;
    }
    out = static_cast<std::uint8_t>(hexValue(at(i)[0]));
  }
  // One character out of `allowed`.
  std::optional<char> letter(std::size_t i, std::string_view what, std::string_view allowed, bool optional_field) {
    const std::string_view text = at(i);
    if (text.empty() && optional_field) return std::nullopt;
    if (text.size() != 1 || allowed.find(text[0]) == std::string_view::npos) {
      std::string expected = "one of ";
      for (char c : allowed) expected += std::string(1, c) + " ";
      if (optional_field) expected += "or empty";
      fail(i, what, expected);
      return std::nullopt;
    }
    return text[0];
  }
  // A unit letter after a value: the letter, or empty.
  void unit(std::size_t i, std::string_view what, char letter_expected) {
    const std::string_view text = at(i);
    if (!text.empty() && !(text.size() == 1 && text[0] == letter_expected)) {
      fail(i, what, std::string("'") + letter_expected + "' or empty");
    }
  }

  void time(std::size_t i, std::optional<UtcTime>& out) {
    const std::string_view text = at(i);
    if (text.empty()) {
      out.reset();
      return;
    }
    const bool shaped = text.size() >= 6 && allDigits(text.substr(0, 6)) && (text.size() == 6 || text[6] == '.');
    const double second = shaped ? toDecimal(text.substr(4)).value_or(-1.0) : -1.0;
    const unsigned hour = shaped ? static_cast<unsigned>((text[0] - '0') * 10 + (text[1] - '0')) : 99;
    const unsigned minute = shaped ? static_cast<unsigned>((text[2] - '0') * 10 + (text[3] - '0')) : 99;
    if (second < 0.0 || hour > 23 || minute > 59 || second >= 61.0) {
      fail(i, "UTC time", "hhmmss or hhmmss.ss with hour < 24, minute < 60, second < 61");
      return;
    }
    out = UtcTime{static_cast<std::uint8_t>(hour), static_cast<std::uint8_t>(minute), second};
  }
  void date6(std::size_t i, std::optional<Date>& out) {
    const std::string_view text = at(i);
    if (text.empty()) {
      out.reset();
      return;
    }
    auto two = [&](std::size_t k) { return static_cast<unsigned>((text[k] - '0') * 10 + (text[k + 1] - '0')); };
    if (text.size() != 6 || !allDigits(text) || two(0) < 1 || two(0) > 31 || two(2) < 1 || two(2) > 12) {
      fail(i, "date", "ddmmyy with day 01-31 and month 01-12");
      return;
    }
    out = Date{static_cast<std::uint16_t>(2000 + two(4)), static_cast<std::uint8_t>(two(2)),
               static_cast<std::uint8_t>(two(0))};
  }
  // ddmm.mmm + N/S, or dddmm.mmm + E/W.
  void angle(std::size_t i, bool latitude, std::optional<double>& out) {
    const std::string_view text = at(i);
    const std::string_view side = at(i + 1);
    const std::string_view what = latitude ? "latitude" : "longitude";
    if (text.empty() && side.empty()) {
      out.reset();
      return;
    }
    const std::size_t degree_digits = latitude ? 2 : 3;
    const std::size_t dot = text.find('.');
    const std::size_t whole = dot == text.npos ? text.size() : dot;
    auto minutes = whole == degree_digits + 2 && allDigits(text.substr(0, degree_digits))
                       ? toDecimal(text.substr(degree_digits))
                       : std::nullopt;
    const double limit = latitude ? 90.0 : 180.0;
    if (!minutes || *minutes >= 60.0) {
      fail(i, what, latitude ? "ddmm.mmmm (2 degree digits, minutes < 60)" : "dddmm.mmmm (3 degree digits, minutes < 60)");
      return;
    }
    double degrees = 0;
    for (std::size_t k = 0; k < degree_digits; ++k) degrees = degrees * 10 + (text[k] - '0');
    degrees += *minutes / 60.0;
    if (degrees > limit) {
      fail(i, what, latitude ? "at most 90 degrees" : "at most 180 degrees");
      return;
    }
    auto hemisphere = letter(i + 1, latitude ? "N/S" : "E/W", latitude ? "NS" : "EW", false);
    if (!hemisphere) return;
    out = (*hemisphere == 'S' || *hemisphere == 'W') ? -degrees : degrees;
  }
  // value + E/W, east positive.
  void eastWest(std::size_t i, std::string_view what, std::optional<double>& out) {
    if (at(i).empty() && at(i + 1).empty()) {
      out.reset();
      return;
    }
    std::optional<double> magnitude;
    decimal(i, what, magnitude, 0.0, 180.0);
    auto side = letter(i + 1, "E/W", "EW", false);
    if (!magnitude || !side) {
      if (!magnitude) fail(i, what, "a decimal number from 0 to 180");
      return;
    }
    out = *side == 'W' ? -*magnitude : *magnitude;
  }
  void mode(std::size_t i, std::optional<ModeIndicator>& out) {
    if (auto c = letter(i, "mode indicator", "ADEFMNPRS", false)) out = static_cast<ModeIndicator>(*c);
  }

 private:
  static std::string trim(double v) {
    std::string text = std::to_string(v);
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
    return text;
  }

  const Fields& f_;
  std::string_view type_;
  std::string error_;
};

template <typename T>
Result<T> finish(const Reader& r, T value) {
  if (!r.ok()) return r.status();
  return value;
}

Result<Rmc> readRmc(const Fields& f, Talker talker) {
  Reader r(f, "RMC");
  Rmc s;
  s.talker = talker;
  if (!r.fieldCount({11, 12, 13}, "11 (NMEA 2.2), 12 (2.3) or 13 (4.1)")) return r.status();
  r.time(0, s.time);
  s.valid = r.letter(1, "status", "AV", false) == 'A';
  r.angle(2, true, s.latitude_deg);
  r.angle(4, false, s.longitude_deg);
  r.decimal(6, "speed over ground", s.speed_knots, 0.0, 1e6);
  r.decimal(7, "course over ground", s.course_true_deg, 0.0, 360.0, true);
  r.date6(8, s.date);
  r.eastWest(9, "magnetic variation", s.magnetic_variation_deg);
  if (f.count >= 12) r.mode(11, s.mode);
  if (f.count == 13) {
    if (auto c = r.letter(12, "navigational status", "SCUV", false)) {
      s.navigational_status = static_cast<NavigationalStatus>(*c);
    }
  }
  return finish(r, s);
}

Result<Gga> readGga(const Fields& f, Talker talker) {
  Reader r(f, "GGA");
  Gga s;
  s.talker = talker;
  if (!r.fieldCount({14}, "14")) return r.status();
  r.time(0, s.time);
  r.angle(1, true, s.latitude_deg);
  r.angle(3, false, s.longitude_deg);
  std::optional<std::uint8_t> quality;
  r.integer(5, "quality indicator", quality, 0, 8);
  if (!quality && r.ok()) r.fail(5, "quality indicator", "a digit 0-8");
  s.quality = static_cast<GgaQuality>(quality.value_or(0));
  r.integer(6, "satellites used", s.satellites_used, 0, 99);
  r.decimal(7, "HDOP", s.hdop, 0.0, 9999.0);
  r.decimal(8, "altitude", s.altitude_msl_m, -1e5, 1e7);
  r.unit(9, "altitude unit", 'M');
  r.decimal(10, "geoidal separation", s.geoid_separation_m, -1e4, 1e4);
  r.unit(11, "geoidal separation unit", 'M');
  r.decimal(12, "age of differential data", s.differential_age_s, 0.0, 1e6);
  r.integer(13, "differential station ID", s.station_id, 0, 1023);
  return finish(r, s);
}

Result<Gll> readGll(const Fields& f, Talker talker) {
  Reader r(f, "GLL");
  Gll s;
  s.talker = talker;
  if (!r.fieldCount({6, 7}, "6 (NMEA 2.2) or 7 (2.3 and later)")) return r.status();
  r.angle(0, true, s.latitude_deg);
  r.angle(2, false, s.longitude_deg);
  r.time(4, s.time);
  if (auto c = r.letter(5, "status", "ADV", false)) s.status = static_cast<GllStatus>(*c);
  if (f.count == 7) r.mode(6, s.mode);
  return finish(r, s);
}

Result<Gsa> readGsa(const Fields& f, Talker talker) {
  Reader r(f, "GSA");
  Gsa s;
  s.talker = talker;
  if (!r.fieldCount({17, 18}, "17, or 18 with the NMEA 4.1 system ID (12 satellite fields, empty when unused)")) {
    return r.status();
  }
  if (auto c = r.letter(0, "mode", "MA", false)) s.selection = static_cast<SelectionMode>(*c);
  std::optional<std::uint8_t> fix;
  r.integer(1, "fix", fix, 1, 3);
  if (!fix && r.ok()) r.fail(1, "fix", "1, 2 or 3");
  s.fix = static_cast<FixType>(fix.value_or(1));
  for (std::size_t i = 2; i < 2 + kGsaIdsPerSentence; ++i) {
    std::optional<std::uint8_t> id;
    r.integer(i, "satellite ID", id, 1, 255);
    if (id) s.addSatellite(*id);
  }
  r.decimal(14, "pDOP", s.pdop, 0.0, 9999.0);
  r.decimal(15, "hDOP", s.hdop, 0.0, 9999.0);
  r.decimal(16, "vDOP", s.vdop, 0.0, 9999.0);
  if (f.count == 18) r.hexDigit(17, "system ID", s.system_id);
  return finish(r, s);
}

Result<Gsv> readGsv(const Fields& f, Talker talker) {
  Reader r(f, "GSV");
  Gsv s;
  s.talker = talker;
  const std::size_t blocks = f.count >= 3 ? (f.count - 3) / 4 : 0;
  const std::size_t rest = f.count >= 3 ? (f.count - 3) % 4 : 0;
  if (f.count < 3 || blocks > kGsvSatellitesPerSentence || rest > 1) {
    r.fieldCount({}, "3 + 4 per satellite (at most 4), plus 1 for the NMEA 4.1 signal ID");
    return r.status();
  }
  std::optional<std::uint8_t> total, number, in_view;
  r.integer(0, "number of sentences", total, 1, 9);
  r.integer(1, "sentence number", number, 1, 9);
  r.integer(2, "satellites in view", in_view, 0, kMaxSatellites);
  if (r.ok() && (!total || !number || !in_view)) r.fail(!total ? 0 : !number ? 1 : 2, "count", "a number");
  if (r.ok() && *number > *total) r.fail(1, "sentence number", "at most the number of sentences");
  s.sentence_count = total.value_or(1);
  s.sentence_number = number.value_or(1);
  s.satellites_in_view = in_view.value_or(0);
  for (std::size_t b = 0; b < blocks; ++b) {
    SatelliteInView sat;
    std::optional<std::uint8_t> id;
    r.integer(3 + 4 * b, "satellite ID", id, 1, 255);
    if (!id && r.ok()) r.fail(3 + 4 * b, "satellite ID", "a satellite ID 1-255");
    sat.id = id.value_or(0);
    r.integer(4 + 4 * b, "elevation", sat.elevation_deg, 0, 90);
    r.integer(5 + 4 * b, "azimuth", sat.azimuth_deg, 0, 359);
    r.integer(6 + 4 * b, "SNR", sat.snr_dbhz, 0, 99);
    s.satellites[s.satellite_count++] = sat;
  }
  if (rest == 1) r.hexDigit(f.count - 1, "signal ID", s.signal_id);
  return finish(r, s);
}

Result<Hdg> readHdg(const Fields& f, Talker talker) {
  Reader r(f, "HDG");
  Hdg s;
  s.talker = talker;
  if (!r.fieldCount({5}, "5")) return r.status();
  r.decimal(0, "heading", s.heading_deg, 0.0, 360.0, true);
  r.eastWest(1, "deviation", s.deviation_deg);
  r.eastWest(3, "variation", s.variation_deg);
  return finish(r, s);
}

Result<Hdt> readHdt(const Fields& f, Talker talker) {
  Reader r(f, "HDT");
  Hdt s;
  s.talker = talker;
  if (!r.fieldCount({2}, "2")) return r.status();
  r.decimal(0, "heading", s.heading_deg, 0.0, 360.0, true);
  r.unit(1, "heading indicator", 'T');
  return finish(r, s);
}

Result<Ths> readThs(const Fields& f, Talker talker) {
  Reader r(f, "THS");
  Ths s;
  s.talker = talker;
  if (!r.fieldCount({2}, "2")) return r.status();
  r.decimal(0, "heading", s.heading_deg, 0.0, 360.0, true);
  if (auto c = r.letter(1, "mode", "AEMSV", false)) s.mode = static_cast<ThsMode>(*c);
  return finish(r, s);
}

Result<Vtg> readVtg(const Fields& f, Talker talker) {
  Reader r(f, "VTG");
  Vtg s;
  s.talker = talker;
  if (!r.fieldCount({8, 9}, "8 (NMEA 2.2) or 9 (2.3 and later)")) return r.status();
  r.decimal(0, "course over ground (true)", s.course_true_deg, 0.0, 360.0, true);
  r.unit(1, "true indicator", 'T');
  r.decimal(2, "course over ground (magnetic)", s.course_magnetic_deg, 0.0, 360.0, true);
  r.unit(3, "magnetic indicator", 'M');
  r.decimal(4, "speed (knots)", s.speed_knots, 0.0, 1e6);
  r.unit(5, "knots indicator", 'N');
  r.decimal(6, "speed (km/h)", s.speed_kmh, 0.0, 2e6);
  r.unit(7, "km/h indicator", 'K');
  if (f.count == 9) r.mode(8, s.mode);
  return finish(r, s);
}

Result<Zda> readZda(const Fields& f, Talker talker) {
  Reader r(f, "ZDA");
  Zda s;
  s.talker = talker;
  if (!r.fieldCount({6}, "6")) return r.status();
  r.time(0, s.time);
  std::optional<std::uint8_t> day, month;
  std::optional<std::uint16_t> year;
  r.integer(1, "day", day, 1, 31);
  r.integer(2, "month", month, 1, 12);
  r.integer(3, "year", year, 0, 9999);
  if (day && month && year) {
    s.date = Date{*year, *month, *day};
  } else if (r.ok() && (day || month || year)) {
    r.fail(day ? (month ? 3 : 2) : 1, "date", "day, month and year all given or all empty");
  }
  const std::string_view zone = r.at(4);
  if (!zone.empty()) {
    const bool negative = zone.front() == '-';
    auto magnitude = toUnsigned(negative || zone.front() == '+' ? zone.substr(1) : zone);
    if (!magnitude || *magnitude > 13) {
      r.fail(4, "local zone hours", "an integer from -13 to 13");
    } else {
      s.zone_hours = static_cast<std::int8_t>(negative ? -static_cast<int>(*magnitude) : static_cast<int>(*magnitude));
    }
  }
  r.integer(5, "local zone minutes", s.zone_minutes, 0, 59);
  return finish(r, s);
}

Result<Pashr> readPashr(const Fields& f) {
  Reader r(f, "PASHR");
  Pashr s;
  if (!r.fieldCount({10}, "10")) return r.status();
  r.time(0, s.time);
  r.decimal(1, "heading", s.heading_deg, 0.0, 360.0, true);
  r.unit(2, "heading indicator", 'T');
  r.decimal(3, "roll", s.roll_deg, -180.0, 180.0);
  r.decimal(4, "pitch", s.pitch_deg, -90.0, 90.0);
  r.decimal(5, "heave", s.heave_m, -1e4, 1e4);
  r.decimal(6, "roll accuracy", s.roll_accuracy_deg, 0.0, 1e6);
  r.decimal(7, "pitch accuracy", s.pitch_accuracy_deg, 0.0, 1e6);
  r.decimal(8, "heading accuracy", s.heading_accuracy_deg, 0.0, 1e6);
  r.integer(9, "GNSS quality", s.gnss_quality, 0, 2);
  return finish(r, s);
}

// The talker and type of an address like "GPRMC"; PASHR has no talker.
struct Address {
  Talker talker = Talker::kGps;
  SentenceType type = SentenceType::kRmc;
};
Result<Address> readAddress(std::string_view address) {
  if (address == "PASHR") return Address{Talker::kGps, SentenceType::kPashr};
  if (address.size() != 5) {
    return Status::Error("sentence address " + quoted(address) +
                         " is not a talker ID and a sentence type (\"GPRMC\") or PASHR");
  }
  auto talker = talkerFromId(address.substr(0, 2));
  if (!talker) {
    return Status::Error("talker ID " + quoted(address.substr(0, 2)) + " is not one of GP, GL, GA, GB, GQ, GN");
  }
  const std::string_view type = address.substr(2);
  for (std::size_t i = 0; i + 1 < kSentenceNames.size(); ++i) {
    if (kSentenceNames[i] == type) return Address{*talker, static_cast<SentenceType>(i)};
  }
  return Status::Error("sentence type " + quoted(type) +
                       " is not one vnstack reads; expected RMC, GGA, GLL, GSA, GSV, HDG, HDT, THS, VTG, ZDA or PASHR");
}

Result<Sentence> readSentence(const Fields& f, const Address& a) {
  auto wrap = [](auto result) -> Result<Sentence> {
    if (!result.ok()) return result.status();
    return Sentence(std::move(result).value());
  };
  switch (a.type) {
    case SentenceType::kRmc: return wrap(readRmc(f, a.talker));
    case SentenceType::kGga: return wrap(readGga(f, a.talker));
    case SentenceType::kGll: return wrap(readGll(f, a.talker));
    case SentenceType::kGsa: return wrap(readGsa(f, a.talker));
    case SentenceType::kGsv: return wrap(readGsv(f, a.talker));
    case SentenceType::kHdg: return wrap(readHdg(f, a.talker));
    case SentenceType::kHdt: return wrap(readHdt(f, a.talker));
    case SentenceType::kThs: return wrap(readThs(f, a.talker));
    case SentenceType::kVtg: return wrap(readVtg(f, a.talker));
    case SentenceType::kZda: return wrap(readZda(f, a.talker));
    case SentenceType::kPashr: return wrap(readPashr(f));
  }
  return Status::Error("unknown sentence type");
}

// Parses `text` as the one type `T` a parseXxx function asks for.
template <typename T>
Result<T> parseAs(std::string_view text, SentenceType want) {
  auto fields = split(text);
  if (!fields.ok()) return fields.status();
  auto address = readAddress(fields->address);
  if (!address.ok()) return address.status();
  if (address->type != want) {
    return Status::Error("sentence is " + std::string(sentenceName(address->type)) + "; expected " +
                         std::string(sentenceName(want)));
  }
  auto sentence = readSentence(*fields, *address);
  if (!sentence.ok()) return sentence.status();
  return std::get<T>(std::move(sentence).value());
}

}  // namespace

std::string_view talkerId(Talker talker) { return kTalkerIds[static_cast<std::size_t>(talker)]; }

std::optional<Talker> talkerFromId(std::string_view id) {
  for (std::size_t i = 0; i < kTalkerIds.size(); ++i) {
    if (kTalkerIds[i] == id) return static_cast<Talker>(i);
  }
  return std::nullopt;
}

std::string_view sentenceName(SentenceType type) { return kSentenceNames[static_cast<std::size_t>(type)]; }

SentenceType sentenceType(const Sentence& sentence) { return static_cast<SentenceType>(sentence.index()); }

bool Gsa::addSatellite(std::uint8_t id) {
  if (id_count >= kMaxSatellites) return false;
  ids[id_count++] = id;
  return true;
}

bool Gsa::operator==(const Gsa& o) const {
  const auto a = satellites(), b = o.satellites();
  return talker == o.talker && selection == o.selection && fix == o.fix && pdop == o.pdop && hdop == o.hdop &&
         vdop == o.vdop && system_id == o.system_id && std::equal(a.begin(), a.end(), b.begin(), b.end());
}

Status appendGsa(Gsa& into, const Gsa& next) {
  if (next.talker != into.talker || next.selection != into.selection || next.fix != into.fix ||
      next.pdop != into.pdop || next.hdop != into.hdop || next.vdop != into.vdop || next.system_id != into.system_id) {
    return Status::Error("GSA continuation differs from the first line in talker, mode, fix, DOPs or system ID; "
                         "it belongs to another fix");
  }
  if (into.id_count + next.id_count > kMaxSatellites) {
    return Status::Error("GSA set would list " + std::to_string(into.id_count + next.id_count) +
                         " satellites; at most " + std::to_string(kMaxSatellites) + " are kept");
  }
  for (std::uint8_t id : next.satellites()) into.addSatellite(id);
  return Status::Ok();
}

bool Gsv::operator==(const Gsv& o) const {
  return talker == o.talker && sentence_count == o.sentence_count && sentence_number == o.sentence_number &&
         satellites_in_view == o.satellites_in_view && signal_id == o.signal_id &&
         satellite_count == o.satellite_count &&
         std::equal(satellites.begin(), satellites.begin() + std::min<std::size_t>(satellite_count, 4),
                    o.satellites.begin());
}

bool SkyView::add(const SatelliteInView& satellite) {
  if (count >= kMaxSatellites) return false;
  satellites[count++] = satellite;
  return true;
}

Gsv SkyView::sentence(std::size_t number) const {
  Gsv s;
  s.talker = talker;
  s.sentence_count = static_cast<std::uint8_t>(sentenceCount());
  s.sentence_number = static_cast<std::uint8_t>(number);
  s.satellites_in_view = count;
  s.signal_id = signal_id;
  for (std::size_t i = (number - 1) * 4; i < count && s.satellite_count < 4; ++i) {
    s.satellites[s.satellite_count++] = satellites[i];
  }
  return s;
}

bool SkyView::operator==(const SkyView& o) const {
  return talker == o.talker && count == o.count && signal_id == o.signal_id &&
         std::equal(satellites.begin(), satellites.begin() + count, o.satellites.begin());
}

Status GsvAssembler::add(const Gsv& s) {
  if (s.sentence_number == 1) {
    reset();
    view_.talker = s.talker;
    view_.signal_id = s.signal_id;
    sentence_count_ = s.sentence_count;
    in_view_ = s.satellites_in_view;
  } else if (complete_ || sentence_count_ == 0 || s.sentence_number != expected_next_) {
    const unsigned expected = complete_ || sentence_count_ == 0 ? 1u : expected_next_;
    reset();
    return Status::Error("GSV sentence " + std::to_string(s.sentence_number) + " arrived; expected sentence " +
                         std::to_string(expected) + " (set dropped)");
  } else if (s.sentence_count != sentence_count_ || s.satellites_in_view != in_view_ || s.talker != view_.talker ||
             s.signal_id != view_.signal_id) {
    reset();
    return Status::Error("GSV sentence " + std::to_string(s.sentence_number) +
                         " disagrees with sentence 1 on the sentence count, satellites in view, talker or signal ID");
  }
  for (std::size_t i = 0; i < s.satellite_count; ++i) {
    if (!view_.add(s.satellites[i])) {
      reset();
      return Status::Error("GSV set lists more than " + std::to_string(kMaxSatellites) + " satellites");
    }
  }
  expected_next_ = static_cast<std::uint8_t>(s.sentence_number + 1);
  if (s.sentence_number == sentence_count_) {
    if (view_.count != in_view_) {
      const unsigned listed = view_.count;
      reset();
      return Status::Error("GSV set lists " + std::to_string(listed) + " satellites but says " +
                           std::to_string(in_view_) + " are in view");
    }
    complete_ = true;
  }
  return Status::Ok();
}

void GsvAssembler::reset() {
  view_ = SkyView{};
  expected_next_ = 1;
  sentence_count_ = 0;
  in_view_ = 0;
  complete_ = false;
}

// ---------------------------------------------------------------- formatting

Result<std::size_t> formatSentence(const Rmc& s, std::span<char> out) {
  Writer w(out, "RMC");
  w.begin(s.talker, "RMC");
  w.comma();
  w.time(s.time);
  w.comma();
  w.put(s.valid ? 'A' : 'V');
  w.comma();
  w.angle(s.latitude_deg, true);
  w.comma();
  w.angle(s.longitude_deg, false);
  w.comma();
  w.number(s.speed_knots, 3, "speed over ground", 0.0, 1e6);
  w.comma();
  w.heading(s.course_true_deg, "course over ground");
  w.comma();
  if (s.date && w.dateValid(*s.date, 2000, 2099)) {
    w.digits(s.date->day, 2);
    w.digits(s.date->month, 2);
    w.digits(s.date->year % 100u, 2);
  }
  w.comma();
  w.eastWest(s.magnetic_variation_deg, "magnetic variation");
  if (s.mode) {
    w.comma();
    w.put(static_cast<char>(*s.mode));
    if (s.navigational_status) {
      w.comma();
      w.put(static_cast<char>(*s.navigational_status));
    }
  } else if (s.navigational_status) {
    w.fail("navigational status", "is set without a mode indicator; NMEA 4.1 puts it after the mode");
  }
  w.end();
  return w.result();
}

Result<std::size_t> formatSentence(const Gga& s, std::span<char> out) {
  Writer w(out, "GGA");
  w.begin(s.talker, "GGA");
  w.comma();
  w.time(s.time);
  w.comma();
  w.angle(s.latitude_deg, true);
  w.comma();
  w.angle(s.longitude_deg, false);
  w.comma();
  w.integer(static_cast<unsigned>(s.quality), 1, "quality indicator", 0, 8);
  w.comma();
  w.integer(widen(s.satellites_used), 2, "satellites used", 0, 99);
  w.comma();
  w.number(s.hdop, 2, "HDOP", 0.0, 9999.0);
  w.comma();
  w.number(s.altitude_msl_m, 3, "altitude", -1e5, 1e7);
  w.put(",M,");
  w.number(s.geoid_separation_m, 3, "geoidal separation", -1e4, 1e4);
  w.put(",M,");
  w.number(s.differential_age_s, 1, "age of differential data", 0.0, 1e6);
  w.comma();
  w.integer(widen(s.station_id), 4, "differential station ID", 0, 1023);
  w.end();
  return w.result();
}

Result<std::size_t> formatSentence(const Gll& s, std::span<char> out) {
  Writer w(out, "GLL");
  w.begin(s.talker, "GLL");
  w.comma();
  w.angle(s.latitude_deg, true);
  w.comma();
  w.angle(s.longitude_deg, false);
  w.comma();
  w.time(s.time);
  w.comma();
  w.put(static_cast<char>(s.status));
  if (s.mode) {
    w.comma();
    w.put(static_cast<char>(*s.mode));
  }
  w.end();
  return w.result();
}

Result<std::size_t> formatSentence(const Gsa& s, std::span<char> out) {
  Writer w(out, "GSA");
  if (s.id_count > kMaxSatellites) w.fail("satellite count", "exceeds " + std::to_string(kMaxSatellites));
  for (std::size_t line = 0; line < s.sentenceCount(); ++line) writeGsaLine(w, s, line * kGsaIdsPerSentence);
  return w.result();
}

Result<std::size_t> formatSentence(const Gsv& s, std::span<char> out) {
  Writer w(out, "GSV");
  writeGsv(w, s);
  return w.result();
}

Result<std::size_t> formatSkyView(const SkyView& view, std::span<char> out) {
  Writer w(out, "GSV");
  if (view.count > kMaxSatellites) w.fail("satellite count", "exceeds " + std::to_string(kMaxSatellites));
  for (std::size_t n = 1; n <= view.sentenceCount(); ++n) writeGsv(w, view.sentence(n));
  return w.result();
}

Result<std::size_t> formatSentence(const Hdg& s, std::span<char> out) {
  Writer w(out, "HDG");
  w.begin(s.talker, "HDG");
  w.comma();
  w.heading(s.heading_deg, "heading");
  w.comma();
  w.eastWest(s.deviation_deg, "deviation");
  w.comma();
  w.eastWest(s.variation_deg, "variation");
  w.end();
  return w.result();
}

Result<std::size_t> formatSentence(const Hdt& s, std::span<char> out) {
  Writer w(out, "HDT");
  w.begin(s.talker, "HDT");
  w.comma();
  w.heading(s.heading_deg, "heading");
  w.put(",T");
  w.end();
  return w.result();
}

Result<std::size_t> formatSentence(const Ths& s, std::span<char> out) {
  Writer w(out, "THS");
  w.begin(s.talker, "THS");
  w.comma();
  w.heading(s.heading_deg, "heading");
  w.comma();
  w.put(static_cast<char>(s.mode));
  w.end();
  return w.result();
}

Result<std::size_t> formatSentence(const Vtg& s, std::span<char> out) {
  Writer w(out, "VTG");
  w.begin(s.talker, "VTG");
  w.comma();
  w.heading(s.course_true_deg, "course over ground (true)");
  w.put(",T,");
  w.heading(s.course_magnetic_deg, "course over ground (magnetic)");
  w.put(",M,");
  w.number(s.speed_knots, 3, "speed (knots)", 0.0, 1e6);
  w.put(",N,");
  w.number(s.speed_kmh, 3, "speed (km/h)", 0.0, 2e6);
  w.put(",K");
  if (s.mode) {
    w.comma();
    w.put(static_cast<char>(*s.mode));
  }
  w.end();
  return w.result();
}

Result<std::size_t> formatSentence(const Zda& s, std::span<char> out) {
  Writer w(out, "ZDA");
  w.begin(s.talker, "ZDA");
  w.comma();
  w.time(s.time);
  w.comma();
  if (s.date && w.dateValid(*s.date, 0, 9999)) {
    w.digits(s.date->day, 2);
    w.comma();
    w.digits(s.date->month, 2);
    w.comma();
    w.digits(s.date->year, 4);
  } else {
    w.put(",,");
  }
  w.comma();
  if (s.zone_hours) {
    if (*s.zone_hours < -13 || *s.zone_hours > 13) {
      w.fail("local zone hours", "is " + std::to_string(*s.zone_hours) + "; expected -13 to 13");
    } else {
      if (*s.zone_hours < 0) w.put('-');
      w.digits(static_cast<unsigned>(*s.zone_hours < 0 ? -*s.zone_hours : *s.zone_hours), 2);
    }
  }
  w.comma();
  w.integer(widen(s.zone_minutes), 2, "local zone minutes", 0, 59);
  w.end();
  return w.result();
}

Result<std::size_t> formatSentence(const Pashr& s, std::span<char> out) {
  Writer w(out, "PASHR");
  w.begin("PASHR");
  w.comma();
  w.time(s.time);
  w.comma();
  w.heading(s.heading_deg, "heading");
  w.put(",T,");
  w.number(s.roll_deg, 2, "roll", -180.0, 180.0, true);
  w.comma();
  w.number(s.pitch_deg, 2, "pitch", -90.0, 90.0, true);
  w.comma();
  w.number(s.heave_m, 2, "heave", -1e4, 1e4, true);
  w.comma();
  w.number(s.roll_accuracy_deg, 3, "roll accuracy", 0.0, 1e6);
  w.comma();
  w.number(s.pitch_accuracy_deg, 3, "pitch accuracy", 0.0, 1e6);
  w.comma();
  w.number(s.heading_accuracy_deg, 3, "heading accuracy", 0.0, 1e6);
  w.comma();
  w.integer(widen(s.gnss_quality), 1, "GNSS quality", 0, 2);
  w.end();
  return w.result();
}

Result<std::size_t> formatSentence(const Sentence& s, std::span<char> out) {
  return std::visit([out](const auto& sentence) { return formatSentence(sentence, out); }, s);
}

// ---------------------------------------------------------------- parsing

Result<Sentence> parseSentence(std::string_view text) {
  auto fields = split(text);
  if (!fields.ok()) return fields.status();
  auto address = readAddress(fields->address);
  if (!address.ok()) return address.status();
  return readSentence(*fields, *address);
}

Result<Rmc> parseRmc(std::string_view text) { return parseAs<Rmc>(text, SentenceType::kRmc); }
Result<Gga> parseGga(std::string_view text) { return parseAs<Gga>(text, SentenceType::kGga); }
Result<Gll> parseGll(std::string_view text) { return parseAs<Gll>(text, SentenceType::kGll); }
Result<Gsa> parseGsa(std::string_view text) { return parseAs<Gsa>(text, SentenceType::kGsa); }
Result<Gsv> parseGsv(std::string_view text) { return parseAs<Gsv>(text, SentenceType::kGsv); }
Result<Hdg> parseHdg(std::string_view text) { return parseAs<Hdg>(text, SentenceType::kHdg); }
Result<Hdt> parseHdt(std::string_view text) { return parseAs<Hdt>(text, SentenceType::kHdt); }
Result<Ths> parseThs(std::string_view text) { return parseAs<Ths>(text, SentenceType::kThs); }
Result<Vtg> parseVtg(std::string_view text) { return parseAs<Vtg>(text, SentenceType::kVtg); }
Result<Zda> parseZda(std::string_view text) { return parseAs<Zda>(text, SentenceType::kZda); }
Result<Pashr> parsePashr(std::string_view text) { return parseAs<Pashr>(text, SentenceType::kPashr); }

}  // namespace vn::protocol::nmea
