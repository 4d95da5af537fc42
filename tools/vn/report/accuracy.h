// The accuracy table: RMS errors of a navigation solution against the truth.
#pragma once
#include <string>
#include <vector>

#include "vn/report/nav_error.h"

namespace vn::report {

struct Accuracy {
  std::string name;           // e.g. "vn-estimator (INS_STATE)"
  int samples = 0;            // solutions compared (those in TRACKING or LOSS_OF_GNSS mode, see below)
  bool tracking_only = true;  // false when no solution was tracking, so the ALIGNING ones were compared
  double horizontal_rms_m = 0, horizontal_max_m = 0, vertical_rms_m = 0;
  double velocity_rms_mps = 0;             // of the 3-D velocity error
  double horizontal_velocity_rms_mps = 0;  // of its north/east part (the velocity target)
  double yaw_rms_deg = 0, pitch_rms_deg = 0, roll_rms_deg = 0;
  double attitude_max_deg = 0;  // largest rotation angle between estimated and true attitude
  // Fraction of the position errors (each NED axis) within 3 sigma; negative when the solution has no sigma.
  double position_within_3sigma = -1;
};

// RMS over the solutions that were tracking (INS mode 2 or 3); over the aligning ones (mode 1) when
// none was.  NOT_TRACKING solutions (mode 0) are never compared: the filter has no solution then.
Accuracy accuracy(std::string name, const std::vector<NavError>& errors);

// A fixed-width text table, one row per solution, with a header.
std::string formatAccuracyTable(const std::vector<Accuracy>& rows);

}  // namespace vn::report
