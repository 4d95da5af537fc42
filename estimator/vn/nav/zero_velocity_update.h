// A vehicle at rest: zero velocity (ZUPT) as a pseudo-measurement, and the
// detector that decides the IMU is still.  At rest nothing moves the INS but
// its errors: the update stops the drift of position (a car stopped in a
// GNSS outage otherwise keeps the velocity error it had, 0.1-0.3 m/s on
// vn-sim's drive) and, through the filter's correlations, corrects the
// tilt and accelerometer bias that made it.
//
// The detector is a variant of the SHOE statistic of Skog et al. (2010,
// "Zero-velocity detection -- an algorithm evaluation": the spread of f
// about its own mean instead of about g along it, so that the gravity model
// and the accelerometer bias do not enter), normalised by the datasheet
// white noise: over a window, T = mean |w_k|^2 / sg^2 + mean |f_k - mean f|^2 / sa^2
// with sg^2, sa^2 the per-sample variances of the gyro and accelerometer
// noise.  At rest T is about 6 (3 + 3 degrees of freedom); rotation,
// acceleration and the vibration of a moving vehicle raise it.  A vehicle
// whose engine shakes the IMU at rest reads above 6 still: raise the ratio.
// Conventions in ins_state.h; dz = predicted - measured = H dx + v.
#pragma once
#include <Eigen/Core>

#include "vn/nav/gnss_update.h"
#include "vn/nav/ins_state.h"

namespace vn::nav {

class StationaryDetector {
 public:
  // gyro / accel noise densities in rad/s/sqrt(Hz) and m/s^2/sqrt(Hz);
  // window in s; still when T < threshold_ratio x 6.
  StationaryDetector(double gyro_noise_density, double accel_noise_density, double window, double threshold_ratio);

  // One bias-compensated sample (rad/s, m/s^2, over dt s).  Returns true
  // when it closes a window; still() then describes it.
  bool add(const Eigen::Vector3d& w_ib_b, const Eigen::Vector3d& f_b, double dt);
  void reset();

  bool still() const { return still_; }
  double statistic() const { return statistic_; }     // T of the last window

 private:
  double gyro_density2_, accel_density2_, window_, threshold_;
  Eigen::Vector3d sum_f_ = Eigen::Vector3d::Zero();
  double sum_w2_ = 0.0, sum_f2_ = 0.0, sum_dt_ = 0.0;
  int n_ = 0;
  bool still_ = false;
  double statistic_ = 0.0;
};

// Velocity (NED) measured as zero with 1-sigma `sigma` (m/s) per axis.
Measurement<3> zeroVelocityMeasurement(const InsState& state, double sigma);

}  // namespace vn::nav
