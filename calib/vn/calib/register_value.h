// The one place that turns a fit into the value of its compensation
// register (23, 25 or 84), for `vn-calib --apply` and `vnctl apply-cal` alike.
//
// A fit X = C_fit (U - B_fit) is made to the device's "uncompensated"
// outputs U, which are not the raw sensor M (manual 4.6.2-4.6.4, errata):
//   UncompMag   U = R C0 (M - B0)   (register 23 = C0, B0 and register 26 = R)
//   UncompAccel U = R M             (register 26 only; register 25 is not in it)
//   UncompGyro  U = R M             (register 26 only; register 84 is not in it)
// and the device computes its compensated output as R C (M - B) with the
// register's C, B.  Equal outputs need
//   C = R^T C_fit R C0,   B = B0 + C0^-1 R^T B_fit   (C0 = I, B0 = 0 for accel/gyro).
#pragma once
#include <Eigen/Core>
#include <optional>
#include <utility>

#include "vn/calib/calibration_result.h"

namespace vn::calib {

struct CompensationValue {
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  Eigen::Vector3d B = Eigen::Vector3d::Zero();
};

// The register value for `fit`, composed with the registers in effect while
// its samples were recorded: fit.recorded_with when the result carries them,
// else `assumed` (e.g. the device's registers as read now, when the caller
// was told the recording was made with them).  Errors: neither is known
// (the message says how to record or declare them), or a singular C0.
Result<CompensationValue> registerValueFor(const CompensationResult& fit,
                                           const std::optional<RecordingRegisters>& assumed = std::nullopt);

// Only the registers that enter `kind`'s composition: 23 and 26 for the
// magnetometer, 26 for accel/gyro ("23 and 26" / "26"), for messages.
const char* recordingRegistersText(SensorKind kind);

}  // namespace vn::calib
