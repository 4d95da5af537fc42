// Gyro compensation from a multi-position recording (Tedaldi, Pretto and
// Menegatti, ICRA 2014): the bias is the mean rate while static; scale and
// misalignment are what makes the integrated rotation of every movement
// between two static positions turn the (calibrated) gravity direction seen
// in the first position into the one seen in the next.
//
// Model, register 84's:  X = C (G - B), C a general 3x3 matrix = T K (Tedaldi's
// misalignment with 6 free angles, times 3 scale factors) that maps the gyro
// axes onto the calibrated accelerometer's frame: gravity directions come from
// the accelerometer, so that frame is the reference.  Rotations about gravity
// are invisible to the method; the movements must turn about several axes.
//
// Each movement is integrated from the last sample of one static interval to
// the first of the next with RK4 on the attitude quaternion (rates
// interpolated linearly between samples).  The rotation-matching residual of
// a movement is the angle between the measured gravity direction after it and
// the one predicted by rotating the direction before it.
#pragma once
#include <Eigen/Core>
#include <vector>
#include "vn/calib/calibration_result.h"
#include "vn/calib/text_samples.h"

namespace vn::calib {

// One static position: its time span and the gravity direction the calibrated
// accelerometer measured there (any length; it is normalised).
struct StaticPose {
  double start_time = 0.0;  // s, first static sample
  double end_time = 0.0;    // s, last static sample
  Eigen::Vector3d gravity = Eigen::Vector3d::UnitZ();
};

struct GyroCalibrationOptions {
  enum class BiasSource {
    kInitialInterval,  // the first static pose (Tedaldi): the long initial rest
    kAllIntervals,     // every static pose, weighted by its sample count
  };
  BiasSource bias_source = BiasSource::kInitialInterval;
  // Starting scale s for C = s I, in X units per input unit.  0 = estimate it
  // from the data (the largest gravity-direction turn per integrated raw rate
  // over the movements), so raw counts need no nominal value.  Give 1 for
  // rad/s input to skip the estimate.
  double initial_scale = 0.0;
  // Huber loss scale on the gravity-direction residual (unit vector, ~rad):
  // 0.02 (about 1.1 deg) lets a badly recorded movement weigh linearly.
  double robust_loss_scale = 0.02;
  int max_iterations = 50;
  // The compensation in effect while recording: residuals "before" use it.
  Eigen::Matrix3d before_C = Eigen::Matrix3d::Identity();
  Eigen::Vector3d before_B = Eigen::Vector3d::Zero();
  // Verdict on the rotation-matching RMS [deg]: accept up to accept_rms_deg
  // with at least accept_min_movements, marginal up to marginal_rms_deg or
  // with fewer movements, reject beyond or when the fit is degenerate.  A
  // 1 % scale error moves the prediction of a 90 deg turn by about 0.9 deg;
  // hand-held recordings reach about 0.5 deg (Xsens, imu_tk).
  double accept_rms_deg = 1.0;
  double marginal_rms_deg = 3.0;
  int accept_min_movements = 12;
  double max_condition_number = 1e8;
};

// Each movement gives two independent constraints (a direction change), so
// the 9 entries of C need at least 5; with fewer the fit is refused.
constexpr int kMinGyroMovements = 5;

struct GyroCalibration {
  CompensationResult result;  // kind kGyro, C, B; residual_* = rotation-matching angle [rad]
  std::vector<double> rotation_error_before;  // per movement [rad], with before_C/B (pi where it diverges)
  std::vector<double> rotation_error_after;   // per movement [rad], with C and B
  double initial_scale = 0.0;                 // the starting s used
  int iterations = 0;
};

// `gyro`: raw rates with their time stamps (any units per second);
// `poses`: the static positions in time order, gravity from the calibrated
// accelerometer.  Errors: fewer than kMinGyroMovements + 1 poses, poses out of
// order or outside the gyro record, a static pose without gyro samples, no
// rotation between poses (nothing to fit).
Result<GyroCalibration> calibrateGyro(const Vector3Series& gyro, const std::vector<StaticPose>& poses,
                                      const GyroCalibrationOptions& options = {});

// The rotation-matching residual (rad) of every movement for a given C and B,
// the figure calibrateGyro minimises (exposed for tests and plots).
std::vector<double> rotationErrors(const Vector3Series& gyro, const std::vector<StaticPose>& poses,
                                   const Eigen::Matrix3d& C, const Eigen::Vector3d& B);

}  // namespace vn::calib
