#include "vn/estimator/message_conversion.h"

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <numbers>
#include <type_traits>

#include "vn/big_endian.h"
#include "vn/nav/rotations.h"

namespace vn::estimator {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

template <typename T>
bool finite3(const T (&v)[3]) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
template <typename T>
Eigen::Vector3d vec3(const T (&v)[3]) {
  return {static_cast<double>(v[0]), static_cast<double>(v[1]), static_cast<double>(v[2])};
}
// Written out: GCC kept a loop of 3 with a multiplication by 1.0 (INS_STATE at
// 800 Hz has 17 of these).
void put3(const Eigen::Vector3d& v, double (&out)[3]) {
  out[0] = v[0];
  out[1] = v[1];
  out[2] = v[2];
}
void put3(const Eigen::Vector3d& v, double (&out)[3], double scale) {
  out[0] = v[0] * scale;
  out[1] = v[1] * scale;
  out[2] = v[2] * scale;
}
Status nonFinite(const char* field) {
  return Status::Error(std::string(field) + " is not finite (NaN or infinity); expected a finite number");
}

}  // namespace

Result<nav::ImuSample> imuSampleFromMessage(const vn::imu_t& msg, double fallback_dt) {
  if (!msg.time.has_time_startup) {
    return Status::Error("imu_t without TimeStartup (time.has_time_startup false); the estimator runs on device "
                         "time: add Time.TimeStartup to the IMU output");
  }
  nav::ImuSample s;
  s.time = static_cast<double>(msg.time.time_startup_ns) * 1e-9;

  const bool device_increments = msg.has_delta_theta && msg.has_delta_vel && msg.has_delta_time &&
                                 msg.delta_frame == vn::imu_t::DELTA_FRAME_BODY;
  if (device_increments) {
    if (!std::isfinite(msg.delta_time_s) || !(msg.delta_time_s > 0.0f)) {
      return Status::Error("imu_t delta_time_s is " + std::to_string(msg.delta_time_s) +
                           "; expected a finite interval > 0 s");
    }
    if (!finite3(msg.delta_theta_deg)) return nonFinite("imu_t delta_theta_deg");
    if (!finite3(msg.delta_vel_mps)) return nonFinite("imu_t delta_vel_mps");
    s.dt = static_cast<double>(msg.delta_time_s);
    s.delta_theta = vec3(msg.delta_theta_deg) * kDegToRad;
    s.delta_v = vec3(msg.delta_vel_mps);
  } else {
    double dt = msg.has_delta_time && msg.delta_time_s > 0.0f ? static_cast<double>(msg.delta_time_s) : fallback_dt;
    if (!std::isfinite(dt) || !(dt > 0.0)) {
      return Status::Error("imu_t has no delta_time_s and the interval since the previous sample is " +
                           std::to_string(dt) + " s; expected > 0 s");
    }
    const float (*rate)[3] = msg.has_angular_rate ? &msg.angular_rate_radps
                             : msg.has_uncomp_gyro ? &msg.uncomp_gyro_radps
                                                   : nullptr;
    const float (*accel)[3] = msg.has_accel ? &msg.accel_mps2 : msg.has_uncomp_accel ? &msg.uncomp_accel_mps2 : nullptr;
    if (rate == nullptr || accel == nullptr) {
      return Status::Error(
          "imu_t carries neither body-frame delta theta + delta velocity (with delta_frame BODY) nor an angular rate "
          "and acceleration; expected Imu.DeltaTheta + Imu.DeltaVel, or Imu.AngularRate + Imu.Accel");
    }
    if (!finite3(*rate)) return nonFinite("imu_t angular rate");
    if (!finite3(*accel)) return nonFinite("imu_t acceleration");
    s.dt = dt;
    s.delta_theta = vec3(*rate) * dt;
    s.delta_v = vec3(*accel) * dt;
  }
  if (msg.has_mag && finite3(msg.mag_gauss)) {
    s.has_mag = true;
    s.mag = vec3(msg.mag_gauss);
  }
  if (msg.has_pres && std::isfinite(msg.pres_kpa) && msg.pres_kpa > 0.0f) {
    s.has_pressure = true;
    s.pressure = static_cast<double>(msg.pres_kpa);
  }
  return s;
}

