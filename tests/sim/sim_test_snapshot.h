// A DeviceSnapshot with a distinct, exactly printable value in every
// quantity the outputs carry, shared by the output-side tests.
#pragma once

#include <memory>

#include "vn/sim/device_snapshot.h"

namespace vn::sim::testing {

inline std::unique_ptr<DeviceSnapshot> makeSnapshot() {
  auto s = std::make_unique<DeviceSnapshot>();
  auto& o = s->out;
  o.time.startup_ns = 123456789000ull;
  o.time.gps_ns = 1'325'000'000'000'000'000ull;
  o.time.gps_tow_ns = 333733000159000ull;  // 333733.000159 s
  o.time.gps_week = 1694;
  o.time.utc = {16, 1, 26, 19, 31, 44, 0};
  o.time.status.raw = 7;
  o.imu.uncomp_mag = {-2.0841f, 0.3810f, 1.2500f};
  o.imu.uncomp_accel = {0.381f, -0.005f, -9.812f};
  o.imu.uncomp_gyro = {-0.005683f, 0.001250f, 0.002500f};
  o.imu.temperature = 21.6f;
  o.imu.pressure = 99.761f;
  o.imu.mag = {0.2500f, -0.1250f, 0.4375f};
  o.imu.accel = {0.125f, 0.250f, -9.750f};
  o.imu.angular_rate = {0.001000f, -0.002000f, 0.003000f};
  o.attitude.ypr = {10.071f, 0.278f, -2.026f};
  o.attitude.quaternion = Eigen::Quaternionf(0.5f, 0.5f, -0.5f, 0.5f);  // w, x, y, z
  o.attitude.dcm << 0.125f, 0.25f, 0.5f, -0.125f, -0.25f, -0.5f, 0.0625f, 0.75f, -1.0f;
  o.attitude.mag_ned = {0.2f, 0.0f, 0.4f};
  o.attitude.linear_accel_body = {0.5f, -0.25f, 0.125f};
  o.attitude.linear_accel_ned = {-0.009f, -0.027f, 0.084f};
  o.attitude.ypr_u = {1.5f, 0.25f, 0.5f};
  o.attitude.heave = {-0.122f, 0.25f, -0.5f};
  o.gnss.utc = {16, 1, 26, 19, 31, 44, 500};
  o.gnss.tow_ns = 333733500000000ull;  // 333733.5 s
  o.gnss.week = 1694;
  o.gnss.num_sats = 9;
  o.gnss.fix = protocol::binary::GnssFix::k3D;
  o.gnss.pos_lla = {32.95622080, -96.71415970, 169.457};
  o.gnss.pos_ecef = {-626351.600, -5320494.250, 3449967.125};
  o.gnss.vel_ned = {3.0f, 4.0f, -0.5f};
  o.gnss.vel_ecef = {-1.25f, 2.5f, 0.75f};
  o.gnss.pos_u = {2.5f, 3.0f, 4.5f};
  o.gnss.vel_u = 0.25f;
  o.gnss.time_u = 2.0e-8f;
  o.gnss.dop = {1.5f, 1.34f, 0.9f, 1.05f, 0.83f, 0.5f, 0.75f};
  o.gnss.sat_info.num_sats = 3;
  using E = protocol::binary::SatInfoElement;
  o.gnss.sat_info.sats[0] = {0, 1, E::kUsedForNavigation | E::kAzimuthElevationValid, 45, 7, 26, 305};
  o.gnss.sat_info.sats[1] = {0, 10, E::kUsedForNavigation | E::kAzimuthElevationValid, 48, 7, 49, 119};
  o.gnss.sat_info.sats[2] = {0, 32, E::kAzimuthElevationValid, 0, 1, 38, 316};
  o.ins.status.raw = 0x0006;  // tracking, GNSS fix
  o.ins.pos_lla = {32.95680804, -96.71414860, 179.592};
  o.ins.pos_ecef = {-626343.875, -5320499.875, 3450022.625};
  o.ins.vel_body = {1.0f, 0.5f, 0.0f};
  o.ins.vel_ned = {0.181f, -0.073f, -0.05f};
  o.ins.vel_ecef = {-0.125f, 0.375f, 0.25f};
  o.ins.pos_u = 7.8f;
  o.ins.vel_u = 0.23f;
  s->vpe_status = 0x1234;
  s->ins_status = 0x0006;
  s->sync_in_count = 17;
  s->sync_in_time_us = 250000;
  s->sync_out_count = 42;
  s->gps_pps_time_us = 1162704;
  return s;
}

}  // namespace vn::sim::testing
