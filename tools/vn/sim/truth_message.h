// SIM_TRUTH on the bus: the physics' truth record as the vn::sim_truth_t
// message (lcmtypes/sim_truth_t.lcm), so accuracy can be scored exactly.
#pragma once

#include <cstdint>
#include <string>

#include "vn/sim/sim_config.h"
#include "vn/sim/sim_truth.h"
#include "vn/sim_truth_t.hpp"

namespace vn::sim {

// `utime` is the host publication time (us since epoch); `time_startup_ns`
// and `time_gps_ns` are the simulated device's clocks at the same instant.
// The white-noise sigmas per sample come from the configuration.
void toMessage(const SimTruthRecord& record, const SimConfig& config, std::int64_t utime,
               std::int64_t time_startup_ns, std::int64_t time_gps_ns, vn::sim_truth_t& msg);

}  // namespace vn::sim
