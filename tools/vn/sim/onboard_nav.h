// The VN-200's onboard NavState / NavFilter outputs (manual 3.2-3.3, 8, 9, 10).
//
// STAND-IN: the host-side filter that will compute these does not exist yet.
// Until it does, every estimate is the simulation's TRUTH PLUS A REALISTIC
// ERROR, with uncertainties consistent with that error:
//  - attitude: error = sigma(t) * a unit Gauss-Markov process per axis (slowly
//    wandering, 60 s); sigma 0.03 deg pitch/roll, 0.2 deg heading when tracking,
//    larger while aligning; heading sigma grows when neither the magnetometer
//    (absent, or Known Magnetic Disturbance set) nor motion makes it observable;
//    pitch/roll sigma grows while Known Acceleration Disturbance is set;
//  - position / velocity: Gauss-Markov errors like a good GNSS/INS (0.7 m
//    horizontal, 1.0 m vertical, 0.05 m/s); during a GNSS outage a random
//    accelerometer-level error (0.005 m/s^2 per axis) integrates into them and
//    into their uncertainties; after the outage both decay back (3 s);
//  - INS status word (register 63): mode 0 until the first fix, 1 while the
//    attitude uncertainty is above 2 deg, 2 tracking, 3 when the fix has been
//    missing for more than 45 s (position and velocity outputs are then held,
//    as the manual says, while their uncertainties keep growing);
//  - filter biases: a 30 s low-pass of (measured - true) rate / specific force,
//    so they converge towards the true sensor biases; start from register 74;
//  - hard/soft iron (registers 44, 47): converges exponentially toward the true
//    distortion (given by the caller) at the ConvergeRate (rate 1 ~ 75 s,
//    rate 5 ~ 17.5 s to converge), paused by Known Magnetic Disturbance;
//  - heave (register 116 InitialWavePeriod != 0): truth + 3 cm; delayed heave is
//    the heave of 50 s ago + 1 cm (0 for the first 50 s).
// In replay (no truth) the stand-in stays in mode 0 with zero estimates.
//
// Attitude, rates and accelerations are of the user body frame, i.e. after the
// cached register 26 rotation R: C_nu = C_nb R^T.
//
// VPE status word: the manual defines no layout; we use the VectorNav VPE
// layout (docs/manual-errata.md): bits 0-1 attitude quality (0 excellent,
// 1 good, 2 bad, 3 not tracking), 2 gyro saturation, 4-5 mag disturbance
// level, 6 mag saturation, 7-8 accel disturbance level, 9 accel saturation,
// 11 known mag disturbance, 12 known accel disturbance.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>

#include "vn/nav/navigator.h"
#include "vn/nav/wmm.h"
#include "vn/protocol/binary_output.h"
#include "vn/sim/gauss_markov.h"
#include "vn/sim/gnss_model.h"
#include "vn/sim/imu_pipeline.h"
#include "vn/sim/truth_state.h"

namespace vn::sim {

struct OnboardNavOptions {
  double pitch_roll_sigma = 0.03;         // deg, 1 sigma when tracking
  double heading_sigma = 0.2;             // deg, 1 sigma when tracking
  double attitude_correlation_time = 60;  // s
  double aligning_pitch_roll_sigma = 1.0; // deg at initialisation
  double aligning_heading_sigma = 10.0;   // deg at initialisation
  double alignment_time_constant = 2.0;   // s, decay of the attitude sigma while aided
  double heading_drift_rate = 0.003;      // deg/s, sigma growth with heading unobservable
  double pitch_roll_drift_rate = 0.01;    // deg/s, sigma growth while KAD is set
  double horizontal_position_sigma = 0.7; // m per axis
  double vertical_position_sigma = 1.0;   // m
  double position_correlation_time = 30;  // s
  double velocity_sigma = 0.05;           // m/s per axis
  double velocity_correlation_time = 5;   // s
  double outage_accel_sigma = 0.005;      // m/s^2 per axis, drift source without GNSS
  double outage_recovery_time = 3.0;      // s
  double loss_of_gnss_timeout = 45.0;     // s (manual 9.2.1)
  double motion_speed = 1.0;              // m/s, above which heading is observable from GNSS
  double heave_sigma = 0.03;              // m
  double heave_rate_sigma = 0.02;         // m/s
  double delayed_heave_sigma = 0.01;      // m
  double delayed_heave_delay = 50.0;      // s (register 115)
  double bias_time_constant = 30.0;       // s
  std::uint64_t seed = 1;
  // Attitude, position, velocity, their uncertainties, the filter biases and
  // the INS mode from vn::nav::Navigator (the host's INS EKF) run on the
  // device's own compensated increments, magnetometer and GNSS fixes, instead
  // of truth plus the modelled errors above (which then only drive heave and
  // the hard/soft iron).  The filter starts from register 74's biases (its
  // inputs have them removed; the bias outputs add them back).
  bool use_navigator = false;
  nav::NavigatorOptions navigator;        // used with use_navigator
  // The device's World Magnetic Model for the navigator's magnetometer heading
  // (manual 9: the VN-200 carries one, register 83 UseMagModel); null: no
  // magnetometer aiding, and a static unit then never leaves Aligning.
  std::shared_ptr<const nav::MagneticModel> magnetic_model;
};

// VPE status bits (see above).
struct VpeStatus {
  static constexpr std::uint16_t kGyroSaturation = 1u << 2;
  static constexpr int kMagDisturbanceShift = 4;
  static constexpr std::uint16_t kMagSaturation = 1u << 6;
  static constexpr int kAccDisturbanceShift = 7;
  static constexpr std::uint16_t kAccSaturation = 1u << 9;
  static constexpr std::uint16_t kKnownMagDisturbance = 1u << 11;
  static constexpr std::uint16_t kKnownAccelDisturbance = 1u << 12;
};

// Register 44.
struct HsiControl {
  int mode = 1;          // 0 off, 1 run, 2 reset
  int output = 3;        // 1 not applied, 3 applied
  int converge_rate = 5; // 1..5
};

struct NavInput {
  const TruthState* truth = nullptr;
  const GnssFix* gnss = nullptr;      // delivered at this tick, else null
  const ImuPipelineOutput* imu = nullptr;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // cached register 26
  bool has_mag = true;                // false when replaying
  bool known_mag_disturbance = false;
  bool known_accel_disturbance = false;
  bool heave_enabled = false;         // register 116 InitialWavePeriod != 0
  HsiControl hsi;
  Compensation hsi_target;            // the true distortion in the register 47 model
};

class OnboardNav {
 public:
  explicit OnboardNav(const OnboardNavOptions& options = {});

