// Magnetometer hard/soft-iron calibration in register 23's model,
//
//   X = C (M - B),   |X| = F  (the local field strength, WMM2025 or given),
//
// solved by non-linear least squares (Ceres) on the field-norm residual
// |C (m_i - B)| - F with a robust loss, started from the algebraic ellipsoid
// fit.  The norm alone determines C only up to a rotation (|R X| = |X|), so C
// is solved symmetric (6 soft-iron + 3 hard-iron unknowns); when gravity
// directions are given (accelerometer samples, any unit) an alignment
// rotation R to the accelerometer frame is solved afterwards from the
// constant angle between the field and gravity (the dip), and C = R S.
//
//   MagCalibrationOptions o;  o.reference_norm = 0.4921;   // Gauss
//   auto cal = calibrateMagnetometer(samples, o);           // cal->result.C, .B, .verdict, .reason
#pragma once
#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "vn/calib/calibration_result.h"
#include "vn/calib/ellipsoid_fit.h"
#include "vn/calib/sphere_coverage.h"

namespace vn::calib {

enum class RobustLoss { kNone, kHuber, kCauchy };

struct MagCalibrationOptions {
  // |X| to fit to, in the unit of the samples (Gauss for the device).
  // Required: the local WMM2025 total intensity, or a given value.
  double reference_norm = 0.0;
  // Loss on the norm residual and where it turns robust, as a fraction of
  // reference_norm.  Default Huber at 1 % (several times the ~0.3 % noise of
  // the VN-200's magnetometer on a ~0.5 G field): samples disturbed by nearby
  // iron count linearly, not quadratically.
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 0.01;
  // Ceres iterations.  Default 50 (from the ellipsoid start 5-10 are typical).
  int max_iterations = 50;
  // Pre-averaging: up to samples_per_block consecutive samples are averaged
  // into one block mean, and the fit, verdict and the residual figures use
  // the block means (coverage counts every sample's direction) (like the device's own moving window of
  // register 85).  The person turns the unit slowly, so consecutive samples
  // see nearly the same field, and averaging N of them divides the white
  // noise by sqrt(N) - the noise would otherwise set the field-norm residual
  // (1.5 mG is 0.3 % of a 0.47 G field).  A block also ends early when a
  // sample is further than block_spread * reference_norm from the block's
  // first one (fast rotation or a spike), which keeps the shortening of the
  // mean of turning vectors near (spread/F)^2/12, ~2e-4 of the field at most.
  // Samples are in time order.  Default 8 (20 ms at 400 Hz, 80 ms at
  // 100 Hz) and 5 %; 1: off.
  // result.residual_rms_after_raw is the figure over the individual samples.
  int samples_per_block = 8;
  double block_spread = 0.05;
  // Gravity-direction alignment: |g| samples further than this fraction from
  // the median |g| (the sensor was accelerating) are left out of it.  Default 5 %.
  double gravity_tolerance = 0.05;

  CoverageGridOptions coverage;
  EllipsoidFitOptions ellipsoid;

  // Verdict thresholds.  Accept needs all of: samples >= min_samples,
  // coverage >= accept_coverage, inlier RMS <= accept_residual, outliers <=
  // max_outlier_fraction, condition <= max_condition.  Reject when samples <
  // min_samples, coverage < reject_coverage, inlier RMS > reject_residual,
  // outliers > 2 max_outlier_fraction, or the fit is degenerate; else marginal.
  int min_samples = 200;             // Default 200 (individual samples, before averaging).
  double accept_coverage = 0.5;      // Default 0.5 of the sphere.
  double reject_coverage = 0.2;      // Default 0.2 (about a belt of one plane of rotation and a bit).
  double accept_residual = 0.01;     // fraction of F.  Default 1 %.
  double reject_residual = 0.05;     // Default 5 %: the field is disturbed or the model does not hold.
  double outlier_threshold = 0.05;   // |residual| above this fraction of F is an outlier.  Default 5 %.
  double max_outlier_fraction = 0.1; // Default 10 %.
  double max_condition = 1e6;        // of J^T J of the normalised parameters.  Default 1e6.
};

struct MagCalibration {
  CompensationResult result;   // kind kMag: C, B, the figures (Gauss), verdict and reason
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();  // the symmetric factor S (C = R S)
  Eigen::Matrix3d alignment = Eigen::Matrix3d::Identity();  // R; identity unless gravity was given
  bool aligned = false;
  double dip_deg = 0.0;           // angle of the field below the plane normal to gravity (aligned only)
  double dip_residual_deg = 0.0;  // RMS of the per-sample dip about it (aligned only)
  double residual_percent_before = 0.0;  // RMS of |m| - F, % of F
  double residual_percent_after = 0.0;   // RMS of |C (m - B)| - F over all samples, % of F
  double inlier_rms_after = 0.0;         // the same without the outliers, Gauss
  int outliers = 0;
  int iterations = 0;
  EllipsoidFit start;             // the algebraic fit it started from
  bool start_ok = false;
};

// Block means of consecutive samples (see samples_per_block), and of the
// gravity samples over the same blocks when given (`gravity_means` then
// gets one per block).
std::vector<Eigen::Vector3d> blockMeans(std::span<const Eigen::Vector3d> samples, int samples_per_block,
                                        double max_spread, std::span<const Eigen::Vector3d> gravity = {},
                                        std::vector<Eigen::Vector3d>* gravity_means = nullptr);

// Errors only for unusable input (no samples, a non-finite one, no reference
// norm, gravity not matching the samples); data that cannot give a good
// solution returns a result with verdict reject and the reason.
Result<MagCalibration> calibrateMagnetometer(std::span<const Eigen::Vector3d> samples,
                                             const MagCalibrationOptions& options,
                                             std::span<const Eigen::Vector3d> gravity = {});

// Field-norm residual statistics of X = C (m - B) against F.
struct NormResiduals {
  double rms = 0.0, max = 0.0;
};
NormResiduals normResiduals(std::span<const Eigen::Vector3d> samples, const Eigen::Matrix3d& C,
                            const Eigen::Vector3d& B, double reference_norm);

// The register value that gives X = C_fit (U - B_fit) from the raw M when
// the samples U were recorded with register 23 = (C0, B0) and register 26 =
// R in effect (U = R C0 (M - B0)):  C = R^T C_fit R C0,  B = B0 + C0^-1 R^T B_fit.
// Fails when C0 is singular.
Result<std::pair<Eigen::Matrix3d, Eigen::Vector3d>> composeWithRecordingCompensation(
    const Eigen::Matrix3d& C_fit, const Eigen::Vector3d& B_fit, const Eigen::Matrix3d& C0, const Eigen::Vector3d& B0,
    const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity());

}  // namespace vn::calib
