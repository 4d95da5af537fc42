#include "vn/nav/alignment.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "vn/nav/rotations.h"

namespace vn::nav {

void Alignment::reset() { *this = Alignment(options_); }

void Alignment::addImu(const Eigen::Vector3d& dtheta, const Eigen::Vector3d& dv, double dt, double gravity) {
  // The window's specific force is summed in the body frame at the window start,
  // so slow turns during the window do not smear it.
  sum_dv_ += q_window_ * dv;
  q_window_ = (q_window_ * quaternionFromRotationVector(dtheta)).normalized();
  sum_dtheta_abs_ += dtheta.cwiseAbs();
  sum_dt_ += dt;
  max_accel_dev_ = std::max(max_accel_dev_, std::abs(dv.norm() / dt - gravity));
  if (levelled_) q_nb_ = (q_nb_ * quaternionFromRotationVector(dtheta)).normalized();

  if (sum_dt_ < options_.level_time - 1e-6) return;
  const Eigen::Vector3d f = sum_dv_ / sum_dt_;
  f_last_ = q_window_.conjugate() * f;
  has_f_last_ = true;
  // Quiet: hardly any net rotation (vibration averages out) and |f| = g.
  const bool quiet = rotationVectorFromQuaternion(q_window_).norm() / sum_dt_ < options_.quiet_gyro &&
                     std::abs(f.norm() - gravity) < 0.1 * options_.quiet_accel;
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

bool Alignment::levelWithAcceleration(double yaw, double gravity) {
  if (!has_accel_ || !has_f_last_) return false;
  // The newest window's force, carried to the current body frame.
  const Eigen::Vector3d f_b = q_window_.conjugate() * f_last_;
  Eigen::Quaterniond q = q_nb_;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d g_b = f_b - q.conjugate() * accel_n_;  // the reaction to gravity alone
    const double pitch = std::atan2(g_b.x(), std::hypot(g_b.y(), g_b.z()));
    const double roll = std::atan2(-g_b.y(), -g_b.z());
    q = quaternionFromYpr(Eigen::Vector3d(yaw, pitch, roll));
  }
  q_nb_ = q;
  levelled_ = true;
  tilt_sigma_ = std::max(0.005, accel_sigma_ / gravity);
  return true;
}

void Alignment::addVelocity(double time, const Eigen::Vector3d& v, double sigma) {
  has_velocity_input_ = true;
  vels_[vel_head_] = Vel{time, v};
  vel_head_ = (vel_head_ + 1) % vels_.size();
  vel_count_ = std::min(vel_count_ + 1, vels_.size());
  // Acceleration from velocities about a second apart, assigned to now.
  for (std::size_t k = 1; k < vel_count_; ++k) {
    const Vel& old = vels_[(vel_head_ + vels_.size() - 1 - k) % vels_.size()];
    if (time - old.time >= 0.8) {
      accel_n_ = (v - old.v) / (time - old.time);
      accel_sigma_ = std::sqrt(2.0) * sigma / (time - old.time) + 0.3;  // + the change over the interval
      has_accel_ = true;
      break;
    }
  }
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
  // Acceleration: a quadratic through the same fixes (normal equations).
  {
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d B = Eigen::Matrix3d::Zero();  // rows: basis 1, t, t^2/2; columns: axes
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
      const Fix& f = fixes_[(fix_head_ + fixes_.size() - 1 - i) % fixes_.size()];
      const double t = f.time - newest.time - tm;
      const Eigen::Vector3d basis(1.0, t, 0.5 * t * t);
      N += basis * basis.transpose();
      B += basis * (f.p - pm).transpose();
    }
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(N);
    if (ldlt.info() == Eigen::Success) {
      const Eigen::Matrix3d X = ldlt.solve(B);
      accel_n_ = X.row(2).transpose();
      accel_sigma_ = position_sigma_ * std::sqrt(std::max(0.0, N.inverse()(2, 2))) + 0.2;
      has_accel_ = accel_n_.allFinite();
    }
  }
  const double speed = v.head<2>().norm();
  if (speed < options_.min_speed || speed < 5.0 * sigma_v) return;
  has_course_ = true;
  course_ = std::atan2(v.y(), v.x());
  course_sigma_ = std::min(1.0, sigma_v / speed);
  course_time_ = newest.time;
  // The fit is the mean velocity at the window's mean time tm (< 0): carry it
  // to the newest fix with the fitted acceleration.
  velocity_ = has_accel_ ? Eigen::Vector3d(v - accel_n_ * tm) : v;
  velocity_sigma_ = sigma_v + (has_accel_ ? accel_sigma_ : 1.0) * std::abs(tm);
}

}  // namespace vn::nav
