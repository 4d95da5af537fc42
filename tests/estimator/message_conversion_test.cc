// Conversions against values computed by hand from the units of
// lcmtypes/*.lcm (deg -> rad, ns -> s, the latency definition), never from
// the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "vn/estimator/message_conversion.h"

namespace vn::estimator {
namespace {

constexpr double kPi = std::numbers::pi;

vn::imu_t baseImu() {
  vn::imu_t m{};
  m.time.has_time_startup = 1;
  m.time.time_startup_ns = 123'456'789'012;
  m.delta_frame = vn::imu_t::DELTA_FRAME_BODY;
  return m;
}

TEST(ImuConversion, DeviceIncrementsInDegreesBecomeRadians) {
  vn::imu_t m = baseImu();
  m.has_delta_time = m.has_delta_theta = m.has_delta_vel = 1;
  m.delta_time_s = 0.00125f;
  m.delta_theta_deg[0] = 1.0f;
  m.delta_theta_deg[1] = -2.0f;
  m.delta_theta_deg[2] = 0.5f;
  m.delta_vel_mps[0] = 0.25f;
  m.delta_vel_mps[1] = -0.125f;
  m.delta_vel_mps[2] = -0.0122f;
  // Present but not used: the device's increments win.
  m.has_angular_rate = m.has_accel = 1;
  m.angular_rate_radps[0] = 100.0f;
  auto s = imuSampleFromMessage(m, 0.5);
  ASSERT_TRUE(s) << s.message();
  EXPECT_DOUBLE_EQ(s->time, 123.456789012);
  EXPECT_DOUBLE_EQ(s->dt, static_cast<double>(0.00125f));
  EXPECT_DOUBLE_EQ(s->delta_theta.x(), kPi / 180.0);
  EXPECT_DOUBLE_EQ(s->delta_theta.y(), -2.0 * kPi / 180.0);
  EXPECT_DOUBLE_EQ(s->delta_theta.z(), 0.5 * kPi / 180.0);
  EXPECT_DOUBLE_EQ(s->delta_v.x(), 0.25);
  EXPECT_DOUBLE_EQ(s->delta_v.y(), -0.125);
  EXPECT_DOUBLE_EQ(s->delta_v.z(), static_cast<double>(-0.0122f));
  EXPECT_FALSE(s->has_mag);
  EXPECT_FALSE(s->has_pressure);
}

TEST(ImuConversion, NonBodyIntegrationFrameFallsBackToRateTimesDt) {
  for (int8_t frame : {vn::imu_t::DELTA_FRAME_NED, vn::imu_t::DELTA_FRAME_ECEF, vn::imu_t::DELTA_FRAME_UNKNOWN}) {
    vn::imu_t m = baseImu();
    m.delta_frame = frame;
    m.has_delta_time = m.has_delta_theta = m.has_delta_vel = 1;
    m.delta_time_s = 1.0f / 256.0f;
    m.delta_theta_deg[0] = 45.0f;  // must be ignored
    m.has_angular_rate = m.has_accel = 1;
    m.angular_rate_radps[0] = 0.5f;
    m.angular_rate_radps[1] = -0.25f;
    m.angular_rate_radps[2] = 1.0f;
    m.accel_mps2[0] = 0.5f;
    m.accel_mps2[1] = 0.25f;
    m.accel_mps2[2] = -9.75f;
    auto s = imuSampleFromMessage(m, 0.1);
    ASSERT_TRUE(s) << s.message();
    EXPECT_DOUBLE_EQ(s->dt, 1.0 / 256.0);
    EXPECT_DOUBLE_EQ(s->delta_theta.x(), 0.5 / 256.0);
    EXPECT_DOUBLE_EQ(s->delta_theta.y(), -0.25 / 256.0);
    EXPECT_DOUBLE_EQ(s->delta_theta.z(), 1.0 / 256.0);
    EXPECT_DOUBLE_EQ(s->delta_v.z(), -9.75 / 256.0);
  }
}

TEST(ImuConversion, WithoutDeltaTimeTheIntervalSincePreviousSampleIsUsed) {
  vn::imu_t m = baseImu();
  m.has_angular_rate = m.has_accel = 1;
  m.angular_rate_radps[2] = 2.0f;
  m.accel_mps2[2] = -9.75f;
  auto s = imuSampleFromMessage(m, 0.0025);
  ASSERT_TRUE(s) << s.message();
  EXPECT_DOUBLE_EQ(s->dt, 0.0025);
  EXPECT_DOUBLE_EQ(s->delta_theta.z(), 2.0 * 0.0025);
  EXPECT_DOUBLE_EQ(s->delta_v.z(), -9.75 * 0.0025);
  // The first sample has no previous one: no interval, an error saying so.
  auto first = imuSampleFromMessage(m, 0.0);
  ASSERT_FALSE(first);
  EXPECT_NE(first.message().find("> 0 s"), std::string::npos) << first.message();
}

TEST(ImuConversion, UncompensatedRatesWhenCompensatedAreMissing) {
  vn::imu_t m = baseImu();
  m.has_uncomp_gyro = m.has_uncomp_accel = 1;
  m.uncomp_gyro_radps[1] = 0.75f;
  m.uncomp_accel_mps2[0] = 1.5f;
  auto s = imuSampleFromMessage(m, 0.005);
  ASSERT_TRUE(s) << s.message();
  EXPECT_DOUBLE_EQ(s->delta_theta.y(), 0.75 * 0.005);
  EXPECT_DOUBLE_EQ(s->delta_v.x(), 1.5 * 0.005);
}

TEST(ImuConversion, MagnetometerAndPressure) {
  vn::imu_t m = baseImu();
  m.has_angular_rate = m.has_accel = 1;
  m.has_mag = 1;
  m.mag_gauss[0] = 0.25f;
  m.mag_gauss[1] = -0.0625f;
  m.mag_gauss[2] = 0.5f;
  m.has_uncomp_mag = 1;
  m.uncomp_mag_gauss[0] = 9.0f;  // the compensated one is used
  m.has_pres = 1;
  m.pres_kpa = 101.25f;
  auto s = imuSampleFromMessage(m, 0.01);
  ASSERT_TRUE(s) << s.message();
  ASSERT_TRUE(s->has_mag);
  EXPECT_DOUBLE_EQ(s->mag.x(), 0.25);
  EXPECT_DOUBLE_EQ(s->mag.y(), -0.0625);
  EXPECT_DOUBLE_EQ(s->mag.z(), 0.5);
  ASSERT_TRUE(s->has_pressure);
  EXPECT_DOUBLE_EQ(s->pressure, 101.25);
}

TEST(ImuConversion, ErrorsNameWhatIsMissingOrWrong) {
  vn::imu_t m = baseImu();
  auto none = imuSampleFromMessage(m, 0.01);
  ASSERT_FALSE(none);
  EXPECT_NE(none.message().find("Imu.AngularRate"), std::string::npos) << none.message();

  m.time.has_time_startup = 0;
  m.has_angular_rate = m.has_accel = 1;
  auto no_time = imuSampleFromMessage(m, 0.01);
  ASSERT_FALSE(no_time);
  EXPECT_NE(no_time.message().find("TimeStartup"), std::string::npos) << no_time.message();

  m = baseImu();
  m.has_delta_time = m.has_delta_theta = m.has_delta_vel = 1;
  m.delta_time_s = 0.00125f;
  m.delta_theta_deg[1] = std::numeric_limits<float>::quiet_NaN();
  auto nan = imuSampleFromMessage(m, 0.01);
  ASSERT_FALSE(nan);
  EXPECT_NE(nan.message().find("delta_theta_deg"), std::string::npos) << nan.message();

  m.delta_theta_deg[1] = 0.0f;
  m.delta_time_s = 0.0f;
  auto zero_dt = imuSampleFromMessage(m, 0.01);
  ASSERT_FALSE(zero_dt);
  EXPECT_NE(zero_dt.message().find("delta_time_s"), std::string::npos) << zero_dt.message();

  m = baseImu();
  m.has_angular_rate = m.has_accel = 1;
  m.accel_mps2[2] = std::numeric_limits<float>::infinity();
  auto inf = imuSampleFromMessage(m, 0.01);
  ASSERT_FALSE(inf);
  EXPECT_NE(inf.message().find("acceleration"), std::string::npos) << inf.message();
}

// GPS week 2400, fix at tow 345600.5 s, the packet 50 ms later.
constexpr std::int64_t kWeek = 2400;
constexpr std::int64_t kFixTowNs = 345'600'500'000'000;
constexpr std::int64_t kPacketStartupNs = 10'500'000'000;
constexpr std::int64_t kPacketGpsNs = kWeek * 604'800'000'000'000 + kFixTowNs + 50'000'000;

vn::gnss_t baseGnss() {
  vn::gnss_t g{};
  g.time.has_time_startup = 1;
  g.time.time_startup_ns = kPacketStartupNs;
  g.has_tow = 1;
  g.tow_ns = kFixTowNs;
  g.has_week = 1;
  g.week = static_cast<int32_t>(kWeek);
  g.has_fix = 1;
  g.fix = vn::gnss_t::FIX_3D;
  g.has_num_sats = 1;
  g.num_sats = 11;
  g.has_pos_lla = 1;
  g.lat_deg = 45.0;
  g.lon_deg = -7.5;
  g.alt_m = 312.25;
  return g;
}

TEST(GnssConversion, EpochIsPacketTimeMinusLatencyFromThePacketsGpsTime) {
  vn::gnss_t g = baseGnss();
  g.time.has_time_gps = 1;
  g.time.time_gps_ns = kPacketGpsNs;
  auto s = gnssSampleFromMessage(g, std::nullopt);
  ASSERT_TRUE(s) << s.message();
  EXPECT_DOUBLE_EQ(s->time, 10.45);
  EXPECT_EQ(s->fix, 3);
  EXPECT_EQ(s->num_sats, 11);
  EXPECT_DOUBLE_EQ(s->latitude, kPi / 4.0);
  EXPECT_DOUBLE_EQ(s->longitude, -7.5 * kPi / 180.0);
  EXPECT_DOUBLE_EQ(s->height, 312.25);
  EXPECT_DOUBLE_EQ(s->gps_time, 2400.0 * 604800.0 + 345600.5);
  ASSERT_TRUE(gnssLatencyNs(g, std::nullopt));
  EXPECT_EQ(*gnssLatencyNs(g, std::nullopt), 50'000'000);
}

TEST(GnssConversion, LatencyFromGpsTowOrFromTheOffsetLearntFromImuPackets) {
  vn::gnss_t g = baseGnss();
  g.time.has_gps_tow = 1;
  g.time.gps_tow_ns = kFixTowNs + 70'000'000;
  auto tow = gnssSampleFromMessage(g, std::nullopt);
  ASSERT_TRUE(tow);
  EXPECT_DOUBLE_EQ(tow->time, 10.43);

  vn::gnss_t h = baseGnss();  // no GPS time in the packet itself
  const std::int64_t offset = kPacketGpsNs - kPacketStartupNs;
  auto learnt = gnssSampleFromMessage(h, offset);
  ASSERT_TRUE(learnt);
  EXPECT_DOUBLE_EQ(learnt->time, 10.45);
  auto unknown = gnssSampleFromMessage(h, std::nullopt);
  ASSERT_TRUE(unknown);
  EXPECT_DOUBLE_EQ(unknown->time, 10.5);  // no correction possible
}

TEST(GnssConversion, LatencyAcrossTheWeekBoundary) {
  vn::gnss_t g = baseGnss();
  g.tow_ns = 604'799'990'000'000;  // 10 ms before the end of the week
  g.time.has_gps_tow = 1;
  g.time.gps_tow_ns = 20'000'000;  // 20 ms into the next
  ASSERT_TRUE(gnssLatencyNs(g, std::nullopt));
  EXPECT_EQ(*gnssLatencyNs(g, std::nullopt), 30'000'000);
}

TEST(GnssConversion, ImplausibleLatencyIsNotApplied) {
  vn::gnss_t g = baseGnss();
  g.time.has_gps_tow = 1;
  g.time.gps_tow_ns = kFixTowNs + 3'000'000'000;  // 3 s: more than the 2 s default
  EXPECT_FALSE(gnssLatencyNs(g, std::nullopt));
  g.time.gps_tow_ns = kFixTowNs - 10'000'000;  // the fix after the packet
  EXPECT_FALSE(gnssLatencyNs(g, std::nullopt));
  auto s = gnssSampleFromMessage(g, std::nullopt);
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->time, 10.5);
}

TEST(GnssConversion, UncertaintiesAndVelocity) {
  vn::gnss_t g = baseGnss();
  EXPECT_FALSE(gnssSampleFromMessage(g, std::nullopt)->has_velocity);
  g.has_pos_u = 1;
  g.pos_u_ned_m[0] = 1.5f;
  g.pos_u_ned_m[1] = 1.25f;
  g.pos_u_ned_m[2] = 3.0f;
  g.has_vel_ned = 1;
  g.vel_ned_mps[0] = 10.5f;
  g.vel_ned_mps[1] = -2.25f;
  g.vel_ned_mps[2] = 0.125f;
  g.has_vel_u = 1;
  g.vel_u_mps = 0.0625f;
  auto s = gnssSampleFromMessage(g, std::nullopt);
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->position_sigma.x(), 1.5);
  EXPECT_DOUBLE_EQ(s->position_sigma.y(), 1.25);
  EXPECT_DOUBLE_EQ(s->position_sigma.z(), 3.0);
  ASSERT_TRUE(s->has_velocity);
  EXPECT_DOUBLE_EQ(s->velocity_ned.x(), 10.5);
  EXPECT_DOUBLE_EQ(s->velocity_ned.y(), -2.25);
  EXPECT_DOUBLE_EQ(s->velocity_ned.z(), 0.125);
  EXPECT_DOUBLE_EQ(s->velocity_sigma, 0.0625);
}

