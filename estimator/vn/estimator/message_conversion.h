// LCM messages <-> the navigation core's types (vn/nav/nav_types.h), with the
// units of lcmtypes/*.lcm on one side and SI / radians on the other.  These
// are the only places where vn-estimator crosses units or frames.
//
// The conversions are stateless; what they need from earlier messages (the
// interval since the previous IMU packet, the TimeStartup -> GPS time offset
// learnt from IMU packets) is passed in.  They never allocate on success.
#pragma once

#include <cstdint>
#include <optional>

#include "vn/gnss_t.hpp"
#include "vn/heave_t.hpp"
#include "vn/imu_t.hpp"
#include "vn/ins_state_t.hpp"
#include "vn/nav/heave_filter.h"
#include "vn/nav/nav_types.h"
#include "vn/nav/status.h"

namespace vn::estimator {

using vn::nav::Result;
using vn::nav::Status;

inline constexpr std::int64_t kNanosPerSecond = 1'000'000'000;
inline constexpr std::int64_t kNanosPerGpsWeek = 604'800LL * kNanosPerSecond;

// Device time of a message in both clocks.  time_gps_ns is meaningful only
// when has_time_gps.
struct DeviceStamp {
  std::int64_t time_startup_ns = 0;
  bool has_time_gps = false;
  std::int64_t time_gps_ns = 0;
};

// The device's own delta theta / delta velocity are used when both are in the
// packet with a positive delta time AND register 82 integrates in the body
// frame; otherwise the compensated angular rate / acceleration (else the
// uncompensated ones) times `fallback_dt` (the interval since the previous
// packet; used also when the packet has no delta time).  The time is
// TimeStartup.  Errors: no TimeStartup, no usable increment or rate, a dt that
// is not positive, a non-finite value (the message names the field).
Result<nav::ImuSample> imuSampleFromMessage(const vn::imu_t& msg, double fallback_dt);

// imu_t::decode(data, 0, size) with the same result (the bytes read, or -1:
// fewer than an imu_t's bytes, another type's hash) and the same message,
// from one load and byte swap per field: lcm-gen's decode assembles every
// 4- and 8-byte field from single bytes, which GCC does not merge (11
// instructions a float; at 800 Hz the IMU message is most of an input log).
// The layout is imu_t.lcm's (with device_time_t and utc_time_t in it); a
// change there shows in MessageDecoding.* (the lcm-gen decode of random bytes).
int decodeImu(const std::uint8_t* data, int size, vn::imu_t& msg);

// The measurement epoch is the packet's TimeStartup minus the receiver
// latency: (the packet's GPS time - the fix's GPS time), known when the
// packet carries TimeGps or GpsTow -- or when `gps_minus_startup_ns` (the
// offset learnt from IMU packets) is given -- and the fix carries Tow.  A
// latency outside [0, max_latency_s] is taken as unknown (no correction).
// Without PosLla or TimeStartup, or with non-finite values, an error.
Result<nav::GnssSample> gnssSampleFromMessage(const vn::gnss_t& msg,
                                              std::optional<std::int64_t> gps_minus_startup_ns,
                                              double max_latency_s = 2.0);

// The GNSS latency [ns] as above, if known and plausible.
std::optional<std::int64_t> gnssLatencyNs(const vn::gnss_t& msg, std::optional<std::int64_t> gps_minus_startup_ns,
                                          double max_latency_s = 2.0);

// Every field of INS_STATE from the solution: degrees at the edge, the
// status word with the mode bits of solution.mode.  `stamp` is the newest
// IMU sample's device time (exact integers, not the solution's double).
void toMessage(const nav::NavSolution& solution, std::int64_t utime, const DeviceStamp& stamp,
               vn::ins_state_t& out);

// HEAVE from the heave filter's output; the delayed heave's time stamps are
// shifted by the same TimeStartup -> GPS offset as `stamp`.
void toMessage(const nav::HeaveOutput& heave, std::int64_t utime, const DeviceStamp& stamp, vn::heave_t& out);

// INS_STATE's doubles, quat_xyzw to vel_sigma_ned_mps: they lie contiguous in
// the message (checked at compile time), in the order they are encoded, so
// the finite check and the encoding below run over them as one array.
inline constexpr int kInsStateDoubles = 62;
const unsigned char* insStateDoubleBytes(const vn::ins_state_t& msg);  // kInsStateDoubles * 8 bytes

// msg.encode(buf, 0, msg.getEncodedSize()) with the same bytes and result
// (MessageEncoding.*: lcm-gen's encode of random messages), from one byte
// swap and store per field: lcm-gen's calls a helper per field with a loop
// per element (an INS_STATE's encode cost 420 instructions at 800 Hz).  `buf`
// holds getEncodedSize() bytes (the sizes are fixed: no strings or variable
// arrays).
int encodeInsState(const vn::ins_state_t& msg, std::uint8_t* buf);
int encodeHeave(const vn::heave_t& msg, std::uint8_t* buf);

}  // namespace vn::estimator
