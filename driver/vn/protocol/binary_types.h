// Small value types carried inside binary output fields (manual 4.5-4.9):
// status bit fields, UTC time, DOP, heave, and the per-satellite elements of
// SatInfo and RawMeas.
//
// Every bit field keeps the raw word exactly as received, so a decoded packet
// re-encodes to the same bytes even where the device sets reserved bits; the
// accessors name the bits the manual defines.
#pragma once

#include <array>
#include <cstdint>

namespace vn::protocol::binary {

// TimeStatus (group 2 bit 9) and the status byte of TimeInfo (group 4 bit 12),
// manual 4.5.10 and 4.7.13: bits 3-7 reserved.
struct TimeStatus {
  static constexpr std::uint8_t kTimeOk = 1u << 0;        // GpsTow is valid
  static constexpr std::uint8_t kDateOk = 1u << 1;        // TimeGps and GpsWeek are valid
  static constexpr std::uint8_t kUtcTimeValid = 1u << 2;  // UTC time is valid

  std::uint8_t raw = 0;

  bool timeOk() const { return (raw & kTimeOk) != 0; }
  bool dateOk() const { return (raw & kDateOk) != 0; }
  bool utcTimeValid() const { return (raw & kUtcTimeValid) != 0; }
  static TimeStatus make(bool time_ok, bool date_ok, bool utc_time_valid) {
    return {static_cast<std::uint8_t>((time_ok ? kTimeOk : 0) | (date_ok ? kDateOk : 0) |
                                      (utc_time_valid ? kUtcTimeValid : 0))};
  }
  friend bool operator==(const TimeStatus&, const TimeStatus&) = default;
};

// TimeInfo (group 4 bit 12): the status flags and the current GPS-UTC leap
// seconds.
struct TimeInfo {
  TimeStatus status;
  std::int8_t leap_seconds = 0;
  friend bool operator==(const TimeInfo&, const TimeInfo&) = default;
};

// TimeUtc (group 2 bit 6) and GNSS Utc (group 4 bit 0): year is an offset from
// 2000 (2013 is 13).
struct TimeUtc {
  std::int8_t year = 0;
  std::uint8_t month = 0;
  std::uint8_t day = 0;
  std::uint8_t hour = 0;
  std::uint8_t minute = 0;
  std::uint8_t second = 0;
  std::uint16_t millisecond = 0;
  friend bool operator==(const TimeUtc&, const TimeUtc&) = default;
};

// ImuStatus (group 3 bit 0): the manual reserves every bit ("will always report
// 0"); kept raw.
struct ImuStatus {
  std::uint16_t raw = 0;
  friend bool operator==(const ImuStatus&, const ImuStatus&) = default;
};

// The INS filter mode, bits 0-1 of InsStatus (INS Solution - LLA register, 9.2.1).
enum class InsMode : std::uint8_t {
  kNotTracking = 0,  // awaiting initialization
  kAligning = 1,     // dynamically aligning, or attitude uncertainty above 2 degrees
  kTracking = 2,     // operating within specification
  kLossOfGnss = 3,   // GNSS outage over 45 s: position and velocity no longer updated
};

// InsStatus (group 1 bit 12, group 6 bit 0), laid out as in the INS Solution -
// LLA register: Mode bits 0-1, GNSSFix bit 2, the 4-bit Error field at bits
// 3-6 (its bit 0 reserved, then IMU, Mag/Pres and GNSS error), bits 7-15
// reserved for internal use (they may toggle and are ignored).
struct InsStatus {
  static constexpr std::uint16_t kModeMask = 0x0003;
  static constexpr std::uint16_t kGnssFix = 1u << 2;
  static constexpr int kErrorShift = 3;
  static constexpr std::uint16_t kErrorMask = 0x000F << kErrorShift;
  static constexpr std::uint16_t kImuError = 1u << 4;
  static constexpr std::uint16_t kMagPresError = 1u << 5;
  static constexpr std::uint16_t kGnssError = 1u << 6;

  std::uint16_t raw = 0;

  InsMode mode() const { return static_cast<InsMode>(raw & kModeMask); }
  bool gnssFix() const { return (raw & kGnssFix) != 0; }
  // The Error field as the register table numbers it (bit 0 reserved,
  // 1 IMU, 2 Mag/Pres, 3 GNSS); 0 means no errors detected.
  std::uint8_t error() const { return static_cast<std::uint8_t>((raw & kErrorMask) >> kErrorShift); }
  bool imuError() const { return (raw & kImuError) != 0; }
  bool magPresError() const { return (raw & kMagPresError) != 0; }
  bool gnssError() const { return (raw & kGnssError) != 0; }

