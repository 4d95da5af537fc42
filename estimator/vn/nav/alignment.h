// Coarse alignment before the Kalman filter starts (the manual's Not tracking
// -> Aligning): roll and pitch from the specific force averaged over a quiet
// interval (the accelerometers then sense only gravity), carried forward by
// the gyros, re-levelled at every later quiet interval; heading from the
// course over ground once the vehicle moves (from the GNSS velocity, or from a
// straight-line fit of GNSS positions when the receiver gives none), or from
// the magnetometer (done by the navigator, which owns the WMM).
#pragma once
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vn::nav {

struct AlignmentOptions {
  double level_time = 1.0;             // s of specific force averaged for one levelling
  double quiet_gyro = 0.02;            // rad/s: mean |w| below this counts as quiet (about 1.1 deg/s)
  double quiet_accel = 0.2;            // m/s^2: | |f| - g | below this counts as quiet
  double min_speed = 3.0;              // m/s for a course over ground
  double position_fit_time = 4.0;      // s of GNSS positions in the straight-line fit
};

class Alignment {
 public:
  explicit Alignment(const AlignmentOptions& options = {}) : options_(options) {}
  void reset();

  // Bias-compensated increments.  gravity is |g| at the (approximate) location.
  void addImu(const Eigen::Vector3d& delta_theta, const Eigen::Vector3d& delta_v, double dt, double gravity);
  bool levelled() const { return levelled_; }
  // Roll and pitch from gravity, yaw whatever the gyros carried from 0: only
  // meaningful after setHeading.
  const Eigen::Quaterniond& attitude() const { return q_nb_; }
  double tiltSigma() const { return tilt_sigma_; }
  // Replaces the yaw (3-2-1) keeping roll and pitch.
  void setHeading(double yaw);
  // Re-levels from the newest window's specific force with the GNSS-derived
  // acceleration removed (f_b - C_bn a_n senses gravity alone), at heading
  // `yaw`: levelling while the vehicle accelerates.  False without an
  // acceleration estimate or a complete window.
  bool levelWithAcceleration(double yaw, double gravity);
  bool hasAcceleration() const { return has_accel_; }
  // GNSS velocities were given (addVelocity): an acceleration estimate will follow.
  bool hasVelocityInput() const { return has_velocity_input_; }
  double accelerationSigma() const { return accel_sigma_; }  // m/s^2

  // GNSS inputs (antenna).  The velocity overrides the position fit.
  void addVelocity(double time, const Eigen::Vector3d& v_ned, double sigma);
  void addPosition(double time, const Eigen::Vector3d& ned_from_origin, double sigma);
  // A course over ground is known: speed above min_speed.
  bool hasCourse() const { return has_course_; }
  double course() const { return course_; }
  double courseSigma() const { return course_sigma_; }
  const Eigen::Vector3d& velocity() const { return velocity_; }  // m/s, at courseTime()
  double velocitySigma() const { return velocity_sigma_; }
  double courseTime() const { return course_time_; }

 private:
  void fitPositions();

  AlignmentOptions options_;
  Eigen::Quaterniond q_nb_ = Eigen::Quaterniond::Identity();
  bool levelled_ = false;
  double tilt_sigma_ = 0.0;
  Eigen::Vector3d sum_dv_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_dtheta_abs_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_window_ = Eigen::Quaterniond::Identity();  // body(window start) -> body(now)
  double sum_dt_ = 0.0;
  double max_accel_dev_ = 0.0;
  Eigen::Vector3d f_last_ = Eigen::Vector3d::Zero();  // newest window's mean force, body frame at its end
  bool has_f_last_ = false;
  bool has_accel_ = false;
  Eigen::Vector3d accel_n_ = Eigen::Vector3d::Zero();
  double accel_sigma_ = 0.0;
  struct Vel { double time; Eigen::Vector3d v; };
  std::array<Vel, 16> vels_{};
  std::size_t vel_head_ = 0, vel_count_ = 0;

  struct Fix { double time; Eigen::Vector3d p; };
  std::array<Fix, 64> fixes_{};
  std::size_t fix_head_ = 0, fix_count_ = 0;
  double position_sigma_ = 1.0;
  bool has_velocity_input_ = false;

  bool has_course_ = false;
  double course_ = 0.0, course_sigma_ = 0.0, course_time_ = 0.0;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  double velocity_sigma_ = 0.0;
};

}  // namespace vn::nav
