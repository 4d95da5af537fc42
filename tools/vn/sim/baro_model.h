// The barometer and the temperature sensor.  Pressure follows the 1976 US
// Standard Atmosphere (= ICAO ISA below 20 km) from the height above mean sea
// level, plus a constant bias and white noise.  kPa, as the VN-200 reports.
#pragma once

#include <cstdint>
#include <random>

#include <yaml-cpp/yaml.h>

#include "vn/protocol/status.h"

namespace vn::sim {

using vn::protocol::Result;
using vn::protocol::Status;

// Standard-atmosphere static pressure (kPa) at geopotential height h_msl (m),
// troposphere and lower stratosphere (valid -500 m .. 20 km).
double standardAtmospherePressure(double h_msl);
// Its inverse: pressure altitude (m) of a static pressure (kPa).
double pressureAltitude(double pressure_kpa);

struct BaroOptions {
  double bias = 0.02;               // kPa, constant offset (typ.; 0.02 kPa ~ 1.7 m)
  double noise = 0.003;             // kPa rms (typ.; ~0.25 m)
  double temperature_bias = 0.0;    // degC
  double temperature_noise = 0.05;  // degC rms
};

// Reads the `baro` mapping: bias, noise, temperature_bias, temperature_noise.
Result<BaroOptions> baroOptionsFromYaml(const YAML::Node& node, const std::string& path = "baro");

struct BaroMeasurement {
  double pressure = 0.0;     // kPa
  double temperature = 0.0;  // degC
};

class BaroModel {
 public:
  static Result<BaroModel> create(const BaroOptions& options, std::uint64_t seed);
  BaroMeasurement measure(double true_pressure_kpa, double true_temperature_c);
  const BaroOptions& options() const { return options_; }

 private:
  BaroModel(const BaroOptions& options, std::uint64_t seed);
  BaroOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace vn::sim
