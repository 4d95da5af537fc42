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

namespace {

// What the step needs of one latitude: its sine and cosine, the meridian and
// prime-vertical radii (wgs84.h's formulas, from the one sine), the earth
// rate and the transport rate.  earthRateNed / transportRateNed /
// meridianRadius / primeVerticalRadius would take five sines, a cosine and a
// tangent of the same angle per call.
struct LatitudeTerms {
  double s = 0.0, c = 1.0, rm = 0.0, rn = 0.0;
  LatitudeTerms(double sin_lat, double cos_lat) : s(sin_lat), c(cos_lat) {
    const double w2 = 1.0 - wgs84::kE2 * s * s;
    const double w = std::sqrt(w2);
    rm = wgs84::kA * (1.0 - wgs84::kE2) / (w2 * w);
    rn = wgs84::kA / w;
  }
  Eigen::Vector3d earthRate() const { return {wgs84::kOmegaIe * c, 0.0, -wgs84::kOmegaIe * s}; }
  Eigen::Vector3d transportRate(double h, const Eigen::Vector3d& v) const {
    const double rn_h = rn + h, rm_h = rm + h;
    return {v.y() / rn_h, -v.x() / rm_h, -v.y() * (s / c) / rn_h};
  }
};

}  // namespace

void mechanize(const InertialIncrement& inc, const Eigen::Vector3d& g_n, InsState& s,
               MechanizationOutput& out) {
  const double dt = inc.dt;
  const double lat0 = s.latitude;
  const double h0 = s.height;
  const Eigen::Vector3d v0 = s.v_n;
  const LatitudeTerms at0(std::sin(lat0), std::cos(lat0));

  // Velocity: specific force resolved with the attitude at the start, turned by
  // half the navigation frame's rotation over the step; then gravity/Coriolis.
  const Eigen::Vector3d w_ie = at0.earthRate();
  const Eigen::Vector3d w_en = at0.transportRate(h0, v0);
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
  s.latitude = lat0 + v_mid.x() / (at0.rm + h_mid) * dt;
  // The mid latitude is d = v_N dt / 2R from lat0 (1e-8 rad at 100 m/s and
  // 800 Hz): its sine and cosine to first order in d.  The d^2 / 2 left out
  // is below the rounding at the IMU rate and 4e-11 for a 1 s (bridged)
  // interval at 100 m/s, i.e. 4 nm of that step's longitude change.
  const double d = 0.5 * (s.latitude - lat0);
  const LatitudeTerms mid(at0.s + at0.c * d, at0.c - at0.s * d);
  s.longitude += v_mid.y() / ((mid.rn + h_mid) * mid.c) * dt;
  if (s.longitude > std::numbers::pi) s.longitude -= 2.0 * std::numbers::pi;
  if (s.longitude < -std::numbers::pi) s.longitude += 2.0 * std::numbers::pi;

  // Attitude: body rotation (right) and the navigation frame's rotation at
  // the mid-point of the step (left).
  const Eigen::Vector3d w_in_mid = mid.earthRate() + mid.transportRate(h_mid, v_mid);
  const Eigen::Quaterniond q_bb = quaternionFromRotationVector(inc.delta_theta);
  const Eigen::Quaterniond q_nn = quaternionFromRotationVector(-w_in_mid * dt);
  s.q_nb = (q_nn * s.q_nb * q_bb).normalized();
}

}  // namespace vn::nav
