// Turns one decoded binary output packet into the LCM messages vn-driver
// publishes (docs/channels.md): imu_t, gnss_t, gnss_sat_info_t, gnss_raw_t,
// ins_t and timing_t, each with the packet's device_time_t block.
//
// A packet selecting fields of several groups yields several messages, all
// with the same utime and time block.  The builder owns one object per
// message type and overwrites every member on each packet, so a member the
// packet did not carry reads 0 with its has_* flag false, and the vectors of
// SatInfo/RawMeas keep their capacity (reserved for 255 satellites up front):
// building never allocates.
#pragma once

#include <cstdint>
#include <optional>

#include "vn/device_time_t.hpp"
#include "vn/gnss_raw_t.hpp"
#include "vn/gnss_sat_info_t.hpp"
#include "vn/gnss_t.hpp"
#include "vn/imu_t.hpp"
#include "vn/ins_t.hpp"
#include "vn/protocol/binary_output.h"
#include "vn/protocol/status.h"
#include "vn/timing_t.hpp"

namespace vn::driver {

// The messages a packet produced, one bit each.
enum class Message : std::uint8_t {
  kImu = 1u << 0,
  kGnss = 1u << 1,
  kGnssSatInfo = 1u << 2,
  kGnssRaw = 1u << 3,
  kIns = 1u << 4,
  kTiming = 1u << 5,
};

struct MessageSet {
  std::uint8_t bits = 0;

  bool has(Message m) const { return (bits & static_cast<std::uint8_t>(m)) != 0; }
  bool empty() const { return bits == 0; }
  MessageSet& add(Message m) {
    bits = static_cast<std::uint8_t>(bits | static_cast<std::uint8_t>(m));
    return *this;
  }
  friend bool operator==(const MessageSet&, const MessageSet&) = default;
};

struct MessageBuilderOptions {
  // device_time_t.binary_output: which Binary Output Register (1-3) the
  // packets come from; 0 = unknown / not a binary output register.
  std::int8_t binary_output = 0;
  // imu_t.delta_frame: register 82's IntegrationFrame as last read, one of
  // imu_t::DELTA_FRAME_*.  Unknown until the driver has read the register.
  std::int8_t delta_frame = vn::imu_t::DELTA_FRAME_UNKNOWN;
};

// Fills `time` from the time quantities of `out` (Time group and its Common
// equivalents); false when the packet carried none.
bool fillDeviceTime(const protocol::binary::BinaryOutput& out, std::int8_t binary_output, vn::device_time_t& time);

// Limits a decoded packet must respect to be published: the second line of
// defence behind the CRC-16 (and the stream parser's framing rule) against a
// corrupted packet that passes its check by chance (one in 65536 for a packet
// that lost or gained a byte).  Such a packet reads shifted bytes, so its
// floats take random exponents and almost never stay inside every range.
// The manual's text lost its sensor specification table; the full-scale
// figures are the VN-200 data sheet's, with 10 % margin for calibration
// (docs/manual-errata.md, driver section).
struct PlausibilityLimits {
  double max_angular_rate_radps = 2000.0 * 3.14159265358979323846 / 180.0 * 1.1;  // +-2000 deg/s full scale
  double max_accel_mps2 = 16.0 * 9.80665 * 1.1;  // +-16 g full scale
  double max_mag_gauss = 2.5 * 1.1;              // +-2.5 Gauss full scale
  // Absolute pressure: the barometer spans 10 - 1200 mbar (1 - 120 kPa).
  double min_pressure_kpa = 1.0;
  double max_pressure_kpa = 120.0;
  // Operating range -40 - +85 deg C (manual 1.3, thermal calibration), widened:
  // a unit may report a little outside it.
  double min_temperature_c = -60.0;
  double max_temperature_c = 125.0;
  // DeltaTheta's dtime spans one output interval: at most 65535 / 800 Hz = 82 s.
  double max_delta_time_s = 90.0;
  // A forward TimeStartup step longer than this between two packets of one
  // output is not a gap the device makes while streaming.
  std::int64_t max_time_step_ns = 10'000'000'000;
  // Packets of an output with a known period land on its grid of TimeStartups
  // (whole multiples of the period) within this fraction of a period.
  double period_tolerance = 0.1;
};

// Checks one decoded packet of one output against PlausibilityLimits:
// every present float finite and inside the sensor ranges, quaternion of unit
// norm, angles and LLA inside their ranges, and TimeStartup increasing on the
// output's period grid.  Keeps the last accepted TimeStartup per output.  A
// device reset sends TimeStartup back: after a backward (or too long) step,
// the next packet that follows the new time line consistently re-anchors it,
// so one packet is lost per reset, not the stream.
class PlausibilityCheck {
 public:
  static constexpr int kMaxOutputs = 3;  // registers 75-77

