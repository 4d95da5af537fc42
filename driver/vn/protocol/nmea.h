// NMEA 0183 sentences the VN-200 sends (manual 7.3, selected by registers
// 101/102; see nmea_output.h): typed structs, formatting exactly as the
// manual's examples, and parsing of any valid NMEA formatting of them.
//
// Formatting writes "$...*hh\r\n" into a caller's buffer and never
// allocates.  Parsing reads one sentence (with or without the trailing CR LF),
// verifies its checksum (the XOR of the bytes between '$' and '*'), and never
// allocates on success.  Empty NMEA fields are std::nullopt.  Field numbers in
// error messages are the manual's (field 1 is the header).
//
// Precision written, from the manual's examples: time hhmmss.ss; latitude
// ddmm.mmmmmm and longitude dddmm.mmmmmm; headings, courses, DOPs and
// magnetic variation 2 decimals; speeds, altitude, geoid separation and
// PASHR accuracies 3 decimals; PASHR roll/pitch/heave signed with 2 decimals.
// VN-200 sentences can exceed NMEA's 82-character limit (the RMC example is
// 83 with CR LF); neither side enforces it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <variant>

#include "vn/protocol/status.h"

namespace vn::protocol::nmea {

// The two-letter talker ID before the sentence type.  Every VN-200 example
// uses GP; the others are NMEA's constellation IDs.  PASHR is proprietary and
// has none.
enum class Talker : std::uint8_t { kGps, kGlonass, kGalileo, kBeidou, kQzss, kMultiGnss };
std::string_view talkerId(Talker talker);  // "GP", "GL", "GA", "GB", "GQ", "GN"
std::optional<Talker> talkerFromId(std::string_view id);

enum class SentenceType : std::uint8_t { kRmc, kGga, kGll, kGsa, kGsv, kHdg, kHdt, kThs, kVtg, kZda, kPashr };
std::string_view sentenceName(SentenceType type);  // "RMC", ..., "PASHR"

struct UtcTime {
  std::uint8_t hour = 0;    // 0-23
  std::uint8_t minute = 0;  // 0-59
  double second = 0;        // [0, 61): 60.xx is a leap second; written to 0.01 s, never rounded up into 61
  friend bool operator==(const UtcTime&, const UtcTime&) = default;
};

struct Date {
  std::uint16_t year = 2000;  // RMC's two-digit year is 2000 + yy
  std::uint8_t month = 1;     // 1-12
  std::uint8_t day = 1;       // 1-31
  friend bool operator==(const Date&, const Date&) = default;
};

// NMEA 2.3+ positioning mode (RMC, GLL, VTG).
enum class ModeIndicator : char {
  kAutonomous = 'A',
  kDifferential = 'D',
  kEstimated = 'E',  // dead reckoning
  kFloatRtk = 'F',
  kManual = 'M',
  kNotValid = 'N',
  kPrecise = 'P',
  kRtk = 'R',
  kSimulator = 'S',
};

// 7.3.1 RMC.
enum class NavigationalStatus : char { kSafe = 'S', kCaution = 'C', kUnsafe = 'U', kNotValid = 'V' };
struct Rmc {
  Talker talker = Talker::kGps;
  std::optional<UtcTime> time;
  bool valid = false;                            // status A / V
  std::optional<double> latitude_deg;            // north positive
  std::optional<double> longitude_deg;           // east positive
  std::optional<double> speed_knots;             // over ground
  std::optional<double> course_true_deg;         // over ground, [0, 360)
  std::optional<Date> date;                      // year 2000-2099
  std::optional<double> magnetic_variation_deg;  // east positive
  std::optional<ModeIndicator> mode;             // absent before NMEA 2.3
  std::optional<NavigationalStatus> navigational_status;  // NMEA 4.1; needs `mode`
  friend bool operator==(const Rmc&, const Rmc&) = default;
};

// 7.3.2 GGA.
enum class GgaQuality : std::uint8_t {
  kInvalid = 0, kGps = 1, kDifferential = 2, kPps = 3, kRtk = 4, kFloatRtk = 5, kEstimated = 6, kManual = 7,
  kSimulator = 8,
};
struct Gga {
  Talker talker = Talker::kGps;
  std::optional<UtcTime> time;
  std::optional<double> latitude_deg;
  std::optional<double> longitude_deg;
  GgaQuality quality = GgaQuality::kInvalid;
  std::optional<std::uint8_t> satellites_used;   // written as 2 digits
  std::optional<double> hdop;
  std::optional<double> altitude_msl_m;
  std::optional<double> geoid_separation_m;      // geoid above ellipsoid
  std::optional<double> differential_age_s;      // empty on the VN-200; written with 1 decimal
  std::optional<std::uint16_t> station_id;       // 0-1023, written as 4 digits ("0000")
  friend bool operator==(const Gga&, const Gga&) = default;
};

// 7.3.3 GLL.  The manual lists D (differential) besides NMEA's A and V.
enum class GllStatus : char { kValid = 'A', kDifferential = 'D', kInvalid = 'V' };
struct Gll {
  Talker talker = Talker::kGps;
  std::optional<double> latitude_deg;
  std::optional<double> longitude_deg;
  std::optional<UtcTime> time;
  GllStatus status = GllStatus::kInvalid;
  std::optional<ModeIndicator> mode;  // absent before NMEA 2.3
  friend bool operator==(const Gll&, const Gll&) = default;
};

// 7.3.4 GSA.  One fix's active satellites; a sentence lists 12, so more take
// several sentences that repeat the mode, fix and DOPs (the manual's
// 13-satellite sample prints 2 lines).
inline constexpr std::size_t kMaxSatellites = 36;  // 9 GSV sentences of 4, 3 GSA sentences of 12
inline constexpr std::size_t kGsaIdsPerSentence = 12;
enum class SelectionMode : char { kManual = 'M', kAutomatic = 'A' };
enum class FixType : std::uint8_t { kNone = 1, k2d = 2, k3d = 3 };
struct Gsa {
  Talker talker = Talker::kGps;
  SelectionMode selection = SelectionMode::kAutomatic;
  FixType fix = FixType::kNone;
  std::array<std::uint8_t, kMaxSatellites> ids{};  // satellite IDs 1-99 ("01-32 GNSS, 33-64 SBAS")
  std::uint8_t id_count = 0;
  std::optional<double> pdop, hdop, vdop;
  std::optional<std::uint8_t> system_id;  // NMEA 4.1 (manual: "1 = L1 C/A"); one hex digit

