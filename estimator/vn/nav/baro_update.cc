#include "vn/nav/baro_update.h"

#include <cmath>

namespace vn::nav {
namespace {
constexpr double kP0 = 101.325;      // kPa at sea level
constexpr double kT0 = 288.15;       // K
constexpr double kLapse = 0.0065;    // K/m
constexpr double kG0 = 9.80665;      // m/s^2
constexpr double kR = 287.05287;     // J/(kg K)
constexpr double kTropopause = 11000.0;
}  // namespace

double pressureAltitude(double p) {
  const double exponent = kG0 / (kR * kLapse);
  const double t11 = kT0 - kLapse * kTropopause;
  const double p11 = kP0 * std::pow(t11 / kT0, exponent);
  if (p >= p11) return kT0 / kLapse * (1.0 - std::pow(p / kP0, 1.0 / exponent));
  return kTropopause - kR * t11 / kG0 * std::log(p / p11);
}

Measurement<1> baroMeasurement(const InsState& s, double h_baro, double sigma) {
  Measurement<1> m;
  m.dz(0) = s.height + s.baro_bias - h_baro;
  // h_hat - h = -dr_D; b_hat - b = -d_b (conventions in ins_state.h).
  m.H(0, ekf::kPos + 2) = -1.0;
  m.H(0, ekf::kBaroBias) = -1.0;
  m.R(0, 0) = sigma * sigma;
  return m;
}

}  // namespace vn::nav
