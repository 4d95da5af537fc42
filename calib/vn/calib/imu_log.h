// The uncompensated IMU samples vn-calib fits to, read from an LCM log of
// vn-driver's IMU channel (vn.imu_t).  Only samples that carry the wanted
// fields are kept; time is the device's TimeStartup in seconds.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>
#include "vn/calib/calibration_result.h"

namespace vn { class imu_t; }

namespace vn::calib {

struct RawImuRecord {
  double time = 0.0;  // s, device TimeStartup (host receive time when the packet had none)
  bool has_accel = false, has_gyro = false, has_mag = false;
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // m/s^2, uncompensated (uncomp_accel_mps2)
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // rad/s, uncompensated (uncomp_gyro_radps)
  Eigen::Vector3d mag = Eigen::Vector3d::Zero();    // Gauss, uncompensated (uncomp_mag_gauss)
};

// Every imu_t on `channel` (e.g. "VN200_IMU") in the log, in log order.
// Errors: the file cannot be opened or is not an LCM log, a message on the
// channel does not decode as vn.imu_t, or none is on the channel.
Result<std::vector<RawImuRecord>> readImuLog(const std::string& path, const std::string& channel);

// One decoded message as a record (the live path uses the same conversion).
RawImuRecord toRawImuRecord(const vn::imu_t& message);

}  // namespace vn::calib
