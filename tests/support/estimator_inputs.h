// vn-estimator's inputs from vn-sim's physics run in-process: the driver
// messages (imu_t, gnss_t) an ideal vn-driver would publish for each sample,
// and the i2Nav/KF-GINS files (200 Hz increments, 5 Hz positions) with the
// truth in the .nav layout.  For the estimator tests and benchmark.
#pragma once

#include <cmath>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "vn/estimator/i2nav_format.h"
#include "vn/estimator/message_conversion.h"
#include "vn/gnss_t.hpp"
#include "vn/imu_t.hpp"
#include "vn/nav/navigator.h"
#include "vn/nav/rotations.h"
#include "vn/sim/physics.h"
#include "vn/sim/gnss_sample.h"
#include "vn/sim/i2nav_export.h"
#include "vn/sim/sim_config.h"

namespace vn::estimator::testing {

inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// The simulated device booted 5 s before the scenario; GPS week 2400, tow 100000 s at scenario start.
inline constexpr std::int64_t kBootOffsetNs = 5'000'000'000;
inline constexpr std::int64_t kGpsWeek = 2400;
inline constexpr double kTowAtStart = 100000.0;

inline std::int64_t startupNs(double t) { return kBootOffsetNs + std::llround(t * 1e9); }
inline std::int64_t gpsNs(double t) {
  return kGpsWeek * 604'800'000'000'000 + std::llround((kTowAtStart + t) * 1e9);
}

// The issue's accuracy setup: `scenario` with VN-200-level sensors and 5 Hz
// GNSS with WHITE noise 1.5 m horizontal, 3 m vertical, 0.05 m/s (the
// Gauss-Markov correlation time at the minimum vn-sim accepts, 1 ms, is white
// at 5 Hz: phi = exp(-200)).
inline vn::sim::SimConfig issueConfig(const std::string& scenario, double duration, std::uint64_t seed) {
  auto config = vn::sim::simConfigFromYamlText("{}");
  vn::sim::SimConfig c = *config;
  c.scenario = scenario;
  c.scenario_options.duration = duration;
  c.scenario_options.seed = seed;
  c.gnss.horizontal_sigma = 1.5;
  c.gnss.vertical_sigma = 3.0;
  c.gnss.position_correlation_time = 1e-3;
  c.gnss.velocity_noise = 0.05;
  return c;
}

// imu_t as vn-driver publishes the default IMU output: TimeStartup, TimeGps,
// TimeStatus, uncompensated and "compensated" (here equal: no user
// compensation) accel / gyro, mag, pressure, delta theta / velocity in body.
inline void toImuMessage(const vn::sim::PhysicsSample& s, vn::imu_t& m) {
  m = vn::imu_t{};  // lcm-gen's types have no initialisers: a field not set below is 0, not garbage
  const double t = s.truth.truth.time;
  m.utime = 1'700'000'000'000'000 + std::llround(t * 1e6);
  m.time.has_time_startup = 1;
  m.time.time_startup_ns = startupNs(t);
  m.time.has_time_gps = 1;
  m.time.time_gps_ns = gpsNs(t);
  m.time.has_time_status = 1;
  m.time.time_status = vn::device_time_t::TIME_STATUS_TIME_OK | vn::device_time_t::TIME_STATUS_DATE_OK;
  m.has_uncomp_accel = m.has_uncomp_gyro = m.has_accel = m.has_angular_rate = 1;
  m.has_delta_time = m.has_delta_theta = m.has_delta_vel = 1;
  m.delta_frame = vn::imu_t::DELTA_FRAME_BODY;
  m.delta_time_s = static_cast<float>(s.imu.dt);
  for (int i = 0; i < 3; ++i) {
    m.uncomp_accel_mps2[i] = m.accel_mps2[i] = static_cast<float>(s.imu.accel[i]);
    m.uncomp_gyro_radps[i] = m.angular_rate_radps[i] = static_cast<float>(s.imu.gyro[i]);
    m.delta_theta_deg[i] = static_cast<float>(s.imu.delta_theta[i] * kRadToDeg);
    m.delta_vel_mps[i] = static_cast<float>(s.imu.delta_v[i]);
  }
  m.has_mag = m.has_uncomp_mag = s.has_mag_baro ? 1 : 0;
  m.has_pres = s.has_mag_baro ? 1 : 0;
  for (int i = 0; i < 3; ++i) m.mag_gauss[i] = m.uncomp_mag_gauss[i] = static_cast<float>(s.mag[i]);
  m.pres_kpa = static_cast<float>(s.baro.pressure);
}

// gnss_t for the fix delivered at this sample: the packet carries
// TimeStartup only (as the default GNSS output), the fix its own Tow/Week.
inline void toGnssMessage(const vn::sim::PhysicsSample& s, const vn::sim::GnssFix& fix, vn::gnss_t& m) {
  m = vn::gnss_t{};  // every field not set below is 0 (has_* off), not what the caller's stack held
  const double t = s.truth.truth.time;
  m.utime = 1'700'000'000'000'000 + std::llround(t * 1e6);
  m.time.has_time_startup = 1;
  m.time.time_startup_ns = startupNs(t);
  m.has_tow = m.has_week = 1;
  m.tow_ns = std::llround((kTowAtStart + fix.time) * 1e9);
  m.week = static_cast<std::int32_t>(kGpsWeek);
  m.has_fix = m.has_num_sats = 1;
  m.fix = static_cast<std::int8_t>(fix.fix);
  m.num_sats = static_cast<std::int16_t>(fix.num_sats);
  m.has_pos_lla = 1;
  m.lat_deg = fix.latitude * kRadToDeg;
  m.lon_deg = fix.longitude * kRadToDeg;
  m.alt_m = fix.height;
  m.has_vel_ned = m.has_pos_u = m.has_vel_u = 1;
  for (int i = 0; i < 3; ++i) {
    m.vel_ned_mps[i] = static_cast<float>(fix.velocity_ned[i]);
    m.pos_u_ned_m[i] = static_cast<float>(fix.position_sigma_ned[i]);
  }
  m.vel_u_mps = static_cast<float>(fix.speed_sigma);
}

// The i2Nav export of a simulation (vn-sim --export-i2nav's library), on the
// tests' GPS week and time of week.
using I2navData = vn::sim::I2navExport;

inline Result<I2navData> exportI2nav(const vn::sim::SimConfig& config, const std::string& data_dir,
                                     int imu_divisor = 4) {
  vn::sim::I2navExportOptions options;
  options.imu_divisor = imu_divisor;
  options.gps_week = static_cast<int>(kGpsWeek);
  options.tow_at_start = kTowAtStart;
  return vn::sim::exportI2nav(config, data_dir, options);
}

// Writes dir/imu.txt, dir/gnss.pos, dir/truth.nav.
inline Status writeI2navData(const I2navData& data, const std::string& dir) {
  return vn::sim::writeI2navExport(data, dir);
}

// vn-sim's `scenario` (issueConfig) through `nav` as vn-estimator feeds it
// (the driver's messages, converted), with no GNSS before `gnss_from_s` of
// scenario time (the AHRS solution shows first); `after_imu()` runs after
// every IMU sample.  Errors: the simulation or a conversion failed.
template <typename AfterImu>
Status runThroughNavigator(vn::nav::Navigator& nav, const std::string& scenario, double duration, std::uint64_t seed,
                           double gnss_from_s, const std::string& data_dir, AfterImu after_imu) {
  auto sim = vn::sim::PhysicsSimulation::create(issueConfig(scenario, duration, seed), data_dir);
  if (!sim) return Status::Error(sim.message());
  std::int64_t gps_minus_startup = 0;
  while (!sim->done()) {
    const auto& s = sim->step();
    if (s.imu.dt > 0.0) {
      vn::imu_t m;
      toImuMessage(s, m);
      gps_minus_startup = m.time.time_gps_ns - m.time.time_startup_ns;
      auto sample = imuSampleFromMessage(m, 0.00125);
      if (!sample) return sample.status();
      nav.addImu(*sample);
      after_imu();
    }
    if (s.gnss && s.truth.truth.time > gnss_from_s) {
      vn::gnss_t g;
      toGnssMessage(s, *s.gnss, g);
      auto fix = gnssSampleFromMessage(g, gps_minus_startup);
      if (!fix) return fix.status();
      nav.addGnss(*fix);
    }
  }
  return Status::Ok();
}

}  // namespace vn::estimator::testing