std::optional<std::int64_t> gnssLatencyNs(const vn::gnss_t& msg, std::optional<std::int64_t> gps_minus_startup_ns,
                                          double max_latency_s) {
  if (!msg.has_tow) return std::nullopt;
  if (msg.has_time_info && !(msg.time_info_status & vn::gnss_t::TIME_INFO_TIME_OK)) return std::nullopt;
  // The packet's GPS time of week: its own Time group if valid, else TimeStartup + the learnt offset.
  const bool time_status_ok =
      !msg.time.has_time_status || (msg.time.time_status & vn::device_time_t::TIME_STATUS_TIME_OK);
  std::optional<std::int64_t> packet_tow;
  if (msg.time.has_gps_tow && time_status_ok) {
    packet_tow = msg.time.gps_tow_ns;
  } else if (msg.time.has_time_gps && time_status_ok) {
    packet_tow = msg.time.time_gps_ns % kNanosPerGpsWeek;
  } else if (gps_minus_startup_ns && msg.time.has_time_startup) {
    packet_tow = (msg.time.time_startup_ns + *gps_minus_startup_ns) % kNanosPerGpsWeek;
  }
  if (!packet_tow) return std::nullopt;
  std::int64_t latency = (*packet_tow - msg.tow_ns) % kNanosPerGpsWeek;
  if (latency > kNanosPerGpsWeek / 2) latency -= kNanosPerGpsWeek;
  if (latency < -kNanosPerGpsWeek / 2) latency += kNanosPerGpsWeek;
  if (latency < 0 || static_cast<double>(latency) > max_latency_s * 1e9) return std::nullopt;
  return latency;
}

Result<nav::GnssSample> gnssSampleFromMessage(const vn::gnss_t& msg,
                                              std::optional<std::int64_t> gps_minus_startup_ns,
                                              double max_latency_s) {
  if (!msg.time.has_time_startup) {
    return Status::Error("gnss_t without TimeStartup (time.has_time_startup false); expected Time.TimeStartup in "
                         "the GNSS output");
  }
  if (!msg.has_pos_lla) {
    return Status::Error("gnss_t without PosLla (has_pos_lla false); expected Gnss.PosLla in the GNSS output");
  }
  if (!std::isfinite(msg.lat_deg) || !std::isfinite(msg.lon_deg) || !std::isfinite(msg.alt_m)) {
    return nonFinite("gnss_t lat_deg/lon_deg/alt_m");
  }
  if (std::abs(msg.lat_deg) > 90.0 || std::abs(msg.lon_deg) > 360.0) {
    return Status::Error("gnss_t lat_deg " + std::to_string(msg.lat_deg) + " / lon_deg " +
                         std::to_string(msg.lon_deg) + " out of range; expected |lat| <= 90, |lon| <= 360");
  }
  nav::GnssSample g;
  const auto latency = gnssLatencyNs(msg, gps_minus_startup_ns, max_latency_s);
  g.time = static_cast<double>(msg.time.time_startup_ns - latency.value_or(0)) * 1e-9;
  g.fix = msg.has_fix ? msg.fix : 0;
  g.num_sats = msg.has_num_sats ? msg.num_sats : 0;
  g.latitude = msg.lat_deg * kDegToRad;
  g.longitude = msg.lon_deg * kDegToRad;
  g.height = msg.alt_m;
  if (msg.has_pos_u && finite3(msg.pos_u_ned_m) && msg.pos_u_ned_m[0] > 0 && msg.pos_u_ned_m[1] > 0 &&
      msg.pos_u_ned_m[2] > 0) {
    g.position_sigma = vec3(msg.pos_u_ned_m);
  }
  if (msg.has_vel_ned && finite3(msg.vel_ned_mps)) {
    g.has_velocity = true;
    g.velocity_ned = vec3(msg.vel_ned_mps);
    if (msg.has_vel_u && std::isfinite(msg.vel_u_mps) && msg.vel_u_mps > 0.0f) {
      g.velocity_sigma = static_cast<double>(msg.vel_u_mps);
    }
  }
  const bool date_ok = !msg.has_time_info || (msg.time_info_status & vn::gnss_t::TIME_INFO_DATE_OK);
  if (msg.has_week && msg.has_tow && date_ok) {
    g.gps_time = static_cast<double>(msg.week) * 604800.0 + static_cast<double>(msg.tow_ns) * 1e-9;
  } else if (msg.time.has_time_gps) {
    g.gps_time = static_cast<double>(msg.time.time_gps_ns - latency.value_or(0)) * 1e-9;
  } else if (gps_minus_startup_ns) {
    g.gps_time = static_cast<double>(msg.time.time_startup_ns + *gps_minus_startup_ns - latency.value_or(0)) * 1e-9;
  }
  return g;
}

