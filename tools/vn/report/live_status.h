// The one-line live status of vn-report --live (the demo's status line).
#pragma once
#include <optional>
#include <string>

#include "vn/report/log_data.h"

namespace vn::report {

// The INS mode name of status bits 0-1 (register 63): NOT_TRACKING, ALIGNING, TRACKING, LOSS_OF_GNSS.
const char* insModeName(int mode);

// E.g. "vn-estimator TRACKING: pos err 0.84 m (h 0.80 v 0.25), att err 0.31 deg".  `truth` is the
// truth at the solution's time, when known.  A NOT_TRACKING solution is said to be none.
std::string formatLiveStatus(const char* name, const std::optional<NavSample>& solution,
                             const std::optional<TruthSample>& truth);

// E.g. "heave +0.42 m (true +0.40, err 0.02)"; positive down.
std::string formatHeaveStatus(const HeaveSample& heave, const std::optional<TruthSample>& truth);

}  // namespace vn::report
