#include "vn/nav/gravity.h"

#include <cmath>
#include <numbers>

#include <GeographicLib/NormalGravity.hpp>

namespace vn::nav {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// WGS-84's own definition (a, GM, omega, f), identical to the constants in wgs84.h.
const GeographicLib::NormalGravity& normalField() { return GeographicLib::NormalGravity::WGS84(); }

}  // namespace

double normalGravity(double lat, double h) {
  return gravityNed(lat, h).norm();
}

Eigen::Vector3d gravityNed(double lat, double h) {
  double gamma_north = 0.0;
  double gamma_up = 0.0;
  normalField().Gravity(lat * kDegPerRad, h, gamma_north, gamma_up);
  return {gamma_north, 0.0, -gamma_up};
}

Eigen::Vector3d gravityEcef(const Eigen::Vector3d& r_e) {
  Eigen::Vector3d g;
  normalField().U(r_e.x(), r_e.y(), r_e.z(), g.x(), g.y(), g.z());
  return g;
}

Eigen::Vector3d gravitationEcef(const Eigen::Vector3d& r_e) {
  Eigen::Vector3d g;
  normalField().V0(r_e.x(), r_e.y(), r_e.z(), g.x(), g.y(), g.z());
  return g;
}

}  // namespace vn::nav
