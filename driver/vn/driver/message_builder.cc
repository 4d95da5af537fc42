#include "vn/driver/message_builder.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace vn::driver {
namespace {

namespace bin = vn::protocol::binary;
using bin::Group;

// LCM booleans are int8_t; write only 0 or 1 (Java reads any non-zero as true).
std::int8_t flag(bool b) { return b ? 1 : 0; }

// Copies a fixed-size vector into an LCM array, or zeros when absent, so a
// reused message never shows a previous packet's value under a false flag.
template <class Scalar, int N, class Dst>
void put(bool has, const Eigen::Matrix<Scalar, N, 1>& v, Dst (&dst)[N]) {
  for (int i = 0; i < N; ++i) dst[i] = has ? static_cast<Dst>(v[i]) : Dst{};
}

template <class Dst, class Src>
Dst value(bool has, Src v) {
  return has ? static_cast<Dst>(v) : Dst{};
}

void putUtc(bool has, const bin::TimeUtc& utc, vn::utc_time_t& dst) {
  // The device's year is a signed offset from 2000 (manual 4.5.7).
  dst.year = value<std::int16_t>(has, 2000 + utc.year);
  dst.month = value<std::int8_t>(has, utc.month);
  dst.day = value<std::int8_t>(has, utc.day);
  dst.hour = value<std::int8_t>(has, utc.hour);
  dst.minute = value<std::int8_t>(has, utc.minute);
  dst.second = value<std::int8_t>(has, utc.second);
  dst.millisecond = value<std::int16_t>(has, utc.millisecond);
}

std::uint32_t groupBits(const bin::OutputSelection& s, Group g) { return s.fields[static_cast<int>(g)]; }

bool fillTime(const bin::OutputSelection& q, const bin::TimeOutputs& t, std::int8_t binary_output,
              vn::device_time_t& m) {
  using namespace bin::time;
  auto has = [&](int bit) { return q.has(Group::kTime, bit); };
  m.binary_output = binary_output;
  m.has_time_startup = flag(has(kTimeStartup));
  m.time_startup_ns = value<std::int64_t>(has(kTimeStartup), t.startup_ns);
  m.has_time_gps = flag(has(kTimeGps));
  m.time_gps_ns = value<std::int64_t>(has(kTimeGps), t.gps_ns);
  m.has_gps_tow = flag(has(kGpsTow));
  m.gps_tow_ns = value<std::int64_t>(has(kGpsTow), t.gps_tow_ns);
  m.has_gps_week = flag(has(kGpsWeek));
  m.gps_week = value<std::int32_t>(has(kGpsWeek), t.gps_week);
  m.has_time_sync_in = flag(has(kTimeSyncIn));
  m.time_sync_in_ns = value<std::int64_t>(has(kTimeSyncIn), t.sync_in_ns);
  m.has_time_pps = flag(has(kTimeGpsPps));
  m.time_pps_ns = value<std::int64_t>(has(kTimeGpsPps), t.gps_pps_ns);
  m.has_time_utc = flag(has(kTimeUtc));
  putUtc(has(kTimeUtc), t.utc, m.time_utc);
  m.has_sync_in_count = flag(has(kSyncInCnt));
  m.sync_in_count = value<std::int64_t>(has(kSyncInCnt), t.sync_in_count);
  m.has_sync_out_count = flag(has(kSyncOutCnt));
  m.sync_out_count = value<std::int64_t>(has(kSyncOutCnt), t.sync_out_count);
  // Derived, not a field: set by MessageBuilder::build when it is given one.
  m.has_host_time = false;
  m.host_time_us = 0;
  m.has_time_status = flag(has(kTimeStatus));
  m.time_status = value<std::int16_t>(has(kTimeStatus), t.status.raw);
  return groupBits(q, Group::kTime) != 0;
}

void fillImu(const bin::OutputSelection& q, const bin::ImuOutputs& d, std::int8_t delta_frame, vn::imu_t& m) {
  using namespace bin::imu;
  auto has = [&](int bit) { return q.has(Group::kImu, bit); };
  m.has_imu_status = flag(has(kImuStatus));
  m.imu_status = value<std::int32_t>(has(kImuStatus), d.status.raw);
  m.has_uncomp_mag = flag(has(kUncompMag));
  put(has(kUncompMag), d.uncomp_mag, m.uncomp_mag_gauss);
  m.has_uncomp_accel = flag(has(kUncompAccel));
  put(has(kUncompAccel), d.uncomp_accel, m.uncomp_accel_mps2);
  m.has_uncomp_gyro = flag(has(kUncompGyro));
  put(has(kUncompGyro), d.uncomp_gyro, m.uncomp_gyro_radps);
  m.has_temp = flag(has(kTemp));
  m.temp_c = value<float>(has(kTemp), d.temperature);
  m.has_pres = flag(has(kPres));
  m.pres_kpa = value<float>(has(kPres), d.pressure);
  // DeltaTheta carries dtime and the angle; DeltaVel only the velocity.
  m.has_delta_time = flag(has(kDeltaTheta));
  m.delta_time_s = value<float>(has(kDeltaTheta), d.delta_time);
  m.has_delta_theta = flag(has(kDeltaTheta));
  put(has(kDeltaTheta), d.delta_theta, m.delta_theta_deg);
  m.has_delta_vel = flag(has(kDeltaVel));
  put(has(kDeltaVel), d.delta_vel, m.delta_vel_mps);
  m.delta_frame = delta_frame;
  m.has_mag = flag(has(kMag));
  put(has(kMag), d.mag, m.mag_gauss);
  m.has_accel = flag(has(kAccel));
  put(has(kAccel), d.accel, m.accel_mps2);
  m.has_angular_rate = flag(has(kAngularRate));
  put(has(kAngularRate), d.angular_rate, m.angular_rate_radps);
}

void fillGnss(const bin::OutputSelection& q, const bin::GnssOutputs& d, vn::gnss_t& m) {
  using namespace bin::gnss;
  auto has = [&](int bit) { return q.has(Group::kGnss, bit); };
  m.has_utc = flag(has(kUtc));
  putUtc(has(kUtc), d.utc, m.utc);
  m.has_tow = flag(has(kTow));
  m.tow_ns = value<std::int64_t>(has(kTow), d.tow_ns);
  m.has_week = flag(has(kWeek));
  m.week = value<std::int32_t>(has(kWeek), d.week);
  m.has_num_sats = flag(has(kNumSats));
  m.num_sats = value<std::int16_t>(has(kNumSats), d.num_sats);
  m.has_fix = flag(has(kFix));
  m.fix = value<std::int8_t>(has(kFix), static_cast<std::uint8_t>(d.fix));
  m.has_pos_lla = flag(has(kPosLla));
  m.lat_deg = value<double>(has(kPosLla), d.pos_lla.x());
  m.lon_deg = value<double>(has(kPosLla), d.pos_lla.y());
  m.alt_m = value<double>(has(kPosLla), d.pos_lla.z());
  m.has_pos_ecef = flag(has(kPosEcef));
  put(has(kPosEcef), d.pos_ecef, m.pos_ecef_m);
  m.has_vel_ned = flag(has(kVelNed));
  put(has(kVelNed), d.vel_ned, m.vel_ned_mps);
  m.has_vel_ecef = flag(has(kVelEcef));
  put(has(kVelEcef), d.vel_ecef, m.vel_ecef_mps);
  m.has_pos_u = flag(has(kPosU));
  put(has(kPosU), d.pos_u, m.pos_u_ned_m);
  m.has_vel_u = flag(has(kVelU));
  m.vel_u_mps = value<float>(has(kVelU), d.vel_u);
  m.has_time_u = flag(has(kTimeU));
  m.time_u_s = value<float>(has(kTimeU), d.time_u);
  m.has_time_info = flag(has(kTimeInfo));
  m.time_info_status = value<std::int16_t>(has(kTimeInfo), d.time_info.status.raw);
  m.leap_seconds = value<std::int8_t>(has(kTimeInfo), d.time_info.leap_seconds);
  const bool dop = has(kDop);
  m.has_dop = flag(dop);
  m.gdop = value<float>(dop, d.dop.gdop);
  m.pdop = value<float>(dop, d.dop.pdop);
  m.tdop = value<float>(dop, d.dop.tdop);
  m.vdop = value<float>(dop, d.dop.vdop);
  m.hdop = value<float>(dop, d.dop.hdop);
  m.ndop = value<float>(dop, d.dop.ndop);
  m.edop = value<float>(dop, d.dop.edop);
}

void fillSatInfo(const bin::SatInfo& d, vn::gnss_sat_info_t& m) {
  m.num_sats = d.num_sats;
  m.sats.resize(d.num_sats);  // within the reserved capacity: no allocation
  for (std::size_t i = 0; i < d.num_sats; ++i) {
    const bin::SatInfoElement& e = d.sats[i];
    vn::gnss_sat_t& s = m.sats[i];
    s.sys = e.sys;
    s.sv_id = e.sv_id;
    s.flags = e.flags;
    s.cno_dbhz = e.cno;
    s.quality = static_cast<std::int8_t>(e.qi);
    s.elevation_deg = e.el;
    s.azimuth_deg = e.az;
  }
}

void fillRaw(const bin::RawMeas& d, vn::gnss_raw_t& m) {
  m.tow_s = d.tow;
  m.week = d.week;
  m.num_sats = d.num_sats;
  m.sats.resize(d.num_sats);
  for (std::size_t i = 0; i < d.num_sats; ++i) {
    const bin::SatRawElement& e = d.sats[i];
    vn::gnss_raw_sat_t& s = m.sats[i];
    s.sys = static_cast<std::int8_t>(e.sys);
    s.sv_id = e.sv_id;
    s.freq = static_cast<std::int8_t>(e.freq);
    s.chan = static_cast<std::int8_t>(e.chan);
    s.slot = e.slot;
    s.cno_dbhz = e.cno;
    s.flags = e.flags;
    s.pseudorange_m = e.pr;
    s.carrier_phase_cycles = e.cp;
    s.doppler_hz = e.dp;
  }
}

void fillIns(const bin::OutputSelection& q, const bin::AttitudeOutputs& a, const bin::InsOutputs& d, vn::ins_t& m) {
  auto att = [&](int bit) { return q.has(Group::kAttitude, bit); };
  auto ins = [&](int bit) { return q.has(Group::kIns, bit); };
  namespace at = bin::attitude;
  namespace in = bin::ins;

  m.has_ins_status = flag(ins(in::kInsStatus));
  m.ins_status = value<std::int32_t>(ins(in::kInsStatus), d.status.raw);

  m.has_ypr = flag(att(at::kYawPitchRoll));
  put(att(at::kYawPitchRoll), a.ypr, m.ypr_deg);
  m.has_quat = flag(att(at::kQuaternion));
  put(att(at::kQuaternion), Eigen::Vector4f(a.quaternion.coeffs()), m.quat_xyzw);  // coeffs are x, y, z, w
  const bool dcm = att(at::kDcm);
  m.has_dcm = flag(dcm);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.dcm_ned_to_body[r][c] = dcm ? a.dcm(r, c) : 0.0f;
  m.has_mag_ned = flag(att(at::kMagNed));
  put(att(at::kMagNed), a.mag_ned, m.mag_ned_gauss);
  m.has_accel_ned = flag(att(at::kAccelNed));
  put(att(at::kAccelNed), a.accel_ned, m.accel_ned_mps2);
  m.has_linear_accel_body = flag(att(at::kLinearAccelBody));
  put(att(at::kLinearAccelBody), a.linear_accel_body, m.linear_accel_body_mps2);
  m.has_linear_accel_ned = flag(att(at::kLinearAccelNed));
  put(att(at::kLinearAccelNed), a.linear_accel_ned, m.linear_accel_ned_mps2);
  m.has_ypr_u = flag(att(at::kYprU));
  put(att(at::kYprU), a.ypr_u, m.ypr_u_deg);
  const bool heave = att(at::kHeave);
  m.has_heave = flag(heave);
  m.heave_m = value<float>(heave, a.heave.heave);
  m.heave_rate_mps = value<float>(heave, a.heave.heave_rate);
  m.delayed_heave_m = value<float>(heave, a.heave.delayed_heave);

  m.has_pos_lla = flag(ins(in::kPosLla));
  m.lat_deg = value<double>(ins(in::kPosLla), d.pos_lla.x());
  m.lon_deg = value<double>(ins(in::kPosLla), d.pos_lla.y());
  m.alt_m = value<double>(ins(in::kPosLla), d.pos_lla.z());
  m.has_pos_ecef = flag(ins(in::kPosEcef));
  put(ins(in::kPosEcef), d.pos_ecef, m.pos_ecef_m);
  m.has_vel_body = flag(ins(in::kVelBody));
  put(ins(in::kVelBody), d.vel_body, m.vel_body_mps);
  m.has_vel_ned = flag(ins(in::kVelNed));
  put(ins(in::kVelNed), d.vel_ned, m.vel_ned_mps);
  m.has_vel_ecef = flag(ins(in::kVelEcef));
  put(ins(in::kVelEcef), d.vel_ecef, m.vel_ecef_mps);
  m.has_mag_ecef = flag(ins(in::kMagEcef));
  put(ins(in::kMagEcef), d.mag_ecef, m.mag_ecef_gauss);
  m.has_accel_ecef = flag(ins(in::kAccelEcef));
  put(ins(in::kAccelEcef), d.accel_ecef, m.accel_ecef_mps2);
  m.has_linear_accel_ecef = flag(ins(in::kLinearAccelEcef));
  put(ins(in::kLinearAccelEcef), d.linear_accel_ecef, m.linear_accel_ecef_mps2);
  m.has_pos_u = flag(ins(in::kPosU));
  m.pos_u_m = value<float>(ins(in::kPosU), d.pos_u);
  m.has_vel_u = flag(ins(in::kVelU));
  m.vel_u_mps = value<float>(ins(in::kVelU), d.vel_u);
}

constexpr std::uint32_t kSatInfoBit = 1u << bin::gnss::kSatInfo;
constexpr std::uint32_t kRawMeasBit = 1u << bin::gnss::kRawMeas;

}  // namespace

