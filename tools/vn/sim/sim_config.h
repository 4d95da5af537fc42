// The whole physical simulation from one YAML document:
//
//   seed: 1                      # every random draw derives from it
//   scenario:
//     name: drive                # static | drive | flight | ship | calibration | replay
//     latitude: 45.0             # deg     longitude: 7.5 deg    height: 300 m (ellipsoid)
//     decimal_year: 2026.0       # for the WMM
//     duration: 600              # s
//     start_temperature: 25      # degC, warmup_rise: 5 degC, warmup_time: 600 s
//     static:      {heading, pitch, roll}                       # deg
//     drive:       {heading, max_speed, max_lateral_accel, max_acceleration, max_grade, vibration_scale}
//     flight:      {heading, cruise_speed, climb_angle, descent_angle, max_bank, cruise_height}
//     ship:        {significant_wave_height, peak_period, gamma, speed, heading,
//                   roll_rms, roll_period, pitch_rms, yaw_rms}
//     calibration: {hold_time, move_time, tumble_time, tumble_rate}
//     replay:      {imu: path, gnss: path}
//   imu:  see imu_error_model.h     mag: mag_model.h
//   baro: baro_model.h              gnss: gnss_model.h
//   faults: ["hard:120", "watchdog:300", "error-overflow:400"]   # device_fault.h
//
// Angles are in degrees, as everywhere in the YAML.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vn/protocol/status.h"
#include "vn/sim/baro_model.h"
#include "vn/sim/calibration_scenario.h"
#include "vn/sim/device_fault.h"
#include "vn/sim/drive_scenario.h"
#include "vn/sim/flight_scenario.h"
#include "vn/sim/gnss_model.h"
#include "vn/sim/imu_error_model.h"
#include "vn/sim/mag_model.h"
#include "vn/sim/scenario.h"
#include "vn/sim/ship_scenario.h"
#include "vn/sim/static_scenario.h"

namespace vn::sim {

struct SimConfig {
  std::string scenario = "static";
  ScenarioOptions scenario_options;
  StaticOptions static_options;
  DriveOptions drive;
  FlightOptions flight;
  ShipOptions ship;
  CalibrationOptions calibration;
  std::string replay_imu_path, replay_gnss_path;  // replay only
  ImuErrorOptions imu;
  MagOptions mag;
  BaroOptions baro;
  GnssOptions gnss;
  // onboard_filter: the device INS outputs from vn::nav::Navigator ("navigator", the default: a real
  // filter on the device's own sensors, as the NavFilter is) or from the truth plus modelled errors
  // ("model"; onboard_nav.h).
  bool onboard_navigator = true;
  // Injected device faults, in the order given (vn-sim --fault appends to them).
  std::vector<DeviceFault> faults;
};

Result<SimConfig> simConfigFromYaml(const YAML::Node& document);
// Parses text (errors name the key, and YAML syntax errors the line).
Result<SimConfig> simConfigFromYamlText(const std::string& text);
Result<SimConfig> loadSimConfig(const std::string& path);

// The motion of config.scenario (not for replay, which has none).
Result<std::shared_ptr<const Motion>> makeMotion(const SimConfig& config);

}  // namespace vn::sim
