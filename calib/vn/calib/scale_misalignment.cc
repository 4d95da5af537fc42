#include "vn/calib/scale_misalignment.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vn::calib {

ScaleMisalignment decomposeScaleMisalignment(const Eigen::Matrix3d& C) {
  ScaleMisalignment d;
  d.scale = C.diagonal();
  for (int j = 0; j < 3; ++j) d.misalignment.col(j) = C.col(j) / d.scale(j);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i == j) continue;
      d.misalignment_deg(i, j) = std::asin(std::clamp(d.misalignment(i, j), -1.0, 1.0)) * 180.0 / std::numbers::pi;
    }
  }
  return d;
}

}  // namespace vn::calib
