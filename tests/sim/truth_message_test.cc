#include "vn/sim/truth_message.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace vn::sim {
namespace {

TEST(TruthMessage, CarriesTheRecordFieldByFieldAndEncodes) {
  SimTruthRecord r;
  r.time = 12.5;
  r.latitude_deg = 45.1;
  r.longitude_deg = 7.6;
  r.height = 301.0;
  r.quaternion = {0.1, 0.2, 0.3, std::sqrt(1 - 0.14)};
  r.ypr_deg = {10, 2, -3};
  r.velocity_ned = {5, -1, 0.2};
  r.heave = -0.7;
  r.mag_hard_iron = {0.1, -0.2, 0.3};
  r.mag_soft_iron = {1.1, 0.05, 0, 0.05, 0.9, 0, 0, 0, 1.0};
  r.gyro_scale_misalignment = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  SimConfig config;
  config.scenario = "drive";
  vn::sim_truth_t msg;
  toMessage(r, config, 1700000000000000, 12500000000, 1400000000000000000, msg);

  EXPECT_EQ(msg.scenario, "drive");
  EXPECT_DOUBLE_EQ(msg.scenario_time_s, 12.5);
  EXPECT_DOUBLE_EQ(msg.lat_deg, 45.1);
  EXPECT_DOUBLE_EQ(msg.quat_xyzw[3], r.quaternion[3]);
  EXPECT_DOUBLE_EQ(msg.vel_ned_mps[1], -1);
  EXPECT_DOUBLE_EQ(msg.heave_m, -0.7);
  EXPECT_DOUBLE_EQ(msg.mag_soft_iron[0][1], 0.05);
  EXPECT_DOUBLE_EQ(msg.gyro_gain[1][2], 6);  // row-major
  EXPECT_DOUBLE_EQ(msg.gyro_gain[2][0], 7);
  // 0.0035 deg/s/sqrt(Hz) at 800 Hz: 0.0035 * sqrt(800) deg/s per sample.
  EXPECT_NEAR(msg.gyro_noise_radps, 0.0035 * std::sqrt(800.0) * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(msg.accel_noise_mps2, 0.14e-3 * 9.80665 * std::sqrt(800.0), 1e-12);

  std::vector<std::uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
  ASSERT_EQ(msg.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  vn::sim_truth_t back;
  ASSERT_EQ(back.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  EXPECT_DOUBLE_EQ(back.mag_hard_iron_gauss[1], -0.2);
}

}  // namespace
}  // namespace vn::sim
