#include "vn/calib/register_value.h"

#include <string>

#include "vn/calib/mag_calibration.h"

namespace vn::calib {

const char* recordingRegistersText(SensorKind kind) {
  return kind == SensorKind::kMag ? "registers 23 and 26" : "register 26";
}

Result<CompensationValue> registerValueFor(const CompensationResult& fit,
                                           const std::optional<RecordingRegisters>& assumed) {
  const std::optional<RecordingRegisters>& rec = fit.recorded_with ? fit.recorded_with : assumed;
  if (!rec) {
    return Status::Error(std::string(sensorKey(fit.kind)) + " result: it does not say which " +
                         recordingRegistersText(fit.kind) +
                         " held while its samples were recorded (no recorded_with), so register " +
                         std::to_string(compensationRegister(fit.kind)) +
                         " cannot be composed from it; " +
                         (fit.kind == SensorKind::kMag ? std::string("record it with vn-calib mag --live (which reads "
                                                                     "them) or ")
                                                       : std::string()) +
                         "solve it again with vn-calib --recorded-with-factory if the recording was made with the "
                         "factory registers, or apply it with --recorded-with-current (vnctl apply-cal, vn-calib "
                         "--apply) if the device still holds what it held while recording");
  }
  if (!fit.C.allFinite() || !fit.B.allFinite()) {
    return Status::Error(std::string(sensorKey(fit.kind)) + " result: C or B is not finite");
  }
  const bool mag = fit.kind == SensorKind::kMag;
  const Eigen::Matrix3d C0 = mag ? rec->C : Eigen::Matrix3d::Identity();
  const Eigen::Vector3d B0 = mag ? rec->B : Eigen::Vector3d::Zero();
  auto composed = composeWithRecordingCompensation(fit.C, fit.B, C0, B0, rec->rotation);
  if (!composed) return composed.status();
  return CompensationValue{composed->first, composed->second};
}

}  // namespace vn::calib
