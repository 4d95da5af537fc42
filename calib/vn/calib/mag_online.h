// The continuous magnetometer calibration (vn-calib mag --continuous), the
// host-side counterpart of the device's onboard estimator (registers 44/47):
// it keeps a bounded memory of samples spread over the sphere, refits every
// `update_every` samples (warm, from the held samples) and moves the
// published solution towards each new fit at a set convergence rate.
//
// Memory: per cell of the coverage grid the last `samples_per_cell`
// samples, so turning the sensor through one direction for a long time
// cannot crowd out the others, and a direction revisited replaces its old
// samples: a change of the installation is forgotten direction by direction.
//
//   MagOnlineCalibrator online(options);
//   for each sample: if (online.add(m)) publish(online.estimate()->result);
#pragma once
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "vn/calib/mag_calibration.h"

namespace vn::calib {

struct MagOnlineOptions {
  MagCalibrationOptions calibration;  // reference norm (required), loss, verdict thresholds
  int samples_per_cell = 12;          // memory per coverage cell.  Default 12 (3456 samples at most).
  int update_every = 400;             // new samples between refits.  Default 400 (0.5 s at 800 Hz).
  // Fraction of the way the published C, B move to each new fit, 0 < rate <
  // = 1: 1 publishes every fit as is; 0.3 averages over ~3 fits, steadier
  // against disturbances but slower to follow a changed installation (like
  // register 44's ConvergeRate 5 .. 1).  Default 0.5.
  double convergence = 0.5;
};

class MagOnlineCalibrator {
 public:
  // Errors: no reference norm, samples_per_cell or update_every < 1, convergence outside (0, 1].
  static Result<MagOnlineCalibrator> create(const MagOnlineOptions& options);

  // Takes one sample; true when it produced a new estimate.  Allocation-free
  // except on the refits.
  bool add(const Eigen::Vector3d& mag);

  // The latest published estimate (blended), its figures computed on the held samples.
  const std::optional<MagCalibration>& estimate() const { return estimate_; }
  long long samplesSeen() const { return seen_; }
  int samplesHeld() const { return static_cast<int>(held_count_); }
  int updates() const { return updates_; }
  // Coverage of the held samples in the current estimate's frame (before one: about the running centre).
  double coverage() const;

 private:
  explicit MagOnlineCalibrator(const MagOnlineOptions& options);
  Eigen::Vector3d direction(const Eigen::Vector3d& m) const;
  void refit();

  MagOnlineOptions options_;
  CoverageGrid grid_;
  std::vector<Eigen::Vector3d> store_;   // cells x samples_per_cell
  std::vector<int> fill_, next_;         // per cell: samples held, next slot
  std::vector<Eigen::Vector3d> scratch_; // the held samples for a refit
  std::size_t held_count_ = 0;
  long long seen_ = 0, since_update_ = 0;
  int updates_ = 0;
  Eigen::Vector3d min_, max_;
  std::optional<MagCalibration> estimate_;
};

}  // namespace vn::calib