  std::span<const std::uint8_t> satellites() const { return {ids.data(), id_count}; }
  // False when the list is full.
  bool addSatellite(std::uint8_t id);
  std::size_t sentenceCount() const { return id_count <= kGsaIdsPerSentence ? 1 : (id_count + 11) / 12; }
  bool operator==(const Gsa& other) const;
};
// Adds the satellites of a parsed continuation line to `into`; refuses a line
// whose mode, fix, DOPs or system differ (it belongs to another fix).
Status appendGsa(Gsa& into, const Gsa& continuation);

// 7.3.5 GSV.  One sentence carries up to 4 satellites; SkyView is the whole
// set, GsvAssembler puts parsed sentences back together.
struct SatelliteInView {
  std::uint8_t id = 0;
  std::optional<std::uint8_t> elevation_deg;   // 0-90
  std::optional<std::uint16_t> azimuth_deg;    // 0-359
  std::optional<std::uint8_t> snr_dbhz;        // 0-99; empty when not tracked
  friend bool operator==(const SatelliteInView&, const SatelliteInView&) = default;
};
inline constexpr std::size_t kGsvSatellitesPerSentence = 4;
struct Gsv {
  Talker talker = Talker::kGps;
  std::uint8_t sentence_count = 1;   // 1-9
  std::uint8_t sentence_number = 1;  // 1-sentence_count
  std::uint8_t satellites_in_view = 0;
  std::array<SatelliteInView, kGsvSatellitesPerSentence> satellites{};
  std::uint8_t satellite_count = 0;  // in this sentence
  std::optional<std::uint8_t> signal_id;  // NMEA 4.1 (manual: "1 = L1 C/A"); one hex digit
  bool operator==(const Gsv& other) const;
};
struct SkyView {
  Talker talker = Talker::kGps;
  std::array<SatelliteInView, kMaxSatellites> satellites{};
  std::uint8_t count = 0;
  std::optional<std::uint8_t> signal_id;

  bool add(const SatelliteInView& satellite);  // false when full
  std::size_t sentenceCount() const { return count == 0 ? 1 : (count + 3) / 4; }
  // Sentence `number` (1-based) of the set.
  Gsv sentence(std::size_t number) const;
  bool operator==(const SkyView& other) const;
};
class GsvAssembler {
 public:
  // Takes the next sentence of a set; sentence 1 starts a new set.  Refuses a
  // sentence out of order or that disagrees with the earlier ones.
  Status add(const Gsv& sentence);
  bool complete() const { return complete_; }
  const SkyView& skyView() const { return view_; }
  void reset();

