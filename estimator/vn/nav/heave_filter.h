// Heave: the vertical displacement of a vessel from its mean surface, from the
// vertical linear acceleration (attitude-resolved specific force with gravity
// removed), positive down.  A real-time (causal) estimate with its rate and
// the tracked dominant wave period, and a delayed (non-causal, about 50 s)
// estimate that is more accurate, each with the device time it refers to.
// Parameters are those of the Heave Configuration register (116).
#pragma once
#include <yaml-cpp/yaml.h>
#include "vn/nav/status.h"

namespace vn::nav {

struct HeaveOptions {
  // Fields named after register 116's (the implementation documents each
  // default and its unit).
  double delay = 50.0;  // s, of the delayed heave
};

// Reads the `heave` mapping (unknown keys are an error naming the key).
Result<HeaveOptions> heaveOptionsFromYaml(const YAML::Node& node);
Status validate(const HeaveOptions& options);

struct HeaveOutput {
  bool valid = false;          // false while the filter initialises
  double time = 0.0;           // s, device time of the newest sample
  double heave = 0.0;          // m, positive down
  double heave_rate = 0.0;     // m/s, positive down
  double wave_period = 0.0;    // s, tracked dominant period; 0 while unknown
  bool has_delayed = false;    // false until the delay line has filled
  double delayed_time = 0.0;   // s, device time the delayed heave refers to
  double delayed_heave = 0.0;  // m, positive down
};

class HeaveFilter {
 public:
  explicit HeaveFilter(const HeaveOptions& options);
  // One sample: `accel_down` is the linear acceleration along NED down
  // (gravity removed) [m/s^2] at device time `time` [s], `dt` since the last.
  // Allocation-free after construction.
  void update(double time, double dt, double accel_down);
  void reset();
  const HeaveOutput& output() const { return output_; }

 private:
  HeaveOptions options_;
  HeaveOutput output_;
};

}  // namespace vn::nav