  static InsStatus make(InsMode mode, bool gnss_fix, bool imu_error = false, bool mag_pres_error = false,
                        bool gnss_error = false) {
    return {static_cast<std::uint16_t>(static_cast<std::uint16_t>(mode) | (gnss_fix ? kGnssFix : 0) |
                                       (imu_error ? kImuError : 0) | (mag_pres_error ? kMagPresError : 0) |
                                       (gnss_error ? kGnssError : 0))};
  }
  friend bool operator==(const InsStatus&, const InsStatus&) = default;
};

// GNSS fix (group 4 bit 4), manual table 1.  Other values are kept as sent.
enum class GnssFix : std::uint8_t { kNoFix = 0, kTimeOnly = 1, k2D = 2, k3D = 3, kSbas = 4 };

// GNSS constellation of a SatInfo/RawMeas element, manual table 8.
enum class GnssSystem : std::uint8_t {
  kGps = 0, kSbas = 1, kGalileo = 2, kBeiDou = 3, kImes = 4, kQzss = 5, kGlonass = 6,
};

// Dilution of precision (group 4 bit 13), in the manual's field order.
struct Dop {
  float gdop = 0, pdop = 0, tdop = 0, vdop = 0, hdop = 0, ndop = 0, edop = 0;
  friend bool operator==(const Dop&, const Dop&) = default;
};

// Heave (group 5 bit 12): real-time heave and its rate, and the delayed heave.
struct Heave {
  float heave = 0;          // m
  float heave_rate = 0;     // m/s
  float delayed_heave = 0;  // m
  friend bool operator==(const Heave&, const Heave&) = default;
};

// One satellite of SatInfo (manual 4.7.15, 8 bytes).
struct SatInfoElement {
  // Tracking flags, manual table 4.
  static constexpr std::uint8_t kHealthy = 1u << 0;
  static constexpr std::uint8_t kAlmanac = 1u << 1;
  static constexpr std::uint8_t kEphemeris = 1u << 2;
  static constexpr std::uint8_t kDifferentialCorrection = 1u << 3;
  static constexpr std::uint8_t kUsedForNavigation = 1u << 4;
  static constexpr std::uint8_t kAzimuthElevationValid = 1u << 5;

  std::int8_t sys = 0;      // GnssSystem; signed on the wire (s8)
  std::uint8_t sv_id = 0;
  std::uint8_t flags = 0;
  std::uint8_t cno = 0;     // dB-Hz
  std::uint8_t qi = 0;      // quality indicator 0-7, manual table 5
  std::int8_t el = 0;       // elevation, deg
  std::int16_t az = 0;      // azimuth, deg
  friend bool operator==(const SatInfoElement&, const SatInfoElement&) = default;
};

// One satellite of RawMeas (manual 4.7.16, 28 bytes).
struct SatRawElement {
  // Tracking flags, manual table 11.
  static constexpr std::uint16_t kSearching = 1u << 0;
  static constexpr std::uint16_t kTracking = 1u << 1;
  static constexpr std::uint16_t kTimeValid = 1u << 2;
  static constexpr std::uint16_t kCodeLock = 1u << 3;
  static constexpr std::uint16_t kPhaseLock = 1u << 4;
  static constexpr std::uint16_t kPhaseHalfAmbiguity = 1u << 5;
  static constexpr std::uint16_t kPhaseHalfSub = 1u << 6;
  static constexpr std::uint16_t kPhaseSlip = 1u << 7;
  static constexpr std::uint16_t kPseudorangeSmoothed = 1u << 8;

  std::uint8_t sys = 0;     // GnssSystem
  std::uint8_t sv_id = 0;
  std::uint8_t freq = 0;    // manual table 9
  std::uint8_t chan = 0;    // manual table 10
  std::int8_t slot = 0;     // GLONASS frequency slot
  std::uint8_t cno = 0;     // dB-Hz
  std::uint16_t flags = 0;
  double pr = 0;            // pseudorange, m
  double cp = 0;            // carrier phase, cycles
  float dp = 0;             // Doppler, Hz, positive for approaching satellites
  friend bool operator==(const SatRawElement&, const SatRawElement&) = default;
};

// The element count of SatInfo/RawMeas is a u8.
inline constexpr int kMaxSatellites = 255;

struct SatInfo {
  std::uint8_t num_sats = 0;
  std::uint8_t reserved = 0;  // kept so a packet re-encodes byte for byte
  std::array<SatInfoElement, kMaxSatellites> sats{};
};

struct RawMeas {
  double tow = 0;        // GPS time of week, s
  std::uint16_t week = 0;
  std::uint8_t num_sats = 0;
  std::uint8_t reserved = 0;
  std::array<SatRawElement, kMaxSatellites> sats{};
};

}  // namespace vn::protocol::binary