void toMessage(const nav::NavSolution& s, std::int64_t utime, const DeviceStamp& stamp, vn::ins_state_t& out) {
  out.utime = utime;
  out.time_startup_ns = stamp.time_startup_ns;
  out.has_time_gps = stamp.has_time_gps ? 1 : 0;
  out.time_gps_ns = stamp.has_time_gps ? stamp.time_gps_ns : 0;
  out.ins_status = static_cast<std::int32_t>((s.ins_status & ~0x0003u) | static_cast<unsigned>(s.mode));

  const Eigen::Vector4d xyzw = nav::xyzwFromQuaternion(s.q_nb);
  for (int i = 0; i < 4; ++i) out.quat_xyzw[i] = xyzw[i];
  put3(s.ypr, out.ypr_deg, kRadToDeg);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.dcm_ned_to_body[r][c] = s.C_bn(r, c);

  out.lat_deg = s.latitude * kRadToDeg;
  out.lon_deg = s.longitude * kRadToDeg;
  out.alt_m = s.height;
  put3(s.position_ecef, out.pos_ecef_m);

  put3(s.velocity_ned, out.vel_ned_mps);
  put3(s.velocity_body, out.vel_body_mps);
  put3(s.velocity_ecef, out.vel_ecef_mps);

  put3(s.accel_body, out.accel_body_mps2);
  put3(s.accel_ned, out.accel_ned_mps2);
  put3(s.linear_accel_body, out.linear_accel_body_mps2);
  put3(s.linear_accel_ned, out.linear_accel_ned_mps2);
  put3(s.angular_rate, out.angular_rate_radps);

  put3(s.gyro_bias, out.gyro_bias_radps);
  put3(s.accel_bias, out.accel_bias_mps2);
  out.baro_bias_m = s.baro_bias;

  put3(s.attitude_sigma, out.att_sigma_deg, kRadToDeg);
  put3(s.position_sigma, out.pos_sigma_ned_m);
  put3(s.velocity_sigma, out.vel_sigma_ned_mps);
}

void toMessage(const nav::HeaveOutput& h, std::int64_t utime, const DeviceStamp& stamp, vn::heave_t& out) {
  out.utime = utime;
  out.time_startup_ns = stamp.time_startup_ns;
  out.has_time_gps = stamp.has_time_gps ? 1 : 0;
  out.time_gps_ns = stamp.has_time_gps ? stamp.time_gps_ns : 0;
  out.valid = h.valid ? 1 : 0;
  out.heave_m = h.heave;
  out.heave_rate_mps = h.heave_rate;
  out.wave_period_s = h.wave_period;
  out.has_delayed = h.has_delayed ? 1 : 0;
  out.delayed_heave_m = h.has_delayed ? h.delayed_heave : 0.0;
  if (h.has_delayed) {
    // The delay is relative to the real-time sample, so it carries over to both clocks exactly.
    const auto delay_ns = static_cast<std::int64_t>(std::llround((h.time - h.delayed_time) * 1e9));
    out.delayed_time_startup_ns = stamp.time_startup_ns - delay_ns;
    out.delayed_time_gps_ns = stamp.has_time_gps ? stamp.time_gps_ns - delay_ns : 0;
  } else {
    out.delayed_time_startup_ns = 0;
    out.delayed_time_gps_ns = 0;
  }
}

namespace {

using vn::lcmlog::swapBigEndian;

// Big-endian fields read in order from a buffer known to hold them all.
class BigEndianFields {
 public:
  explicit BigEndianFields(const std::uint8_t* p) : p_(p) {}
  const std::uint8_t* position() const { return p_; }
  void get(std::int8_t& v) { v = static_cast<std::int8_t>(*p_++); }
  void get(std::int16_t& v) { v = static_cast<std::int16_t>(load<std::uint16_t>()); }
  void get(std::int32_t& v) { v = static_cast<std::int32_t>(load<std::uint32_t>()); }
  void get(std::int64_t& v) { v = static_cast<std::int64_t>(load<std::uint64_t>()); }
  void get(float& v) { v = std::bit_cast<float>(load<std::uint32_t>()); }
  template <typename T, std::size_t N>
  void get(T (&a)[N]) {
#pragma GCC unroll 4
    for (T& v : a) get(v);
  }

