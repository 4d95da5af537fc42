#include "vn/calib/imu_log.h"

#include <lcm/lcm-cpp.hpp>

#include "vn/imu_t.hpp"

namespace vn::calib {
namespace {
Eigen::Vector3d vec(const float v[3]) { return {v[0], v[1], v[2]}; }
}  // namespace

RawImuRecord toRawImuRecord(const vn::imu_t& m) {
  RawImuRecord r;
  r.time = m.time.has_time_startup ? static_cast<double>(m.time.time_startup_ns) * 1e-9
                                   : static_cast<double>(m.utime) * 1e-6;
  r.has_accel = m.has_uncomp_accel;
  r.has_gyro = m.has_uncomp_gyro;
  r.has_mag = m.has_uncomp_mag;
  if (r.has_accel) r.accel = vec(m.uncomp_accel_mps2);
  if (r.has_gyro) r.gyro = vec(m.uncomp_gyro_radps);
  if (r.has_mag) r.mag = vec(m.uncomp_mag_gauss);
  return r;
}

Result<std::vector<RawImuRecord>> readImuLog(const std::string& path, const std::string& channel) {
  lcm::LogFile log(path, "r");
  if (!log.good()) return Status::Error("cannot open LCM log " + path);
  std::vector<RawImuRecord> records;
  std::size_t events = 0;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    ++events;
    if (event->channel != channel) continue;
    vn::imu_t message;
    if (message.decode(event->data, 0, event->datalen) < 0) {
      return Status::Error(path + ": event " + std::to_string(event->eventnum) + " on " + channel +
                           " is not a vn.imu_t (is the channel right? vn-driver publishes <prefix>_IMU)");
    }
    records.push_back(toRawImuRecord(message));
  }
  if (events == 0) return Status::Error(path + ": no events (not an LCM log, or empty)");
  if (records.empty()) return Status::Error(path + ": no messages on channel " + channel);
  return records;
}

}  // namespace vn::calib
