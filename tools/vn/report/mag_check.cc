#include "vn/report/mag_check.h"

#include <cmath>
#include <cstdio>

namespace vn::report {
namespace {

struct Accumulator {
  int n = 0;
  double sum = 0, sum2 = 0;
  void add(double v) {
    ++n;
    sum += v;
    sum2 += v * v;
  }
  FieldStats stats() const {
    FieldStats s;
    s.samples = n;
    if (n == 0) return s;
    s.mean_gauss = sum / n;
    s.std_gauss = std::sqrt(std::max(0.0, sum2 / n - s.mean_gauss * s.mean_gauss));
    return s;
  }
};

}  // namespace

std::optional<MagCheck> checkMagCalibration(const LogData& data, const MagCheckOptions& options) {
  // The first magnetometer calibration, by its position among the CALIBRATION messages.
  int first = -1;
  for (size_t i = 0; i < data.calibration.size(); ++i)
    if (data.calibration[i].kind == 0) {
      first = static_cast<int>(i);
      break;
    }
  if (first < 0) return std::nullopt;
  MagCheck check;
  check.reference_norm = data.calibration[static_cast<size_t>(first)].reference_norm;
  Accumulator before, after;
  int64_t t_cal = -1;
  for (const MagSample& s : data.mag) {
    if (s.calibrations_before <= first) {
      before.add(s.norm_gauss);
      continue;
    }
    if (t_cal < 0) t_cal = s.utime;
    if (static_cast<double>(s.utime - t_cal) * 1e-6 >= options.settle_s) after.add(s.norm_gauss);
  }
  check.before = before.stats();
  check.after = after.stats();
  if (check.after.samples == 0) return std::nullopt;
  const double mean_error =
      check.reference_norm > 0 ? std::abs(check.after.mean_gauss - check.reference_norm) / check.reference_norm : 0.0;
  check.undistorted = check.after.relativeSpread() < options.max_relative_spread &&
                      (check.reference_norm <= 0 || mean_error < options.max_mean_error);
  char line[320];
  std::snprintf(line, sizeof line,
                "magnetometer |B| (compensated): before calibration %.4f +/- %.4f G (%.2f %%, %d samples), after "
                "%.4f +/- %.4f G (%.2f %%, %d samples), reference %.4f G: %s",
                check.before.mean_gauss, check.before.std_gauss, 100 * check.before.relativeSpread(),
                check.before.samples, check.after.mean_gauss, check.after.std_gauss,
                100 * check.after.relativeSpread(), check.after.samples, check.reference_norm,
                check.undistorted ? "UNDISTORTED" : "STILL DISTORTED");
  check.summary = line;
  return check;
}

}  // namespace vn::report
