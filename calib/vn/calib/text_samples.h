// Three-axis samples with time stamps, and the plain-text reader for the
// imu_tk format: one sample per line, `time x y z`, whitespace separated, in
// any units (vn-calib fits in the units it is given).  Lines that are blank or
// start with `#` or `%` are skipped, so Octave/MATLAB headers pass.
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>
#include "vn/calib/calibration_result.h"

namespace vn::calib {

// Samples in time order: time[i] belongs to value[i].
struct Vector3Series {
  std::vector<double> time;             // s, non-decreasing
  std::vector<Eigen::Vector3d> value;   // in the units of the source
  std::size_t size() const { return time.size(); }
  bool empty() const { return time.empty(); }
  void reserve(std::size_t n) { time.reserve(n); value.reserve(n); }
  void push_back(double t, const Eigen::Vector3d& v) { time.push_back(t); value.push_back(v); }
};

// Errors name `origin`:line and what was expected there: four finite
// numbers, a time not earlier than the line before, at least one sample.
Result<Vector3Series> parseTextSamples(std::string_view text, const std::string& origin);
Result<Vector3Series> readTextSamples(const std::string& path);

}  // namespace vn::calib
