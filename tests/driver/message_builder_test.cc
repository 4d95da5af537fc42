// MessageBuilder against docs/channels.md: every member of every message from
// a BinaryOutput whose every quantity has a distinct value (the expected
// values are the literals put in, member by member), the has_* flags exact,
// reused messages zeroed where a later packet lacks a field, the DCM
// transpose checked from wire bytes, and the manual's two binary examples
// from bytes to message values.
#include "vn/driver/message_builder.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "../protocol/binary_test_util.h"
#include "vn/protocol/binary_output.h"

namespace vn::driver {
namespace {

namespace bin = vn::protocol::binary;
using bin::BinaryOutput;
using bin::Group;
using bin::OutputSelection;

// Every defined field of every group (the all-fields masks of manual 4.2.2).
OutputSelection allFields() {
  OutputSelection s;
  s.fields = {0x7FFF, 0x03FF, 0x07FF, 0xFFFF, 0x11FE, 0x07FF};
  return s;
}

// Distinct values for every quantity; the expectations below repeat these literals.
std::unique_ptr<BinaryOutput> distinctOutput() {
  auto o = std::make_unique<BinaryOutput>();
  o->time.startup_ns = 1'000'000'001;
  o->time.gps_ns = 1'400'000'000'000'000'002;
  o->time.gps_tow_ns = 300'000'000'003;
  o->time.gps_week = 2304;
  o->time.sync_in_ns = 5'000'005;
  o->time.gps_pps_ns = 6'000'006;
  o->time.utc = {25, 7, 14, 11, 42, 59, 876};
  o->time.sync_in_count = 4'000'000'007u;  // above INT32_MAX: must survive as int64
  o->time.sync_out_count = 8;
  o->time.status.raw = 0x07;

  o->imu.status.raw = 0x1234;
  o->imu.uncomp_mag = {0.11f, 0.12f, 0.13f};
  o->imu.uncomp_accel = {1.21f, 1.22f, -9.23f};
  o->imu.uncomp_gyro = {0.031f, 0.032f, 0.033f};
  o->imu.temperature = 24.5f;
  o->imu.pressure = 101.25f;
  o->imu.delta_time = 0.00125f;
  o->imu.delta_theta = {0.41f, 0.42f, 0.43f};
  o->imu.delta_vel = {0.051f, 0.052f, -0.053f};
  o->imu.mag = {0.61f, 0.62f, 0.63f};
  o->imu.accel = {1.71f, 1.72f, -9.73f};
  o->imu.angular_rate = {0.081f, 0.082f, 0.083f};

  o->gnss.utc = {26, 12, 31, 23, 59, 60, 999};
  o->gnss.tow_ns = 86'400'000'000'011;
  o->gnss.week = 2305;
  o->gnss.num_sats = 13;
  o->gnss.fix = bin::GnssFix::k3D;
  o->gnss.pos_lla = {37.123456789012, -122.987654321098, 14.5};
  o->gnss.pos_ecef = {-2'700'000.25, -4'290'000.5, 3'860'000.75};
  o->gnss.vel_ned = {1.5f, -2.5f, 0.25f};
  o->gnss.vel_ecef = {3.5f, -4.5f, 0.75f};
  o->gnss.pos_u = {1.25f, 1.5f, 2.75f};
  o->gnss.vel_u = 0.125f;
  o->gnss.time_u = 2.5e-8f;
  o->gnss.time_info.status.raw = 0x03;
  o->gnss.time_info.leap_seconds = 18;
  o->gnss.dop = {2.1f, 2.2f, 2.3f, 2.4f, 2.5f, 2.6f, 2.7f};
  o->gnss.sat_info.num_sats = 2;
  o->gnss.sat_info.sats[0] = {0, 17, 0x3F, 45, 7, 63, 271};
  o->gnss.sat_info.sats[1] = {6, 22, 0x11, 31, 4, -5, -90};
  o->gnss.raw_meas.tow = 345'678.125;
  o->gnss.raw_meas.week = 2306;
  o->gnss.raw_meas.num_sats = 2;
  o->gnss.raw_meas.sats[0] = {0, 5, 1, 1, 0, 42, 0x01FF, 21'000'123.5, 110'000'456.25, -1234.5f};
  o->gnss.raw_meas.sats[1] = {6, 9, 2, 3, -7, 38, 0x001A, 22'000'321.75, 120'000'654.5, 2345.25f};

  o->attitude.ypr = {123.5f, -12.25f, 3.125f};
  o->attitude.quaternion.coeffs() << 0.1f, 0.2f, 0.3f, 0.9f;  // x, y, z, w
  // Column-major storage, as on the wire: data()[k] is wire element k.
  for (int k = 0; k < 9; ++k) o->attitude.dcm.data()[k] = 10.0f + static_cast<float>(k);
  o->attitude.mag_ned = {0.21f, 0.05f, 0.43f};
  o->attitude.accel_ned = {0.01f, 0.02f, -9.79f};
  o->attitude.linear_accel_body = {0.31f, 0.32f, 0.33f};
  o->attitude.linear_accel_ned = {0.34f, 0.35f, 0.36f};
  o->attitude.ypr_u = {0.5f, 0.05f, 0.06f};
  o->attitude.heave = {0.75f, -0.125f, 0.625f};

  o->ins.status.raw = 0x0006;
  o->ins.pos_lla = {37.5, -122.25, 20.125};
  o->ins.pos_ecef = {-2'700'100.5, -4'290'200.25, 3'860'300.125};
  o->ins.vel_body = {4.1f, 4.2f, 4.3f};
  o->ins.vel_ned = {5.1f, 5.2f, 5.3f};
  o->ins.vel_ecef = {6.1f, 6.2f, 6.3f};
  o->ins.mag_ecef = {0.71f, 0.72f, 0.73f};
  o->ins.accel_ecef = {8.1f, 8.2f, 8.3f};
  o->ins.linear_accel_ecef = {0.91f, 0.92f, 0.93f};
  o->ins.pos_u = 1.75f;
  o->ins.vel_u = 0.0625f;
  return o;
}

void expectTimeFull(const vn::device_time_t& t) {
  EXPECT_EQ(t.binary_output, 2);
  EXPECT_EQ(t.has_time_startup, 1);
  EXPECT_EQ(t.time_startup_ns, 1'000'000'001);
  EXPECT_EQ(t.has_time_gps, 1);
  EXPECT_EQ(t.time_gps_ns, 1'400'000'000'000'000'002);
  EXPECT_EQ(t.has_gps_tow, 1);
  EXPECT_EQ(t.gps_tow_ns, 300'000'000'003);
  EXPECT_EQ(t.has_gps_week, 1);
  EXPECT_EQ(t.gps_week, 2304);
  EXPECT_EQ(t.has_time_sync_in, 1);
  EXPECT_EQ(t.time_sync_in_ns, 5'000'005);
  EXPECT_EQ(t.has_time_pps, 1);
  EXPECT_EQ(t.time_pps_ns, 6'000'006);
  EXPECT_EQ(t.has_time_utc, 1);
  EXPECT_EQ(t.time_utc.year, 2025);  // the wire's 25 is an offset from 2000
  EXPECT_EQ(t.time_utc.month, 7);
  EXPECT_EQ(t.time_utc.day, 14);
  EXPECT_EQ(t.time_utc.hour, 11);
  EXPECT_EQ(t.time_utc.minute, 42);
  EXPECT_EQ(t.time_utc.second, 59);
  EXPECT_EQ(t.time_utc.millisecond, 876);
  EXPECT_EQ(t.has_sync_in_count, 1);
  EXPECT_EQ(t.sync_in_count, 4'000'000'007);
  EXPECT_EQ(t.has_sync_out_count, 1);
  EXPECT_EQ(t.sync_out_count, 8);
  EXPECT_EQ(t.has_time_status, 1);
  EXPECT_EQ(t.time_status, 0x07);
}

template <class T, std::size_t N>
std::vector<T> v(const T (&a)[N]) {
  return std::vector<T>(a, a + N);
}
using F = std::vector<float>;
using D = std::vector<double>;

class MessageBuilderTest : public ::testing::Test {
 protected:
  std::unique_ptr<BinaryOutput> out = distinctOutput();
  MessageBuilder builder{MessageBuilderOptions{2, vn::imu_t::DELTA_FRAME_NED}};
};

TEST_F(MessageBuilderTest, AllFieldsMakeEveryMessage) {
  out->present = allFields();
  MessageSet made = builder.build(*out, 1'765'000'000'123'456);
  for (Message m : {Message::kImu, Message::kGnss, Message::kGnssSatInfo, Message::kGnssRaw, Message::kIns,
                    Message::kTiming})
    EXPECT_TRUE(made.has(m)) << static_cast<int>(m);
  EXPECT_EQ(made.bits, 0x3F);
  EXPECT_EQ(builder.timing().utime, 1'765'000'000'123'456);
  expectTimeFull(builder.timing().time);
}

TEST_F(MessageBuilderTest, ImuEveryMember) {
  out->present = allFields();
  builder.build(*out, 77);
  const vn::imu_t& m = builder.imu();
  EXPECT_EQ(m.utime, 77);
  expectTimeFull(m.time);
  EXPECT_EQ(m.has_imu_status, 1);
  EXPECT_EQ(m.imu_status, 0x1234);
  EXPECT_EQ(m.has_uncomp_mag, 1);
  EXPECT_EQ(v(m.uncomp_mag_gauss), (F{0.11f, 0.12f, 0.13f}));
  EXPECT_EQ(m.has_uncomp_accel, 1);
  EXPECT_EQ(v(m.uncomp_accel_mps2), (F{1.21f, 1.22f, -9.23f}));
  EXPECT_EQ(m.has_uncomp_gyro, 1);
  EXPECT_EQ(v(m.uncomp_gyro_radps), (F{0.031f, 0.032f, 0.033f}));
  EXPECT_EQ(m.has_temp, 1);
  EXPECT_EQ(m.temp_c, 24.5f);
  EXPECT_EQ(m.has_pres, 1);
  EXPECT_EQ(m.pres_kpa, 101.25f);
  EXPECT_EQ(m.has_delta_time, 1);
  EXPECT_EQ(m.delta_time_s, 0.00125f);
  EXPECT_EQ(m.has_delta_theta, 1);
  EXPECT_EQ(v(m.delta_theta_deg), (F{0.41f, 0.42f, 0.43f}));
  EXPECT_EQ(m.has_delta_vel, 1);
  EXPECT_EQ(v(m.delta_vel_mps), (F{0.051f, 0.052f, -0.053f}));
  EXPECT_EQ(m.delta_frame, vn::imu_t::DELTA_FRAME_NED);
  EXPECT_EQ(m.has_mag, 1);
  EXPECT_EQ(v(m.mag_gauss), (F{0.61f, 0.62f, 0.63f}));
  EXPECT_EQ(m.has_accel, 1);
  EXPECT_EQ(v(m.accel_mps2), (F{1.71f, 1.72f, -9.73f}));
  EXPECT_EQ(m.has_angular_rate, 1);
  EXPECT_EQ(v(m.angular_rate_radps), (F{0.081f, 0.082f, 0.083f}));
}

TEST_F(MessageBuilderTest, GnssEveryMember) {
  out->present = allFields();
  builder.build(*out, 78);
  const vn::gnss_t& m = builder.gnss();
  EXPECT_EQ(m.utime, 78);
  expectTimeFull(m.time);
  EXPECT_EQ(m.has_utc, 1);
  EXPECT_EQ(m.utc.year, 2026);
  EXPECT_EQ(m.utc.month, 12);
  EXPECT_EQ(m.utc.day, 31);
  EXPECT_EQ(m.utc.hour, 23);
  EXPECT_EQ(m.utc.minute, 59);
  EXPECT_EQ(m.utc.second, 60);
  EXPECT_EQ(m.utc.millisecond, 999);
  EXPECT_EQ(m.has_tow, 1);
  EXPECT_EQ(m.tow_ns, 86'400'000'000'011);
  EXPECT_EQ(m.has_week, 1);
  EXPECT_EQ(m.week, 2305);
  EXPECT_EQ(m.has_num_sats, 1);
  EXPECT_EQ(m.num_sats, 13);
  EXPECT_EQ(m.has_fix, 1);
  EXPECT_EQ(m.fix, vn::gnss_t::FIX_3D);
  EXPECT_EQ(m.has_pos_lla, 1);
  EXPECT_EQ(m.lat_deg, 37.123456789012);
  EXPECT_EQ(m.lon_deg, -122.987654321098);
  EXPECT_EQ(m.alt_m, 14.5);
  EXPECT_EQ(m.has_pos_ecef, 1);
  EXPECT_EQ(v(m.pos_ecef_m), (D{-2'700'000.25, -4'290'000.5, 3'860'000.75}));
  EXPECT_EQ(m.has_vel_ned, 1);
  EXPECT_EQ(v(m.vel_ned_mps), (F{1.5f, -2.5f, 0.25f}));
  EXPECT_EQ(m.has_vel_ecef, 1);
  EXPECT_EQ(v(m.vel_ecef_mps), (F{3.5f, -4.5f, 0.75f}));
  EXPECT_EQ(m.has_pos_u, 1);
  EXPECT_EQ(v(m.pos_u_ned_m), (F{1.25f, 1.5f, 2.75f}));
  EXPECT_EQ(m.has_vel_u, 1);
  EXPECT_EQ(m.vel_u_mps, 0.125f);
  EXPECT_EQ(m.has_time_u, 1);
  EXPECT_EQ(m.time_u_s, 2.5e-8f);
  EXPECT_EQ(m.has_time_info, 1);
  EXPECT_EQ(m.time_info_status, vn::gnss_t::TIME_INFO_TIME_OK | vn::gnss_t::TIME_INFO_DATE_OK);
  EXPECT_EQ(m.leap_seconds, 18);
  EXPECT_EQ(m.has_dop, 1);
  EXPECT_EQ(m.gdop, 2.1f);
  EXPECT_EQ(m.pdop, 2.2f);
  EXPECT_EQ(m.tdop, 2.3f);
  EXPECT_EQ(m.vdop, 2.4f);
  EXPECT_EQ(m.hdop, 2.5f);
  EXPECT_EQ(m.ndop, 2.6f);
  EXPECT_EQ(m.edop, 2.7f);
}

TEST_F(MessageBuilderTest, SatInfoEveryMember) {
  out->present = allFields();
  builder.build(*out, 79);
  const vn::gnss_sat_info_t& m = builder.gnssSatInfo();
  EXPECT_EQ(m.utime, 79);
  expectTimeFull(m.time);
  ASSERT_EQ(m.num_sats, 2);
  ASSERT_EQ(m.sats.size(), 2u);
  EXPECT_EQ(m.sats[0].sys, vn::gnss_sat_t::SYS_GPS);
  EXPECT_EQ(m.sats[0].sv_id, 17);
  EXPECT_EQ(m.sats[0].flags, 0x3F);
  EXPECT_EQ(m.sats[0].cno_dbhz, 45);
  EXPECT_EQ(m.sats[0].quality, 7);
  EXPECT_EQ(m.sats[0].elevation_deg, 63);
  EXPECT_EQ(m.sats[0].azimuth_deg, 271);
  EXPECT_EQ(m.sats[1].sys, vn::gnss_sat_t::SYS_GLONASS);
  EXPECT_EQ(m.sats[1].sv_id, 22);
  EXPECT_EQ(m.sats[1].flags, vn::gnss_sat_t::FLAG_HEALTHY | vn::gnss_sat_t::FLAG_USED_FOR_NAV);
  EXPECT_EQ(m.sats[1].cno_dbhz, 31);
  EXPECT_EQ(m.sats[1].quality, vn::gnss_sat_t::QUALITY_CODE_LOCKED);
  EXPECT_EQ(m.sats[1].elevation_deg, -5);
  EXPECT_EQ(m.sats[1].azimuth_deg, -90);
}

TEST_F(MessageBuilderTest, RawMeasEveryMember) {
  out->present = allFields();
  builder.build(*out, 80);
  const vn::gnss_raw_t& m = builder.gnssRaw();
  EXPECT_EQ(m.utime, 80);
  expectTimeFull(m.time);
  EXPECT_EQ(m.tow_s, 345'678.125);
  EXPECT_EQ(m.week, 2306);
  ASSERT_EQ(m.num_sats, 2);
  ASSERT_EQ(m.sats.size(), 2u);
  const vn::gnss_raw_sat_t& a = m.sats[0];
  EXPECT_EQ(a.sys, vn::gnss_raw_sat_t::SYS_GPS);
  EXPECT_EQ(a.sv_id, 5);
  EXPECT_EQ(a.freq, vn::gnss_raw_sat_t::FREQ_L1);
  EXPECT_EQ(a.chan, vn::gnss_raw_sat_t::CHAN_CA);
  EXPECT_EQ(a.slot, 0);
  EXPECT_EQ(a.cno_dbhz, 42);
  EXPECT_EQ(a.flags, 0x01FF);
  EXPECT_EQ(a.pseudorange_m, 21'000'123.5);
  EXPECT_EQ(a.carrier_phase_cycles, 110'000'456.25);
  EXPECT_EQ(a.doppler_hz, -1234.5f);
  const vn::gnss_raw_sat_t& b = m.sats[1];
  EXPECT_EQ(b.sys, vn::gnss_raw_sat_t::SYS_GLONASS);
  EXPECT_EQ(b.sv_id, 9);
  EXPECT_EQ(b.freq, vn::gnss_raw_sat_t::FREQ_L2);
  EXPECT_EQ(b.chan, vn::gnss_raw_sat_t::CHAN_Y);
  EXPECT_EQ(b.slot, -7);
  EXPECT_EQ(b.cno_dbhz, 38);
  EXPECT_EQ(b.flags, vn::gnss_raw_sat_t::FLAG_TRACKING | vn::gnss_raw_sat_t::FLAG_CODE_LOCK |
                         vn::gnss_raw_sat_t::FLAG_PHASE_LOCK);
  EXPECT_EQ(b.pseudorange_m, 22'000'321.75);
  EXPECT_EQ(b.carrier_phase_cycles, 120'000'654.5);
  EXPECT_EQ(b.doppler_hz, 2345.25f);
}

TEST_F(MessageBuilderTest, InsEveryMember) {
  out->present = allFields();
  builder.build(*out, 81);
  const vn::ins_t& m = builder.ins();
  EXPECT_EQ(m.utime, 81);
  expectTimeFull(m.time);
  EXPECT_EQ(m.has_ins_status, 1);
  EXPECT_EQ(m.ins_status, vn::ins_t::INS_MODE_TRACKING | vn::ins_t::INS_GNSS_FIX);
  EXPECT_EQ(m.has_ypr, 1);
  EXPECT_EQ(v(m.ypr_deg), (F{123.5f, -12.25f, 3.125f}));
  EXPECT_EQ(m.has_quat, 1);
  EXPECT_EQ(v(m.quat_xyzw), (F{0.1f, 0.2f, 0.3f, 0.9f}));
  EXPECT_EQ(m.has_dcm, 1);
  // channels.md: wire dcm[k] (column-major) is [k % 3][k / 3]; wire k holds 10 + k.
  EXPECT_EQ(v(m.dcm_ned_to_body[0]), (F{10, 13, 16}));
  EXPECT_EQ(v(m.dcm_ned_to_body[1]), (F{11, 14, 17}));
  EXPECT_EQ(v(m.dcm_ned_to_body[2]), (F{12, 15, 18}));
  EXPECT_EQ(m.has_mag_ned, 1);
  EXPECT_EQ(v(m.mag_ned_gauss), (F{0.21f, 0.05f, 0.43f}));
  EXPECT_EQ(m.has_accel_ned, 1);
  EXPECT_EQ(v(m.accel_ned_mps2), (F{0.01f, 0.02f, -9.79f}));
  EXPECT_EQ(m.has_linear_accel_body, 1);
  EXPECT_EQ(v(m.linear_accel_body_mps2), (F{0.31f, 0.32f, 0.33f}));
  EXPECT_EQ(m.has_linear_accel_ned, 1);
  EXPECT_EQ(v(m.linear_accel_ned_mps2), (F{0.34f, 0.35f, 0.36f}));
  EXPECT_EQ(m.has_ypr_u, 1);
  EXPECT_EQ(v(m.ypr_u_deg), (F{0.5f, 0.05f, 0.06f}));
  EXPECT_EQ(m.has_heave, 1);
  EXPECT_EQ(m.heave_m, 0.75f);
  EXPECT_EQ(m.heave_rate_mps, -0.125f);
  EXPECT_EQ(m.delayed_heave_m, 0.625f);
  EXPECT_EQ(m.has_pos_lla, 1);
  EXPECT_EQ(m.lat_deg, 37.5);
  EXPECT_EQ(m.lon_deg, -122.25);
  EXPECT_EQ(m.alt_m, 20.125);
  EXPECT_EQ(m.has_pos_ecef, 1);
  EXPECT_EQ(v(m.pos_ecef_m), (D{-2'700'100.5, -4'290'200.25, 3'860'300.125}));
  EXPECT_EQ(m.has_vel_body, 1);
  EXPECT_EQ(v(m.vel_body_mps), (F{4.1f, 4.2f, 4.3f}));
  EXPECT_EQ(m.has_vel_ned, 1);
  EXPECT_EQ(v(m.vel_ned_mps), (F{5.1f, 5.2f, 5.3f}));
  EXPECT_EQ(m.has_vel_ecef, 1);
  EXPECT_EQ(v(m.vel_ecef_mps), (F{6.1f, 6.2f, 6.3f}));
  EXPECT_EQ(m.has_mag_ecef, 1);
  EXPECT_EQ(v(m.mag_ecef_gauss), (F{0.71f, 0.72f, 0.73f}));
  EXPECT_EQ(m.has_accel_ecef, 1);
  EXPECT_EQ(v(m.accel_ecef_mps2), (F{8.1f, 8.2f, 8.3f}));
  EXPECT_EQ(m.has_linear_accel_ecef, 1);
  EXPECT_EQ(v(m.linear_accel_ecef_mps2), (F{0.91f, 0.92f, 0.93f}));
  EXPECT_EQ(m.has_pos_u, 1);
  EXPECT_EQ(m.pos_u_m, 1.75f);
  EXPECT_EQ(m.has_vel_u, 1);
  EXPECT_EQ(m.vel_u_mps, 0.0625f);
}

// Encodes a message and counts its bytes: a reused message whose absent
// blocks read anything but 0 would differ from a fresh zeroed one.
template <class M>
std::vector<std::uint8_t> bytesOf(const M& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  return b;
}

TEST_F(MessageBuilderTest, ReusedMessagesZeroWhatTheNextPacketLacks) {
  out->present = allFields();
  builder.build(*out, 1);
  // Next packet: Common Ypr + Common Imu + Common TimeStartup only.
  OutputSelection s;
  s.set(Group::kCommon, bin::common::kYawPitchRoll)
      .set(Group::kCommon, bin::common::kImu)
      .set(Group::kCommon, bin::common::kTimeStartup);
  out->present = s;
  MessageSet made = builder.build(*out, 2);
  EXPECT_EQ(made, MessageSet{}.add(Message::kImu).add(Message::kIns).add(Message::kTiming));

  vn::ins_t ins{};
  ins.utime = 2;
  ins.time.binary_output = 2;
  ins.time.has_time_startup = 1;
  ins.time.time_startup_ns = 1'000'000'001;
  ins.has_ypr = 1;
  ins.ypr_deg[0] = 123.5f;
  ins.ypr_deg[1] = -12.25f;
  ins.ypr_deg[2] = 3.125f;
  EXPECT_EQ(bytesOf(builder.ins()), bytesOf(ins));

  vn::imu_t imu{};
  imu.utime = 2;
  imu.time = ins.time;
  imu.has_uncomp_accel = 1;
  imu.uncomp_accel_mps2[0] = 1.21f;
  imu.uncomp_accel_mps2[1] = 1.22f;
  imu.uncomp_accel_mps2[2] = -9.23f;
  imu.has_uncomp_gyro = 1;
  imu.uncomp_gyro_radps[0] = 0.031f;
  imu.uncomp_gyro_radps[1] = 0.032f;
  imu.uncomp_gyro_radps[2] = 0.033f;
  imu.delta_frame = vn::imu_t::DELTA_FRAME_NED;
  EXPECT_EQ(bytesOf(builder.imu()), bytesOf(imu));
}

TEST_F(MessageBuilderTest, CommonFieldsFillTheMembersOfTheirQuantities) {
  OutputSelection s;
  for (int bit = 0; bit <= 14; ++bit) s.set(Group::kCommon, bit);
  out->present = s;
  MessageSet made = builder.build(*out, 3);
  EXPECT_EQ(made, MessageSet{}.add(Message::kImu).add(Message::kIns).add(Message::kTiming));
  const vn::device_time_t& t = builder.timing().time;
  EXPECT_EQ(t.has_time_startup, 1);
  EXPECT_EQ(t.has_time_gps, 1);
  EXPECT_EQ(t.has_time_sync_in, 1);
  EXPECT_EQ(t.has_sync_in_count, 1);
  EXPECT_EQ(t.has_time_pps, 1);
  EXPECT_EQ(t.time_pps_ns, 6'000'006);
  EXPECT_EQ(t.has_gps_tow, 0);
  EXPECT_EQ(t.gps_tow_ns, 0);
  EXPECT_EQ(t.has_gps_week, 0);
  EXPECT_EQ(t.has_time_utc, 0);
  EXPECT_EQ(t.time_utc.year, 0);
  EXPECT_EQ(t.has_sync_out_count, 0);
  EXPECT_EQ(t.has_time_status, 0);

  const vn::imu_t& imu = builder.imu();
  EXPECT_EQ(imu.has_imu_status, 0);
  EXPECT_EQ(imu.has_uncomp_mag, 0);
  EXPECT_EQ(imu.uncomp_mag_gauss[0], 0.0f);
  EXPECT_EQ(imu.has_uncomp_accel, 1);
  EXPECT_EQ(imu.has_uncomp_gyro, 1);
  EXPECT_EQ(imu.has_temp, 1);
  EXPECT_EQ(imu.has_pres, 1);
  EXPECT_EQ(imu.has_mag, 1);
  EXPECT_EQ(imu.has_delta_time, 1);
  EXPECT_EQ(imu.has_delta_theta, 1);
  EXPECT_EQ(imu.has_delta_vel, 1);
  EXPECT_EQ(imu.has_accel, 1);
  EXPECT_EQ(imu.has_angular_rate, 1);
  EXPECT_EQ(imu.angular_rate_radps[2], 0.083f);

  const vn::ins_t& ins = builder.ins();
  EXPECT_EQ(ins.has_ins_status, 1);
  EXPECT_EQ(ins.has_ypr, 1);
  EXPECT_EQ(ins.has_quat, 1);
  EXPECT_EQ(ins.has_pos_lla, 1);
  EXPECT_EQ(ins.lat_deg, 37.5);
  EXPECT_EQ(ins.has_vel_ned, 1);
  EXPECT_EQ(ins.has_dcm, 0);
  EXPECT_EQ(ins.dcm_ned_to_body[0][0], 0.0f);
  EXPECT_EQ(ins.has_heave, 0);
  EXPECT_EQ(ins.has_pos_ecef, 0);
  EXPECT_EQ(ins.has_vel_body, 0);
  EXPECT_EQ(ins.has_pos_u, 0);
}

TEST_F(MessageBuilderTest, EachGroupMakesOnlyItsMessages) {
  struct Case {
    Group group;
    int bit;
    MessageSet expected;
  };
  const Case cases[] = {
      {Group::kTime, bin::time::kGpsWeek, MessageSet{}.add(Message::kTiming)},
      {Group::kCommon, bin::common::kSyncInCnt, MessageSet{}.add(Message::kTiming)},
      {Group::kImu, bin::imu::kImuStatus, MessageSet{}.add(Message::kImu)},
      {Group::kCommon, bin::common::kAccel, MessageSet{}.add(Message::kImu)},
      {Group::kGnss, bin::gnss::kFix, MessageSet{}.add(Message::kGnss)},
      {Group::kGnss, bin::gnss::kSatInfo, MessageSet{}.add(Message::kGnssSatInfo)},
      {Group::kGnss, bin::gnss::kRawMeas, MessageSet{}.add(Message::kGnssRaw)},
      {Group::kAttitude, bin::attitude::kHeave, MessageSet{}.add(Message::kIns)},
      {Group::kIns, bin::ins::kVelU, MessageSet{}.add(Message::kIns)},
      {Group::kCommon, bin::common::kPosition, MessageSet{}.add(Message::kIns)},
  };
  for (const Case& c : cases) {
    out->present = OutputSelection{}.set(c.group, c.bit);
    EXPECT_EQ(builder.build(*out, 4), c.expected) << static_cast<int>(c.group) << " bit " << c.bit;
  }
  // Without a time field the nested block is all absent and 0.
  out->present = OutputSelection{}.set(Group::kImu, bin::imu::kTemp);
  builder.build(*out, 5);
  EXPECT_EQ(builder.imu().time.has_time_startup, 0);
  EXPECT_EQ(builder.imu().time.time_startup_ns, 0);
  EXPECT_EQ(builder.imu().temp_c, 24.5f);
}

TEST_F(MessageBuilderTest, SatelliteVectorsFollowTheCountWithoutReallocating) {
  out->present = OutputSelection{}.set(Group::kGnss, bin::gnss::kSatInfo).set(Group::kGnss, bin::gnss::kRawMeas);
  out->gnss.sat_info.num_sats = 255;
  out->gnss.raw_meas.num_sats = 255;
  builder.build(*out, 6);
  const auto* sat_data = builder.gnssSatInfo().sats.data();
  const auto* raw_data = builder.gnssRaw().sats.data();
  EXPECT_EQ(builder.gnssSatInfo().sats.size(), 255u);
  EXPECT_EQ(builder.gnssRaw().sats.size(), 255u);
  out->gnss.sat_info.num_sats = 0;
  out->gnss.raw_meas.num_sats = 3;
  builder.build(*out, 7);
  EXPECT_EQ(builder.gnssSatInfo().num_sats, 0);
  EXPECT_TRUE(builder.gnssSatInfo().sats.empty());
  EXPECT_EQ(builder.gnssRaw().sats.size(), 3u);
  out->gnss.sat_info.num_sats = 255;
  builder.build(*out, 8);
  EXPECT_EQ(builder.gnssSatInfo().sats.data(), sat_data);
  EXPECT_EQ(builder.gnssRaw().sats.data(), raw_data);
  // Encodable: the count matches the vector (lcm-gen does not check).
  EXPECT_GT(bytesOf(builder.gnssSatInfo()).size(), 255u * 8u);
}

// Every field through the wire: encodePacket -> decodePacket -> build gives
// the same member values as the literals put in (floats and doubles travel
// bit-exact).
TEST_F(MessageBuilderTest, EveryFieldThroughTheWire) {
  std::vector<std::uint8_t> buf(bin::kMaxPacketSize);
  auto n = bin::encodePacket(allFields(), *out, buf);
  ASSERT_TRUE(n.ok()) << n.message();
  auto decoded = std::make_unique<BinaryOutput>();
  ASSERT_TRUE(bin::decodePacket(std::span(buf).first(*n), *decoded).ok());
  EXPECT_EQ(builder.build(*decoded, 12).bits, 0x3F);
  expectTimeFull(builder.imu().time);
  EXPECT_EQ(v(builder.imu().delta_vel_mps), (F{0.051f, 0.052f, -0.053f}));
  EXPECT_EQ(builder.gnss().lon_deg, -122.987654321098);
  EXPECT_EQ(builder.gnss().edop, 2.7f);
  EXPECT_EQ(builder.gnssSatInfo().sats[1].azimuth_deg, -90);
  EXPECT_EQ(builder.gnssRaw().sats[1].slot, -7);
  EXPECT_EQ(builder.gnssRaw().sats[0].carrier_phase_cycles, 110'000'456.25);
  EXPECT_EQ(v(builder.ins().dcm_ned_to_body[0]), (F{10, 13, 16}));
  EXPECT_EQ(builder.ins().delayed_heave_m, 0.625f);
  EXPECT_EQ(builder.ins().vel_u_mps, 0.0625f);
}

// The DCM transpose from wire bytes: Attitude group (bit 4 of the group
// byte), field Dcm (bit 3), nine floats 1..9 in wire order.
TEST(MessageBuilderBytes, DcmWireOrderIsColumnMajor) {
  std::vector<std::uint8_t> payload;
  for (int k = 0; k < 9; ++k) {
    float f = static_cast<float>(k + 1);
    std::uint8_t b[4];
    std::memcpy(b, &f, 4);  // little-endian host, as the wire
    payload.insert(payload.end(), b, b + 4);
  }
  auto packet = vn::protocol::binary::testing::framePacket({0x10, 0x08, 0x00}, payload);
  auto out = std::make_unique<BinaryOutput>();
  ASSERT_TRUE(decodePacket(packet, *out).ok());
  MessageBuilder builder;
  EXPECT_EQ(builder.build(*out, 9), MessageSet{}.add(Message::kIns));
  const vn::ins_t& m = builder.ins();
  EXPECT_EQ(m.has_dcm, 1);
  EXPECT_EQ(v(m.dcm_ned_to_body[0]), (F{1, 4, 7}));
  EXPECT_EQ(v(m.dcm_ned_to_body[1]), (F{2, 5, 8}));
  EXPECT_EQ(v(m.dcm_ned_to_body[2]), (F{3, 6, 9}));
  EXPECT_EQ(m.has_ypr, 0);
  EXPECT_EQ(builder.options().binary_output, 0);
  EXPECT_EQ(m.time.binary_output, 0);
}

// Manual 4.3.7 example case 1, byte for byte: Common YawPitchRoll only.
TEST(MessageBuilderBytes, ManualExample1) {
  const std::vector<std::uint8_t> bytes = {0xFA, 0x01, 0x08, 0x00, 0x93, 0x50, 0x2E, 0x42, 0x83,
                                           0x3E, 0xF1, 0x3F, 0x48, 0xB5, 0x04, 0xBB, 0x92, 0x88};
  auto out = std::make_unique<BinaryOutput>();
  ASSERT_TRUE(decodePacket(bytes, *out).ok());
  MessageBuilder builder;
  EXPECT_EQ(builder.build(*out, 10), MessageSet{}.add(Message::kIns));
  const vn::ins_t& m = builder.ins();
  EXPECT_EQ(m.has_ypr, 1);
  EXPECT_EQ(m.ypr_deg[0], 43.578686f);
  EXPECT_EQ(m.ypr_deg[1], 1.8847202f);
  EXPECT_EQ(m.ypr_deg[2], -2.0249654e-3f);
  EXPECT_EQ(m.has_quat, 0);
  EXPECT_EQ(m.has_ins_status, 0);
  EXPECT_EQ(m.time.has_time_startup, 0);
}

// Manual 4.3.7 example case 2: Common Ypr and IMU Temp.  The bytes verify
// (CRC AF 1A, not the printed 0XA83A; manual-errata.md), so they are used.
TEST(MessageBuilderBytes, ManualExample2) {
  const std::vector<std::uint8_t> bytes = {0xFA, 0x05, 0x08, 0x00, 0x10, 0x00, 0xA4, 0x15, 0x02, 0x42, 0x4D, 0xDF,
                                           0xEB, 0x3F, 0xF6, 0x1A, 0x36, 0xBE, 0xBF, 0x2D, 0xA4, 0x41, 0xAF, 0x1A};
  auto out = std::make_unique<BinaryOutput>();
  ASSERT_TRUE(decodePacket(bytes, *out).ok());
  MessageBuilder builder;
  EXPECT_EQ(builder.build(*out, 11), MessageSet{}.add(Message::kIns).add(Message::kImu));
  EXPECT_EQ(builder.ins().ypr_deg[0], 32.521133f);
  EXPECT_EQ(builder.ins().ypr_deg[1], 1.8427521f);
  EXPECT_EQ(builder.ins().ypr_deg[2], -1.7783722e-1f);
  EXPECT_EQ(builder.imu().has_temp, 1);
  EXPECT_EQ(builder.imu().temp_c, 20.522337f);
  EXPECT_EQ(builder.imu().has_pres, 0);
  EXPECT_EQ(builder.imu().has_mag, 0);
  EXPECT_EQ(builder.imu().utime, 11);
  EXPECT_EQ(builder.ins().utime, 11);
}

}  // namespace
}  // namespace vn::driver