 private:
  template <typename U>
  U load() {
    U v;
    std::memcpy(&v, p_, sizeof v);
    p_ += sizeof v;
    v = swapBigEndian(v);
    return v;
  }
  const std::uint8_t* p_;
};

// Big-endian fields written in order into a buffer known to hold them all.
class BigEndianOut {
 public:
  explicit BigEndianOut(std::uint8_t* p) : p_(p) {}
  std::uint8_t* position() const { return p_; }
  void put(std::int8_t v) { *p_++ = static_cast<std::uint8_t>(v); }
  void put(std::int32_t v) { store(static_cast<std::uint32_t>(v)); }
  void put(std::int64_t v) { store(static_cast<std::uint64_t>(v)); }
  void put(double v) { store(std::bit_cast<std::uint64_t>(v)); }
  // `n` doubles from their bytes in memory (native order).
  void putDoubles(const unsigned char* bytes, int n) {
#pragma GCC unroll 8
    for (int i = 0; i < n; ++i) {
      std::uint64_t v;
      std::memcpy(&v, bytes + 8 * i, sizeof v);
      store(v);
    }
  }

 private:
  template <typename U>
  void store(U v) {
    v = swapBigEndian(v);
    std::memcpy(p_, &v, sizeof v);
    p_ += sizeof v;
  }
  std::uint8_t* p_;
};

// The doubles of ins_state_t.lcm from quat_xyzw on: all of them, declared in
// this order (each at the end of the one before), so the span holds exactly
// these, in their encoded order.
using vn::ins_state_t;
static_assert(std::is_standard_layout_v<ins_state_t>);
#define VN_FOLLOWS(a, b) (offsetof(ins_state_t, a) + sizeof(ins_state_t::a) == offsetof(ins_state_t, b))
static_assert(VN_FOLLOWS(quat_xyzw, ypr_deg) && VN_FOLLOWS(ypr_deg, dcm_ned_to_body) &&
              VN_FOLLOWS(dcm_ned_to_body, lat_deg) && VN_FOLLOWS(lat_deg, lon_deg) && VN_FOLLOWS(lon_deg, alt_m) &&
              VN_FOLLOWS(alt_m, pos_ecef_m) && VN_FOLLOWS(pos_ecef_m, vel_ned_mps) &&
              VN_FOLLOWS(vel_ned_mps, vel_body_mps) && VN_FOLLOWS(vel_body_mps, vel_ecef_mps) &&
              VN_FOLLOWS(vel_ecef_mps, accel_body_mps2) && VN_FOLLOWS(accel_body_mps2, accel_ned_mps2) &&
              VN_FOLLOWS(accel_ned_mps2, linear_accel_body_mps2) &&
              VN_FOLLOWS(linear_accel_body_mps2, linear_accel_ned_mps2) &&
              VN_FOLLOWS(linear_accel_ned_mps2, angular_rate_radps) &&
              VN_FOLLOWS(angular_rate_radps, gyro_bias_radps) && VN_FOLLOWS(gyro_bias_radps, accel_bias_mps2) &&
              VN_FOLLOWS(accel_bias_mps2, baro_bias_m) && VN_FOLLOWS(baro_bias_m, att_sigma_deg) &&
              VN_FOLLOWS(att_sigma_deg, pos_sigma_ned_m) && VN_FOLLOWS(pos_sigma_ned_m, vel_sigma_ned_mps));
#undef VN_FOLLOWS
static_assert(offsetof(ins_state_t, vel_sigma_ned_mps) + sizeof(ins_state_t::vel_sigma_ned_mps) -
                      offsetof(ins_state_t, quat_xyzw) ==
                  kInsStateDoubles * sizeof(double),
              "ins_state_t.lcm's doubles changed: update kInsStateDoubles and the list above");

// The encoded size of imu_t (fixed: no strings, no variable arrays).
int imuEncodedSize() {
  static const int size = vn::imu_t().getEncodedSize();
  return size;
}

}  // namespace

