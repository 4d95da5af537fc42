#include "vn/protocol/tss1.h"

#include <cmath>
#include <string>

namespace vn::protocol::tss1 {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// Rounds value / lsb to a count in [lo, hi], or explains why it does not fit.
Status toCount(double value, double lsb, long lo, long hi, const char* what, const char* unit, long& count) {
  const double scaled = value / lsb;
  if (!std::isfinite(value) || std::llround(scaled) < lo || std::llround(scaled) > hi) {
    return Status::Error("TSS1 " + std::string(what) + " is " + std::to_string(value) + " " + unit + "; expected " +
                         std::to_string(static_cast<double>(lo) * lsb) + " to " +
                         std::to_string(static_cast<double>(hi) * lsb));
  }
  count = static_cast<long>(std::llround(scaled));
  return Status::Ok();
}

void putSigned4(char* out, long count) {
  out[0] = count < 0 ? '-' : ' ';
  unsigned long magnitude = static_cast<unsigned long>(count < 0 ? -count : count);
  for (int i = 4; i >= 1; --i) {
    out[i] = static_cast<char>('0' + magnitude % 10);
    magnitude /= 10;
  }
}

// Sign (' ' or '-') and four decimal digits.
bool readSigned4(std::string_view text, long& count) {
  if (text.size() != 5 || (text[0] != ' ' && text[0] != '-')) return false;
  long value = 0;
  for (std::size_t i = 1; i < 5; ++i) {
    if (text[i] < '0' || text[i] > '9') return false;
    value = value * 10 + (text[i] - '0');
  }
  count = text[0] == '-' ? -value : value;
  return true;
}

Status fieldError(std::string_view what, std::string_view got, std::string_view expected) {
  return Status::Error("TSS1 " + std::string(what) + " is '" + std::string(got) + "'; expected " +
                       std::string(expected));
}

}  // namespace

Result<std::size_t> formatTss1(const Tss1& s, std::span<char> out) {
  long horizontal = 0, vertical = 0, heave = 0, roll = 0, pitch = 0;
  for (Status status : {
           toCount(s.horizontal_accel_mps2, kHorizontalAccelLsb, 0, 255, "horizontal acceleration", "m/s^2", horizontal),
           toCount(s.vertical_accel_mps2, kVerticalAccelLsb, -32768, 32767, "vertical acceleration", "m/s^2", vertical),
           toCount(s.heave_m, kHeaveLsb, -9999, 9999, "heave", "m", heave),
           toCount(s.roll_deg, kAngleLsb, -9000, 9000, "roll", "deg", roll),
           toCount(s.pitch_deg, kAngleLsb, -9000, 9000, "pitch", "deg", pitch)}) {
    if (!status.ok()) return status;
  }
  if (s.status != StatusFlag::kHeadingAidedUnstable && s.status != StatusFlag::kFullAidedStable) {
    return Status::Error("TSS1 status flag is '" + std::string(1, static_cast<char>(s.status)) +
                         "'; expected 'h' (heading aided, unstable) or 'F' (full aided, stable)");
  }
  if (out.size() < kSentenceLength) {
    return Status::Error("output buffer holds " + std::to_string(out.size()) + " characters; TSS1 needs 27");
  }
  char* p = out.data();
  p[0] = ':';
  p[1] = kHex[(horizontal >> 4) & 0xF];
  p[2] = kHex[horizontal & 0xF];
  const unsigned twos = static_cast<unsigned>(vertical) & 0xFFFFu;  // two's complement in 16 bits
  for (int i = 0; i < 4; ++i) p[3 + i] = kHex[(twos >> (12 - 4 * i)) & 0xF];
  p[7] = ' ';
  putSigned4(p + 8, heave);
  p[13] = static_cast<char>(s.status);
  putSigned4(p + 14, roll);
  p[19] = ' ';
  putSigned4(p + 20, pitch);
  p[25] = '\r';
  p[26] = '\n';
  return kSentenceLength;
}

Result<Tss1> parseTss1(std::string_view text) {
  if (text.ends_with("\r\n")) text.remove_suffix(2);
  if (text.size() != kSentenceLength - 2) {
    return Status::Error("TSS1 sentence has " + std::to_string(text.size()) +
                         " characters before CR LF; expected 25 (\":XXAAAA MHHHHQMRRRR MPPPP\")");
  }
  if (text[0] != ':') return fieldError("start of packet", text.substr(0, 1), "':'");
  int digits[6];
  for (int i = 0; i < 6; ++i) {
    digits[i] = hexValue(text[1 + i]);
    if (digits[i] < 0) {
      return fieldError(i < 2 ? "horizontal acceleration" : "vertical acceleration",
                        i < 2 ? text.substr(1, 2) : text.substr(3, 4), "hex digits");
    }
  }
  if (text[7] != ' ') return fieldError("separator after the accelerations", text.substr(7, 1), "' '");
  if (text[19] != ' ') return fieldError("separator before pitch", text.substr(19, 1), "' '");
  Tss1 s;
  s.horizontal_accel_mps2 = (digits[0] * 16 + digits[1]) * kHorizontalAccelLsb;
  const int raw = ((digits[2] * 16 + digits[3]) * 16 + digits[4]) * 16 + digits[5];
  s.vertical_accel_mps2 = (raw >= 0x8000 ? raw - 0x10000 : raw) * kVerticalAccelLsb;
  long heave = 0, roll = 0, pitch = 0;
  if (!readSigned4(text.substr(8, 5), heave)) {
    return fieldError("heave", text.substr(8, 5), "a sign (' ' or '-') and 4 digits of cm");
  }
  if (text[13] != 'h' && text[13] != 'F') {
    return fieldError("status flag", text.substr(13, 1), "'h' (heading aided, unstable) or 'F' (full aided, stable)");
  }
  if (!readSigned4(text.substr(14, 5), roll) || roll < -9000 || roll > 9000) {
    return fieldError("roll", text.substr(14, 5), "a sign (' ' or '-') and 4 digits of 0.01 deg, within 90 deg");
  }
  if (!readSigned4(text.substr(20, 5), pitch) || pitch < -9000 || pitch > 9000) {
    return fieldError("pitch", text.substr(20, 5), "a sign (' ' or '-') and 4 digits of 0.01 deg, within 90 deg");
  }
  s.heave_m = static_cast<double>(heave) * kHeaveLsb;
  s.status = static_cast<StatusFlag>(text[13]);
  s.roll_deg = static_cast<double>(roll) * kAngleLsb;
  s.pitch_deg = static_cast<double>(pitch) * kAngleLsb;
  return s;
}

}  // namespace vn::protocol::tss1