 private:
  SkyView view_;
  std::uint8_t expected_next_ = 1;
  std::uint8_t sentence_count_ = 0;
  std::uint8_t in_view_ = 0;
  bool complete_ = false;
};

// HDG (register bit 8; 7.3 gives no format): NMEA's magnetic sensor heading
// with deviation and variation, written like HDT.
struct Hdg {
  Talker talker = Talker::kGps;
  std::optional<double> heading_deg;    // magnetic sensor heading, [0, 360)
  std::optional<double> deviation_deg;  // east positive
  std::optional<double> variation_deg;  // east positive
  friend bool operator==(const Hdg&, const Hdg&) = default;
};

// 7.3.6 HDT.
struct Hdt {
  Talker talker = Talker::kGps;
  std::optional<double> heading_deg;  // true, [0, 360)
  friend bool operator==(const Hdt&, const Hdt&) = default;
};

// 7.3.7 THS.
enum class ThsMode : char { kAutonomous = 'A', kEstimated = 'E', kManual = 'M', kSimulator = 'S', kNotValid = 'V' };
struct Ths {
  Talker talker = Talker::kGps;
  std::optional<double> heading_deg;  // true, [0, 360)
  ThsMode mode = ThsMode::kNotValid;
  friend bool operator==(const Ths&, const Ths&) = default;
};

// 7.3.8 VTG.
struct Vtg {
  Talker talker = Talker::kGps;
  std::optional<double> course_true_deg;
  std::optional<double> course_magnetic_deg;
  std::optional<double> speed_knots;
  std::optional<double> speed_kmh;
  std::optional<ModeIndicator> mode;  // absent before NMEA 2.3
  friend bool operator==(const Vtg&, const Vtg&) = default;
};

// 7.3.9 ZDA.
struct Zda {
  Talker talker = Talker::kGps;
  std::optional<UtcTime> time;
  std::optional<Date> date;                   // year 0-9999
  std::optional<std::int8_t> zone_hours;      // -13..13; the VN-200 always sends 00
  std::optional<std::uint8_t> zone_minutes;   // 0-59; always 00
  friend bool operator==(const Zda&, const Zda&) = default;
};

// 7.3.10 PASHR (proprietary, no talker).
struct Pashr {
  std::optional<UtcTime> time;
  std::optional<double> heading_deg;  // true, [0, 360)
  std::optional<double> roll_deg;
  std::optional<double> pitch_deg;
  std::optional<double> heave_m;
  std::optional<double> roll_accuracy_deg;     // 1 sigma
  std::optional<double> pitch_accuracy_deg;
  std::optional<double> heading_accuracy_deg;
  std::optional<std::uint8_t> gnss_quality;    // 0 no position, 1 non-RTK, 2 RTK fixed
  friend bool operator==(const Pashr&, const Pashr&) = default;
};

using Sentence = std::variant<Rmc, Gga, Gll, Gsa, Gsv, Hdg, Hdt, Ths, Vtg, Zda, Pashr>;
SentenceType sentenceType(const Sentence& sentence);

// Writes the sentence, "$" to "\r\n", into `out` and returns its length.
// Refuses values out of range (naming the field and the range) and a buffer
// that is too small (naming the size needed).  A Gsa with more than 12
// satellites writes all of its sentences back to back; so does formatSkyView.
Result<std::size_t> formatSentence(const Rmc& s, std::span<char> out);
Result<std::size_t> formatSentence(const Gga& s, std::span<char> out);
Result<std::size_t> formatSentence(const Gll& s, std::span<char> out);
Result<std::size_t> formatSentence(const Gsa& s, std::span<char> out);
Result<std::size_t> formatSentence(const Gsv& s, std::span<char> out);
Result<std::size_t> formatSentence(const Hdg& s, std::span<char> out);
Result<std::size_t> formatSentence(const Hdt& s, std::span<char> out);
Result<std::size_t> formatSentence(const Ths& s, std::span<char> out);
Result<std::size_t> formatSentence(const Vtg& s, std::span<char> out);
Result<std::size_t> formatSentence(const Zda& s, std::span<char> out);
Result<std::size_t> formatSentence(const Pashr& s, std::span<char> out);
Result<std::size_t> formatSentence(const Sentence& s, std::span<char> out);
Result<std::size_t> formatSkyView(const SkyView& view, std::span<char> out);

// Parses one sentence of any of the types above (dispatching on its
// address) or of the type asked for.
Result<Sentence> parseSentence(std::string_view text);
Result<Rmc> parseRmc(std::string_view text);
Result<Gga> parseGga(std::string_view text);
Result<Gll> parseGll(std::string_view text);
Result<Gsa> parseGsa(std::string_view text);
Result<Gsv> parseGsv(std::string_view text);
Result<Hdg> parseHdg(std::string_view text);
Result<Hdt> parseHdt(std::string_view text);
Result<Ths> parseThs(std::string_view text);
Result<Vtg> parseVtg(std::string_view text);
Result<Zda> parseZda(std::string_view text);
Result<Pashr> parsePashr(std::string_view text);

}  // namespace vn::protocol::nmea