int decodeImu(const std::uint8_t* data, int size, vn::imu_t& msg) {
  const int total = imuEncodedSize();
  if (size < total) return -1;
  BigEndianFields f(data);
  std::int64_t hash = 0;
  f.get(hash);
  if (hash != vn::imu_t::getHash()) return -1;
  f.get(msg.utime);
  vn::device_time_t& t = msg.time;
  f.get(t.binary_output);
  f.get(t.has_time_startup);
  f.get(t.time_startup_ns);
  f.get(t.has_time_gps);
  f.get(t.time_gps_ns);
  f.get(t.has_gps_tow);
  f.get(t.gps_tow_ns);
  f.get(t.has_gps_week);
  f.get(t.gps_week);
  f.get(t.has_time_sync_in);
  f.get(t.time_sync_in_ns);
  f.get(t.has_time_pps);
  f.get(t.time_pps_ns);
  f.get(t.has_time_utc);
  f.get(t.time_utc.year);
  f.get(t.time_utc.month);
  f.get(t.time_utc.day);
  f.get(t.time_utc.hour);
  f.get(t.time_utc.minute);
  f.get(t.time_utc.second);
  f.get(t.time_utc.millisecond);
  f.get(t.has_sync_in_count);
  f.get(t.sync_in_count);
  f.get(t.has_sync_out_count);
  f.get(t.sync_out_count);
  f.get(t.has_time_status);
  f.get(t.time_status);
  f.get(t.has_host_time);
  f.get(t.host_time_us);
  f.get(msg.has_imu_status);
  f.get(msg.imu_status);
  f.get(msg.has_uncomp_mag);
  f.get(msg.uncomp_mag_gauss);
  f.get(msg.has_uncomp_accel);
  f.get(msg.uncomp_accel_mps2);
  f.get(msg.has_uncomp_gyro);
  f.get(msg.uncomp_gyro_radps);
  f.get(msg.has_temp);
  f.get(msg.temp_c);
  f.get(msg.has_pres);
  f.get(msg.pres_kpa);
  f.get(msg.has_delta_time);
  f.get(msg.delta_time_s);
  f.get(msg.has_delta_theta);
  f.get(msg.delta_theta_deg);
  f.get(msg.has_delta_vel);
  f.get(msg.delta_vel_mps);
  f.get(msg.delta_frame);
  f.get(msg.has_mag);
  f.get(msg.mag_gauss);
  f.get(msg.has_accel);
  f.get(msg.accel_mps2);
  f.get(msg.has_angular_rate);
  f.get(msg.angular_rate_radps);
  // Reading past the fixed size would be a layout out of step with imu_t.lcm.
  return f.position() - data == total ? total : -1;
}

const unsigned char* insStateDoubleBytes(const vn::ins_state_t& msg) {
  return reinterpret_cast<const unsigned char*>(&msg) + offsetof(vn::ins_state_t, quat_xyzw);
}

int encodeInsState(const vn::ins_state_t& msg, std::uint8_t* buf) {
  BigEndianOut f(buf);
  f.put(vn::ins_state_t::getHash());
  f.put(msg.utime);
  f.put(msg.time_startup_ns);
  f.put(msg.has_time_gps);
  f.put(msg.time_gps_ns);
  f.put(msg.ins_status);
  f.putDoubles(insStateDoubleBytes(msg), kInsStateDoubles);
  return static_cast<int>(f.position() - buf);
}

int encodeHeave(const vn::heave_t& msg, std::uint8_t* buf) {
  BigEndianOut f(buf);
  f.put(vn::heave_t::getHash());
  f.put(msg.utime);
  f.put(msg.time_startup_ns);
  f.put(msg.has_time_gps);
  f.put(msg.time_gps_ns);
  f.put(msg.valid);
  f.put(msg.heave_m);
  f.put(msg.heave_rate_mps);
  f.put(msg.wave_period_s);
  f.put(msg.has_delayed);
  f.put(msg.delayed_heave_m);
  f.put(msg.delayed_time_startup_ns);
  f.put(msg.delayed_time_gps_ns);
  return static_cast<int>(f.position() - buf);
}

}  // namespace vn::estimator
