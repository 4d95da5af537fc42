// A solved compensation X = C * (raw - B) and how good it is: what vn-calib
// writes, `vnctl apply-cal` and `vn-calib --apply` read, and the CALIBRATION
// message carries.  One file holds up to one result per sensor under the
// top-level keys `mag`, `accel` and `gyro`:
//
//   mag:
//     register: 23
//     C: [[c00, c01, c02], [c10, c11, c12], [c20, c21, c22]]
//     B: [b0, b1, b2]
//     reference_norm: 0.4921
//     ...quality figures...
//     verdict: accept | marginal | reject
//     reason: "..."
//     recorded_with: {C: [[...]], B: [...], rotation: [[...]]}   # optional
//
// C and B are in the register's field order (C row-major, then B) and in the
// units of the input (Gauss, m/s^2, rad/s for device data).
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>
#include "vn/nav/status.h"

namespace vn::calib {

using vn::nav::Result;
using vn::nav::Status;

enum class SensorKind { kMag, kAccel, kGyro };

// The device's compensation in effect while the samples of a fit were
// recorded.  The "uncompensated" outputs are not all raw (manual 4.6.2-4.6.4,
// docs/manual-errata.md): UncompMag already carries register 23 and the
// reference frame rotation of register 26; UncompAccel and UncompGyro carry
// register 26 but not registers 25/84.  So a fit to them is relative to these
// values, and the register value is composed from both (register_value.h).
struct RecordingRegisters {
  // The sensor's compensation register (23, 25 or 84) as it was.  Only the
  // magnetometer's enters the composition.
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  Eigen::Vector3d B = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // register 26, row-major as the register
};
enum class Verdict { kAccept, kMarginal, kReject };

// "mag", "accel", "gyro"; and the register each goes to: 23, 25, 84.
const char* sensorKey(SensorKind kind);
int compensationRegister(SensorKind kind);
const char* verdictName(Verdict verdict);  // "accept", "marginal", "reject"

struct CompensationResult {
  SensorKind kind = SensorKind::kMag;
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  Eigen::Vector3d B = Eigen::Vector3d::Zero();
  double reference_norm = 0.0;       // the magnitude fitted to (|B_earth|, g, or a rate)
  int n_samples = 0;                 // samples or static intervals used
  double residual_rms_before = 0.0;  // norm residual RMS with the compensation in effect while recording
  double residual_rms_after = 0.0;   // with this C, B
  double residual_max_before = 0.0;
  double residual_max_after = 0.0;
  double coverage = 0.0;             // fraction of the unit sphere covered, 0-1 (mag; 0 where not used)
  double condition_number = 0.0;     // of the fit's normal matrix
  Verdict verdict = Verdict::kReject;
  std::string reason;                // why, and what would fix it
  // The registers in effect while recording, when known (a live recording
  // reads them from the device; --recorded-with-factory declares them).
  // Without it a result cannot be turned into a register value safely.
  std::optional<RecordingRegisters> recorded_with;
  // Consecutive samples averaged into each fitted block (1: none); the
  // residual figures above are over those block means (mag).
  int samples_per_block = 1;
  // RMS norm residual after, over the individual samples (equal to
  // residual_rms_after when samples_per_block is 1).
  double residual_rms_after_raw = 0.0;
};

struct CalibrationFile {
  std::optional<CompensationResult> mag, accel, gyro;
  std::optional<CompensationResult>& operator[](SensorKind kind);
  const std::optional<CompensationResult>& operator[](SensorKind kind) const;
};

// Writes atomically (a temporary file renamed over `path`), so a reader never
// sees half a file.
Status writeCalibrationFile(const std::string& path, const CalibrationFile& file);
// Errors name the file, the key and what was expected (e.g. "C must be 3 rows of 3 numbers").
Result<CalibrationFile> readCalibrationFile(const std::string& path);
// What a result about to be written to `path` may replace: nothing (no file,
// an empty file, or not a regular file such as /dev/null: an empty
// CalibrationFile), or a calibration file (its results, to keep beside the
// new one).  Any other file - a user's unrelated config, a calibration file
// that no longer parses - is an error that names the file, says what it
// holds and how to proceed: a result must not destroy it.  The vn-calib
// commands ask before recording or reading anything, and again just before
// writing (the file may have changed meanwhile).
Result<CalibrationFile> replaceableCalibrationFile(const std::string& path);
Result<CalibrationFile> parseCalibrationYaml(const std::string& text, const std::string& origin = "<text>");

}  // namespace vn::calib
