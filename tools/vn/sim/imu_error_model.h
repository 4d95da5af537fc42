// The VN-200's inertial sensor errors after factory calibration: what the
// manual (3.1.5) calls the calibrated but uncompensated IMU measurement.
//
//   gyro  = (I + S_g) w_ib_b + b_g + b_g,gm(t) + G f_b + k_g (T - T_ref) + n_g
//   accel = (I + S_a) f_b    + b_a + b_a,gm(t)         + k_a (T - T_ref) + n_a
//
// S: scale-factor errors on the diagonal, misalignment off it.  b: turn-on
// bias, constant for a run.  b_gm: in-run bias, a first-order Gauss-Markov
// process per axis whose Allan deviation peaks at the configured bias
// stability.  G: gyro g-sensitivity.  k: temperature coefficient of the bias.
// n: white noise whose Allan deviation at tau = 1 s is the noise density
// (sample sigma = density * sqrt(rate)).  The increments get the same errors
// integrated over the step, with the noise of the very same sample.
//
// Units in the options are the datasheet's; the model works in SI.
// Defaults are VN-200 datasheet level where the datasheet gives a figure
// (noise densities, in-run bias stability) and typical factory-calibrated
// MEMS values otherwise (noted "typ.").
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>

#include <yaml-cpp/yaml.h>

#include "vn/protocol/status.h"
#include "vn/sim/gauss_markov.h"

namespace vn::sim {

using vn::protocol::Result;
using vn::protocol::Status;

struct GyroErrorOptions {
  double noise_density = 0.0035;          // deg/s/sqrt(Hz)   (datasheet)
  double bias_instability = 10.0;         // deg/h, Allan peak (datasheet "in-run bias stability")
  double bias_correlation_time = 100.0;   // s, of the in-run bias process (typ.)
  double turn_on_bias_sigma = 0.02;       // deg/s, 1 sigma per axis, drawn per seed (typ.)
  double scale_factor_sigma = 500.0;      // ppm, 1 sigma per axis (typ.)
  double misalignment_sigma = 0.05;       // deg, 1 sigma per off-diagonal element (typ.)
  double temperature_sigma = 0.001;       // deg/s/degC, 1 sigma per axis (typ.)
  double g_sensitivity_sigma = 0.005;     // deg/s/g, 1 sigma per element of G (typ.)
  double range = 2000.0;                  // deg/s, output saturates (datasheet)
  // Explicit values instead of the random draws (deg/s; dimensionless; deg/s/g).
  std::optional<Eigen::Vector3d> turn_on_bias;
  std::optional<Eigen::Matrix3d> scale_misalignment;  // the whole I + S
  std::optional<Eigen::Matrix3d> g_sensitivity;
};

struct AccelErrorOptions {
  double noise_density = 0.14;            // mg/sqrt(Hz)      (datasheet)
  double bias_instability = 0.04;         // mg, Allan peak   (datasheet)
  double bias_correlation_time = 100.0;   // s (typ.)
  double turn_on_bias_sigma = 1.0;        // mg, 1 sigma per axis (typ.)
  double scale_factor_sigma = 500.0;      // ppm (typ.)
  double misalignment_sigma = 0.05;       // deg (typ.)
  double temperature_sigma = 0.01;        // mg/degC (typ.)
  double range = 16.0;                    // g (datasheet)
  std::optional<Eigen::Vector3d> turn_on_bias;        // mg
  std::optional<Eigen::Matrix3d> scale_misalignment;  // I + S
};

struct ImuErrorOptions {
  GyroErrorOptions gyro;
  AccelErrorOptions accel;
  double reference_temperature = 25.0;  // degC at which the temperature terms vanish
  double rate = 800.0;                  // Hz, IMU rate (manual: 800 Hz)
};

// Reads the `imu` mapping: keys gyro/accel (each with the option names
// above), reference_temperature, rate.  Absent keys keep the defaults.
Result<ImuErrorOptions> imuErrorOptionsFromYaml(const YAML::Node& node,
                                                const std::string& path = "imu");
// Range and consistency checks (also done by ImuErrorModel::create).
Status validate(const ImuErrorOptions& options);

// The true inertial quantities of one IMU step (from the truth generator).
struct ImuTruthSample {
  Eigen::Vector3d w_ib_b = Eigen::Vector3d::Zero();       // rad/s at the sample time
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();          // m/s^2 at the sample time
  Eigen::Vector3d delta_theta = Eigen::Vector3d::Zero();  // rad over the step ending at the sample
  Eigen::Vector3d delta_v = Eigen::Vector3d::Zero();      // m/s over the step
  double dt = 1.0 / 800.0;                                // s
  double temperature = 25.0;                              // degC
};

// What the sensor reports, uncompensated (manual 3.1.5), SI units.
struct ImuMeasurement {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();         // rad/s
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();        // m/s^2
  Eigen::Vector3d delta_theta = Eigen::Vector3d::Zero();  // rad
  Eigen::Vector3d delta_v = Eigen::Vector3d::Zero();      // m/s
  double dt = 0.0;
};

// The errors in effect at the last sample, SI units, for SIM_TRUTH.
struct ImuErrorState {
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();    // rad/s, total additive (turn-on + in-run + temperature)
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();   // m/s^2, total additive
  Eigen::Vector3d gyro_turn_on_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_turn_on_bias = Eigen::Vector3d::Zero();
  Eigen::Matrix3d gyro_scale_misalignment = Eigen::Matrix3d::Identity();   // I + S_g
  Eigen::Matrix3d accel_scale_misalignment = Eigen::Matrix3d::Identity();  // I + S_a
  Eigen::Matrix3d gyro_g_sensitivity = Eigen::Matrix3d::Zero();            // rad/s per m/s^2
};

class ImuErrorModel {
 public:
  static Result<ImuErrorModel> create(const ImuErrorOptions& options, std::uint64_t seed);

  // One IMU step; allocation-free.  truth.dt should be 1/rate.
  ImuMeasurement apply(const ImuTruthSample& truth);
  const ImuErrorState& state() const { return state_; }
  const ImuErrorOptions& options() const { return options_; }

 private:
  ImuErrorModel(const ImuErrorOptions& options, std::uint64_t seed);

  ImuErrorOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  GaussMarkov gyro_gm_[3];
  GaussMarkov accel_gm_[3];
  Eigen::Vector3d gyro_temperature_coefficient_ = Eigen::Vector3d::Zero();   // rad/s/degC
  Eigen::Vector3d accel_temperature_coefficient_ = Eigen::Vector3d::Zero();  // m/s^2/degC
  double gyro_sample_sigma_ = 0.0;   // rad/s
  double accel_sample_sigma_ = 0.0;  // m/s^2
  double gyro_range_ = 0.0;          // rad/s
  double accel_range_ = 0.0;         // m/s^2
  ImuErrorState state_;
};

// Unit conversions the models share.
inline constexpr double kStandardGravity = 9.80665;       // m/s^2 per g (the "mg" of datasheets)
inline constexpr double kDegToRad = 0.017453292519943295;

}  // namespace vn::sim
