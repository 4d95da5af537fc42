#include "vn/sim/baro_model.h"

#include <cmath>
#include <limits>

#include "vn/sim/yaml_options.h"

namespace vn::sim {
namespace {

// US Standard Atmosphere 1976 constants.
constexpr double kP0 = 101.325;          // kPa at sea level
constexpr double kT0 = 288.15;           // K at sea level
constexpr double kLapse = 0.0065;        // K/m in the troposphere
constexpr double kG0 = 9.80665;          // m/s^2
constexpr double kR = 287.05287;         // J/(kg K), specific gas constant of dry air
constexpr double kTropopause = 11000.0;  // m
constexpr double kT11 = kT0 - kLapse * kTropopause;  // 216.65 K
const double kExponent = kG0 / (kR * kLapse);         // 5.25588
const double kP11 = kP0 * std::pow(kT11 / kT0, kExponent);

}  // namespace

double standardAtmospherePressure(double h) {
  if (h <= kTropopause) return kP0 * std::pow(1.0 - kLapse * h / kT0, kExponent);
  return kP11 * std::exp(-kG0 * (h - kTropopause) / (kR * kT11));
}

double pressureAltitude(double p) {
  if (p >= kP11) return kT0 / kLapse * (1.0 - std::pow(p / kP0, 1.0 / kExponent));
  return kTropopause - kR * kT11 / kG0 * std::log(p / kP11);
}

Result<BaroOptions> baroOptionsFromYaml(const YAML::Node& node, const std::string& path) {
  BaroOptions o;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (Status s = yaml::checkKeys(node, path, {"bias", "noise", "temperature_bias", "temperature_noise"});
      !s.ok())
    return s;
  if (Status s = yaml::readNumber(node, path, "bias", o.bias, -10.0, 10.0); !s.ok()) return s;
  if (Status s = yaml::readNumber(node, path, "noise", o.noise, 0.0, kInf); !s.ok()) return s;
  if (Status s = yaml::readNumber(node, path, "temperature_bias", o.temperature_bias, -50.0, 50.0);
      !s.ok())
    return s;
  if (Status s = yaml::readNumber(node, path, "temperature_noise", o.temperature_noise, 0.0, kInf);
      !s.ok())
    return s;
  return o;
}

Result<BaroModel> BaroModel::create(const BaroOptions& options, std::uint64_t seed) {
  if (!(options.noise >= 0.0) || !(options.temperature_noise >= 0.0)) {
    return Status::Error("baro: noise and temperature_noise must be >= 0");
  }
  return BaroModel(options, seed);
}

BaroModel::BaroModel(const BaroOptions& options, std::uint64_t seed) : options_(options) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    0xBA20u};
  rng_.seed(seq);
}

BaroMeasurement BaroModel::measure(double true_pressure_kpa, double true_temperature_c) {
  BaroMeasurement m;
  m.pressure = true_pressure_kpa + options_.bias + options_.noise * normal_(rng_);
  m.temperature =
      true_temperature_c + options_.temperature_bias + options_.temperature_noise * normal_(rng_);
  return m;
}

}  // namespace vn::sim
