// The AHRS fallback: attitude and gyro bias from the gyros, the accelerometer
// as a gravity reference and the magnetometer as a heading reference, for when
// there is no GNSS at all (the manual's AHRS Kalman filter, 3.3.3).
//
//   AhrsFilter ahrs(AhrsOptions{});
//   ahrs.initialize(f_b, mag_b, mag_ref_n);           // or from an INS attitude
//   per IMU sample:  ahrs.propagate(delta_theta, dt);
//                    ahrs.updateAccel(f_b, g);  ahrs.updateMag(mag_b, mag_ref_n);
//
// An error-state Kalman filter with 6 states: the attitude error phi, a small
// rotation in the NED frame (q_true = exp(phi) * q_est), and the gyro bias
// error (body, rad/s).  The accelerometer observes roll and pitch only; the
// magnetometer observes heading only: its gain on the roll/pitch errors and on
// the gyro bias across the down axis is removed, so a magnetic disturbance can
// never tilt the attitude.  Both
// measurement noises adapt to the innovation statistics (adaptive_noise.h).
//
// Units: SI and radians everywhere, also in the YAML (`ahrs:` mapping with the
// field names below; `accel:` and `mag:` sub-mappings for the adaptive noise).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include "vn/nav/adaptive_noise.h"
#include "vn/nav/status.h"

namespace vn::nav {

struct AhrsOptions {
  // Gyro angle random walk, rad/s/sqrt(Hz) (VN-200 datasheet 0.0035 deg/s/sqrt(Hz)).
  double gyro_noise_density = 6.1e-5;
  // Gyro in-run bias instability, rad/s (datasheet 10 deg/h): the peak of the
  // Allan deviation.  Modelled as a first-order Gauss-Markov process with this
  // correlation time (s), whose sigma is instability / 0.6174 (the Allan peak
  // of a Gauss-Markov process, at 1.89 correlation times).
  double gyro_bias_instability = 4.8e-5;
  double gyro_bias_correlation_time = 100.0;
  // 1 sigma of the initial gyro bias, rad/s (turn-on bias, 0.05 deg/s).
  double initial_gyro_bias_sigma = 8.7e-4;
  // 1 sigma of the initial roll/pitch and heading from initialize(f, m, m_ref),
  // rad (1 deg, 5 deg): the measurements there are single, possibly disturbed.
  double initial_tilt_sigma = 0.0175;
  double initial_heading_sigma = 0.087;
  // Accelerometer as gravity reference (m/s^2 per axis): the base noise covers
  // sensor noise and small vibration; accelerations inflate it.
  // Rejected for 20 s in a row, the tilt uncertainty is reopened.
  AdaptiveNoiseOptions accel{.base_sigma = 0.05, .adaptive_gain = 10.0, .threshold = 4.0, .attack_time = 0.05,
                             .time_constant = 2.0, .max_scale = 1e6, .rejection_scale = 100.0,
                             .max_rejection_time = 20.0};
  // Magnetometer (Gauss per axis, compensated field): noise plus the residual
  // of a hard/soft-iron calibration.  The heading sigma is base_sigma divided
  // by the horizontal reference field.
  // Rejected for 60 s in a row, the heading uncertainty is reopened (a
  // disturbance that lasts is the new field).
  AdaptiveNoiseOptions mag{.base_sigma = 0.005, .adaptive_gain = 10.0, .threshold = 4.0, .attack_time = 0.05,
                           .time_constant = 5.0, .max_scale = 1e6, .rejection_scale = 100.0,
                           .max_rejection_time = 60.0};
  // Below this horizontal reference field (Gauss) the magnetometer carries no
  // usable heading (near the magnetic poles) and is not used.
  double min_horizontal_field = 0.02;
  // Specific force whose norm differs from gravity by more than this fraction
  // is not used as a gravity reference at all (free fall, impacts).
  double max_accel_norm_error = 0.5;
};

// Reads the `ahrs` mapping (unknown keys are an error naming the key).
Result<AhrsOptions> ahrsOptionsFromYaml(const YAML::Node& node);
Status validate(const AhrsOptions& options);

class AhrsFilter {
 public:
  explicit AhrsFilter(const AhrsOptions& options);

