#include "vn/nav/ins_mechanization.h"

#include <cmath>
#include <numbers>

#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"

namespace vn::nav {

InertialIncrement twoSampleCorrected(const InertialIncrement& previous, const InertialIncrement& current) {
  InertialIncrement out = current;
  out.delta_theta += previous.delta_theta.cross(current.delta_theta) / 12.0;
  out.delta_v += 0.5 * current.delta_theta.cross(current.delta_v) +
                 (previous.delta_theta.cross(current.delta_v) + previous.delta_v.cross(current.delta_theta)) / 12.0;
  return out;
}

void mechanize(const InertialIncrement& inc, const Eigen::Vector3d& g_n, InsState& s,
               MechanizationOutput& out) {
  const double dt = inc.dt;
  const double lat0 = s.latitude;
  const double h0 = s.height;
  const Eigen::Vector3d v0 = s.v_n;

  // Velocity: specific force resolved with the attitude at the start, turned by
  // half the navigation frame's rotation over the step; then gravity/Coriolis.
  const Eigen::Vector3d w_ie = earthRateNed(lat0);
  const Eigen::Vector3d w_en = transportRateNed(lat0, h0, v0);
  const Eigen::Vector3d zeta = (w_ie + w_en) * dt;
  const Eigen::Vector3d dv_body_n = s.q_nb * inc.delta_v;
  const Eigen::Vector3d dv_f = dv_body_n - 0.5 * zeta.cross(dv_body_n);
  const Eigen::Vector3d dv_g = (g_n - (2.0 * w_ie + w_en).cross(v0)) * dt;
  s.v_n = v0 + dv_f + dv_g;
  out.f_n = dv_f / dt;
  out.g_n = g_n;

  // Position: trapezoid on the mean velocity, radii at the mid height/latitude.
  const Eigen::Vector3d v_mid = 0.5 * (v0 + s.v_n);
  s.height = h0 - v_mid.z() * dt;
  const double h_mid = 0.5 * (h0 + s.height);
  s.latitude = lat0 + v_mid.x() / (meridianRadius(lat0) + h_mid) * dt;
  const double lat_mid = 0.5 * (lat0 + s.latitude);
  s.longitude += v_mid.y() / ((primeVerticalRadius(lat_mid) + h_mid) * std::cos(lat_mid)) * dt;
  if (s.longitude > std::numbers::pi) s.longitude -= 2.0 * std::numbers::pi;
  if (s.longitude < -std::numbers::pi) s.longitude += 2.0 * std::numbers::pi;

  // Attitude: body rotation (right) and the navigation frame's rotation at
  // the mid-point of the step (left).
  const Eigen::Vector3d w_in_mid = earthRateNed(lat_mid) + transportRateNed(lat_mid, h_mid, v_mid);
  const Eigen::Quaterniond q_bb = quaternionFromRotationVector(inc.delta_theta);
  const Eigen::Quaterniond q_nn = quaternionFromRotationVector(-w_in_mid * dt);
  s.q_nb = (q_nn * s.q_nb * q_bb).normalized();
}

}  // namespace vn::nav
