// What the virtual VN-200 knows at one IMU tick: every quantity it can put in
// an output, and what the output side needs besides (per-tick increments for
// the coning/sculling integrals, the counters and status words that
// register 30 appends to ASCII messages).  The IMU pipeline and onboard
// navigation fill it (imu_pipeline.h, onboard_nav.h); the output side
// (output_generator.h) and register reads only read it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "vn/protocol/binary_output.h"

namespace vn::sim {

struct DeviceSnapshot {
  std::int64_t tick = 0;  // IMU ticks since start-up (800 Hz)

  // Every binary output quantity as the device would send it now; `present`
  // is unused here (everything is always filled).  Units and frames are
  // binary_output.h's.
  protocol::binary::BinaryOutput out;

  // The inertial increments of this tick alone (1/800 s), body frame after
  // the user compensation and reference frame rotation, before any output
  // filtering: what the delta theta / delta velocity integrals accumulate.
  Eigen::Vector3d tick_delta_theta = Eigen::Vector3d::Zero();  // rad
  Eigen::Vector3d tick_delta_v = Eigen::Vector3d::Zero();      // m/s
  double tick_dt = 1.0 / 800.0;                                // s
  // The onboard filter's bias estimates, subtracted when register 82 asks
  // for bias compensation.
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();   // rad/s
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  // m/s^2
  // Attitude and position for the NED / ECEF integration frames of register 82.
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  // body -> NED
  double latitude = 0.0, longitude = 0.0;                    // rad
  // The device's geoid model at its position (EGM96): height above the
  // ellipsoid minus height above mean sea level, for NMEA's GGA.
  double geoid_undulation = 0.0;  // m

  // Register 30's appended fields: SerialStatus (VPE or INS status word)
  // and SerialCount (SyncIn count/time, SyncOut count, GPS PPS time).
  std::uint16_t vpe_status = 0;
  std::uint16_t ins_status = 0;
  std::uint32_t sync_in_count = 0;
  std::uint32_t sync_in_time_us = 0;
  std::uint32_t sync_out_count = 0;
  std::uint32_t gps_pps_time_us = 0;

  // A new GNSS solution arrived at this tick (GNSS-sourced NMEA sentences
  // and GNSS registers change only then).
  bool gnss_updated = false;
};

}  // namespace vn::sim
