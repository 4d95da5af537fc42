// A simulation written as i2Nav / KF-GINS text files (vn/estimator/i2nav_format.h):
// the IMU's increments at 800 / imu_divisor Hz, the receiver's positions only
// (the .pos format the offline mode reads: no velocity), and the true
// state at every IMU record in the .nav layout, so `vn-estimator --imu --gnss`
// and any other GNSS/INS filter can be run and scored on the same data.
#pragma once

#include <string>
#include <vector>

#include "vn/estimator/i2nav_format.h"
#include "vn/nav/nav_types.h"
#include "vn/sim/sim_config.h"

namespace vn::sim {

struct I2navExportOptions {
  // 800 Hz increments combined in groups of this many: 4 gives the 200 Hz of
  // KF-GINS' sample data.  Must be 1 or more.
  int imu_divisor = 4;
  // The time column: GPS seconds of week `gps_week`, `tow_at_start` at the
  // scenario's t = 0.  scenarioGpsStart() gives the scenario's own GPS time.
  int gps_week = 0;
  double tow_at_start = 0.0;
};

struct I2navExport {
  std::vector<nav::ImuSample> imu;                  // dt, dtheta, dv in body forward-right-down
  std::vector<nav::GnssSample> gnss;                // positions with their sigmas, fixes only
  std::vector<estimator::I2navNavRecord> truth;     // at every IMU record's time
};

// The GPS week and time of week of the scenario's start (its decimal year,
// GPS = UTC + the leap seconds), as the simulated device reports it.
void scenarioGpsStart(const SimConfig& config, int& gps_week, double& tow_at_start);

// Runs `config` to its end.  Consecutive 800 Hz increments are combined
// exactly, by the IncrementAccumulator the simulated device uses for its own
// delta theta / velocity outputs.  Errors: the simulation could not be made, or a bad divisor.
nav::Result<I2navExport> exportI2nav(const SimConfig& config, const std::string& data_dir,
                                     const I2navExportOptions& options);

// Writes folder/imu.txt, folder/gnss.pos and folder/truth.nav, each whole or
// not at all (written beside and renamed).  Errors name the file.
nav::Status writeI2navExport(const I2navExport& data, const std::string& folder);

}  // namespace vn::sim
