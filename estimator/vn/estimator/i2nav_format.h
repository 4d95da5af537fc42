// The i2Nav / KF-GINS text formats (github.com/i2Nav-WHU/KF-GINS), so data and
// results can be exchanged with other GNSS/INS filters.  One record per line,
// fields separated by blanks or commas; blank lines and lines starting with
// '#' are skipped.  Times are seconds (GPS seconds of week in that project).
//
//  IMU file   t  dtheta_x dtheta_y dtheta_z [rad]  dv_x dv_y dv_z [m/s]
//             increments over the interval ending at t, body forward-right-down;
//             KF-GINS' optional 8th column (odometer) is accepted and ignored.
//  GNSS .pos  t  lat [deg]  lon [deg]  h [m]  sigma_N sigma_E sigma_D [m]
//             or 13 columns: t lat lon h vN vE vD [m/s] sigma_N sigma_E sigma_D
//             sigma_vN sigma_vE sigma_vD (position sigmas then velocity sigmas).
//  .nav       week  t  lat [deg]  lon [deg]  h [m]  vN vE vD [m/s]
//             roll pitch yaw [deg]  (KF-GINS writes week 0)
//
// Readers fail on the first bad line with "<name>:<line>: " and what was
// expected there.
#pragma once

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "vn/nav/nav_types.h"
#include "vn/nav/status.h"

namespace vn::estimator {

using vn::nav::Result;
using vn::nav::Status;

struct I2navNavRecord {
  int week = 0;
  double time = 0.0;                                        // s
  double latitude_deg = 0.0, longitude_deg = 0.0, height = 0.0;
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();   // m/s
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;    // yaw in [-180, 180)
};

// Times strictly increasing.  dt is the time since the previous record when
// that is under 0.1 s (as KF-GINS), else the previous record's dt; the first
// record's is the second's.  At least two records.
Result<std::vector<nav::ImuSample>> readI2navImu(std::istream& in, const std::string& name);
// Fixes are 3D with `num_sats` satellites (the format has no count).  Times
// strictly increasing; sigmas > 0.
Result<std::vector<nav::GnssSample>> readI2navGnss(std::istream& in, const std::string& name, int num_sats = 0);
Result<std::vector<I2navNavRecord>> readI2navNav(std::istream& in, const std::string& name);

Result<std::vector<nav::ImuSample>> readI2navImuFile(const std::string& path);
Result<std::vector<nav::GnssSample>> readI2navGnssFile(const std::string& path, int num_sats = 0);
Result<std::vector<I2navNavRecord>> readI2navNavFile(const std::string& path);

// One line each (with '\n').  IMU and GNSS values are written with 17
// significant digits (exact round trip); .nav with 1e-10 deg, 0.1 mm,
// 0.1 mm/s, 1e-6 deg resolution.  GNSS writes the 7-column form, or the
// 13-column one when the sample has a velocity.
void writeI2navImu(std::ostream& out, const nav::ImuSample& imu);
void writeI2navGnss(std::ostream& out, const nav::GnssSample& gnss);
void writeI2navNav(std::ostream& out, const I2navNavRecord& record);

I2navNavRecord navRecordFromSolution(const nav::NavSolution& solution, int week);

}  // namespace vn::estimator