TEST(GnssConversion, ErrorsNameWhatIsMissingOrWrong) {
  vn::gnss_t g = baseGnss();
  g.has_pos_lla = 0;
  auto no_pos = gnssSampleFromMessage(g, std::nullopt);
  ASSERT_FALSE(no_pos);
  EXPECT_NE(no_pos.message().find("PosLla"), std::string::npos) << no_pos.message();
  g = baseGnss();
  g.lat_deg = std::numeric_limits<double>::quiet_NaN();
  auto nan = gnssSampleFromMessage(g, std::nullopt);
  ASSERT_FALSE(nan);
  EXPECT_NE(nan.message().find("lat_deg"), std::string::npos);
  g = baseGnss();
  g.lat_deg = 91.0;
  EXPECT_FALSE(gnssSampleFromMessage(g, std::nullopt));
  g = baseGnss();
  g.time.has_time_startup = 0;
  auto no_time = gnssSampleFromMessage(g, std::nullopt);
  ASSERT_FALSE(no_time);
  EXPECT_NE(no_time.message().find("TimeStartup"), std::string::npos);
}

TEST(InsStateConversion, EveryFieldInTheMessagesUnits) {
  nav::NavSolution s;
  s.valid = true;
  s.mode = nav::InsMode::kTracking;
  s.ins_status = nav::kInsStatusGnssFix;
  const double yaw = 0.1, pitch = -0.2, roll = 0.3;
  s.ypr = {yaw, pitch, roll};
  // 3-2-1: yaw about down, pitch about the new Y, roll about the new X.
  s.q_nb = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  s.C_bn = s.q_nb.toRotationMatrix().transpose();
  s.latitude = 0.7;
  s.longitude = -0.1;
  s.height = 250.5;
  s.position_ecef = {4.5e6, -0.4e6, 4.4e6};
  s.velocity_ned = {1, 2, 3};
  s.velocity_body = {4, 5, 6};
  s.velocity_ecef = {7, 8, 9};
  s.accel_body = {0.1, 0.2, -9.8};
  s.accel_ned = {0.3, 0.4, -9.7};
  s.linear_accel_body = {0.5, 0.6, 0.7};
  s.linear_accel_ned = {0.8, 0.9, 1.0};
  s.angular_rate = {0.01, 0.02, 0.03};
  s.gyro_bias = {1e-4, 2e-4, 3e-4};
  s.accel_bias = {1e-3, 2e-3, 3e-3};
  s.baro_bias = 4.25;
  s.attitude_sigma = {kPi / 180.0, kPi / 360.0, kPi / 720.0};
  s.position_sigma = {0.5, 0.6, 0.7};
  s.velocity_sigma = {0.05, 0.06, 0.07};
  DeviceStamp stamp{987'654'321'000, true, 1'400'000'000'123'456'789};
  vn::ins_state_t m{};
  toMessage(s, 1'700'000'000'000'000, stamp, m);
  EXPECT_EQ(m.utime, 1'700'000'000'000'000);
  EXPECT_EQ(m.time_startup_ns, 987'654'321'000);
  EXPECT_EQ(m.has_time_gps, 1);
  EXPECT_EQ(m.time_gps_ns, 1'400'000'000'123'456'789);
  EXPECT_EQ(m.ins_status, 0x0006);  // Tracking (2) | GNSS fix (bit 2)
  EXPECT_EQ(m.ins_status & vn::ins_state_t::INS_MODE_MASK, vn::ins_state_t::INS_MODE_TRACKING);
  EXPECT_DOUBLE_EQ(m.quat_xyzw[0], s.q_nb.x());
  EXPECT_DOUBLE_EQ(m.quat_xyzw[1], s.q_nb.y());
  EXPECT_DOUBLE_EQ(m.quat_xyzw[2], s.q_nb.z());
  EXPECT_DOUBLE_EQ(std::abs(m.quat_xyzw[3]), std::abs(s.q_nb.w()));
  EXPECT_GT(m.quat_xyzw[3] * s.q_nb.w(), 0.0);
  EXPECT_DOUBLE_EQ(m.ypr_deg[0], 5.729577951308232);
  EXPECT_DOUBLE_EQ(m.ypr_deg[1], -11.459155902616464);
  EXPECT_DOUBLE_EQ(m.ypr_deg[2], 17.188733853924695);
  // v_body = dcm * v_ned: the north unit vector seen in body axes.
  const Eigen::Vector3d north_b = s.q_nb.conjugate() * Eigen::Vector3d::UnitX();
  for (int r = 0; r < 3; ++r) EXPECT_NEAR(m.dcm_ned_to_body[r][0], north_b[r], 1e-15);
  EXPECT_DOUBLE_EQ(m.dcm_ned_to_body[0][1], s.C_bn(0, 1));
  EXPECT_DOUBLE_EQ(m.dcm_ned_to_body[2][1], s.C_bn(2, 1));
  EXPECT_DOUBLE_EQ(m.lat_deg, 40.10704565915762);
  EXPECT_DOUBLE_EQ(m.lon_deg, -5.729577951308232);
  EXPECT_DOUBLE_EQ(m.alt_m, 250.5);
  EXPECT_DOUBLE_EQ(m.pos_ecef_m[1], -0.4e6);
  EXPECT_DOUBLE_EQ(m.vel_ned_mps[2], 3);
  EXPECT_DOUBLE_EQ(m.vel_body_mps[0], 4);
  EXPECT_DOUBLE_EQ(m.vel_ecef_mps[1], 8);
  EXPECT_DOUBLE_EQ(m.accel_body_mps2[2], -9.8);
  EXPECT_DOUBLE_EQ(m.accel_ned_mps2[0], 0.3);
  EXPECT_DOUBLE_EQ(m.linear_accel_body_mps2[1], 0.6);
  EXPECT_DOUBLE_EQ(m.linear_accel_ned_mps2[2], 1.0);
  EXPECT_DOUBLE_EQ(m.angular_rate_radps[2], 0.03);  // rad/s stays rad/s
  EXPECT_DOUBLE_EQ(m.gyro_bias_radps[0], 1e-4);
  EXPECT_DOUBLE_EQ(m.accel_bias_mps2[2], 3e-3);
  EXPECT_DOUBLE_EQ(m.baro_bias_m, 4.25);
  EXPECT_DOUBLE_EQ(m.att_sigma_deg[0], 1.0);
  EXPECT_DOUBLE_EQ(m.att_sigma_deg[1], 0.5);
  EXPECT_DOUBLE_EQ(m.att_sigma_deg[2], 0.25);
  EXPECT_DOUBLE_EQ(m.pos_sigma_ned_m[1], 0.6);
  EXPECT_DOUBLE_EQ(m.vel_sigma_ned_mps[2], 0.07);
}

TEST(InsStateConversion, ModeBitsFollowTheModeAndErrorBitsAreKept) {
  nav::NavSolution s;
  s.mode = nav::InsMode::kLossOfGnss;
  s.ins_status = nav::kInsStatusImuError | nav::kInsStatusGnssError | 0x0001;  // stale mode bits
  vn::ins_state_t m{};
  toMessage(s, 0, DeviceStamp{}, m);
  EXPECT_EQ(m.ins_status, 0x0053);  // 3 | 0x10 | 0x40
  EXPECT_EQ(m.has_time_gps, 0);
  EXPECT_EQ(m.time_gps_ns, 0);
}

TEST(HeaveConversion, DelayedHeaveCarriesItsOwnStamps) {
  nav::HeaveOutput h;
  h.valid = true;
  h.time = 100.0;
  h.heave = 0.75;
  h.heave_rate = -0.5;
  h.wave_period = 8.5;
  h.has_delayed = true;
  h.delayed_time = 50.0;
  h.delayed_heave = 0.125;
  DeviceStamp stamp{100'000'000'000, true, 1'400'000'000'000'000'000};
  vn::heave_t m{};
  toMessage(h, 42, stamp, m);
  EXPECT_EQ(m.utime, 42);
  EXPECT_EQ(m.time_startup_ns, 100'000'000'000);
  EXPECT_EQ(m.time_gps_ns, 1'400'000'000'000'000'000);
  EXPECT_EQ(m.valid, 1);
  EXPECT_DOUBLE_EQ(m.heave_m, 0.75);
  EXPECT_DOUBLE_EQ(m.heave_rate_mps, -0.5);
  EXPECT_DOUBLE_EQ(m.wave_period_s, 8.5);
  EXPECT_EQ(m.has_delayed, 1);
  EXPECT_DOUBLE_EQ(m.delayed_heave_m, 0.125);
  EXPECT_EQ(m.delayed_time_startup_ns, 50'000'000'000);
  EXPECT_EQ(m.delayed_time_gps_ns, 1'399'999'950'000'000'000);

  h.has_delayed = false;
  stamp.has_time_gps = false;
  toMessage(h, 42, stamp, m);
  EXPECT_EQ(m.has_delayed, 0);
  EXPECT_EQ(m.delayed_time_startup_ns, 0);
  EXPECT_EQ(m.delayed_time_gps_ns, 0);  // "0 if not known"
  EXPECT_EQ(m.has_time_gps, 0);
}

// decodeImu against lcm-gen's imu_t::decode (the reference here, not the
// code under test): random bytes after imu_t's hash (every bit pattern of
// every field, NaN payloads among them) give the same result and the same
// message, compared as lcm-gen re-encodes it (byte for byte, so NaN compares).
template <typename Msg>
std::vector<std::uint8_t> lcmEncoded(const Msg& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  return b;
}

TEST(MessageDecoding, ImuIsLcmGensDecodeOnRandomBytes) {
  const int size = vn::imu_t().getEncodedSize();
  std::mt19937_64 rng(5);
  const std::vector<std::uint8_t> hash = lcmEncoded(vn::imu_t{});  // its first 8 bytes: the hash
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size) + 16);
    for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
    std::copy(hash.begin(), hash.begin() + 8, bytes.begin());
    vn::imu_t by_lcm{}, by_us{};
    ASSERT_EQ(by_lcm.decode(bytes.data(), 0, size), size);
    ASSERT_EQ(decodeImu(bytes.data(), size, by_us), size) << "trial " << trial;
    ASSERT_EQ(lcmEncoded(by_us), lcmEncoded(by_lcm)) << "trial " << trial;
    // The encoded message is the bytes decoded (every field read once, in order).
    ASSERT_TRUE(std::equal(bytes.begin(), bytes.begin() + size, lcmEncoded(by_us).begin())) << "trial " << trial;
    // Trailing bytes are not read, as by lcm-gen.
    vn::imu_t longer{};
    ASSERT_EQ(decodeImu(bytes.data(), size + 16, longer), by_lcm.decode(bytes.data(), 0, size + 16));
    ASSERT_EQ(lcmEncoded(longer), lcmEncoded(by_lcm));
  }
}

TEST(MessageDecoding, ImuShortBufferAndOtherHashAreErrorsAsForLcmGen) {
  vn::imu_t m = baseImu();
  std::vector<std::uint8_t> bytes = lcmEncoded(m);
  const int size = static_cast<int>(bytes.size());
  vn::imu_t out{};
  for (int n : {0, 7, 8, size / 2, size - 1}) {
    EXPECT_EQ(decodeImu(bytes.data(), n, out), -1) << n << " bytes";
    EXPECT_EQ(out.decode(bytes.data(), 0, n), -1) << n << " bytes";
  }
  bytes[3] ^= 0x10;  // another hash
  EXPECT_EQ(decodeImu(bytes.data(), size, out), -1);
  EXPECT_EQ(out.decode(bytes.data(), 0, size), -1);
}

// Random bytes after the hash, decoded by lcm-gen: every field an arbitrary
// bit pattern (NaNs, infinities, subnormals, any boolean byte).
template <typename Msg>
Msg lcmDecodedRandom(std::mt19937_64& rng) {
  const std::vector<std::uint8_t> hash = lcmEncoded(Msg{});
  std::vector<std::uint8_t> bytes(hash.size());
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
  std::copy(hash.begin(), hash.begin() + 8, bytes.begin());
  Msg m{};
  EXPECT_EQ(m.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  return m;
}

template <typename Msg>
void expectLcmGensBytes(int (*encode)(const Msg&, std::uint8_t*), std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 2000; ++trial) {
    const Msg m = lcmDecodedRandom<Msg>(rng);
    const std::vector<std::uint8_t> expected = lcmEncoded(m);
    // Guard bytes after the message: nothing is written past its size.
    std::vector<std::uint8_t> ours(expected.size() + 8, 0xA5);
    ASSERT_EQ(encode(m, ours.data()), static_cast<int>(expected.size())) << "trial " << trial;
    ASSERT_TRUE(std::equal(expected.begin(), expected.end(), ours.begin())) << "trial " << trial;
    for (std::size_t i = expected.size(); i < ours.size(); ++i) ASSERT_EQ(ours[i], 0xA5) << "trial " << trial;
  }
}

TEST(MessageEncoding, InsStateIsLcmGensEncodeOnRandomFields) {
  expectLcmGensBytes<vn::ins_state_t>(&encodeInsState, 7);
}

TEST(MessageEncoding, HeaveIsLcmGensEncodeOnRandomFields) { expectLcmGensBytes<vn::heave_t>(&encodeHeave, 8); }

// The contiguous span is every double of the message: a value planted in each
// field through its name is found at its place in the span.
TEST(MessageEncoding, InsStateDoubleSpanIsEveryDoubleFieldInOrder) {
  vn::ins_state_t m{};
  std::vector<double*> fields;
  auto add = [&](auto& a) {
    for (auto& v : a) fields.push_back(&v);
  };
  add(m.quat_xyzw);
  add(m.ypr_deg);
  for (auto& row : m.dcm_ned_to_body) add(row);
  fields.push_back(&m.lat_deg);
  fields.push_back(&m.lon_deg);
  fields.push_back(&m.alt_m);
  add(m.pos_ecef_m);
  add(m.vel_ned_mps);
  add(m.vel_body_mps);
  add(m.vel_ecef_mps);
  add(m.accel_body_mps2);
  add(m.accel_ned_mps2);
  add(m.linear_accel_body_mps2);
  add(m.linear_accel_ned_mps2);
  add(m.angular_rate_radps);
  add(m.gyro_bias_radps);
  add(m.accel_bias_mps2);
  fields.push_back(&m.baro_bias_m);
  add(m.att_sigma_deg);
  add(m.pos_sigma_ned_m);
  add(m.vel_sigma_ned_mps);
  ASSERT_EQ(fields.size(), static_cast<std::size_t>(kInsStateDoubles));
  for (std::size_t i = 0; i < fields.size(); ++i) *fields[i] = 1000.0 + static_cast<double>(i);
  const unsigned char* span = insStateDoubleBytes(m);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    double v;
    std::memcpy(&v, span + 8 * i, sizeof v);
    EXPECT_EQ(v, 1000.0 + static_cast<double>(i)) << "double " << i;
  }
}

}  // namespace
}  // namespace vn::estimator
