// PlausibilityCheck (message_builder.h): the check behind the CRC-16 that
// keeps a corrupted packet whose CRC matched by chance from being published.
// Ranges are the VN-200 data sheet's full scales (the manual's text lost its
// specification table; docs/manual-errata.md): gyro +-2000 deg/s, accel
// +-16 g, mag +-2.5 Gauss, barometer 10-1200 mbar; each rule is tested on
// both sides of its bound, and the packet the corruption test caught
// (|a| 4e-9 m/s^2, |w| 4.5e8 rad/s) is rejected.
#include "vn/driver/message_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "vn/protocol/binary_output.h"

namespace vn::driver {
namespace {

namespace bin = vn::protocol::binary;
using bin::Group;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr std::int64_t kPeriodNs = 2'500'000;  // 400 Hz: RateDivisor 2 of 800 Hz

void select(bin::BinaryOutput& o, Group g, int bit) {
  o.present.fields[static_cast<int>(g)] |= 1u << bit;
}

// What vn-driver's default IMU output carries, from a unit at rest.
bin::BinaryOutput staticImu(std::uint64_t startup_ns) {
  bin::BinaryOutput o;
  using namespace bin::imu;
  select(o, Group::kTime, bin::time::kTimeStartup);
  for (int bit : {kUncompMag, kUncompAccel, kUncompGyro, kTemp, kPres, kDeltaTheta, kDeltaVel, kMag, kAccel,
                  kAngularRate})
    select(o, Group::kImu, bit);
  o.time.startup_ns = startup_ns;
  o.imu.uncomp_mag = o.imu.mag = {0.2f, 0.01f, 0.45f};
  o.imu.uncomp_accel = o.imu.accel = {0.01f, -0.02f, -9.81f};
  o.imu.uncomp_gyro = o.imu.angular_rate = {0.001f, -0.002f, 0.0005f};
  o.imu.temperature = 25.0f;
  o.imu.pressure = 101.3f;
  o.imu.delta_time = 0.0025f;
  o.imu.delta_theta = {0.0001f, 0.0f, 0.0f};
  o.imu.delta_vel = {0.0f, 0.0f, -0.0245f};
  return o;
}

TEST(Plausibility, AStaticUnitsPacketsOnTheGridPass) {
  PlausibilityCheck check;
  for (int i = 0; i < 5; ++i) {
    const auto s = check.check(staticImu(1'000'000'000 + static_cast<std::uint64_t>(i) * kPeriodNs), 0, kPeriodNs);
    EXPECT_TRUE(s.ok()) << i << ": " << s.message();
  }
}

TEST(Plausibility, ThePacketTheCorruptionTestPublishedIsRejected) {
  PlausibilityCheck check;
  auto o = staticImu(7'490'000'000);
  o.imu.accel = {4e-9f, 0.0f, 0.0f};
  o.imu.angular_rate = {4.5e8f, 0.0f, 0.0f};
  const auto s = check.check(o, 0, kPeriodNs);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("AngularRate"), std::string::npos) << s.message();
}

TEST(Plausibility, GyroBeyond2000DegPerSecondIsRejectedBelowPasses) {
  for (bool uncomp : {false, true}) {
    PlausibilityCheck check;
    auto o = staticImu(0);
    Eigen::Vector3f& w = uncomp ? o.imu.uncomp_gyro : o.imu.angular_rate;
    w = {static_cast<float>(1990 * kDegToRad), 0.0f, 0.0f};  // inside full scale
    EXPECT_TRUE(check.check(o).ok()) << check.check(o).message();
    w = {0.0f, static_cast<float>(-2500 * kDegToRad), 0.0f};  // beyond full scale + 10 %
    const auto s = check.check(o);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("rad/s"), std::string::npos) << s.message();
  }
}

TEST(Plausibility, AccelBeyond16gIsRejected) {
  PlausibilityCheck check;
  auto o = staticImu(0);
  o.imu.accel = {0.0f, 0.0f, static_cast<float>(-15.9 * 9.80665)};
  EXPECT_TRUE(check.check(o).ok());
  o.imu.accel = {0.0f, 0.0f, static_cast<float>(-20 * 9.80665)};
  EXPECT_FALSE(check.check(o).ok());
  o = staticImu(0);
  o.imu.uncomp_accel = {200.0f, 0.0f, 0.0f};
  EXPECT_FALSE(check.check(o).ok());
}

TEST(Plausibility, MagBeyond2Point5GaussIsRejected) {
  PlausibilityCheck check;
  auto o = staticImu(0);
  o.imu.mag = {2.4f, 0.0f, 0.0f};
  EXPECT_TRUE(check.check(o).ok());
  o.imu.mag = {0.0f, 3.0f, 0.0f};
  EXPECT_FALSE(check.check(o).ok());
  o = staticImu(0);
  o.imu.uncomp_mag = {0.0f, 0.0f, -40.0f};
  EXPECT_FALSE(check.check(o).ok());
}

TEST(Plausibility, NonFiniteValuesAreRejected) {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    PlausibilityCheck check;
    auto o = staticImu(0);
    o.imu.accel[1] = bad;
    const auto s = check.check(o);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("not finite"), std::string::npos) << s.message();
    o = staticImu(0);
    o.imu.temperature = bad;
    EXPECT_FALSE(check.check(o).ok());
  }
}

TEST(Plausibility, PressureOutside10To1200MbarAndTemperatureFarOutsideItsRangeAreRejected) {
  PlausibilityCheck check;
  auto o = staticImu(0);
  o.imu.pressure = 1.5f;  // 15 mbar: inside
  EXPECT_TRUE(check.check(o).ok());
  o.imu.pressure = 4e-9f;
  const auto s = check.check(o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("Pres"), std::string::npos) << s.message();
  o.imu.pressure = 130.0f;  // 1300 mbar
  EXPECT_FALSE(check.check(o).ok());
  o = staticImu(0);
  o.imu.temperature = -40.0f;  // the operating range's end
  EXPECT_TRUE(check.check(o).ok());
  o.imu.temperature = 85.0f;
  EXPECT_TRUE(check.check(o).ok());
  o.imu.temperature = 1e6f;
  EXPECT_FALSE(check.check(o).ok());
}

TEST(Plausibility, DeltaThetaAndDeltaVelBeyondFullScaleOverDtimeAreRejected) {
  PlausibilityCheck check;
  auto o = staticImu(0);
  o.imu.delta_theta = {4.9f, 0.0f, 0.0f};  // 1960 deg/s over 2.5 ms
  EXPECT_TRUE(check.check(o).ok());
  o.imu.delta_theta = {0.0f, 0.0f, 6.0f};  // 2400 deg/s
  EXPECT_FALSE(check.check(o).ok());
  o = staticImu(0);
  o.imu.delta_vel = {0.0f, 0.5f, 0.0f};  // 200 m/s^2 over 2.5 ms
  EXPECT_FALSE(check.check(o).ok());
  o = staticImu(0);
  o.imu.delta_time = -0.0025f;
  EXPECT_FALSE(check.check(o).ok());
}

TEST(Plausibility, FieldsThePacketDoesNotCarryAreNotChecked) {
  PlausibilityCheck check;
  bin::BinaryOutput o;
  select(o, Group::kImu, bin::imu::kAccel);
  o.imu.accel = {0.0f, 0.0f, -9.8f};
  // Members of absent fields keep whatever an earlier packet left there.
  o.imu.angular_rate = {1e30f, 0.0f, 0.0f};
  o.imu.pressure = 0.0f;
  o.time.startup_ns = 5;
  EXPECT_TRUE(check.check(o, 0, kPeriodNs).ok());
}

TEST(Plausibility, AttitudeAndPositionOutsideTheirRangesAreRejected) {
  PlausibilityCheck check;
  bin::BinaryOutput o;
  select(o, Group::kAttitude, bin::attitude::kYawPitchRoll);
  select(o, Group::kAttitude, bin::attitude::kQuaternion);
  select(o, Group::kIns, bin::ins::kPosLla);
  o.attitude.ypr = {179.0f, -89.0f, -179.0f};
  o.attitude.quaternion = Eigen::Quaternionf(0.5f, 0.5f, 0.5f, 0.5f);
  o.ins.pos_lla = {45.0, -122.0, 100.0};
  EXPECT_TRUE(check.check(o).ok()) << check.check(o).message();
  o.attitude.ypr[1] = 95.0f;  // pitch is +-90 deg (manual, YawPitchRoll)
  EXPECT_FALSE(check.check(o).ok());
  o.attitude.ypr[1] = 0.0f;
  o.attitude.quaternion = Eigen::Quaternionf(0.9f, 0.0f, 0.0f, 0.0f);
  EXPECT_FALSE(check.check(o).ok());
  o.attitude.quaternion = Eigen::Quaternionf(1.0f, 0.0f, 0.0f, 0.0f);
  o.ins.pos_lla = {91.0, 0.0, 0.0};
  EXPECT_FALSE(check.check(o).ok());
}

TEST(Plausibility, TimeStartupMustAdvanceOnTheOutputsPeriodGrid) {
  PlausibilityCheck check;
  const std::uint64_t t0 = 3'000'000'000;
  ASSERT_TRUE(check.check(staticImu(t0), 0, kPeriodNs).ok());
  EXPECT_TRUE(check.check(staticImu(t0 + 3 * kPeriodNs), 0, kPeriodNs).ok()) << "two lost packets: a gap is fine";
  const std::uint64_t t1 = t0 + 3 * kPeriodNs;
  EXPECT_FALSE(check.check(staticImu(t1 + kPeriodNs / 2), 0, kPeriodNs).ok()) << "half a period off the grid";
  EXPECT_FALSE(check.check(staticImu(t1), 0, kPeriodNs).ok()) << "not after the previous one";
  EXPECT_FALSE(check.check(staticImu(t1 + 3'600'000'000'000ull), 0, kPeriodNs).ok()) << "an hour ahead";
  // None of the rejects moved the time line: the next real packet passes.
  EXPECT_TRUE(check.check(staticImu(t1 + kPeriodNs), 0, kPeriodNs).ok());
  // Another output keeps its own time line.
  EXPECT_TRUE(check.check(staticImu(1'000), 1, 0).ok());
}

TEST(Plausibility, ADeviceResetStartsANewTimeLineAfterOnePacket) {
  PlausibilityCheck check;
  ASSERT_TRUE(check.check(staticImu(600'000'000'000), 0, kPeriodNs).ok());
  // The device reset: TimeStartup starts again near 0.
  EXPECT_FALSE(check.check(staticImu(50'000'000), 0, kPeriodNs).ok());
  EXPECT_TRUE(check.check(staticImu(50'000'000 + kPeriodNs), 0, kPeriodNs).ok());
  EXPECT_TRUE(check.check(staticImu(50'000'000 + 2 * kPeriodNs), 0, kPeriodNs).ok());
  // reset() (a new configuration) forgets the time lines at once.
  check.reset();
  EXPECT_TRUE(check.check(staticImu(1'000'000), 0, kPeriodNs).ok());
}

TEST(Plausibility, APolledCopyOffTheGridIsAcceptedOnceAfterItsPoll) {
  PlausibilityCheck check;
  const std::uint64_t t0 = 3'000'000'000;
  ASSERT_TRUE(check.check(staticImu(t0), 0, kPeriodNs).ok());
  const std::uint64_t polled = t0 + kPeriodNs / 2;  // $VNBOM answered between two async packets
  EXPECT_FALSE(check.check(staticImu(polled), 0, kPeriodNs).ok()) << "no poll sent: off the grid";
  check.expectPolled(0);
  EXPECT_TRUE(check.check(staticImu(polled + 1'000), 0, kPeriodNs).ok()) << "the poll's answer";
  // The async time line goes on from t0, and only one copy was forgiven.
  EXPECT_TRUE(check.check(staticImu(t0 + kPeriodNs), 0, kPeriodNs).ok());
  EXPECT_FALSE(check.check(staticImu(t0 + kPeriodNs + kPeriodNs / 2), 0, kPeriodNs).ok());
  // The allowance ends after kPolledWindow packets of that output.
  check.expectPolled(0);
  std::uint64_t t = t0 + kPeriodNs;
  for (int i = 0; i < PlausibilityCheck::kPolledWindow; ++i) {
    t += kPeriodNs;
    ASSERT_TRUE(check.check(staticImu(t), 0, kPeriodNs).ok());
  }
  EXPECT_FALSE(check.check(staticImu(t + kPeriodNs / 2), 0, kPeriodNs).ok());
}

}  // namespace
}  // namespace vn::driver