  // Start-up / reset: mode 0, biases from register 74.
  void reset(const Eigen::Vector3d& startup_gyro_bias, const Eigen::Vector3d& startup_accel_bias);
  // One IMU tick; fills out.attitude and out.ins.
  void step(const NavInput& in, double dt, protocol::binary::BinaryOutput& out);

  protocol::binary::InsMode mode() const { return mode_; }
  std::uint16_t insStatus() const { return ins_status_; }
  std::uint16_t vpeStatus() const { return vpe_status_; }
  const Eigen::Vector3d& gyroBias() const { return gyro_bias_; }
  const Eigen::Vector3d& accelBias() const { return accel_bias_; }
  const Compensation& hsiEstimate() const { return hsi_; }
  const Eigen::Quaterniond& attitude() const { return q_nu_; }  // user body -> NED
  double latitude() const { return lla_(0); }
  double longitude() const { return lla_(1); }
  // 1 sigma: yaw, pitch, roll (deg); position N, E, D (m); velocity per axis (m/s).
  const Eigen::Vector3d& yprSigma() const { return ypr_sigma_; }
  Eigen::Vector3d positionSigma() const;
  double velocitySigma() const;
  // The errors in this tick's outputs (estimate - truth), for tests and SIM_TRUTH.
  const Eigen::Vector3d& yprError() const { return ypr_error_; }        // deg
  const Eigen::Vector3d& positionError() const { return pos_error_; }   // m, NED
  const Eigen::Vector3d& velocityError() const { return vel_error_; }   // m/s
  double timeSinceFix() const { return time_since_fix_; }

 private:
  OnboardNavOptions o_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  GaussMarkov att_gm_[3], pos_gm_[3], vel_gm_[3], heave_gm_, heave_rate_gm_, delayed_gm_;
  double dt_gm_ = 1.0 / 800.0;

  protocol::binary::InsMode mode_ = protocol::binary::InsMode::kNotTracking;
  bool initialised_ = false;
  bool had_fix_ = false;
  double time_since_fix_ = 1e9;
  std::uint16_t ins_status_ = 0, vpe_status_ = 0;
  Eigen::Vector3d ypr_sigma_;  // deg
  Eigen::Vector3d ypr_error_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d pos_error_ = Eigen::Vector3d::Zero(), vel_error_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d outage_accel_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d drift_pos_ = Eigen::Vector3d::Zero(), drift_vel_ = Eigen::Vector3d::Zero();
  double drift_pos_sigma_ = 0.0, drift_vel_sigma_ = 0.0, outage_time_ = 0.0;
  bool in_outage_ = false;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero(), accel_bias_ = Eigen::Vector3d::Zero();
  Compensation hsi_;
  Eigen::Quaterniond q_nu_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d lla_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_ned_ = Eigen::Vector3d::Zero();
  // Truth heave at 10 Hz for the delayed heave.
  std::array<double, 512> heave_history_{};
  int heave_count_ = 0;
  double heave_clock_ = 0.0;
  // use_navigator: the filter, and its uncertainties for positionSigma()/velocitySigma().
  std::shared_ptr<nav::Navigator> navigator_;
  Eigen::Vector3d nav_position_sigma_ = Eigen::Vector3d::Zero();
  double nav_velocity_sigma_ = 0.0;
  double nav_time_ = 0.0;
  // Register 74 at the last reset: the navigator's starting bias estimate.
  Eigen::Vector3d startup_gyro_bias_ = Eigen::Vector3d::Zero(), startup_accel_bias_ = Eigen::Vector3d::Zero();
};

// The GNSS group (4) of the last delivered fix: `fix` null gives No fix and zeros.
// `start_unix` is the scenario start (UTC, Unix s) for the fix's time stamps.
// SatInfo lists plausible satellites (num_sats used plus two low ones not used);
// RawMeas stays empty.
void fillGnssOutputs(const GnssFix* fix, double start_unix, protocol::binary::GnssOutputs& out);

}  // namespace vn::sim
