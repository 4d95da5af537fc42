// `replay`: external data in the i2Nav / KF-GINS text formats, played back as
// the sensor output itself (no error model is applied: the data already are
// measurements).  There is no truth: TruthState::valid is false.
//
// IMU file: one record per line, whitespace or comma separated,
//   t [s]  dtheta_x dtheta_y dtheta_z [rad]  dv_x dv_y dv_z [m/s]
// increments over the interval ending at t, body forward-right-down (the
// VN-200's own axes).  GNSS .pos file:
//   t [s]  lat [deg]  lon [deg]  h [m]  sigma_N sigma_E sigma_D [m]
// (13-column files with velocity NED and its sigmas appended are accepted).
// Times are strictly increasing; '#' starts a comment line.
#pragma once

#include <Eigen/Core>
#include <istream>
#include <string>
#include <vector>

#include "vn/protocol/status.h"
#include "vn/sim/gnss_model.h"
#include "vn/sim/imu_error_model.h"
#include "vn/sim/truth_state.h"

namespace vn::sim {

using vn::protocol::Result;

struct ReplayImuRecord {
  double time = 0.0;                                      // s
  double dt = 0.0;                                        // s, from the previous record
  Eigen::Vector3d delta_theta = Eigen::Vector3d::Zero();  // rad
  Eigen::Vector3d delta_v = Eigen::Vector3d::Zero();      // m/s
};

struct ReplayGnssRecord {
  double time = 0.0;                                        // s
  double latitude = 0.0, longitude = 0.0, height = 0.0;     // rad, rad, m
  Eigen::Vector3d sigma_ned = Eigen::Vector3d::Zero();      // m
  bool has_velocity = false;
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();   // m/s
  Eigen::Vector3d velocity_sigma_ned = Eigen::Vector3d::Zero();
};

// `name` appears in errors ("imu.txt line 12: ...").  The first record's dt
// is the second record's (an interval before the first time is unknown).
Result<std::vector<ReplayImuRecord>> readReplayImu(std::istream& in, const std::string& name);
Result<std::vector<ReplayGnssRecord>> readReplayGnss(std::istream& in, const std::string& name);
Result<std::vector<ReplayImuRecord>> readReplayImuFile(const std::string& path);
Result<std::vector<ReplayGnssRecord>> readReplayGnssFile(const std::string& path);

// The record as the sensor's output: increments as given, rates and
// accelerations as their averages over dt.
ImuMeasurement replayMeasurement(const ReplayImuRecord& record);
// The record as a receiver fix (3D; the .pos format has no satellite count,
// so `num_sats` is reported as given).
GnssFix replayFix(const ReplayGnssRecord& record, int num_sats = 8);
// A TruthState marked invalid at the record's time (everything else default).
TruthState replayTruth(double time);

}  // namespace vn::sim
