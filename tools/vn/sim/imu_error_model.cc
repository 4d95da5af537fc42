#include "vn/sim/imu_error_model.h"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <string>

#include "vn/sim/yaml_options.h"

namespace vn::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDegPerHour = kDegToRad / 3600.0;  // rad/s per deg/h
constexpr double kMg = kStandardGravity * 1e-3;     // m/s^2 per mg

// I + S with scale-factor errors (ppm) on the diagonal and misalignments (deg,
// small-angle, so radians as a fraction) off it.
Eigen::Matrix3d drawScaleMisalignment(double scale_ppm, double misalignment_deg,
                                      std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      m(r, c) += (r == c) ? scale_ppm * 1e-6 * normal(rng)
                          : misalignment_deg * kDegToRad * normal(rng);
    }
  }
  return m;
}

Eigen::Vector3d saturate(const Eigen::Vector3d& v, double range) {
  return v.cwiseMax(-range).cwiseMin(range);
}

// The keys gyro and accelerometer share; `range_min` is the smallest range
// the model accepts for the sensor.
template <typename Options>
Status readSharedSensorKeys(const YAML::Node& node, const std::string& path, Options& o, double range_min) {
  for (auto [key, value] : std::initializer_list<std::pair<const char*, double*>>{{"noise_density", &o.noise_density},
                            {"bias_instability", &o.bias_instability},
                            {"turn_on_bias_sigma", &o.turn_on_bias_sigma},
                            {"scale_factor_sigma", &o.scale_factor_sigma},
                            {"misalignment_sigma", &o.misalignment_sigma},
                            {"temperature_sigma", &o.temperature_sigma}}) {
    if (Status s = yaml::readNumber(node, path, key, *value, 0.0, kInf); !s.ok()) return s;
  }
  if (Status s = yaml::readNumber(node, path, "bias_correlation_time", o.bias_correlation_time,
                                  1e-3, kInf);
      !s.ok())
    return s;
  if (Status s = yaml::readNumber(node, path, "range", o.range, range_min, kInf); !s.ok()) return s;
  if (Status s = yaml::readOptionalVector3(node, path, "turn_on_bias", o.turn_on_bias); !s.ok())
    return s;
  return yaml::readOptionalMatrix3(node, path, "scale_misalignment", o.scale_misalignment);
}

Status readGyro(const YAML::Node& node, const std::string& path, GyroErrorOptions& o) {
  if (Status s = yaml::checkKeys(node, path,
                                 {"noise_density", "bias_instability", "bias_correlation_time",
                                  "turn_on_bias_sigma", "scale_factor_sigma", "misalignment_sigma",
                                  "temperature_sigma", "g_sensitivity_sigma", "range",
                                  "turn_on_bias", "scale_misalignment", "g_sensitivity"});
      !s.ok())
    return s;
  if (Status s = readSharedSensorKeys(node, path, o, 1.0); !s.ok()) return s;
  if (Status s = yaml::readNumber(node, path, "g_sensitivity_sigma", o.g_sensitivity_sigma, 0.0, kInf); !s.ok())
    return s;
  return yaml::readOptionalMatrix3(node, path, "g_sensitivity", o.g_sensitivity);
}

Status readAccel(const YAML::Node& node, const std::string& path, AccelErrorOptions& o) {
  if (Status s = yaml::checkKeys(node, path,
                                 {"noise_density", "bias_instability", "bias_correlation_time",
                                  "turn_on_bias_sigma", "scale_factor_sigma", "misalignment_sigma",
                                  "temperature_sigma", "range", "turn_on_bias",
                                  "scale_misalignment"});
      !s.ok())
    return s;
  return readSharedSensorKeys(node, path, o, 0.1);
}

Status checkMatrix(const std::optional<Eigen::Matrix3d>& m, const std::string& name) {
  if (m && std::abs(m->determinant()) < 1e-6) {
    return Status::Error(name + ": matrix is singular; it must be invertible (near identity)");
  }
  return Status::Ok();
}

}  // namespace

Result<ImuErrorOptions> imuErrorOptionsFromYaml(const YAML::Node& node, const std::string& path) {
  ImuErrorOptions o;
  if (Status s = yaml::checkKeys(node, path, {"gyro", "accel", "reference_temperature", "rate"});
      !s.ok())
    return s;
  {
    if (Status s = readGyro(yaml::child(node, "gyro"), yaml::join(path, "gyro"), o.gyro); !s.ok()) return s;
    if (Status s = readAccel(yaml::child(node, "accel"), yaml::join(path, "accel"), o.accel); !s.ok()) return s;
  }
  if (Status s = yaml::readNumber(node, path, "reference_temperature", o.reference_temperature,
                                  -60.0, 120.0);
      !s.ok())
    return s;
  if (Status s = yaml::readNumber(node, path, "rate", o.rate, 1.0, 10000.0); !s.ok()) return s;
  if (Status s = validate(o); !s.ok()) return s;
  return o;
}

