#include "vn/calib/imu_calibration.h"

#include <algorithm>
#include <optional>
#include <string>

namespace vn::calib {

Result<ImuCalibration> calibrateAccelOnly(const Vector3Series& accel, const ImuCalibrationOptions& options) {
  if (options.threshold_multiples.empty()) {
    return Status::Error("IMU calibration: threshold_multiples is empty; give at least one multiple (e.g. 6)");
  }
  auto detector = StaticDetector::create(accel, options.detector);
  if (!detector) return detector.status();
  std::optional<ImuCalibration> best;
  std::size_t most_intervals = 0;
  std::string last_error;
  for (double k : options.threshold_multiples) {
    std::vector<StaticInterval> intervals = detector->intervals(k);
    most_intervals = std::max(most_intervals, intervals.size());
    if (intervals.size() < static_cast<std::size_t>(std::max(options.min_intervals, kMinAccelPositions))) continue;
    std::vector<Eigen::Vector3d> means = intervalMeans(accel, intervals);
    auto fit = calibrateAccelerometer(means, options.accel);
    if (!fit) {
      last_error = fit.message();
      continue;
    }
    if (!best || fit->result.residual_rms_after < best->accel.result.residual_rms_after) {
      ImuCalibration c;
      c.threshold_multiple = k;
      c.intervals = std::move(intervals);
      c.static_means = std::move(means);
      c.accel = std::move(*fit);
      best = std::move(c);
    }
  }
  if (!best) {
    if (!last_error.empty()) return Status::Error(last_error);
    return Status::Error("IMU calibration: at most " + std::to_string(most_intervals) +
                         " static intervals found at any threshold, " + std::to_string(options.min_intervals) +
                         " needed; needs more orientations (hold each one still for a few seconds), or the initial " +
                         "static period was not still");
  }
  for (std::size_t i = 0; i < best->intervals.size(); ++i) {
    const StaticInterval& iv = best->intervals[i];
    StaticPose p;
    p.start_time = accel.time[iv.start];
    p.end_time = accel.time[iv.end - 1];
    p.gravity = best->accel.result.C * (best->static_means[i] - best->accel.result.B);
    best->poses.push_back(p);
  }
  return std::move(*best);
}

Result<ImuCalibration> calibrateImu(const Vector3Series& accel, const Vector3Series& gyro,
                                    const ImuCalibrationOptions& options) {
  auto c = calibrateAccelOnly(accel, options);
  if (!c) return c.status();
  auto g = calibrateGyro(gyro, c->poses, options.gyro);
  if (!g) return g.status();
  c->gyro = std::move(*g);
  return c;
}

}  // namespace vn::calib
