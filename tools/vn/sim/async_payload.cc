#include "vn/sim/async_payload.h"

#include <algorithm>

namespace vn::sim {
namespace {

ascii::Vec3f v3(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }
ascii::Vec3d v3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
std::array<float, 4> xyzw(const Eigen::Quaternionf& q) { return {q.x(), q.y(), q.z(), q.w()}; }
double seconds(std::uint64_t ns) { return static_cast<double>(ns) * 1e-9; }
// Registers 63/64 have one attitude uncertainty; the filter gives one per
// angle (YprU).  The largest is the honest single figure.
float attitudeUncertainty(const BinaryOutput& o) { return o.attitude.ypr_u.maxCoeff(); }

}  // namespace

ascii::YawPitchRoll yprPayload(const BinaryOutput& o) { return {v3(o.attitude.ypr)}; }
ascii::Quaternion quaternionPayload(const BinaryOutput& o) { return {xyzw(o.attitude.quaternion)}; }
ascii::QuaternionMagAccelRate qmrPayload(const BinaryOutput& o) {
  return {xyzw(o.attitude.quaternion), v3(o.imu.mag), v3(o.imu.accel), v3(o.imu.angular_rate)};
}
ascii::DirectionCosineMatrix dcmPayload(const BinaryOutput& o) {
  // The ASCII DCM is row-major (async_ascii.h); the binary one column-major.
  ascii::DirectionCosineMatrix m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.dcm[static_cast<std::size_t>(3 * r + c)] = o.attitude.dcm(r, c);
  }
  return m;
}
ascii::Magnetic magPayload(const BinaryOutput& o) { return {v3(o.imu.mag)}; }
ascii::Acceleration accelPayload(const BinaryOutput& o) { return {v3(o.imu.accel)}; }
ascii::AngularRate gyroPayload(const BinaryOutput& o) { return {v3(o.imu.angular_rate)}; }
ascii::MagAccelRate marPayload(const BinaryOutput& o) {
  return {v3(o.imu.mag), v3(o.imu.accel), v3(o.imu.angular_rate)};
}
ascii::YprMagAccelRate ymrPayload(const BinaryOutput& o) {
  return {v3(o.attitude.ypr), v3(o.imu.mag), v3(o.imu.accel), v3(o.imu.angular_rate)};
}
ascii::YprBodyAccelRate ybaPayload(const BinaryOutput& o) {
  return {v3(o.attitude.ypr), v3(o.attitude.linear_accel_body), v3(o.imu.angular_rate)};
}
ascii::YprInertialAccelRate yiaPayload(const BinaryOutput& o) {
  return {v3(o.attitude.ypr), v3(o.attitude.linear_accel_ned), v3(o.imu.angular_rate)};
}
ascii::ImuMeasurements imuPayload(const BinaryOutput& o) {
  return {v3(o.imu.uncomp_mag), v3(o.imu.uncomp_accel), v3(o.imu.uncomp_gyro), o.imu.temperature, o.imu.pressure};
}
ascii::GnssLla gpsPayload(const BinaryOutput& o) {
  const auto& g = o.gnss;
  ascii::GnssLla m;
  m.tow = seconds(g.tow_ns);
  m.week = g.week;
  m.fix = static_cast<std::uint8_t>(g.fix);
  m.num_sats = g.num_sats;
  m.lla = v3(g.pos_lla);
  m.vel_ned = v3(g.vel_ned);
  m.pos_acc = v3(g.pos_u);
  m.speed_acc = g.vel_u;
  m.time_acc = g.time_u;
  return m;
}
ascii::GnssEcef gpePayload(const BinaryOutput& o) {
  const auto& g = o.gnss;
  ascii::GnssEcef m;
  m.tow = seconds(g.tow_ns);
  m.week = g.week;
  m.fix = static_cast<std::uint8_t>(g.fix);
  m.num_sats = g.num_sats;
  m.position = v3(g.pos_ecef);
  m.velocity = v3(g.vel_ecef);
  m.pos_acc = v3(g.pos_u);
  m.speed_acc = g.vel_u;
  m.time_acc = g.time_u;
  return m;
}
ascii::InsLla insPayload(const BinaryOutput& o) {
  ascii::InsLla m;
  m.tow = seconds(o.time.gps_tow_ns);
  m.week = o.time.gps_week;
  m.status = o.ins.status.raw;
  m.ypr = v3(o.attitude.ypr);
  m.lla = v3(o.ins.pos_lla);
  m.vel_ned = v3(o.ins.vel_ned);
  m.att_uncertainty = attitudeUncertainty(o);
  m.pos_uncertainty = o.ins.pos_u;
  m.vel_uncertainty = o.ins.vel_u;
  return m;
}
ascii::InsEcef inePayload(const BinaryOutput& o) {
  ascii::InsEcef m;
  m.tow = seconds(o.time.gps_tow_ns);
  m.week = o.time.gps_week;
  m.status = o.ins.status.raw;
  m.ypr = v3(o.attitude.ypr);
  m.position = v3(o.ins.pos_ecef);
  m.velocity = v3(o.ins.vel_ecef);
  m.att_uncertainty = attitudeUncertainty(o);
  m.pos_uncertainty = o.ins.pos_u;
  m.vel_uncertainty = o.ins.vel_u;
  return m;
}
ascii::InsStateLla islPayload(const BinaryOutput& o) {
  return {v3(o.attitude.ypr), v3(o.ins.pos_lla), v3(o.ins.vel_ned), v3(o.imu.accel), v3(o.imu.angular_rate)};
}
ascii::InsStateEcef isePayload(const BinaryOutput& o) {
  return {v3(o.attitude.ypr), v3(o.ins.pos_ecef), v3(o.ins.vel_ecef), v3(o.imu.accel), v3(o.imu.angular_rate)};
}
ascii::DeltaThetaVelocity dtvPayload(const DeltaOutput& d) {
  return {d.delta_time, v3(d.delta_theta), v3(d.delta_velocity)};
}
ascii::Heave hvePayload(const BinaryOutput& o) {
  return {o.attitude.heave.heave, o.attitude.heave.heave_rate, o.attitude.heave.delayed_heave};
}

ascii::AsyncPayload asyncPayload(ascii::AsyncType type, const BinaryOutput& o, const DeltaOutput& delta) {
  using T = ascii::AsyncType;
  switch (type) {
    case T::kYpr: return yprPayload(o);
    case T::kQtn: return quaternionPayload(o);
    case T::kQmr: return qmrPayload(o);
    case T::kDcm: return dcmPayload(o);
    case T::kMag: return magPayload(o);
    case T::kAcc: return accelPayload(o);
    case T::kGyr: return gyroPayload(o);
    case T::kMar: return marPayload(o);
    case T::kYmr: return ymrPayload(o);
    case T::kYba: return ybaPayload(o);
    case T::kYia: return yiaPayload(o);
    case T::kImu: return imuPayload(o);
    case T::kGps: return gpsPayload(o);
    case T::kGpe: return gpePayload(o);
    case T::kIns: return insPayload(o);
    case T::kIne: return inePayload(o);
    case T::kIsl: return islPayload(o);
    case T::kIse: return isePayload(o);
    case T::kDtv: return dtvPayload(delta);
    case T::kHve: return hvePayload(o);
  }
  return yprPayload(o);
}

}  // namespace vn::sim
