#include "vn/nav/alignment.h"

#include <cmath>

#include "vn/nav/rotations.h"

namespace vn::nav {

void Alignment::reset() { *this = Alignment(options_); }

void Alignment::addImu(const Eigen::Vector3d& dtheta, const Eigen::Vector3d& dv, double dt, double gravity) {
  // The window's specific force is summed in the body frame at the window start,
  // so slow turns during the window do not smear it.
  sum_dv_ += q_window_.inverse() * dv;
  q_window_ = (q_window_ * quaternionFromRotationVector(dtheta)).normalized();
  sum_dtheta_abs_ += dtheta.cwiseAbs();
  sum_dt_ += dt;
  max_accel_dev_ = std::max(max_accel_dev_, std::abs(dv.norm() / dt - gravity));
  if (levelled_) q_nb_ = (q_nb_ * quaternionFromRotationVector(dtheta)).normalized();

  if (sum_dt_ < options_.level_time - 1e-6) return;
  const Eigen::Vector3d f = sum_dv_ / sum_dt_;
  const bool quiet = sum_dtheta_abs_.norm() / sum_dt_ < options_.quiet_gyro &&
                     std::abs(f.norm() - gravity) < options_.quiet_accel;
  if (quiet || !levelled_) {
    // f_b = C_bn (0, 0, -g): pitch = atan2(f_x, |f_yz|), roll = atan2(-f_y, -f_z).
    const double pitch = std::atan2(f.x(), std::hypot(f.y(), f.z()));
    const double roll = std::atan2(-f.y(), -f.z());
    // Level at the window start, then carried to now by the window's rotation.
    const Eigen::Quaterniond q_start = levelled_ ? q_nb_ * q_window_.inverse() : Eigen::Quaterniond::Identity();
    const double yaw = yprFromQuaternion(q_start).x();
    q_nb_ = (quaternionFromYpr(Eigen::Vector3d(yaw, pitch, roll)) * q_window_).normalized();
    // Accelerometer bias (mg level) and residual motion bound the tilt error.
    tilt_sigma_ = quiet ? 0.01 : 0.05 + std::abs(f.norm() - gravity) / gravity;
    levelled_ = true;
  }
  sum_dv_.setZero();
  sum_dtheta_abs_.setZero();
  q_window_.setIdentity();
  sum_dt_ = 0.0;
  max_accel_dev_ = 0.0;
}

void Alignment::setHeading(double yaw) {
  Eigen::Vector3d ypr = yprFromQuaternion(q_nb_);
  ypr.x() = yaw;
  q_nb_ = quaternionFromYpr(ypr);
}

void Alignment::addVelocity(double time, const Eigen::Vector3d& v, double sigma) {
  has_velocity_input_ = true;
  const double speed = v.head<2>().norm();
  if (speed < options_.min_speed) {
    has_course_ = false;
    return;
  }
  has_course_ = true;
  course_ = std::atan2(v.y(), v.x());
  course_sigma_ = std::min(1.0, std::max(sigma, 0.01) / speed);
  course_time_ = time;
  velocity_ = v;
  velocity_sigma_ = sigma;
}

void Alignment::addPosition(double time, const Eigen::Vector3d& p, double sigma) {
  fixes_[fix_head_] = Fix{time, p};
  fix_head_ = (fix_head_ + 1) % fixes_.size();
  fix_count_ = std::min(fix_count_ + 1, fixes_.size());
  position_sigma_ = sigma;
  if (!has_velocity_input_) fitPositions();
}

void Alignment::fitPositions() {
  // Least-squares straight line through the fixes of the last position_fit_time.
  const std::size_t n_all = fix_count_;
  const Fix& newest = fixes_[(fix_head_ + fixes_.size() - 1) % fixes_.size()];
  double st = 0.0, n = 0.0;
  Eigen::Vector3d sp = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n_all; ++i) {
    const Fix& f = fixes_[(fix_head_ + fixes_.size() - 1 - i) % fixes_.size()];
    if (newest.time - f.time > options_.position_fit_time) break;
    st += f.time - newest.time;
    sp += f.p;
    n += 1.0;
  }
  has_course_ = false;
  if (n < 5.0) return;
  const double tm = st / n;
  const Eigen::Vector3d pm = sp / n;
  double stt = 0.0;
  Eigen::Vector3d stp = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
    const Fix& f = fixes_[(fix_head_ + fixes_.size() - 1 - i) % fixes_.size()];
    const double t = f.time - newest.time - tm;
    stt += t * t;
    stp += t * (f.p - pm);
  }
  if (!(stt > 0.0)) return;
  const Eigen::Vector3d v = stp / stt;
  const double sigma_v = position_sigma_ / std::sqrt(stt);
  const double speed = v.head<2>().norm();
  if (speed < options_.min_speed || speed < 5.0 * sigma_v) return;
  has_course_ = true;
  course_ = std::atan2(v.y(), v.x());
  course_sigma_ = std::min(1.0, sigma_v / speed);
  course_time_ = newest.time;
  velocity_ = v;
  // The fit is the mean velocity over the window: allow for acceleration.
  velocity_sigma_ = sigma_v + 0.5 * speed * 0.2;
}

}  // namespace vn::nav