  explicit PlausibilityCheck(PlausibilityLimits limits = {}) : limits_(limits) {}

  // `output`: 0-2 for registers 75-77 (other values check no time line);
  // `period_ns`: the output's period, 0 when unknown or polled.  OK, or what
  // was out of range and what the range is.  Allocates only on a reject.
  protocol::Status check(const protocol::binary::BinaryOutput& out, int output = -1, std::int64_t period_ns = 0);
  // Forgets the time lines (a new connection or configuration).
  void reset();
  // A $VNBOM for `output` (0-2) was sent: its answer is a copy of the output
  // at the poll's instant, off the async grid.  One off-grid packet among the
  // next kPolledWindow of that output is accepted without moving the time line.
  void expectPolled(int output);
  static constexpr int kPolledWindow = 4;

  const PlausibilityLimits& limits() const { return limits_; }

 private:
  protocol::Status checkValues(const protocol::binary::BinaryOutput& out) const;
  protocol::Status checkTime(std::int64_t startup_ns, int output, std::int64_t period_ns);

  struct TimeLine {
    bool anchored = false;
    std::int64_t last_ns = 0;
    bool has_candidate = false;  // a rejected step that may start a new time line
    std::int64_t candidate_ns = 0;
    int polled_window = 0;  // packets left in which a polled copy may arrive
  };
  PlausibilityLimits limits_;
  TimeLine lines_[kMaxOutputs];
};

class MessageBuilder {
 public:
  explicit MessageBuilder(MessageBuilderOptions options = {});

  // Builds every message `out` has data for, stamped with `host_utime` (µs
  // since the epoch, the arrival of the packet's sync byte), and says which.
  // Messages not in the returned set keep their previous contents.
  // `device_host_us`: the host time the packet's TimeStartup maps to
  // (ClockOffset::map), copied to time.host_time_us when the packet has a
  // TimeStartup; without it has_host_time is false.
  MessageSet build(const protocol::binary::BinaryOutput& out, std::int64_t host_utime,
                   std::optional<std::int64_t> device_host_us = std::nullopt);

  const vn::imu_t& imu() const { return imu_; }
  const vn::gnss_t& gnss() const { return gnss_; }
  const vn::gnss_sat_info_t& gnssSatInfo() const { return sat_info_; }
  const vn::gnss_raw_t& gnssRaw() const { return raw_; }
  const vn::ins_t& ins() const { return ins_; }
  const vn::timing_t& timing() const { return timing_; }

  const MessageBuilderOptions& options() const { return options_; }
  void setBinaryOutput(std::int8_t binary_output) { options_.binary_output = binary_output; }
  void setDeltaFrame(std::int8_t delta_frame) { options_.delta_frame = delta_frame; }

 private:
  MessageBuilderOptions options_;
  vn::imu_t imu_{};
  vn::gnss_t gnss_{};
  vn::gnss_sat_info_t sat_info_{};
  vn::gnss_raw_t raw_{};
  vn::ins_t ins_{};
  vn::timing_t timing_{};
};

}  // namespace vn::driver
