// Reading a compensation matrix C as Tedaldi's T * K: K the diagonal scale
// factors, T the misalignment with a unit diagonal.  For a small angle the
// off-diagonal T(i, j) is the angle (rad) by which sensor axis i leans towards
// reference axis j; the upper-triangular accelerometer C has T(i, j) = 0 for
// i > j (its own x axis and xy plane define the frame).
#pragma once
#include <Eigen/Core>

namespace vn::calib {

struct ScaleMisalignment {
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();                  // K's diagonal, = C's diagonal
  Eigen::Matrix3d misalignment = Eigen::Matrix3d::Identity();       // T = C * K^-1, unit diagonal
  Eigen::Matrix3d misalignment_deg = Eigen::Matrix3d::Zero();       // asin(T(i, j)) in degrees, 0 on the diagonal
};

// C must have a non-zero diagonal (every result of the fits has).
ScaleMisalignment decomposeScaleMisalignment(const Eigen::Matrix3d& C);

}  // namespace vn::calib
