// Did a magnetometer calibration take?  The compensated field's strength is
// constant in every orientation when hard and soft iron are removed, and
// varies with orientation while they are not: compare its spread before the
// first CALIBRATION in the log with its spread after it.
#pragma once
#include <optional>
#include <string>

#include "vn/report/log_data.h"

namespace vn::report {

struct FieldStats {
  int samples = 0;
  double mean_gauss = 0, std_gauss = 0;  // of |B|
  double relativeSpread() const { return mean_gauss > 0 ? std_gauss / mean_gauss : 0.0; }
};

struct MagCheck {
  FieldStats before, after;       // before the first magnetometer CALIBRATION; after it (and the settle time)
  double reference_norm = 0;      // the field strength the calibration fitted to [Gauss]
  bool undistorted = false;       // after: spread below max_relative_spread and mean within max_mean_error of reference
  std::string summary;            // one line saying so, with the figures
};

struct MagCheckOptions {
  // Host time after the first sample that follows the CALIBRATION message before
  // samples count as "after": vn-calib publishes, then reads registers 23 and 26,
  // writes 23 and reads it back through the driver, which takes about a second
  // of wall time (at 5x speed-up that is 4 s of device time).  Default 2 s.
  double settle_s = 2.0;
  // The compensated |B| spread (1 sigma / mean) an undistorted magnetometer stays under:
  // vn-sim's noise is 1.5 mGauss on about 0.48 Gauss (0.3 %).  Default 1 %.
  double max_relative_spread = 0.01;
  // Largest relative difference between the mean |B| after and the reference.  Default 2 %.
  double max_mean_error = 0.02;
};

// None when the log has no magnetometer CALIBRATION or no compensated Mag samples after it.
std::optional<MagCheck> checkMagCalibration(const LogData& data, const MagCheckOptions& options = {});

}  // namespace vn::report
