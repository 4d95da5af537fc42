// TSS1 (manual 7.3.11): the fixed-width heave/roll/pitch sentence of motion
// sensors, 27 characters with CR LF and no checksum:
//
//   :XXAAAA MHHHHQMRRRR MPPPP<CR><LF>
//    |  |    |   || |     `- pitch, 0.01 deg, sign ' ' or '-'
//    |  |    |   || `- roll, 0.01 deg
//    |  |    |   |`- status flag
//    |  |    `- heave, cm
//    |  `- vertical acceleration, 4 hex digits two's complement, 0.000625 m/s^2
//    `- horizontal acceleration, 2 hex digits, 0.03835 m/s^2
//
// Values are SI/degrees here; formatting rounds to the sentence's units.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

#include "vn/protocol/status.h"

namespace vn::protocol::tss1 {

inline constexpr std::size_t kSentenceLength = 27;  // CR LF included
inline constexpr double kHorizontalAccelLsb = 0.03835;  // m/s^2 per count, 0-255
inline constexpr double kVerticalAccelLsb = 0.000625;   // m/s^2 per count, -32768..32767
inline constexpr double kHeaveLsb = 0.01;               // m per count, -9999..9999
inline constexpr double kAngleLsb = 0.01;               // deg per count, -9000..9000

// The two flags the manual lists.
enum class StatusFlag : char {
  kHeadingAidedUnstable = 'h',  // heading aided mode but unstable data
  kFullAidedStable = 'F',       // full aided mode and stable data
};

struct Tss1 {
  double horizontal_accel_mps2 = 0;  // 0 to 9.779 (255 counts; the manual's "0-9.81" exceeds 2 hex digits)
  double vertical_accel_mps2 = 0;    // -20.48 to 20.479
  double heave_m = 0;                // -99.99 to 99.99
  StatusFlag status = StatusFlag::kFullAidedStable;
  double roll_deg = 0;               // -90 to 90
  double pitch_deg = 0;              // -90 to 90
  friend bool operator==(const Tss1&, const Tss1&) = default;
};

// Writes exactly kSentenceLength characters; refuses a value that does not
// fit its field (naming the field and its range) and a short buffer.
Result<std::size_t> formatTss1(const Tss1& sentence, std::span<char> out);

// Reads one sentence, with or without CR LF; hex digits in either case.
Result<Tss1> parseTss1(std::string_view text);

}  // namespace vn::protocol::tss1