bool fillDeviceTime(const protocol::binary::BinaryOutput& out, std::int8_t binary_output, vn::device_time_t& time) {
  return fillTime(out.quantities(), out.time, binary_output, time);
}

MessageBuilder::MessageBuilder(MessageBuilderOptions options) : options_(options) {
  // Reserve the largest element count a packet can carry (a u8), so no
  // packet ever makes the vectors grow.
  sat_info_.sats.reserve(bin::kMaxSatellites);
  raw_.sats.reserve(bin::kMaxSatellites);
}

MessageSet MessageBuilder::build(const protocol::binary::BinaryOutput& out, std::int64_t host_utime,
                                 std::optional<std::int64_t> device_host_us) {
  // Group-1 fields folded onto their own groups: one presence test per quantity.
  const bin::OutputSelection q = out.quantities();
  MessageSet made;

  vn::device_time_t& time = timing_.time;
  const bool has_time = fillTime(q, out.time, options_.binary_output, time);
  if (device_host_us && time.has_time_startup) {
    time.has_host_time = true;
    time.host_time_us = *device_host_us;
  }
  if (has_time) {
    timing_.utime = host_utime;
    made.add(Message::kTiming);
  }

  if (groupBits(q, Group::kImu) != 0) {
    imu_.utime = host_utime;
    imu_.time = time;
    fillImu(q, out.imu, options_.delta_frame, imu_);
    made.add(Message::kImu);
  }
  const std::uint32_t gnss_bits = groupBits(q, Group::kGnss);
  if ((gnss_bits & ~(kSatInfoBit | kRawMeasBit)) != 0) {
    gnss_.utime = host_utime;
    gnss_.time = time;
    fillGnss(q, out.gnss, gnss_);
    made.add(Message::kGnss);
  }
  if ((gnss_bits & kSatInfoBit) != 0) {
    sat_info_.utime = host_utime;
    sat_info_.time = time;
    fillSatInfo(out.gnss.sat_info, sat_info_);
    made.add(Message::kGnssSatInfo);
  }
  if ((gnss_bits & kRawMeasBit) != 0) {
    raw_.utime = host_utime;
    raw_.time = time;
    fillRaw(out.gnss.raw_meas, raw_);
    made.add(Message::kGnssRaw);
  }
  if (groupBits(q, Group::kAttitude) != 0 || groupBits(q, Group::kIns) != 0) {
    ins_.utime = host_utime;
    ins_.time = time;
    fillIns(q, out.attitude, out.ins, ins_);
    made.add(Message::kIns);
  }
  return made;
}

}  // namespace vn::driver

