// What vn-report reads from an LCM log: the navigation solutions (the host
// estimator's INS_STATE and the device's own VN200_INS), the simulator's truth,
// heave, driver health and calibration results, as plain samples on device
// time.  Messages are recognised by their LCM type fingerprint, not by channel
// name, so any --prefix works.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "vn/protocol/status.h"

namespace vn::report {

using protocol::Result;
using protocol::Status;

// One navigation solution (INS_STATE or VN200_INS).
struct NavSample {
  int64_t time_startup_ns = 0;  // device TimeStartup the solution is for
  int mode = 0;                 // INS status bits 0-1 (0 not tracking, 1 aligning, 2 tracking, 3 GNSS lost)
  double lat_deg = 0, lon_deg = 0, alt_m = 0;
  double ypr_deg[3] = {0, 0, 0};
  double quat_xyzw[4] = {0, 0, 0, 1};
  double vel_ned_mps[3] = {0, 0, 0};
  bool has_sigma = false;
  double att_sigma_deg[3] = {0, 0, 0};      // yaw, pitch, roll
  double pos_sigma_ned_m[3] = {0, 0, 0};    // north, east, down (VN200_INS: PosU on all three)
  double vel_sigma_ned_mps[3] = {0, 0, 0};  // (VN200_INS: VelU on all three)
};

struct TruthSample {
  int64_t time_startup_ns = 0;
  double lat_deg = 0, lon_deg = 0, alt_m = 0;
  double ypr_deg[3] = {0, 0, 0};
  double quat_xyzw[4] = {0, 0, 0, 1};
  double vel_ned_mps[3] = {0, 0, 0};
  double heave_m = 0;
};

struct HeaveSample {
  int64_t time_startup_ns = 0;
  bool valid = false;
  double heave_m = 0, heave_rate_mps = 0;
  bool has_delayed = false;
  double delayed_heave_m = 0;
  int64_t delayed_time_startup_ns = 0;
};

struct StatusSample {
  int64_t utime = 0;  // host time (the driver's health has no device time while disconnected)
  int link_state = 0;
  int64_t bytes_received = 0, crc_failures = 0, checksum_failures = 0, resyncs = 0, reconnects = 0;
  int64_t device_errors = 0;
  // Intact packets the driver did not publish, by reason (docs/channels.md,
  // the VN200_STATUS counter table; vnctl monitor's "not published" line).
  int64_t packets_unexpected = 0, packets_implausible = 0, packets_unframed = 0, packets_undecodable = 0;
  double imu_rate_hz = 0;  // the *_IMU entry of rates_hz, 0 if absent
  std::string last_error;
};

// The compensated magnetometer field strength (VN200_IMU Mag), for the
// before/after check of a magnetometer calibration.
struct MagSample {
  int64_t time_startup_ns = 0;
  int64_t utime = 0;  // host receive time [us]: how long the register write took is host time
  double norm_gauss = 0;
  int calibrations_before = 0;  // CALIBRATION messages earlier in the log
};

struct CalibrationSample {
  int kind = 0;  // 0 mag, 1 accel, 2 gyro (vn.calibration_t KIND_*)
  int register_id = 0;
  double c[3][3] = {};
  double b[3] = {};
  int n_samples = 0;
  double reference_norm = 0;  // the field magnitude fitted to [Gauss | m/s^2 | rad/s]
  double residual_rms_before = 0, residual_rms_after = 0, coverage = 0;
  int verdict = 0;
  std::string reason;
};

struct LogData {
  std::vector<NavSample> estimator;  // INS_STATE
  std::vector<NavSample> device;     // VN200_INS with attitude and position
  std::vector<TruthSample> truth;    // SIM_TRUTH
  std::vector<HeaveSample> heave;    // HEAVE
  std::vector<StatusSample> status;  // VN200_STATUS
  std::vector<CalibrationSample> calibration;
  std::vector<MagSample> mag;        // VN200_IMU packets with the compensated Mag field
  int64_t events = 0;                // every event in the log
  int64_t undecoded = 0;             // events of other types (IMU, GNSS, ...) or that did not decode
};

// Adds one LCM message (the encoded bytes of any vn type) to `data`; other
// types are counted in `undecoded`.
void addMessage(LogData& data, const void* bytes, int size);

// Reads every event of an LCM log file.
Result<LogData> readLog(const std::string& path);

}  // namespace vn::report
