#include "vn/sim/truth_message.h"

#include <algorithm>
#include <cmath>

namespace vn::sim {
namespace {

template <std::size_t N>
void copy3(const std::array<double, N>& from, double (&to)[3]) {
  static_assert(N == 3);
  std::copy(from.begin(), from.end(), to);
}

void copy9(const std::array<double, 9>& row_major, double (&to)[3][3]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) to[r][c] = row_major[static_cast<std::size_t>(3 * r + c)];
}

}  // namespace

void toMessage(const SimTruthRecord& record, const SimConfig& config, std::int64_t utime,
               std::int64_t time_startup_ns, std::int64_t time_gps_ns, vn::sim_truth_t& msg) {
  constexpr double kMilliG = kStandardGravity * 1e-3;
  // A noise density n per sqrt(Hz) sampled at f Hz has a per-sample sigma of n sqrt(f).
  const double sqrt_rate = std::sqrt(config.imu.rate);
  msg.utime = utime;
  msg.scenario_time_s = record.time;
  msg.time_startup_ns = time_startup_ns;
  msg.time_gps_ns = time_gps_ns;
  msg.scenario = config.scenario;
  msg.lat_deg = record.latitude_deg;
  msg.lon_deg = record.longitude_deg;
  msg.alt_m = record.height;
  std::copy(record.quaternion.begin(), record.quaternion.end(), msg.quat_xyzw);
  copy3(record.ypr_deg, msg.ypr_deg);
  copy3(record.velocity_ned, msg.vel_ned_mps);
  copy3(record.acceleration_ned, msg.accel_ned_mps2);
  copy3(record.specific_force_body, msg.specific_force_body_mps2);
  copy3(record.angular_rate_body, msg.angular_rate_radps);
  copy3(record.mag_body, msg.mag_body_gauss);
  msg.heave_m = record.heave;
  msg.heave_rate_mps = record.heave_rate;
  copy3(record.gyro_bias, msg.gyro_bias_radps);
  copy9(record.gyro_scale_misalignment, msg.gyro_gain);
  copy3(record.accel_bias, msg.accel_bias_mps2);
  copy9(record.accel_scale_misalignment, msg.accel_gain);
  copy3(record.mag_hard_iron, msg.mag_hard_iron_gauss);
  copy9(record.mag_soft_iron, msg.mag_soft_iron);
  msg.pres_bias_kpa = record.baro_bias;
  msg.gyro_noise_radps = config.imu.gyro.noise_density * kDegToRad * sqrt_rate;
  msg.accel_noise_mps2 = config.imu.accel.noise_density * kMilliG * sqrt_rate;
  msg.mag_noise_gauss = config.mag.noise;
}

}  // namespace vn::sim
