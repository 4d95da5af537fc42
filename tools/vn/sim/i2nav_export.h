// A simulation written as i2Nav / KF-GINS text files (vn/estimator/i2nav_format.h):
// the IMU's increments at 800 / imu_divisor Hz, the receiver's positions only
// (the .pos format the offline mode reads: no velocity), and the true
// state at every IMU record in the .nav layout, so `vn-estimator --imu --gnss`
// and any other GNSS/INS filter can be run and scored on the same data.
#pragma once

#include <atomic>
#include <cstddef>
#include <fstream>
#include <string>
#include <vector>

#include "vn/estimator/i2nav_format.h"
#include "vn/nav/nav_types.h"
#include "vn/protocol/file_replacement.h"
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

// Runs `config` to its end, in memory (tests; an hour at 200 Hz is ~190 MB
// of text: vn-sim streams with exportI2navFiles instead).  Consecutive 800 Hz
// increments are combined exactly, by the IncrementAccumulator the simulated
// device uses for its own delta theta / velocity outputs.  Errors: the
// simulation could not be made, or a bad divisor.
nav::Result<I2navExport> exportI2nav(const SimConfig& config, const std::string& data_dir,
                                     const I2navExportOptions& options);

// The three files of an export, written a record at a time: FOLDER/imu.txt,
// FOLDER/gnss.pos and FOLDER/truth.nav are each FILE.partial until commit()
// has closed all three whole and renames them onto their names.  Destroyed
// uncommitted (an error, a stop) it removes the partial files: the folder is
// as it was, a previous export in it untouched.  Nothing is held in memory
// but the streams' buffers.
class I2navFileWriter {
 public:
  explicit I2navFileWriter(const std::string& folder);
  // Opens the three partial files.  Errors name the file.
  nav::Status open();
  void imu(const nav::ImuSample& sample);
  void gnss(const nav::GnssSample& sample);
  void truth(const estimator::I2navNavRecord& record);
  // Closes the three, checks every write went through (a full disk), then
  // renames them; errors name the file.
  nav::Status commit();
  std::size_t imuCount() const { return imu_count_; }
  std::size_t gnssCount() const { return gnss_count_; }
  std::size_t truthCount() const { return truth_count_; }

 private:
  protocol::FileReplacement imu_file_, gnss_file_, truth_file_;
  std::ofstream imu_, gnss_, truth_;
  std::size_t imu_count_ = 0, gnss_count_ = 0, truth_count_ = 0;
};

struct I2navFileCounts {
  std::size_t imu = 0, gnss = 0, truth = 0;
};

// exportI2nav's simulation written straight to folder's three files through
// an I2navFileWriter, byte for byte what writeI2navExport writes of
// exportI2nav's result.  `stop` (may be null) is read at every step: when it
// reads true the export ends with an error and no file is written.
nav::Result<I2navFileCounts> exportI2navFiles(const SimConfig& config, const std::string& data_dir,
                                              const I2navExportOptions& options, const std::string& folder,
                                              const std::atomic<bool>* stop = nullptr);

// Writes an in-memory export as the same three files (I2navFileWriter).
nav::Status writeI2navExport(const I2navExport& data, const std::string& folder);

}  // namespace vn::sim