Status validate(const ImuErrorOptions& o) {
  const double gyro_values[] = {o.gyro.noise_density, o.gyro.bias_instability,
                                o.gyro.turn_on_bias_sigma, o.gyro.scale_factor_sigma,
                                o.gyro.misalignment_sigma, o.gyro.temperature_sigma,
                                o.gyro.g_sensitivity_sigma};
  const double accel_values[] = {o.accel.noise_density, o.accel.bias_instability,
                                 o.accel.turn_on_bias_sigma, o.accel.scale_factor_sigma,
                                 o.accel.misalignment_sigma, o.accel.temperature_sigma};
  for (double v : gyro_values) {
    if (!(v >= 0.0)) return Status::Error("imu.gyro: noise, bias and sigma values must be >= 0");
  }
  for (double v : accel_values) {
    if (!(v >= 0.0)) return Status::Error("imu.accel: noise, bias and sigma values must be >= 0");
  }
  if (!(o.gyro.bias_correlation_time > 0.0) || !(o.accel.bias_correlation_time > 0.0)) {
    return Status::Error("imu: bias_correlation_time must be > 0 s");
  }
  if (!(o.rate > 0.0)) return Status::Error("imu.rate: must be > 0 Hz (the VN-200 runs at 800)");
  if (!(o.gyro.range > 0.0) || !(o.accel.range > 0.0)) {
    return Status::Error("imu: range must be > 0");
  }
  if (Status s = checkMatrix(o.gyro.scale_misalignment, "imu.gyro.scale_misalignment"); !s.ok())
    return s;
  return checkMatrix(o.accel.scale_misalignment, "imu.accel.scale_misalignment");
}

Result<ImuErrorModel> ImuErrorModel::create(const ImuErrorOptions& options, std::uint64_t seed) {
  if (Status s = validate(options); !s.ok()) return s;
  return ImuErrorModel(options, seed);
}

ImuErrorModel::ImuErrorModel(const ImuErrorOptions& o, std::uint64_t seed) : options_(o) {
  // A stream of its own, so adding draws to another model never shifts this one.
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    0x1A0u};
  rng_.seed(seq);
  const double dt = 1.0 / o.rate;
  const GyroErrorOptions& g = o.gyro;
  const AccelErrorOptions& a = o.accel;

  for (int i = 0; i < 3; ++i) {
    state_.gyro_turn_on_bias[i] = g.turn_on_bias_sigma * kDegToRad * normal_(rng_);
    state_.accel_turn_on_bias[i] = a.turn_on_bias_sigma * kMg * normal_(rng_);
    gyro_temperature_coefficient_[i] = g.temperature_sigma * kDegToRad * normal_(rng_);
    accel_temperature_coefficient_[i] = a.temperature_sigma * kMg * normal_(rng_);
  }
  state_.gyro_scale_misalignment = drawScaleMisalignment(g.scale_factor_sigma, g.misalignment_sigma, rng_);
  state_.accel_scale_misalignment =
      drawScaleMisalignment(a.scale_factor_sigma, a.misalignment_sigma, rng_);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      state_.gyro_g_sensitivity(r, c) =
          g.g_sensitivity_sigma * kDegToRad / kStandardGravity * normal_(rng_);
    }
  }
  // Explicit values replace the draws; the draws still happen so the rest of
  // the stream does not depend on which values were given.
  if (g.turn_on_bias) state_.gyro_turn_on_bias = *g.turn_on_bias * kDegToRad;
  if (a.turn_on_bias) state_.accel_turn_on_bias = *a.turn_on_bias * kMg;
  if (g.scale_misalignment) state_.gyro_scale_misalignment = *g.scale_misalignment;
  if (a.scale_misalignment) state_.accel_scale_misalignment = *a.scale_misalignment;
  if (g.g_sensitivity) state_.gyro_g_sensitivity = *g.g_sensitivity * kDegToRad / kStandardGravity;

  const double gyro_gm_sigma = g.bias_instability * kDegPerHour / kGaussMarkovAllanPeak;
  const double accel_gm_sigma = a.bias_instability * kMg / kGaussMarkovAllanPeak;
  for (int i = 0; i < 3; ++i) {
    gyro_gm_[i] = GaussMarkov(gyro_gm_sigma, g.bias_correlation_time, dt);
    accel_gm_[i] = GaussMarkov(accel_gm_sigma, a.bias_correlation_time, dt);
    gyro_gm_[i].start(rng_);
    accel_gm_[i].start(rng_);
  }
  // White noise whose Allan deviation at 1 s equals the density.
  gyro_sample_sigma_ = g.noise_density * kDegToRad * std::sqrt(o.rate);
  accel_sample_sigma_ = a.noise_density * kMg * std::sqrt(o.rate);
  gyro_range_ = g.range * kDegToRad;
  accel_range_ = a.range * kStandardGravity;
}

ImuMeasurement ImuErrorModel::apply(const ImuTruthSample& truth) {
  const double dtemp = truth.temperature - options_.reference_temperature;
  Eigen::Vector3d gyro_in_run, accel_in_run, gyro_noise, accel_noise;
  for (int i = 0; i < 3; ++i) {
    gyro_in_run[i] = gyro_gm_[i].step(rng_);
    accel_in_run[i] = accel_gm_[i].step(rng_);
    gyro_noise[i] = gyro_sample_sigma_ * normal_(rng_);
    accel_noise[i] = accel_sample_sigma_ * normal_(rng_);
  }
  state_.gyro_bias = state_.gyro_turn_on_bias + gyro_in_run + gyro_temperature_coefficient_ * dtemp;
  state_.accel_bias =
      state_.accel_turn_on_bias + accel_in_run + accel_temperature_coefficient_ * dtemp;

  const Eigen::Vector3d gyro_additive = state_.gyro_bias + state_.gyro_g_sensitivity * truth.f_b;
  ImuMeasurement m;
  m.dt = truth.dt;
  m.gyro = saturate(state_.gyro_scale_misalignment * truth.w_ib_b + gyro_additive + gyro_noise,
                    gyro_range_);
  m.accel = saturate(state_.accel_scale_misalignment * truth.f_b + state_.accel_bias + accel_noise,
                     accel_range_);
  m.delta_theta = state_.gyro_scale_misalignment * truth.delta_theta +
                  (gyro_additive + gyro_noise) * truth.dt;
  m.delta_v = state_.accel_scale_misalignment * truth.delta_v +
              (state_.accel_bias + accel_noise) * truth.dt;
  return m;
}

}  // namespace vn::sim
