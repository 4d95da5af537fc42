#include "vn/sim/device_time.h"

#include <cmath>

namespace vn::sim {
namespace {

bool leapYear(std::int64_t y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

// Days from 1970-01-01 to y-m-d (proleptic Gregorian), by counting eras of 400 years.
std::int64_t daysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? static_cast<unsigned>(-3) : 9u)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

}  // namespace

double unixTimeFromDecimalYear(double decimal_year) {
  const auto year = static_cast<std::int64_t>(std::floor(decimal_year));
  const double days = leapYear(year) ? 366.0 : 365.0;
  const double start = static_cast<double>(daysFromCivil(year, 1, 1)) * 86400.0;
  return start + (decimal_year - static_cast<double>(year)) * days * 86400.0;
}

std::uint64_t gpsNsFromUnix(double unix_start, double elapsed) {
  const double whole = std::floor(unix_start);
  const auto seconds = static_cast<std::int64_t>(whole) - kGpsEpochUnix + kGpsUtcLeapSeconds;
  const auto ns = std::llround((unix_start - whole) * 1e9) + std::llround(elapsed * 1e9);
  return static_cast<std::uint64_t>(seconds * 1'000'000'000ll + ns);
}

protocol::binary::TimeUtc utcFromUnixNs(std::int64_t unix_ns) {
  std::int64_t seconds = unix_ns / 1'000'000'000;
  std::int64_t rem_ns = unix_ns % 1'000'000'000;
  if (rem_ns < 0) {
    rem_ns += 1'000'000'000;
    --seconds;
  }
  std::int64_t days = seconds / 86400;
  std::int64_t sod = seconds % 86400;
  if (sod < 0) {
    sod += 86400;
    --days;
  }
  // Inverse of daysFromCivil.
  const std::int64_t z = days + 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  std::int64_t y = static_cast<std::int64_t>(yoe) + era * 400;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  if (m <= 2) ++y;
  protocol::binary::TimeUtc u;
  u.year = static_cast<std::int8_t>(y - 2000);
  u.month = static_cast<std::uint8_t>(m);
  u.day = static_cast<std::uint8_t>(d);
  u.hour = static_cast<std::uint8_t>(sod / 3600);
  u.minute = static_cast<std::uint8_t>((sod / 60) % 60);
  u.second = static_cast<std::uint8_t>(sod % 60);
  u.millisecond = static_cast<std::uint16_t>(rem_ns / 1'000'000);
  return u;
}

DeviceTime::DeviceTime(double start_decimal_year) : start_unix_(unixTimeFromDecimalYear(start_decimal_year)) {}

void DeviceTime::reset() {
  tick_ = -1;
  time_known_ = false;
  gps_ns_ = 0;
  last_pps_second_ = -1;
  pps_now_ = false;
  sync_in_count_ = sync_out_count_ = 0;
  last_sync_in_ns_ = 0;
  sync_in_edges_ = sync_out_events_ = 0;
  sync_in_skip_ = 0;
}

void DeviceTime::step(double scenario_time, bool fix_valid, bool fix_3d, const protocol::RegisterValue& sync_control,
                      std::uint32_t sync_in_count_reg, std::uint32_t sync_out_count_reg) {
  ++tick_;
  // A host write of 0 to register 33 resets that count; other writes have no effect.
  if (sync_in_count_reg == 0 && sync_in_count_ != 0) sync_in_count_ = 0;
  if (sync_out_count_reg == 0 && sync_out_count_ != 0) sync_out_count_ = 0;

  if (fix_valid) time_known_ = true;
  pps_now_ = false;
  if (time_known_) {
    gps_ns_ = gpsNsFromUnix(start_unix_, scenario_time);
    const auto second = static_cast<std::int64_t>(gps_ns_ / 1'000'000'000);
    if (last_pps_second_ < 0) {
      last_pps_second_ = second;  // the receiver's first pulse once time is known
      pps_now_ = true;
    } else if (second > last_pps_second_) {
      last_pps_second_ = second;
      pps_now_ = true;
    }
  }

  // Field order of register 32: SyncInMode, SyncInEdge, SyncInSkipFactor,
  // Reserved, SyncOutMode, SyncOutPolarity, SyncOutSkipFactor, ...
  sync_in_skip_ = sync_control.integer(std::size_t{2});
  const std::int64_t out_mode = sync_control.integer(std::size_t{4});
  const std::int64_t out_skip = sync_control.integer(std::size_t{6});
  bool event = false;
  switch (out_mode) {
    case 1:  // IMU_START
    case 2:  // IMU_READY
      event = true;
      break;
    case 3:  // INS: NavState attitude at 400 Hz, every other IMU tick
      event = tick_ % 2 == 0;
      break;
    case 6:  // GPS_PPS, while a 3D fix is valid
      event = pps_now_ && fix_3d;
      break;
    default:
      break;
  }
  if (event) {
    if (sync_out_events_ % (out_skip + 1) == 0) ++sync_out_count_;
    ++sync_out_events_;
  }
}

void DeviceTime::trigger(int edges) {
  // Every SyncInSkipFactor + 1 edges make one SyncIn event (5.2.9).
  for (int i = 0; i < edges; ++i) {
    if (sync_in_edges_++ % (sync_in_skip_ + 1) != 0) continue;
    ++sync_in_count_;
    last_sync_in_ns_ = startupNs();
  }
}

std::uint64_t DeviceTime::ppsNs() const {
  if (last_pps_second_ < 0) return 0;
  return gps_ns_ - static_cast<std::uint64_t>(last_pps_second_) * 1'000'000'000ull;
}

void DeviceTime::fill(protocol::binary::TimeOutputs& out) const {
  using protocol::binary::TimeStatus;
  out.startup_ns = startupNs();
  out.sync_in_ns = syncInNs();
  out.sync_in_count = sync_in_count_;
  out.sync_out_count = sync_out_count_;
  out.gps_pps_ns = ppsNs();
  if (time_known_) {
    constexpr std::uint64_t kWeekNs = 604'800ull * 1'000'000'000ull;
    out.gps_ns = gps_ns_;
    out.gps_week = static_cast<std::uint16_t>(gps_ns_ / kWeekNs);
    out.gps_tow_ns = gps_ns_ % kWeekNs;
    const auto unix_ns = static_cast<std::int64_t>(gps_ns_) + (kGpsEpochUnix - kGpsUtcLeapSeconds) * 1'000'000'000ll;
    out.utc = utcFromUnixNs(unix_ns);
    out.status = TimeStatus::make(true, true, true);
  } else {
    out.gps_ns = 0;
    out.gps_week = 0;
    out.gps_tow_ns = 0;
    out.utc = {};
    out.status = TimeStatus::make(false, false, false);
  }
}

}  // namespace vn::sim
