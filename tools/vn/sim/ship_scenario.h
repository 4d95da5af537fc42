// `ship`: a vessel at slow speed in irregular long-crested waves.
//
// Heave (positive down, about the mean height) is the exact sum of sinusoids
// of a JONSWAP spectrum with significant height Hs and peak period Tp: the
// truth the heave filter is scored against.  Roll and pitch are sums of
// sinusoids of the same spectrum passed through a second-order response (a
// roll resonance at roll_period, pitch following the waves), scaled to the
// configured rms; yaw oscillates slightly about a constant course.  The
// encounter-frequency shift of the slow forward speed is ignored.
#pragma once

#include <memory>

#include "vn/sim/scenario.h"

namespace vn::sim {

struct ShipOptions {
  double significant_wave_height = 2.0;  // m, Hs = 4 sqrt(m0)
  double peak_period = 8.0;              // s, Tp
  double gamma = 3.3;                    // JONSWAP peak enhancement
  int heave_components = 96;
  double speed = 3.0;                    // m/s over ground
  double heading_deg = 0.0;              // course
  double roll_rms_deg = 3.0;
  double roll_period = 10.0;             // s, natural roll period
  double roll_damping = 0.1;             // damping ratio of the roll resonance
  double pitch_rms_deg = 1.5;
  double yaw_rms_deg = 0.8;
};

std::shared_ptr<const Motion> makeShipMotion(const ScenarioOptions& options,
                                             const ShipOptions& ship_options = {});

}  // namespace vn::sim