namespace vn::driver {
namespace {

namespace bin = vn::protocol::binary;
using protocol::Status;

std::string fmt(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

template <class Vec>
bool finiteAll(const Vec& v) {
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(static_cast<double>(v[i]))) return false;
  return true;
}

// Every component finite and within +-limit.
template <class Vec>
Status inRange(const char* what, const Vec& v, double limit, const char* unit) {
  if (!finiteAll(v)) return Status::Error(std::string(what) + " is not finite; a sensor always reads a number");
  for (int i = 0; i < v.size(); ++i) {
    const double x = static_cast<double>(v[i]);
    if (std::abs(x) > limit)
      return Status::Error(std::string(what) + " reads " + fmt(x) + " " + unit + "; the sensor's range is +-" +
                           fmt(limit) + " " + unit);
  }
  return Status::Ok();
}

Status between(const char* what, double x, double lo, double hi, const char* unit) {
  if (!std::isfinite(x) || x < lo || x > hi)
    return Status::Error(std::string(what) + " reads " + fmt(x) + " " + unit + "; plausible is [" + fmt(lo) + ", " +
                         fmt(hi) + "] " + unit);
  return Status::Ok();
}

}  // namespace

Status PlausibilityCheck::checkValues(const bin::BinaryOutput& out) const {
  const bin::OutputSelection q = out.quantities();
  const PlausibilityLimits& l = limits_;
  auto imu = [&](int bit) { return q.has(bin::Group::kImu, bit); };
  using namespace bin::imu;
  const bin::ImuOutputs& d = out.imu;
  const double rate_deg = l.max_angular_rate_radps * 180.0 / 3.14159265358979323846;
  Status s = Status::Ok();
  if (imu(kUncompGyro) && !(s = inRange("UncompGyro", d.uncomp_gyro, l.max_angular_rate_radps, "rad/s"))) return s;
  if (imu(kAngularRate) && !(s = inRange("AngularRate", d.angular_rate, l.max_angular_rate_radps, "rad/s")))
    return s;
  if (imu(kUncompAccel) && !(s = inRange("UncompAccel", d.uncomp_accel, l.max_accel_mps2, "m/s^2"))) return s;
  if (imu(kAccel) && !(s = inRange("Accel", d.accel, l.max_accel_mps2, "m/s^2"))) return s;
  if (imu(kUncompMag) && !(s = inRange("UncompMag", d.uncomp_mag, l.max_mag_gauss, "Gauss"))) return s;
  if (imu(kMag) && !(s = inRange("Mag", d.mag, l.max_mag_gauss, "Gauss"))) return s;
  if (imu(kTemp) && !(s = between("Temp", d.temperature, l.min_temperature_c, l.max_temperature_c, "deg C")))
    return s;
  if (imu(kPres) && !(s = between("Pres", d.pressure, l.min_pressure_kpa, l.max_pressure_kpa, "kPa"))) return s;
  if (imu(kDeltaTheta)) {
    if (!(s = between("DeltaTheta dtime", d.delta_time, 0.0, l.max_delta_time_s, "s"))) return s;
    // What the gyro can turn through in dtime (plus one float's rounding).
    if (!(s = inRange("DeltaTheta", d.delta_theta, rate_deg * d.delta_time + 1e-3, "deg"))) return s;
  }
  if (imu(kDeltaVel) && !(s = inRange("DeltaVel", d.delta_vel,
                                      l.max_accel_mps2 * (imu(kDeltaTheta) ? d.delta_time : l.max_delta_time_s) + 1e-3,
                                      "m/s")))
    return s;

  auto att = [&](int bit) { return q.has(bin::Group::kAttitude, bit); };
  const bin::AttitudeOutputs& a = out.attitude;
  if (att(bin::attitude::kYawPitchRoll)) {
    if (!(s = between("Yaw", a.ypr[0], -180.0, 180.0, "deg"))) return s;
    if (!(s = between("Pitch", a.ypr[1], -90.0, 90.0, "deg"))) return s;
    if (!(s = between("Roll", a.ypr[2], -180.0, 180.0, "deg"))) return s;
  }
  if (att(bin::attitude::kQuaternion) &&
      !(s = between("Quaternion norm", static_cast<double>(a.quaternion.coeffs().norm()), 0.99, 1.01, "")))
    return s;

  auto ins = [&](int bit) { return q.has(bin::Group::kIns, bit); };
  auto lla = [&](const char* what, const Eigen::Vector3d& p) {
    Status r = between(what, p[0], -90.0, 90.0, "deg latitude");
    if (r) r = between(what, p[1], -180.0, 180.0, "deg longitude");
    if (r && !std::isfinite(p[2])) r = Status::Error(std::string(what) + " altitude is not finite");
    return r;
  };
  if (ins(bin::ins::kPosLla) && !(s = lla("INS PosLla", out.ins.pos_lla))) return s;
  if (q.has(bin::Group::kGnss, bin::gnss::kPosLla) && !(s = lla("GNSS PosLla", out.gnss.pos_lla))) return s;
  return Status::Ok();
}

Status PlausibilityCheck::checkTime(std::int64_t t, int output, std::int64_t period_ns) {
  if (output < 0 || output >= kMaxOutputs) return Status::Ok();
  TimeLine& line = lines_[output];
  auto fits = [&](std::int64_t from) {
    const std::int64_t step = t - from;
    if (step <= 0 || step > limits_.max_time_step_ns) return false;
    if (period_ns <= 0) return true;
    const std::int64_t k = (step + period_ns / 2) / period_ns;
    const double off = std::abs(static_cast<double>(step - k * period_ns));
    return k >= 1 && off <= limits_.period_tolerance * static_cast<double>(period_ns);
  };
  const bool polled_may_arrive = line.polled_window > 0;
  if (polled_may_arrive) --line.polled_window;
  if (!line.anchored || fits(line.last_ns)) {
    line = TimeLine{true, t, false, 0, line.polled_window};
    return Status::Ok();
  }
  if (polled_may_arrive && t > line.last_ns) {
    line.polled_window = 0;  // the polled copy: the async time line goes on from last_ns
    return Status::Ok();
  }
  // A step the time line cannot make: a corrupted time stamp, or a reset of
  // the device.  A second packet that follows this one consistently starts
  // the new time line.
  if (line.has_candidate && fits(line.candidate_ns)) {
    line = TimeLine{true, t, false, 0, 0};
    return Status::Ok();
  }
  const std::int64_t last = line.last_ns;
  line.has_candidate = true;
  line.candidate_ns = t;
  return Status::Error("TimeStartup " + std::to_string(t) + " ns after " + std::to_string(last) +
                       " ns of the same output; the next one must come later by a whole number of periods (" +
                       std::to_string(period_ns) + " ns) and less than " +
                       std::to_string(limits_.max_time_step_ns / 1'000'000'000) + " s");
}

void PlausibilityCheck::expectPolled(int output) {
  if (output >= 0 && output < kMaxOutputs) lines_[output].polled_window = kPolledWindow;
}

Status PlausibilityCheck::check(const bin::BinaryOutput& out, int output, std::int64_t period_ns) {
  if (Status s = checkValues(out); !s) return s;
  if (out.quantities().has(bin::Group::kTime, bin::time::kTimeStartup)) {
    const std::int64_t t = static_cast<std::int64_t>(out.time.startup_ns);
    if (t < 0) return Status::Error("TimeStartup " + std::to_string(out.time.startup_ns) + " ns is beyond 2^63 ns");
    return checkTime(t, output, period_ns);
  }
  return Status::Ok();
}

void PlausibilityCheck::reset() {
  for (TimeLine& line : lines_) line = TimeLine{};
}

}  // namespace vn::driver
