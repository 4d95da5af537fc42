// The whole multi-position calibration of Tedaldi, Pretto and Menegatti
// (ICRA 2014) for one recording: static intervals from the accelerometer,
// accelerometer C/B from their means, then gyro C/B from the movements
// between them, with the calibrated gravity directions as reference.
//
// Like the paper (and imu_tk), the static-detector threshold is not guessed:
// every multiple in `threshold_multiples` is tried and the one whose
// accelerometer fit leaves the smallest norm-error RMS wins, among those
// finding at least `min_intervals` positions.
#pragma once
#include <vector>
#include "vn/calib/accel_calibration.h"
#include "vn/calib/gyro_calibration.h"
#include "vn/calib/static_detector.h"
#include "vn/calib/text_samples.h"

namespace vn::calib {

struct ImuCalibrationOptions {
  StaticDetectorOptions detector;  // its threshold_multiple is replaced by the scan's
  // Multiples of the initial variance magnitude tried as static threshold.
  std::vector<double> threshold_multiples = {2, 3, 4, 5, 6, 7, 8, 9, 10};
  // A threshold finding fewer positions is not considered (imu_tk uses 12).
  int min_intervals = 12;
  AccelCalibrationOptions accel;
  GyroCalibrationOptions gyro;
};

struct ImuCalibration {
  double threshold_multiple = 0.0;        // the chosen one
  std::vector<StaticInterval> intervals;  // accelerometer sample indices
  std::vector<Eigen::Vector3d> static_means;  // raw accelerometer mean per interval
  std::vector<StaticPose> poses;          // times and calibrated gravity per interval
  AccelCalibration accel;
  GyroCalibration gyro;
};

// Errors: from the detector, no threshold with at least min_intervals
// positions ("needs more orientations"), and from the accel and gyro fits.
Result<ImuCalibration> calibrateImu(const Vector3Series& accel, const Vector3Series& gyro,
                                    const ImuCalibrationOptions& options = {});

// The accelerometer part alone (no gyro record): same scan.
Result<ImuCalibration> calibrateAccelOnly(const Vector3Series& accel, const ImuCalibrationOptions& options = {});

}  // namespace vn::calib
