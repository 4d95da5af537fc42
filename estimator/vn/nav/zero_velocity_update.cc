#include "vn/nav/zero_velocity_update.h"

#include <algorithm>

namespace vn::nav {

StationaryDetector::StationaryDetector(double gyro_noise_density, double accel_noise_density, double window,
                                       double threshold_ratio)
    : gyro_density2_(gyro_noise_density * gyro_noise_density),
      accel_density2_(accel_noise_density * accel_noise_density),
      window_(window),
      threshold_(6.0 * threshold_ratio) {}

void StationaryDetector::reset() {
  sum_f_.setZero();
  sum_w2_ = sum_f2_ = sum_dt_ = 0.0;
  n_ = 0;
  still_ = false;
}

bool StationaryDetector::add(const Eigen::Vector3d& w, const Eigen::Vector3d& f, double dt) {
  sum_f_ += f;
  sum_w2_ += w.squaredNorm();
  sum_f2_ += f.squaredNorm();
  sum_dt_ += dt;
  ++n_;
  if (sum_dt_ < window_ - 0.5 * dt) return false;  // half a sample: a sum of 400 x 1/800 s is not 0.5 exactly
  const double n = n_;
  // White noise of density d sampled every dt has variance d^2 / dt.
  const double dt_mean = sum_dt_ / n;
  const double sg2 = gyro_density2_ / dt_mean, sa2 = accel_density2_ / dt_mean;
  const Eigen::Vector3d mean_f = sum_f_ / n;
  const double f_spread = std::max(0.0, sum_f2_ / n - mean_f.squaredNorm());
  statistic_ = (sum_w2_ / n) / sg2 + f_spread / sa2;
  still_ = n_ >= 2 && statistic_ < threshold_;
  sum_f_.setZero();
  sum_w2_ = sum_f2_ = sum_dt_ = 0.0;
  n_ = 0;
  return true;
}

Measurement<3> zeroVelocityMeasurement(const InsState& s, double sigma) {
  Measurement<3> m;
  m.dz = s.v_n;  // dv = v_computed - v_true, v_true = 0
  m.H.block<3, 3>(0, ekf::kVel).setIdentity();
  m.R = Eigen::Matrix3d::Identity() * (sigma * sigma);
  return m;
}

}  // namespace vn::nav
