#include "vn/calib/static_detector.h"

#include <algorithm>
#include <cmath>

namespace vn::calib {
namespace {

// Median sample period: robust to the odd dropped sample.
double medianPeriod(const std::vector<double>& t) {
  std::vector<double> dt;
  const std::size_t step = std::max<std::size_t>(1, t.size() / 2000);  // a sample of the periods is enough
  for (std::size_t i = step; i < t.size(); i += step) dt.push_back((t[i] - t[i - step]) / static_cast<double>(step));
  if (dt.empty()) return 0.0;
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

double magnitude(const Eigen::Vector3d& sum, const Eigen::Vector3d& sum_sq, double n) {
  const Eigen::Vector3d mean = sum / n;
  // Population variance; clamp the tiny negative values rounding can leave.
  const Eigen::Vector3d var = (sum_sq / n - mean.cwiseProduct(mean)).cwiseMax(0.0);
  return var.norm();
}

}  // namespace

Result<StaticDetector> StaticDetector::create(const Vector3Series& accel, const StaticDetectorOptions& options) {
  if (!(options.initial_static_duration > 0.0) || !(options.window_duration > 0.0) ||
      !(options.min_interval_duration >= 0.0) || !(options.threshold_multiple > 0.0)) {
    return Status::Error("static detector: initial_static_duration, window_duration and threshold_multiple must be > 0 "
                         "and min_interval_duration >= 0");
  }
  const std::size_t n = accel.size();
  if (n < 3) return Status::Error("static detector: " + std::to_string(n) + " samples; a multi-position recording has thousands");
  const double period = medianPeriod(accel.time);
  if (!(period > 0.0)) return Status::Error("static detector: the time stamps do not advance; expected increasing times in s");
  const double duration = accel.time.back() - accel.time.front();
  if (duration <= options.initial_static_duration) {
    return Status::Error("static detector: the recording lasts " + std::to_string(duration) +
                         " s, not longer than its initial static period of " +
                         std::to_string(options.initial_static_duration) +
                         " s; record the initial rest and then the positions (or shorten the initial rest: vn-calib imu --initial-static S)");
  }
  const auto half = static_cast<std::size_t>(std::lround(options.window_duration / period / 2.0));
  if (half < 1) {
    return Status::Error("static detector: a " + std::to_string(options.window_duration) + " s window holds fewer than 3 samples at " +
                         std::to_string(1.0 / period) + " Hz; use a longer window_duration");
  }

  StaticDetector d;
  d.options_ = options;
  d.time_ = accel.time;
  // Centre the values on the first sample so the running sums of squares keep
  // their precision with raw counts around 32768.
  const Eigen::Vector3d origin = accel.value.front();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  std::size_t n_init = 0;
  const double init_end = accel.time.front() + options.initial_static_duration;
  while (n_init < n && accel.time[n_init] <= init_end) {
    const Eigen::Vector3d v = accel.value[n_init] - origin;
    sum += v;
    sum_sq += v.cwiseProduct(v);
    ++n_init;
  }
  d.initial_variance_ = magnitude(sum, sum_sq, static_cast<double>(n_init));
  if (!(d.initial_variance_ > 0.0)) {
    return Status::Error("static detector: the initial static period has zero variance (a constant or quantised-flat "
                         "signal); the threshold needs the sensor's noise");
  }

  // Sliding window [i - half, i + half], clipped at the ends of the recording.
  d.variance_.resize(n);
  sum.setZero();
  sum_sq.setZero();
  std::size_t lo = 0, hi = 0;  // window is [lo, hi)
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t want_hi = std::min(n, i + half + 1);
    const std::size_t want_lo = i > half ? i - half : 0;
    for (; hi < want_hi; ++hi) {
      const Eigen::Vector3d v = accel.value[hi] - origin;
      sum += v;
      sum_sq += v.cwiseProduct(v);
    }
    for (; lo < want_lo; ++lo) {
      const Eigen::Vector3d v = accel.value[lo] - origin;
      sum -= v;
      sum_sq -= v.cwiseProduct(v);
    }
    d.variance_[i] = magnitude(sum, sum_sq, static_cast<double>(hi - lo));
  }
  return d;
}

std::vector<StaticInterval> StaticDetector::intervals(double threshold_multiple) const {
  std::vector<StaticInterval> out;
  const double threshold = threshold_multiple * initial_variance_;
  const std::size_t n = variance_.size();
  std::size_t i = 0;
  while (i < n) {
    if (!(variance_[i] < threshold)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < n && variance_[j] < threshold) ++j;
    if (time_[j - 1] - time_[i] >= options_.min_interval_duration) out.push_back({i, j});
    i = j;
  }
  return out;
}

std::vector<Eigen::Vector3d> intervalMeans(const Vector3Series& series, const std::vector<StaticInterval>& intervals) {
  std::vector<Eigen::Vector3d> means;
  means.reserve(intervals.size());
  for (const StaticInterval& iv : intervals) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t k = iv.start; k < iv.end; ++k) sum += series.value[k];
    means.push_back(sum / static_cast<double>(iv.size()));
  }
  return means;
}

}  // namespace vn::calib
