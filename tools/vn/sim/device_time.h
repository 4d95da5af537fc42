// The virtual VN-200's time base (manual 3.1.9, 4.5, 5.2.9, 5.3.1):
//
//  - TimeStartup: ns since start-up or the last reset, 1 250 000 ns per IMU tick.
//  - GPS time: the scenario starts at its decimal year (UTC); GPS = UTC + 18 s
//    (the GPS-UTC leap seconds since 2017), counted from 1980-01-06 00:00:00.
//    TOW / week, and UTC as a calendar date.  The device only knows them after
//    the first GNSS fix: until then they are 0 and TimeStatus says so; once
//    known the receiver keeps time through outages.
//  - GPS PPS: one pulse at every whole GPS second once time is known;
//    TimePps is the time since the last one.
//  - SyncOut (register 32): an event per IMU sample (IMU_START, IMU_READY),
//    per NavState update at 400 Hz (INS), or per PPS while a 3D fix is valid
//    (GPS_PPS); a pulse every SyncOutSkipFactor + 1 events, counted.
//  - SyncIn: the simulation has no external signal; trigger() injects edges
//    (every SyncInSkipFactor + 1 edges make an event).  Before the first event
//    the time since SyncIn is the time since start-up.
// Writing 0 to a count of register 33 resets it (5.3.1): the caller passes the
// count the register holds, and a 0 where the device last wrote more resets.
#pragma once

#include <cstdint>

#include "vn/protocol/binary_output.h"
#include "vn/protocol/register_value.h"

namespace vn::sim {

inline constexpr std::int64_t kImuTickNs = 1'250'000;  // 800 Hz
inline constexpr int kGpsUtcLeapSeconds = 18;
// GPS epoch 1980-01-06 in Unix seconds.
inline constexpr std::int64_t kGpsEpochUnix = 315'964'800;

// Unix seconds (UTC) of a decimal year: year + fraction of that year's length.
double unixTimeFromDecimalYear(double decimal_year);
// GPS ns since the GPS epoch of `unix_start` (s) + `elapsed` (s), exact to the
// ns: the large start is split into whole seconds so a double never carries
// 1e18 ns (its resolution there is 256 ns).
std::uint64_t gpsNsFromUnix(double unix_start, double elapsed);
// Calendar fields of a Unix time (the binary TimeUtc layout: year since 2000).
protocol::binary::TimeUtc utcFromUnixNs(std::int64_t unix_ns);

class DeviceTime {
 public:
  explicit DeviceTime(double start_decimal_year = 2026.0);

  // Start-up / reset: TimeStartup and the sync counters restart; GPS time
  // knowledge is lost until the next fix.
  void reset();
  // One IMU tick.  `scenario_time` s since the scenario started (UTC follows
  // it); `fix_valid` a fix with time (>= time only) is current; `fix_3d` a 3D
  // (or SBAS) fix; `sync_control` register 32; `sync_in_count_reg` and
  // `sync_out_count_reg` the counts register 33 holds now.
  void step(double scenario_time, bool fix_valid, bool fix_3d, const protocol::RegisterValue& sync_control,
            std::uint32_t sync_in_count_reg, std::uint32_t sync_out_count_reg);
  // Injects `edges` SyncIn trigger edges at the current tick (tests).
  void trigger(int edges = 1);

  void fill(protocol::binary::TimeOutputs& out) const;

  std::int64_t tick() const { return tick_; }
  std::uint64_t startupNs() const { return static_cast<std::uint64_t>(tick_ * kImuTickNs); }
  bool timeKnown() const { return time_known_; }
  std::uint64_t gpsNs() const { return gps_ns_; }
  std::uint32_t syncInCount() const { return sync_in_count_; }
  std::uint32_t syncOutCount() const { return sync_out_count_; }
  std::uint64_t syncInNs() const { return startupNs() - last_sync_in_ns_; }
  std::uint64_t ppsNs() const;  // 0 until a PPS has occurred

 private:
  double start_unix_;
  std::int64_t tick_ = -1;  // the first step() makes it 0
  bool time_known_ = false;
  std::uint64_t gps_ns_ = 0;
  std::int64_t last_pps_second_ = -1;  // GPS second of the last PPS
  bool pps_now_ = false;
  std::uint32_t sync_in_count_ = 0, sync_out_count_ = 0;
  std::uint64_t last_sync_in_ns_ = 0;
  std::int64_t sync_in_edges_ = 0;
  std::int64_t sync_out_events_ = 0;
  std::int64_t sync_in_skip_ = 0;
};

}  // namespace vn::sim
