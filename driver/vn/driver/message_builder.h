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
