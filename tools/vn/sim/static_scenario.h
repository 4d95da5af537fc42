// `static`: level and at rest; the gyros feel only the earth's rotation.
#pragma once

#include <memory>

#include "vn/sim/scenario.h"

namespace vn::sim {

struct StaticOptions {
  double heading_deg = 0.0;  // yaw of the body X axis from north
  double pitch_deg = 0.0;    // a tilted static mounting, if wanted
  double roll_deg = 0.0;
};

std::shared_ptr<const Motion> makeStaticMotion(const ScenarioOptions& options,
                                               const StaticOptions& static_options = {});

}  // namespace vn::sim
