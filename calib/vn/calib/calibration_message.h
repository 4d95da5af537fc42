// A CompensationResult as the CALIBRATION message (vn.calibration_t): one
// conversion for every subcommand that publishes.
#pragma once
#include <cstdint>
#include <string>

#include "vn/calib/calibration_result.h"
#include "vn/calibration_t.hpp"

namespace vn::calib {

// `first_ns`/`last_ns`: device TimeStartup of the first and last sample used;
// `source`: "live" or the log/file path; `utime`: host time of publication.
vn::calibration_t toCalibrationMessage(const CompensationResult& r, std::int64_t first_ns, std::int64_t last_ns,
                                       const std::string& source, std::int64_t utime);

}  // namespace vn::calib