  // Attitude from one specific-force (m/s^2, body; at rest f_b = C_bn (0,0,-g))
  // and one magnetometer sample (body) against the reference field (NED,
  // WMM); the gyro bias starts at zero.  Fails, without changing the filter,
  // for non-finite or zero vectors and when the field gives no heading.
  Status initialize(const Eigen::Vector3d& f_b, const Eigen::Vector3d& mag_b,
                    const Eigen::Vector3d& mag_ref_n);
  // From a known attitude (e.g. the INS's, for a hand-over without a jump).
  // Non-finite or non-PD values are replaced by the option defaults.
  void initialize(const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& gyro_bias,
                  const Eigen::Matrix3d& attitude_cov);

  // Body rotation increment (rad, coning-corrected) over dt seconds.  Ignored
  // before initialisation, for non-finite values, |delta_theta| > pi, or dt
  // outside (0, 1] s.
  void propagate(const Eigen::Vector3d& delta_theta, double dt);
  // Specific force in body axes (m/s^2) and the local gravity magnitude
  // (used only inside [1, 50] m/s^2).
  void updateAccel(const Eigen::Vector3d& f_b, double gravity);
  // Compensated magnetometer (body) and the reference field (NED), Gauss.  A
  // reference outside (0, 10] G, or a measurement whose magnitude is not
  // within 10x of it, is not used (the latter counts as a disturbance).
  void updateMag(const Eigen::Vector3d& mag_b, const Eigen::Vector3d& mag_ref_n);

  // The manual's KMD / KAD commands: while set, the magnetometer /
  // accelerometer is tuned out completely (no update, statistics frozen).
  void setKnownMagneticDisturbance(bool present) { known_mag_disturbance_ = present; }
  void setKnownAccelerationDisturbance(bool present) { known_accel_disturbance_ = present; }

  // Rotation rate of the NED frame wrt inertial space in NED (earth rate plus
  // transport rate), rad/s, when known; zero by default, and then the gyro
  // bias estimate absorbs the earth rate.
  void setNavigationFrameRate(const Eigen::Vector3d& w_in_n);

  bool initialized() const { return initialized_; }
  Eigen::Quaterniond attitude() const { return q_nb_; }  // body -> NED
  Eigen::Vector3d gyroBias() const { return gyro_bias_; }  // rad/s, body
  // Covariance of phi (NED, rad^2) and of the gyro bias (rad/s)^2.
  Eigen::Matrix3d attitudeCovariance() const { return P_.topLeftCorner<3, 3>(); }
  Eigen::Matrix3d gyroBiasCovariance() const { return P_.bottomRightCorner<3, 3>(); }
  const Eigen::Matrix<double, 6, 6>& covariance() const { return P_; }
  // The current R scales of the adaptive noise (1 = undisturbed).
  double accelNoiseScale() const { return accel_noise_.scale(); }
  double magNoiseScale() const { return mag_noise_.scale(); }
  const AhrsOptions& options() const { return options_; }

 private:
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  void correct(const Vector6& dx);
  // Forget what is known about attitude errors first..first+count-1 and the gyro bias.
  void reopenAttitude(int first, int count, double sigma);
  void keepCovarianceSane();

  AhrsOptions options_;
  bool initialized_ = false;
  Eigen::Quaterniond q_nb_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_in_n_ = Eigen::Vector3d::Zero();
  Matrix6 P_ = Matrix6::Identity();
  AdaptiveNoise accel_noise_;
  AdaptiveNoise mag_noise_;
  double time_since_accel_ = 0.0;  // s of propagation since the last accelerometer update
  double time_since_mag_ = 0.0;
  bool known_mag_disturbance_ = false;
  bool known_accel_disturbance_ = false;
};

}  // namespace vn::nav
