#include "vn/sim/delta_integrator.h"

#include <numbers>

#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"

namespace vn::sim {

DeltaConfig DeltaConfig::fromRegister(const protocol::RegisterValue& reg82) {
  DeltaConfig config;
  switch (reg82.integer(0)) {
    case 1: config.frame = Frame::kNed; break;
    case 2: config.frame = Frame::kEcef; break;
    default: config.frame = Frame::kBody; break;
  }
  config.gyro_bias = reg82.integer(1) == 1;
  config.accel_bias = reg82.integer(2) == 1;
  return config;
}

void DeltaIntegrator::add(const DeviceSnapshot& s, const DeltaConfig& config) {
  Eigen::Vector3d dtheta = s.tick_delta_theta;
  Eigen::Vector3d dv = s.tick_delta_v;
  if (config.gyro_bias) dtheta -= s.gyro_bias * s.tick_dt;
  if (config.accel_bias) dv -= s.accel_bias * s.tick_dt;
  if (body_.count() == 0) {
    // The snapshot's attitude is the one after this tick's rotation; the
    // interval starts before it.
    q_nb_start_ = (s.q_nb * vn::nav::quaternionFromRotationVector(dtheta).conjugate()).normalized();
    latitude_start_ = s.latitude;
    longitude_start_ = s.longitude;
  }
  body_.add(dtheta, dv, s.tick_dt);
}

DeltaOutput DeltaIntegrator::value(const DeltaConfig& config) const {
  const ImuIncrement total = body_.total();
  Eigen::Matrix3d to_frame = Eigen::Matrix3d::Identity();
  if (config.frame != DeltaConfig::Frame::kBody) to_frame = q_nb_start_.toRotationMatrix();
  if (config.frame == DeltaConfig::Frame::kEcef) {
    to_frame = vn::nav::rotationNedToEcef(latitude_start_, longitude_start_) * to_frame;
  }
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  DeltaOutput out;
  out.delta_time = static_cast<float>(total.dt);
  out.delta_theta = (to_frame * total.delta_theta * kDegPerRad).cast<float>();
  out.delta_velocity = (to_frame * total.delta_v).cast<float>();
  return out;
}

void DeltaIntegrator::reset() { body_.reset(); }

}  // namespace vn::sim
