// Plain-text sample files, one sample a line: `time x y z` (whitespace or
// comma separated, any unit), as in the imu_tk recordings; blank lines and
// lines starting with '#' or '%' are skipped.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "vn/calib/calibration_result.h"

namespace vn::calib {

struct TimedVector {
  double time = 0.0;
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
};

// Errors name the line and what it holds instead of four numbers.
Result<std::vector<TimedVector>> parseTimedVectors(const std::string& text, const std::string& origin = "<text>");
Result<std::vector<TimedVector>> readTimedVectors(const std::string& path);

}  // namespace vn::calib
