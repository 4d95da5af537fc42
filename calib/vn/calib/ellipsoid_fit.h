// Algebraic least-squares ellipsoid fit: the closed-form starting point of the
// magnetometer calibration.  The samples m are fitted to the quadric
//
//   m^T A m + v^T m = 1   (A symmetric, 9 unknowns, linear least squares)
//
// and rewritten as |L (m - centre)| = 1 with L the symmetric square root of
// the normalised A.  Scaled by the reference norm F, C = F L and B = centre
// give |C (m - B)| = F: register 23's model with a symmetric soft iron.  The
// algebraic residual is not the geometric one (it weights samples by their
// distance from the centre), so the result is refined by MagCalibration.
#pragma once
#include <Eigen/Core>
#include <span>

#include "vn/calib/calibration_result.h"

namespace vn::calib {

struct EllipsoidFitOptions {
  // Smallest ratio of the smallest to the largest eigenvalue of the fitted
  // A: below it the samples do not close an ellipsoid (e.g. one plane of
  // rotation).  Default 1e-3 (axes more than ~30:1).
  double min_axis_ratio = 1e-3;
  // Reciprocal condition number of the 9x9 normal matrix below which the fit
  // is called degenerate.  Default 1e-12.
  double min_rcond = 1e-12;
};

struct EllipsoidFit {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();        // B
  Eigen::Matrix3d shape = Eigen::Matrix3d::Identity();     // L: |L (m - centre)| = 1, symmetric positive definite
  Eigen::Vector3d radii = Eigen::Vector3d::Ones();         // semi-axes, ascending
  double normal_condition = 0.0;                           // of the 9x9 normal matrix
};

// Needs at least 9 samples (more, in all directions, for a meaningful fit).
// Errors: too few samples, a non-finite sample, a degenerate or non-ellipsoid
// quadric (the message says the samples must cover more orientations).
Result<EllipsoidFit> fitEllipsoid(std::span<const Eigen::Vector3d> samples, const EllipsoidFitOptions& options = {});

}  // namespace vn::calib
