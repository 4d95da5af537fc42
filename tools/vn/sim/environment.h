// The earth's fields for the truth generator from the shipped model data:
// WMM2025 (data/wmm/WMM2025.COF) for the magnetic field and EGM96
// (data/egm96/WW15MGH_721x1440_int16be_cm.bin) for mean sea level.
#pragma once

#include <string>

#include "vn/protocol/status.h"
#include "vn/sim/scenario.h"

namespace vn::sim {

// Loads both models from `data_dir` (the project's data/ folder).  Fails when
// a file is missing or malformed, or when decimal_year is outside the WMM's
// validity window (the message names the window).
Result<Environment> loadEnvironment(const std::string& data_dir, double decimal_year);

}  // namespace vn::sim
