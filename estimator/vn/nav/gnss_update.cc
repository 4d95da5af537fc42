#include "vn/nav/gnss_update.h"

#include <cmath>
#include <numbers>

#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"

namespace vn::nav {

Eigen::Vector3d nedDifference(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  double dlon = to.y() - from.y();
  if (dlon > std::numbers::pi) dlon -= 2.0 * std::numbers::pi;
  if (dlon < -std::numbers::pi) dlon += 2.0 * std::numbers::pi;
  return {(to.x() - from.x()) * (meridianRadius(from.x()) + from.z()),
          dlon * (primeVerticalRadius(from.x()) + from.z()) * std::cos(from.x()), -(to.z() - from.z())};
}

Measurement<3> gnssPositionMeasurement(const InsState& s, const Eigen::Vector3d& l_b, const Eigen::Vector3d& lla,
                                       const Eigen::Vector3d& sigma) {
  Measurement<3> m;
  const Eigen::Vector3d l_n = s.q_nb * l_b;
  m.dz = nedDifference(lla, Eigen::Vector3d(s.latitude, s.longitude, s.height)) + l_n;
  m.H.block<3, 3>(0, ekf::kPos).setIdentity();
  m.H.block<3, 3>(0, ekf::kAtt) = skew(l_n);
  m.R = sigma.cwiseProduct(sigma).asDiagonal();
  return m;
}

Measurement<3> gnssVelocityMeasurement(const InsState& s, const Eigen::Vector3d& l_b, const Eigen::Vector3d& w_ib_b,
                                       const Eigen::Vector3d& v_ned, double sigma) {
  Measurement<3> m;
  const Eigen::Matrix3d C_nb = s.q_nb.toRotationMatrix();
  const Eigen::Vector3d w_in = earthRateNed(s.latitude) + transportRateNed(s.latitude, s.height, s.v_n);
  const Eigen::Vector3d lever_velocity = C_nb * w_ib_b.cross(l_b);
  m.dz = s.v_n + lever_velocity - w_in.cross(C_nb * l_b) - v_ned;
  m.H.block<3, 3>(0, ekf::kVel).setIdentity();
  m.H.block<3, 3>(0, ekf::kAtt) = skew(lever_velocity);
  m.H.block<3, 3>(0, ekf::kGyroBias) = -C_nb * skew(l_b);
  m.R = Eigen::Matrix3d::Identity() * sigma * sigma;
  return m;
}

}  // namespace vn::nav
