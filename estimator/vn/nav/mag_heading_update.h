// Magnetic heading aiding: the azimuth of the body-frame magnetometer reading
// resolved in NED with the INS attitude, against the azimuth of the WMM
// reference field at the current position and date.  Only heading is taken
// from the magnetometer (tilt comes from the accelerometers and GNSS), so the
// measurement is one angle.  The noise adapts to the innovation statistics
// (magnetic disturbances are tuned out, as the manual's VPE does).
#pragma once
#include <Eigen/Core>

#include "vn/nav/gnss_update.h"
#include "vn/nav/ins_state.h"

namespace vn::nav {

// dz = azimuth(C_nb m_b) - azimuth(m_ref_n) (rad, wrapped); H on phi is the
// exact linearisation (dip included).  Fails (returns false) when either
// field has no horizontal component.
bool magHeadingMeasurement(const InsState& state, const Eigen::Vector3d& mag_b, const Eigen::Vector3d& mag_ref_n,
                           double sigma, Measurement<1>& out);

// Adaptive measurement variance: R = max(R0, E[dz^2] - H P H^T) with the
// expectation an exponential average over `window` updates.
class AdaptiveVariance {
 public:
  AdaptiveVariance(double nominal_variance, double window) : r0_(nominal_variance), alpha_(1.0 / window) {}
  double variance() const { return r_; }
  void add(double dz, double hph) {
    mean_square_ = initialized_ ? (1.0 - alpha_) * mean_square_ + alpha_ * dz * dz : dz * dz;
    initialized_ = true;
    r_ = std::max(r0_, mean_square_ - hph);
  }
  void reset() { initialized_ = false; r_ = r0_; }

 private:
  double r0_;
  double alpha_;
  double r_ = r0_;
  double mean_square_ = 0.0;
  bool initialized_ = false;
};

}  // namespace vn::nav
