// Accelerometer compensation from the static intervals of a multi-position
// recording (Tedaldi, Pretto and Menegatti, ICRA 2014): at rest the
// compensated specific force has the magnitude of local gravity, whatever the
// orientation, so C and B are fitted to make |C (a_i - B)| = g for every
// static-interval mean a_i.
//
// Model, register 25's:  X = C (A - B).  C = T K is Tedaldi's misalignment
// times scale with the accelerometer's own frame as reference (x axis along
// the sensor's x, y in its xy plane), which makes C a general upper-triangular
// matrix: 6 entries, fitted directly, plus the 3 of B.  A rotation of the
// frame leaves every |X| unchanged, so the lower triangle is not observable;
// fixing it to zero is what makes the fit unique.
#pragma once
#include <Eigen/Core>
#include <vector>
#include "vn/calib/calibration_result.h"

namespace vn::calib {

struct AccelCalibrationOptions {
  // Local gravity [m/s^2, or the unit X should come out in].  The default is
  // standard gravity; give the local value (vn-nav's normal gravity at the
  // site, or 9.81744 for the imu_tk Xsens recording) for a true scale.
  double gravity = 9.80665;
  // Huber loss scale, as a fraction of gravity: static means whose norm error
  // exceeds it (a bump during a "static" interval) weigh linearly, not
  // quadratically.  0.5 % of g is ten times the error of a good fit.
  double robust_loss_scale = 0.005;
  int max_iterations = 100;
  // The compensation in effect while recording: the residuals "before" are
  // computed with it.  Identity/zero for the device's uncompensated outputs;
  // for raw counts, a nominal scale and offset.
  Eigen::Matrix3d before_C = Eigen::Matrix3d::Identity();
  Eigen::Vector3d before_B = Eigen::Vector3d::Zero();
  // Verdict: accept when the norm-error RMS is at most accept_rms (fraction
  // of g) with at least accept_min_intervals positions; marginal up to
  // marginal_rms or with fewer positions; reject beyond, or when the fit is
  // degenerate (condition number above max_condition_number).
  double accept_rms = 0.001;
  double marginal_rms = 0.005;
  int accept_min_intervals = 12;
  double max_condition_number = 1e8;
};

// 9 parameters need at least 9 static positions.
constexpr int kMinAccelPositions = 9;

struct AccelCalibration {
  CompensationResult result;              // kind kAccel, C, B, figures, verdict
  std::vector<double> norm_error_before;  // |X| - g per static interval, with before_C/B [m/s^2]
  std::vector<double> norm_error_after;   // with the fitted C, B
  int iterations = 0;                     // Ceres iterations used
};

// `static_means`: the mean raw accelerometer reading of each static interval.
// Errors: fewer than kMinAccelPositions means, non-finite values, a
// non-positive gravity, or means that do not determine an ellipsoid (all in
// one plane or on one axis: "needs more orientations").
Result<AccelCalibration> calibrateAccelerometer(const std::vector<Eigen::Vector3d>& static_means,
                                                const AccelCalibrationOptions& options = {});

}  // namespace vn::calib
