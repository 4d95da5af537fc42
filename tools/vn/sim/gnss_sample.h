// The navigator's GNSS input (vn::nav::GnssSample) from a fix of vn-sim's
// receiver model (GnssFix): one conversion for vn-sim's onboard filter, the
// in-process navigation tests and the benchmarks.
//
// The receiver states one 3-D speed sigma, the navigator wants a 1-sigma per
// velocity axis, and the callers read it differently (the onboard filter takes
// the 3-D figure as it is, a conservative choice; the in-process harness
// divides it by sqrt(3); some tests state the sigma of the noise they
// configured), so the velocity sigma is the caller's parameter.
#pragma once

#include <optional>

#include "vn/nav/nav_types.h"
#include "vn/sim/gnss_model.h"

namespace vn::sim {

// `velocity_sigma`: m/s, 1 sigma per NED axis given to the navigator with the
// fix's velocity; empty gives a positions-only sample (has_velocity false, as
// the i2Nav text format has).  A fix without a position (No fix, Time only)
// never carries a velocity.  `time_offset` (s) is added to the fix's time, for
// callers whose clock does not start at the scenario's 0 (GPS time of week).
inline nav::GnssSample gnssSampleFromFix(const GnssFix& fix, std::optional<double> velocity_sigma,
                                         double time_offset = 0.0) {
  nav::GnssSample g;
  g.time = time_offset + fix.time;
  g.fix = static_cast<int>(fix.fix);
  g.num_sats = fix.num_sats;
  g.latitude = fix.latitude;
  g.longitude = fix.longitude;
  g.height = fix.height;
  g.position_sigma = fix.position_sigma_ned;
  g.has_velocity = velocity_sigma.has_value() && fix.fix >= GnssFixType::k2D;
  if (g.has_velocity) {
    g.velocity_ned = fix.velocity_ned;
    g.velocity_sigma = *velocity_sigma;
  }
  return g;
}

}  // namespace vn::sim
