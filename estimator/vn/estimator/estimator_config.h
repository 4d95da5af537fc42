// vn-estimator's configuration: the navigator's and heave filter's options
// plus how the pipeline feeds and publishes them.  One YAML document
// (docs/vn-estimator-example.yaml lists every key with its default):
//
//   navigator: {...}          # vn::nav::navigatorOptionsFromYaml
//   heave: {...}              # vn::nav::heaveOptionsFromYaml
//   heave_enabled: true
//   output_divisor: 1
//   ...
//
// Unknown keys are an error naming the key; absent keys keep the defaults.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "vn/nav/heave_filter.h"
#include "vn/nav/navigator.h"
#include "vn/nav/status.h"

namespace vn::estimator {

using vn::nav::Result;
using vn::nav::Status;

struct EstimatorConfig {
  nav::NavigatorOptions navigator;
  nav::HeaveOptions heave;
  // Run the heave filter and publish HEAVE.  Default true.
  bool heave_enabled = true;
  // Publish INS_STATE (and HEAVE) every Nth accepted IMU sample: 1 = the IMU
  // rate.  Default 1.  Range 1-800.
  int output_divisor = 1;
  // Publish INS_STATE also before the navigator has a solution (mode Not
  // tracking, attitude identity), as the device does.  Default true.
  bool publish_invalid = true;
  // TimeStartup going back by more than this is a restarted device: the
  // filters start over.  Less is an out-of-order or duplicated sample,
  // dropped.  Default 0.5 s.
  double restart_backward_s = 0.5;
  // An IMU gap longer than this restarts the navigator (its increments cannot
  // bridge it).  Default 5 s.
  double navigator_reset_gap_s = 5.0;
  // An IMU gap longer than this restarts the heave filter (its integrators
  // would see one wrong step).  Default 0.5 s.
  double heave_reset_gap_s = 0.5;
  // A GNSS latency (packet GPS time - fix time) above this is taken as
  // unknown and not corrected for.  Default 2 s.
  double gnss_max_latency_s = 2.0;
  // A GNSS packet whose TimeStartup is this far from the newest IMU sample's
  // belongs to another time base (a restart in between): dropped.  Default 2 s.
  double gnss_time_window_s = 2.0;
  // i2Nav text mode: the GPS week written in the .nav file's first column
  // (the .pos/.txt times are seconds of week; KF-GINS writes 0).  Default 0.
  int i2nav_gps_week = 0;
  // i2Nav text mode: satellites reported with each .pos fix (the format has
  // no count; 0 = unknown).  Default 0.
  int i2nav_num_sats = 0;
};

Status validate(const EstimatorConfig& config);

// From a parsed YAML document (a mapping, or null for all defaults).
Result<EstimatorConfig> estimatorConfigFromYaml(const YAML::Node& document);
// From YAML text; syntax errors name the line.
Result<EstimatorConfig> estimatorConfigFromYamlText(const std::string& text);
// From a file; errors name the file.
Result<EstimatorConfig> loadEstimatorConfig(const std::string& path);

}  // namespace vn::estimator
