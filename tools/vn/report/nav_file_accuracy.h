// The accuracy table for i2Nav/KF-GINS .nav files: a result (vn-estimator
// --imu --gnss --out, KF-GINS, any filter writing the layout) against a truth
// .nav (vn-sim --export-i2nav), so filters run on the same exported data are
// scored the same way as the LCM logs are (accuracy.h).
#pragma once
#include <string>
#include <vector>

#include "vn/estimator/i2nav_format.h"
#include "vn/protocol/status.h"
#include "vn/report/accuracy.h"

namespace vn::report {

struct NavFileScoreOptions {
  // Seconds after the truth's first epoch before which nothing is scored
  // (the targets are scored after the first 60 s: alignment).
  double skip_s = 0.0;
};

// The records are matched on their time of week alone (KF-GINS writes week
// 0); the truth is interpolated to each result epoch it spans.  Every result
// record counts as tracking, and the files carry no sigma.  Errors: no result
// epoch inside the truth's span after skip_s.
protocol::Result<Accuracy> navFileAccuracy(const std::string& name, const std::vector<estimator::I2navNavRecord>& result,
                                           const std::vector<estimator::I2navNavRecord>& truth,
                                           const NavFileScoreOptions& options = {});

}  // namespace vn::report
