// A navigation solution's error against the simulator's truth, on device time.
#pragma once
#include <optional>
#include <vector>

#include "vn/report/log_data.h"

namespace vn::report {

struct NavError {
  int64_t time_startup_ns = 0;
  int mode = 0;
  double pos_ned_m[3] = {0, 0, 0};     // estimated minus true position, NED [m]
  double vel_ned_mps[3] = {0, 0, 0};   // estimated minus true velocity [m/s]
  double ypr_deg[3] = {0, 0, 0};       // estimated minus true yaw, pitch, roll, wrapped to +/-180 [deg]
  double att_angle_deg = 0;            // angle of the rotation from true to estimated attitude [deg]
  bool has_sigma = false;
  double att_sigma_deg[3] = {0, 0, 0};
  double pos_sigma_ned_m[3] = {0, 0, 0};
  double vel_sigma_ned_mps[3] = {0, 0, 0};
};

// The truth at `time_startup_ns`: linear in position and velocity, spherical
// linear in attitude, between the two samples around it.  None outside the
// truth's span or across a gap longer than `max_gap_ns` (a lost SIM_TRUTH stretch).
// `truth` must be sorted by time_startup_ns.
std::optional<TruthSample> interpolateTruth(const std::vector<TruthSample>& truth, int64_t time_startup_ns,
                                            int64_t max_gap_ns = 100'000'000);

// Error of one solution against the truth at the same instant.  The position
// error is the ECEF difference expressed in the NED frame at the true position.
NavError navError(const NavSample& estimate, const TruthSample& truth);

// The error of every solution the truth covers (others are left out).
std::vector<NavError> navErrors(const std::vector<NavSample>& solutions, const std::vector<TruthSample>& truth);

// Sorts samples by device time (LCM may deliver them out of order across channels).
void sortByTime(LogData& data);

}  // namespace vn::report
