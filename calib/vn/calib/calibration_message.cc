#include "vn/calib/calibration_message.h"

namespace vn::calib {

vn::calibration_t toCalibrationMessage(const CompensationResult& r, std::int64_t first_ns, std::int64_t last_ns,
                                       const std::string& source, std::int64_t utime) {
  vn::calibration_t m{};
  m.utime = utime;
  m.first_time_startup_ns = first_ns;
  m.last_time_startup_ns = last_ns;
  m.source = source;
  m.kind = r.kind == SensorKind::kMag     ? vn::calibration_t::KIND_MAG
           : r.kind == SensorKind::kAccel ? vn::calibration_t::KIND_ACCEL
                                          : vn::calibration_t::KIND_GYRO;
  m.register_id = compensationRegister(r.kind);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m.c[i][j] = r.C(i, j);
    m.b[i] = r.B(i);
  }
  m.reference_norm = r.reference_norm;
  m.n_samples = r.n_samples;
  m.residual_rms_before = r.residual_rms_before;
  m.residual_rms_after = r.residual_rms_after;
  m.residual_max_before = r.residual_max_before;
  m.residual_max_after = r.residual_max_after;
  m.coverage = r.coverage;
  m.condition_number = r.condition_number;
  m.verdict = r.verdict == Verdict::kAccept     ? vn::calibration_t::VERDICT_ACCEPT
              : r.verdict == Verdict::kMarginal ? vn::calibration_t::VERDICT_MARGINAL
                                                : vn::calibration_t::VERDICT_REJECT;
  m.reason = r.reason;
  return m;
}

}  // namespace vn::calib
