// Static intervals of a multi-position recording, found from the
// accelerometer's variance as in Tedaldi, Pretto and Menegatti (ICRA 2014):
// the recording starts with a static period of known length; the variance
// magnitude over that period sets the scale, and a sample is static when the
// variance magnitude of the window centred on it stays below a multiple of it.
//
// Variance magnitude of a window: sqrt(var(x)^2 + var(y)^2 + var(z)^2), in the
// input's units squared.  The threshold multiplies this quantity itself (not
// its square root), so threshold_multiple = 4 allows twice the noise's
// standard deviation.
#pragma once
#include <cstddef>
#include <vector>
#include "vn/calib/text_samples.h"

namespace vn::calib {

struct StaticDetectorOptions {
  // Length of the static period the recording starts with [s].  Tedaldi et al.
  // use 50 s; imu_tk's recordings hold still for about that long.
  double initial_static_duration = 50.0;
  // Width of the sliding variance window centred on each sample [s].  1 s
  // (101 samples at 100 Hz, as imu_tk) sees a hand movement but not the noise.
  double window_duration = 1.0;
  // Static when the window's variance magnitude < threshold_multiple times the
  // initial period's.  Tedaldi et al. scan integer multiples; 6 is in the
  // middle of the range that works on the Xsens recording.
  double threshold_multiple = 6.0;
  // Static runs shorter than this are dropped [s]: too few samples for a mean.
  double min_interval_duration = 1.0;
};

// Samples [start, end) of the series are static (end is one past the last).
struct StaticInterval {
  std::size_t start = 0;
  std::size_t end = 0;
  std::size_t size() const { return end - start; }
};

// Computes the variance signal once; intervals() then answers for any
// threshold, so that a threshold scan costs one pass per threshold.
class StaticDetector {
 public:
  // Errors: fewer than 3 samples per window, a recording no longer than its
  // initial static period, non-positive durations, or a flat (zero-variance)
  // initial period, which leaves no scale for the threshold.
  static Result<StaticDetector> create(const Vector3Series& accel, const StaticDetectorOptions& options);

  std::vector<StaticInterval> intervals() const { return intervals(options_.threshold_multiple); }
  std::vector<StaticInterval> intervals(double threshold_multiple) const;

  // Variance magnitude of the initial static period, and of the window centred on each sample.
  double initialVarianceMagnitude() const { return initial_variance_; }
  const std::vector<double>& varianceMagnitude() const { return variance_; }
  const StaticDetectorOptions& options() const { return options_; }

 private:
  StaticDetector() = default;
  StaticDetectorOptions options_;
  std::vector<double> variance_;
  std::vector<double> time_;
  double initial_variance_ = 0.0;
};

// Mean of the samples of each interval (the static accelerometer readings the fit uses).
std::vector<Eigen::Vector3d> intervalMeans(const Vector3Series& series, const std::vector<StaticInterval>& intervals);

}  // namespace vn::calib
