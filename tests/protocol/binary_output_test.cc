// Typed decoding/encoding of binary output packets against the manual: the
// two printed examples (4.3.7), hand-built packets laid out from each field
// section (4.4-4.9), and the bit tables of the status fields.
#include "vn/protocol/binary_output.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "binary_test_util.h"

namespace vn::protocol::binary {
namespace {

using testing::Bytes;
using testing::framePacket;

// Manual 4.3.7 example case 1, byte for byte.
const std::vector<std::uint8_t> kExample1 = {0xFA, 0x01, 0x08, 0x00, 0x93, 0x50, 0x2E, 0x42, 0x83,
                                             0x3E, 0xF1, 0x3F, 0x48, 0xB5, 0x04, 0xBB, 0x92, 0x88};
// Manual 4.3.7 example case 2, byte for byte (the CRC bytes are AF 1A; the
// text prints 0XA83A).
const std::vector<std::uint8_t> kExample2 = {0xFA, 0x05, 0x08, 0x00, 0x10, 0x00, 0xA4, 0x15, 0x02, 0x42, 0x4D, 0xDF,
                                             0xEB, 0x3F, 0xF6, 0x1A, 0x36, 0xBE, 0xBF, 0x2D, 0xA4, 0x41, 0xAF, 0x1A};

std::vector<std::uint8_t> encode(const OutputSelection& s, const BinaryOutput& v) {
  std::vector<std::uint8_t> buf(kMaxPacketSize);
  auto n = encodePacket(s, v, buf);
  EXPECT_TRUE(n.ok()) << n.message();
  buf.resize(n.ok() ? *n : 0);
  return buf;
}

class BinaryOutputTest : public ::testing::Test {
 protected:
  std::unique_ptr<BinaryOutput> out = std::make_unique<BinaryOutput>();
};

TEST_F(BinaryOutputTest, ManualExample1DecodesToPrintedValues) {
  ASSERT_TRUE(decodePacket(kExample1, *out).ok());
  OutputSelection expected;
  expected.set(Group::kCommon, common::kYawPitchRoll);
  EXPECT_EQ(out->present, expected);
  // The printed decimals are the floats 0x422E5093, 0x3FF13E83, 0xBB04B548.
  EXPECT_EQ(out->attitude.ypr.x(), 43.578686f);
  EXPECT_EQ(out->attitude.ypr.y(), 1.8847202f);
  EXPECT_EQ(out->attitude.ypr.z(), -2.0249654e-3f);
  EXPECT_EQ(std::bit_cast<std::uint32_t>(out->attitude.ypr.x()), 0x422E5093u);
}

TEST_F(BinaryOutputTest, ManualExample1EncodesFromPrintedValues) {
  BinaryOutput v;
  v.attitude.ypr = {43.578686f, 1.8847202f, -2.0249654e-3f};
  OutputSelection s;
  s.set(Group::kCommon, common::kYawPitchRoll);
  EXPECT_EQ(encode(s, v), kExample1);
  EXPECT_EQ(packetSize(s), kExample1.size());
}

TEST_F(BinaryOutputTest, ManualExample2DecodesFromTheBytes) {
  // The bytes verify (CRC residue 0); the printed CRC 0xA83A does not, and
  // the printed roll 0XB3E361AF6 has nine digits: the bytes F6 1A 36 BE are
  // 0xBE361AF6 = -1.7783722e-1, the printed decimal (manual-errata.md).
  EXPECT_EQ(testing::referenceCrc(kExample2.data() + 1, kExample2.size() - 3), 0xAF1A);
  ASSERT_TRUE(decodePacket(kExample2, *out).ok());
  EXPECT_EQ(out->attitude.ypr.x(), 32.521133f);
  EXPECT_EQ(out->attitude.ypr.y(), 1.8427521f);
  EXPECT_EQ(out->attitude.ypr.z(), -1.7783722e-1f);
  EXPECT_EQ(std::bit_cast<std::uint32_t>(out->attitude.ypr.z()), 0xBE361AF6u);
  EXPECT_EQ(out->imu.temperature, 20.522337f);
  EXPECT_TRUE(out->present.has(Group::kImu, imu::kTemp));
}

TEST_F(BinaryOutputTest, ManualExample2EncodesFromPrintedValues) {
  BinaryOutput v;
  v.attitude.ypr = {32.521133f, 1.8427521f, -1.7783722e-1f};
  v.imu.temperature = 20.522337f;
  OutputSelection s;
  s.set(Group::kCommon, common::kYawPitchRoll).set(Group::kImu, imu::kTemp);
  EXPECT_EQ(encode(s, v), kExample2);
}

TEST_F(BinaryOutputTest, ManualExample2WithPrintedCrcIsRefused) {
  std::vector<std::uint8_t> printed = kExample2;
  printed[22] = 0xA8;
  printed[23] = 0x3A;
  Status s = decodePacket(printed, *out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("0xA83A"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("0xAF1A"), std::string::npos) << s.message();
}

// ---- every field of every group, laid out from the manual's field sections

TEST_F(BinaryOutputTest, CommonGroupAllFields) {
  Bytes b;
  b.u64(1000000001).u64(2000000002).u64(3000000003);          // TimeStartup, TimeGps, TimeSyncIn
  b.f32s({10.5f, -20.25f, 30.125f});                           // YawPitchRoll
  b.f32s({0.1f, 0.2f, 0.3f, 0.9f});                            // Quaternion, scalar last
  b.f32s({0.01f, 0.02f, 0.03f});                               // AngularRate
  b.f64s({32.95602815, -96.71424297, 171.195});                // Position (LLA)
  b.f32s({1.5f, 2.5f, -0.5f});                                 // Velocity (NED)
  b.f32s({0.1f, 0.2f, -9.8f});                                 // Accel
  b.f32s({0.11f, 0.21f, -9.81f, 0.001f, 0.002f, 0.003f});      // Imu: accel then rate
  b.f32s({0.25f, -0.05f, 0.45f, 24.5f, 101.325f});             // MagPres: mag, temp, pres
  b.f32s({0.0125f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f});       // DeltaThetaVel: dt, dtheta, dvel
  b.u16(0x0016);                                               // InsStatus
  b.u32(77);                                                   // SyncInCnt
  b.u64(123456789);                                            // TimeGpsPps
  auto packet = framePacket({0x01, 0xFF, 0x7F}, b.v);
  ASSERT_TRUE(decodePacket(packet, *out).ok()) << decodePacket(packet, *out).message();

  EXPECT_EQ(out->time.startup_ns, 1000000001u);
  EXPECT_EQ(out->time.gps_ns, 2000000002u);
  EXPECT_EQ(out->time.sync_in_ns, 3000000003u);
  EXPECT_EQ(out->attitude.ypr, Eigen::Vector3f(10.5f, -20.25f, 30.125f));
  EXPECT_EQ(out->attitude.quaternion.x(), 0.1f);
  EXPECT_EQ(out->attitude.quaternion.y(), 0.2f);
  EXPECT_EQ(out->attitude.quaternion.z(), 0.3f);
  EXPECT_EQ(out->attitude.quaternion.w(), 0.9f);
  EXPECT_EQ(out->imu.angular_rate, Eigen::Vector3f(0.01f, 0.02f, 0.03f));
  EXPECT_EQ(out->ins.pos_lla, Eigen::Vector3d(32.95602815, -96.71424297, 171.195));
  EXPECT_EQ(out->ins.vel_ned, Eigen::Vector3f(1.5f, 2.5f, -0.5f));
  EXPECT_EQ(out->imu.accel, Eigen::Vector3f(0.1f, 0.2f, -9.8f));
  EXPECT_EQ(out->imu.uncomp_accel, Eigen::Vector3f(0.11f, 0.21f, -9.81f));
  EXPECT_EQ(out->imu.uncomp_gyro, Eigen::Vector3f(0.001f, 0.002f, 0.003f));
  EXPECT_EQ(out->imu.mag, Eigen::Vector3f(0.25f, -0.05f, 0.45f));
  EXPECT_EQ(out->imu.temperature, 24.5f);
  EXPECT_EQ(out->imu.pressure, 101.325f);
  EXPECT_EQ(out->imu.delta_time, 0.0125f);
  EXPECT_EQ(out->imu.delta_theta, Eigen::Vector3f(0.4f, 0.5f, 0.6f));
  EXPECT_EQ(out->imu.delta_vel, Eigen::Vector3f(0.7f, 0.8f, 0.9f));
  EXPECT_EQ(out->ins.status.mode(), InsMode::kTracking);
  EXPECT_TRUE(out->ins.status.gnssFix());
  EXPECT_TRUE(out->ins.status.imuError());
  EXPECT_EQ(out->time.sync_in_count, 77u);
  EXPECT_EQ(out->time.gps_pps_ns, 123456789u);

  OutputSelection s;
  s.fields[0] = 0x7FFF;
  EXPECT_EQ(encode(s, *out), packet);
}

TEST_F(BinaryOutputTest, TimeGroupAllFields) {
  Bytes b;
  b.u64(11).u64(1234567890123456789ull).u64(345600000000000ull).u16(2250);  // startup, gps, tow, week
  b.u64(44).u64(55);                                                        // TimeSyncIn, TimeGpsPps
  b.s8(24).u8(12).u8(31).u8(23).u8(59).u8(58).u16(999);                     // TimeUtc
  b.u32(7).u32(8).u8(0x07);                                                 // SyncInCnt, SyncOutCnt, TimeStatus
  auto packet = framePacket({0x02, 0xFF, 0x03}, b.v);
  ASSERT_TRUE(decodePacket(packet, *out).ok());
  EXPECT_EQ(out->time.startup_ns, 11u);
  EXPECT_EQ(out->time.gps_ns, 1234567890123456789ull);
  EXPECT_EQ(out->time.gps_tow_ns, 345600000000000ull);
  EXPECT_EQ(out->time.gps_week, 2250);
  EXPECT_EQ(out->time.sync_in_ns, 44u);
  EXPECT_EQ(out->time.gps_pps_ns, 55u);
  EXPECT_EQ(out->time.utc, (TimeUtc{24, 12, 31, 23, 59, 58, 999}));
  EXPECT_EQ(out->time.sync_in_count, 7u);
  EXPECT_EQ(out->time.sync_out_count, 8u);
  EXPECT_TRUE(out->time.status.timeOk() && out->time.status.dateOk() && out->time.status.utcTimeValid());
  OutputSelection s;
  s.fields[1] = 0x03FF;
  EXPECT_EQ(encode(s, *out), packet);
}

TEST_F(BinaryOutputTest, ImuGroupAllFields) {
  Bytes b;
  b.u16(0);                                          // ImuStatus
  b.f32s({0.1f, 0.2f, 0.3f});                        // UncompMag
  b.f32s({1.1f, 1.2f, 1.3f});                        // UncompAccel
  b.f32s({2.1f, 2.2f, 2.3f});                        // UncompGyro
  b.f32(25.5f).f32(99.5f);                           // Temp, Pres
  b.f32s({0.005f, 3.1f, 3.2f, 3.3f});                // DeltaTheta: dtime, dtheta
  b.f32s({4.1f, 4.2f, 4.3f});                        // DeltaVel
  b.f32s({5.1f, 5.2f, 5.3f});                        // Mag
  b.f32s({6.1f, 6.2f, 6.3f});                        // Accel
  b.f32s({7.1f, 7.2f, 7.3f});                        // AngularRate
  auto packet = framePacket({0x04, 0xFF, 0x07}, b.v);
  ASSERT_TRUE(decodePacket(packet, *out).ok());
  EXPECT_EQ(out->imu.status.raw, 0);
  EXPECT_EQ(out->imu.uncomp_mag, Eigen::Vector3f(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(out->imu.uncomp_accel, Eigen::Vector3f(1.1f, 1.2f, 1.3f));
  EXPECT_EQ(out->imu.uncomp_gyro, Eigen::Vector3f(2.1f, 2.2f, 2.3f));
  EXPECT_EQ(out->imu.temperature, 25.5f);
  EXPECT_EQ(out->imu.pressure, 99.5f);
  EXPECT_EQ(out->imu.delta_time, 0.005f);
  EXPECT_EQ(out->imu.delta_theta, Eigen::Vector3f(3.1f, 3.2f, 3.3f));
  EXPECT_EQ(out->imu.delta_vel, Eigen::Vector3f(4.1f, 4.2f, 4.3f));
  EXPECT_EQ(out->imu.mag, Eigen::Vector3f(5.1f, 5.2f, 5.3f));
  EXPECT_EQ(out->imu.accel, Eigen::Vector3f(6.1f, 6.2f, 6.3f));
  EXPECT_EQ(out->imu.angular_rate, Eigen::Vector3f(7.1f, 7.2f, 7.3f));
  OutputSelection s;
  s.fields[2] = 0x07FF;
  EXPECT_EQ(encode(s, *out), packet);
}

TEST_F(BinaryOutputTest, GnssGroupAllFieldsWithSatellites) {
  Bytes b;
  b.s8(13).u8(6).u8(15).u8(10).u8(30).u8(45).u16(200);   // UTC
  b.u64(333811902862000ull).u16(1694).u8(9).u8(3);       // Tow, Week, NumSats, Fix (3D)
  b.f64s({32.95602815, -96.71424297, 171.195});          // PosLla
  b.f64s({-626356.433, -5320530.947, 3449961.679});      // PosEcef
  b.f32s({1.f, 2.f, 3.f}).f32s({4.f, 5.f, 6.f});         // VelNed, VelEcef
  b.f32s({2.5f, 2.6f, 4.1f}).f32(0.2f).f32(1e-8f);       // PosU, VelU, TimeU
  b.u8(0x03).s8(18);                                     // TimeInfo
  b.f32s({1.1f, 1.2f, 1.3f, 1.4f, 1.5f, 1.6f, 1.7f});    // DOP g p t v h n e
  // SatInfo: numSats 2, resv, then sys svId flags cno qi el az.
  b.u8(2).u8(0);
  b.s8(0).u8(12).u8(0x31).u8(45).u8(7).s8(60).s16(-120);
  b.s8(6).u8(3).u8(0x01).u8(30).u8(4).s8(-5).s16(359);
  // RawMeas: tow, week, numSats 1, resv, then one 28-byte element.
  b.f64(333811.9).u16(1694).u8(1).u8(0);
  b.u8(0).u8(12).u8(1).u8(1).s8(-7).u8(45).u16(0x011E).f64(21234567.125).f64(111589012.5).f32(-1234.5f);
  auto packet = framePacket({0x08, 0xFF, 0xFF, 0x01, 0x00}, b.v);
  ASSERT_TRUE(decodePacket(packet, *out).ok()) << decodePacket(packet, *out).message();
  const GnssOutputs& g = out->gnss;
  EXPECT_EQ(g.utc, (TimeUtc{13, 6, 15, 10, 30, 45, 200}));
  EXPECT_EQ(g.tow_ns, 333811902862000ull);
  EXPECT_EQ(g.week, 1694);
  EXPECT_EQ(g.num_sats, 9);
  EXPECT_EQ(g.fix, GnssFix::k3D);
  EXPECT_EQ(g.pos_lla, Eigen::Vector3d(32.95602815, -96.71424297, 171.195));
  EXPECT_EQ(g.pos_ecef, Eigen::Vector3d(-626356.433, -5320530.947, 3449961.679));
  EXPECT_EQ(g.vel_ned, Eigen::Vector3f(1.f, 2.f, 3.f));
  EXPECT_EQ(g.vel_ecef, Eigen::Vector3f(4.f, 5.f, 6.f));
  EXPECT_EQ(g.pos_u, Eigen::Vector3f(2.5f, 2.6f, 4.1f));
  EXPECT_EQ(g.vel_u, 0.2f);
  EXPECT_EQ(g.time_u, 1e-8f);
  EXPECT_TRUE(g.time_info.status.timeOk());
  EXPECT_TRUE(g.time_info.status.dateOk());
  EXPECT_FALSE(g.time_info.status.utcTimeValid());
  EXPECT_EQ(g.time_info.leap_seconds, 18);
  EXPECT_EQ(g.dop, (Dop{1.1f, 1.2f, 1.3f, 1.4f, 1.5f, 1.6f, 1.7f}));
  ASSERT_EQ(g.sat_info.num_sats, 2);
  EXPECT_EQ(g.sat_info.sats[0], (SatInfoElement{0, 12, 0x31, 45, 7, 60, -120}));
  EXPECT_EQ(g.sat_info.sats[1], (SatInfoElement{6, 3, 0x01, 30, 4, -5, 359}));
  EXPECT_TRUE(g.sat_info.sats[0].flags & SatInfoElement::kUsedForNavigation);
  EXPECT_TRUE(g.sat_info.sats[0].flags & SatInfoElement::kAzimuthElevationValid);
  EXPECT_EQ(g.raw_meas.tow, 333811.9);
  EXPECT_EQ(g.raw_meas.week, 1694);
  ASSERT_EQ(g.raw_meas.num_sats, 1);
  EXPECT_EQ(g.raw_meas.sats[0], (SatRawElement{0, 12, 1, 1, -7, 45, 0x011E, 21234567.125, 111589012.5, -1234.5f}));
  EXPECT_TRUE(g.raw_meas.sats[0].flags & SatRawElement::kPseudorangeSmoothed);
  EXPECT_TRUE(g.raw_meas.sats[0].flags & SatRawElement::kCodeLock);
  OutputSelection s;
  s.fields[3] = 0xFFFF;
  EXPECT_EQ(encode(s, *out), packet);
  EXPECT_EQ(packet.size(), packetSize(s, 0) + 2 * 8 + 28);
}

TEST_F(BinaryOutputTest, AttitudeGroupAllFields) {
  Bytes b;
  b.f32s({90.f, 10.f, -5.f});                                      // YawPitchRoll
  b.f32s({0.f, 0.f, 0.70710678f, 0.70710678f});                    // Quaternion
  b.f32s({1.f, 2.f, 3.f, 4.f, 5.f, 6.f, 7.f, 8.f, 9.f});           // DCM, column major
  b.f32s({0.2f, 0.01f, 0.4f}).f32s({0.1f, 0.f, 9.8f});             // MagNed, AccelNed
  b.f32s({0.3f, 0.4f, 0.5f}).f32s({0.6f, 0.7f, 0.8f});             // LinearAccelBody, LinearAccelNed
  b.f32s({0.5f, 0.1f, 0.1f});                                      // YprU
  b.f32s({0.25f, -0.5f, 0.125f});                                  // Heave
  // Bits 1-8 and 12.
  auto packet = framePacket({0x10, 0xFE, 0x11}, b.v);
  ASSERT_TRUE(decodePacket(packet, *out).ok());
  const AttitudeOutputs& a = out->attitude;
  EXPECT_EQ(a.ypr, Eigen::Vector3f(90.f, 10.f, -5.f));
  EXPECT_EQ(a.quaternion.z(), 0.70710678f);
  EXPECT_EQ(a.quaternion.w(), 0.70710678f);
  // dcm[0], dcm[1], dcm[2] are the first column.
  EXPECT_EQ(a.dcm(0, 0), 1.f);
  EXPECT_EQ(a.dcm(1, 0), 2.f);
  EXPECT_EQ(a.dcm(2, 0), 3.f);
  EXPECT_EQ(a.dcm(0, 1), 4.f);
  EXPECT_EQ(a.dcm(2, 2), 9.f);
  EXPECT_EQ(a.mag_ned, Eigen::Vector3f(0.2f, 0.01f, 0.4f));
  EXPECT_EQ(a.accel_ned, Eigen::Vector3f(0.1f, 0.f, 9.8f));
  EXPECT_EQ(a.linear_accel_body, Eigen::Vector3f(0.3f, 0.4f, 0.5f));
  EXPECT_EQ(a.linear_accel_ned, Eigen::Vector3f(0.6f, 0.7f, 0.8f));
  EXPECT_EQ(a.ypr_u, Eigen::Vector3f(0.5f, 0.1f, 0.1f));
  EXPECT_EQ(a.heave, (Heave{0.25f, -0.5f, 0.125f}));
  OutputSelection s;
  s.fields[4] = 0x11FE;
  EXPECT_EQ(encode(s, *out), packet);
}

TEST_F(BinaryOutputTest, InsGroupAllFields) {
  Bytes b;
  b.u16(0x0006);                                              // InsStatus: tracking, GNSS fix
  b.f64s({45.5, 7.25, 300.0}).f64s({4.0e6, 5.0e5, 4.9e6});    // PosLla, PosEcef
  b.f32s({10.f, 0.1f, 0.2f}).f32s({1.f, 2.f, 3.f}).f32s({4.f, 5.f, 6.f});  // VelBody, VelNed, VelEcef
  b.f32s({0.1f, 0.2f, 0.3f}).f32s({1.1f, 2.2f, 3.3f}).f32s({0.01f, 0.02f, 0.03f});
  b.f32(1.25f).f32(0.05f);                                    // PosU, VelU
  auto packet = framePacket({0x20, 0xFF, 0x07}, b.v);
  ASSERT_TRUE(decodePacket(packet, *out).ok());
  const InsOutputs& n = out->ins;
  EXPECT_EQ(n.status.mode(), InsMode::kTracking);
  EXPECT_TRUE(n.status.gnssFix());
  EXPECT_EQ(n.pos_lla, Eigen::Vector3d(45.5, 7.25, 300.0));
  EXPECT_EQ(n.pos_ecef, Eigen::Vector3d(4.0e6, 5.0e5, 4.9e6));
  EXPECT_EQ(n.vel_body, Eigen::Vector3f(10.f, 0.1f, 0.2f));
  EXPECT_EQ(n.vel_ned, Eigen::Vector3f(1.f, 2.f, 3.f));
  EXPECT_EQ(n.vel_ecef, Eigen::Vector3f(4.f, 5.f, 6.f));
  EXPECT_EQ(n.mag_ecef, Eigen::Vector3f(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(n.accel_ecef, Eigen::Vector3f(1.1f, 2.2f, 3.3f));
  EXPECT_EQ(n.linear_accel_ecef, Eigen::Vector3f(0.01f, 0.02f, 0.03f));
  EXPECT_EQ(n.pos_u, 1.25f);
  EXPECT_EQ(n.vel_u, 0.05f);
  OutputSelection s;
  s.fields[5] = 0x07FF;
  EXPECT_EQ(encode(s, *out), packet);
}

TEST_F(BinaryOutputTest, CommonAndOwnGroupFillTheSameMembers) {
  // Group-1 Imu (accel then rate) and group-3 UncompAccel + UncompGyro.
  auto common = framePacket({0x01, 0x00, 0x02}, Bytes().f32s({1, 2, 3, 4, 5, 6}).v);
  ASSERT_TRUE(decodePacket(common, *out).ok());
  EXPECT_EQ(out->imu.uncomp_accel, Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(out->imu.uncomp_gyro, Eigen::Vector3f(4, 5, 6));
  OutputSelection q = out->quantities();
  EXPECT_TRUE(q.has(Group::kImu, imu::kUncompAccel));
  EXPECT_TRUE(q.has(Group::kImu, imu::kUncompGyro));
  EXPECT_EQ(q.fields[0], 0u);

  auto own = framePacket({0x04, 0x0C, 0x00}, Bytes().f32s({7, 8, 9, 10, 11, 12}).v);
  ASSERT_TRUE(decodePacket(own, *out).ok());
  EXPECT_EQ(out->imu.uncomp_accel, Eigen::Vector3f(7, 8, 9));
  EXPECT_EQ(out->imu.uncomp_gyro, Eigen::Vector3f(10, 11, 12));
  EXPECT_EQ(out->quantities(), q);

  // Group-1 Position is the INS PosLla, Velocity the INS VelNed.
  EXPECT_TRUE(commonEquivalent(common::kPosition).has(Group::kIns, ins::kPosLla));
  EXPECT_TRUE(commonEquivalent(common::kVelocity).has(Group::kIns, ins::kVelNed));
  EXPECT_TRUE(commonEquivalent(common::kMagPres).has(Group::kImu, imu::kPres));
  EXPECT_TRUE(commonEquivalent(15).empty());
}

TEST_F(BinaryOutputTest, QuantityCarriedTwiceTakesTheOwnGroupCopy) {
  // Group 1 InsStatus (bit 12) then group 6 InsStatus (bit 0): payload order
  // is group 1 first, so the group-6 copy is the one kept.
  auto packet = framePacket({0x21, 0x00, 0x10, 0x01, 0x00}, Bytes().u16(0x0001).u16(0x0006).v);
  ASSERT_TRUE(decodePacket(packet, *out).ok());
  EXPECT_EQ(out->ins.status.raw, 0x0006);
  EXPECT_TRUE(out->quantities().has(Group::kIns, ins::kInsStatus));
}

TEST_F(BinaryOutputTest, AbsentFieldsKeepTheirValues) {
  out->imu.temperature = 42.0f;
  ASSERT_TRUE(decodePacket(kExample1, *out).ok());
  EXPECT_EQ(out->imu.temperature, 42.0f);
  EXPECT_FALSE(out->present.has(Group::kImu, imu::kTemp));
}

// ---- refused packets

TEST_F(BinaryOutputTest, RefusesBadPacketsNamingTheProblem) {
  auto message = [&](std::vector<std::uint8_t> p) {
    Status s = decodePacket(p, *out);
    EXPECT_FALSE(s.ok());
    return s.message();
  };
  EXPECT_NE(message({}).find("empty"), std::string::npos);
  auto bad_sync = kExample1;
  bad_sync[0] = 0xFB;
  EXPECT_NE(message(bad_sync).find("0xFB"), std::string::npos);
  EXPECT_NE(message(framePacket({0x40, 0x01, 0x00}, std::vector<std::uint8_t>(8))).find("reserved"),
            std::string::npos);
  EXPECT_NE(message(framePacket({0x10, 0x01, 0x00}, std::vector<std::uint8_t>(2))).find("reserved field bit 0"),
            std::string::npos);
  auto truncated = kExample1;
  truncated.pop_back();
  EXPECT_NE(message(truncated).find("make 18"), std::string::npos) << message(truncated);
  auto longer = kExample1;
  longer.push_back(0);
  EXPECT_NE(message(longer).find("19 bytes"), std::string::npos) << message(longer);
  auto flipped = kExample1;
  flipped[8] ^= 0x10;
  EXPECT_NE(message(flipped).find("CRC"), std::string::npos);
}

TEST_F(BinaryOutputTest, RefusedPacketLeavesOutputUnchanged) {
  out->attitude.ypr = {1, 2, 3};
  out->present.set(Group::kIns, ins::kVelU);
  auto flipped = kExample1;
  flipped[5] ^= 0x01;
  ASSERT_FALSE(decodePacket(flipped, *out).ok());
  EXPECT_EQ(out->attitude.ypr, Eigen::Vector3f(1, 2, 3));
  EXPECT_TRUE(out->present.has(Group::kIns, ins::kVelU));
}

TEST_F(BinaryOutputTest, EncodeRefusesInvalidSelectionAndSmallBuffer) {
  std::vector<std::uint8_t> buf(64);
  OutputSelection reserved;
  reserved.set(Group::kAttitude, 0);
  auto r = encodePacket(reserved, *out, buf);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("reserved field bit 0"), std::string::npos) << r.message();
  EXPECT_FALSE(encodePacket(OutputSelection{}, *out, buf).ok());
  OutputSelection ypr;
  ypr.set(Group::kCommon, common::kYawPitchRoll);
  auto small = encodePacket(ypr, *out, std::span(buf).first(17));
  ASSERT_FALSE(small.ok());
  EXPECT_NE(small.message().find("needs 18"), std::string::npos) << small.message();
}

// ---- status bit fields against the manual's bit tables

TEST(BinaryTypes, TimeStatusBits) {
  // 4.5.10: bit 0 timeOk, bit 1 dateOk, bit 2 utcTimeValid.
  EXPECT_TRUE(TimeStatus{0x01}.timeOk());
  EXPECT_FALSE(TimeStatus{0x01}.dateOk());
  EXPECT_TRUE(TimeStatus{0x02}.dateOk());
  EXPECT_FALSE(TimeStatus{0x02}.utcTimeValid());
  EXPECT_TRUE(TimeStatus{0x04}.utcTimeValid());
  EXPECT_FALSE(TimeStatus{0xF8}.timeOk() || TimeStatus{0xF8}.dateOk() || TimeStatus{0xF8}.utcTimeValid());
  EXPECT_EQ(TimeStatus::make(true, false, true).raw, 0x05);
  EXPECT_EQ(TimeStatus::make(false, true, false).raw, 0x02);
}

TEST(BinaryTypes, TimeInfoBitsAndLeapSeconds) {
  // 4.7.13: status u8 with the TimeStatus bits, then s8 leap seconds.
  auto packet = framePacket({0x08, 0x00, 0x10}, {0x06, 0xFE});
  auto out = std::make_unique<BinaryOutput>();
  ASSERT_TRUE(decodePacket(packet, *out).ok());
  EXPECT_FALSE(out->gnss.time_info.status.timeOk());
  EXPECT_TRUE(out->gnss.time_info.status.dateOk());
  EXPECT_TRUE(out->gnss.time_info.status.utcTimeValid());
  EXPECT_EQ(out->gnss.time_info.leap_seconds, -2);
}

TEST(BinaryTypes, InsStatusBits) {
  // INS Solution - LLA register: Mode bits 0-1, GNSSFix bit 2, Error bits 3-6
  // (error bit 0 reserved, 1 IMU, 2 Mag/Pres, 3 GNSS), bits 7-15 reserved.
  EXPECT_EQ(InsStatus{0x0000}.mode(), InsMode::kNotTracking);
  EXPECT_EQ(InsStatus{0x0001}.mode(), InsMode::kAligning);
  EXPECT_EQ(InsStatus{0x0002}.mode(), InsMode::kTracking);
  EXPECT_EQ(InsStatus{0x0003}.mode(), InsMode::kLossOfGnss);
  EXPECT_TRUE(InsStatus{0x0004}.gnssFix());  // the register 63 example's status 0004
  EXPECT_EQ(InsStatus{0x0004}.mode(), InsMode::kNotTracking);
  EXPECT_EQ(InsStatus{0x0004}.error(), 0);
  EXPECT_TRUE(InsStatus{0x0010}.imuError());
  EXPECT_EQ(InsStatus{0x0010}.error(), 0b0010);
  EXPECT_TRUE(InsStatus{0x0020}.magPresError());
  EXPECT_EQ(InsStatus{0x0020}.error(), 0b0100);
  EXPECT_TRUE(InsStatus{0x0040}.gnssError());
  EXPECT_EQ(InsStatus{0x0040}.error(), 0b1000);
  EXPECT_EQ(InsStatus{0x0008}.error(), 0b0001);  // the reserved error bit
  EXPECT_FALSE(InsStatus{0x0008}.imuError() || InsStatus{0x0008}.magPresError() || InsStatus{0x0008}.gnssError());
  InsStatus internal{0xFF80};  // reserved bits only
  EXPECT_EQ(internal.mode(), InsMode::kNotTracking);
  EXPECT_FALSE(internal.gnssFix());
  EXPECT_EQ(internal.error(), 0);
  EXPECT_EQ(InsStatus::make(InsMode::kTracking, true).raw, 0x0006);
  EXPECT_EQ(InsStatus::make(InsMode::kLossOfGnss, false, true, true, true).raw, 0x0073);
}

TEST(BinaryTypes, ImuStatusIsKeptRaw) {
  // 4.6.1: reserved, reported as 0; a nonzero word still round-trips.
  auto packet = framePacket({0x04, 0x01, 0x00}, {0x34, 0x12});
  auto out = std::make_unique<BinaryOutput>();
  ASSERT_TRUE(decodePacket(packet, *out).ok());
  EXPECT_EQ(out->imu.status.raw, 0x1234);
  OutputSelection s;
  s.set(Group::kImu, imu::kImuStatus);
  EXPECT_EQ(encode(s, *out), packet);
}

}  // namespace
}  // namespace vn::protocol::binary
