// The time base: start date -> GPS/UTC, validity after the first fix, PPS,
// SyncOut at its mode and skip factor, SyncIn by injected triggers.
#include <gtest/gtest.h>

#include "vn/sim/device_time.h"
#include "vn/sim/register_file.h"

namespace vn::sim {
namespace {

TEST(DeviceTime, DecimalYearToUnix) {
  // 2026-01-01T00:00:00Z = 1767225600 (date -d 2026-01-01 +%s with TZ=UTC).
  EXPECT_DOUBLE_EQ(unixTimeFromDecimalYear(2026.0), 1767225600.0);
  // 2024.5 is 183 days into leap year 2024: 2024-07-02T00:00:00Z = 1719878400.
  EXPECT_NEAR(unixTimeFromDecimalYear(2024.5), 1719878400.0, 1e-3);
  const auto u = utcFromUnixNs(1719878400ll * 1'000'000'000 + 250'000'000);
  EXPECT_EQ(u.year, 24);
  EXPECT_EQ(u.month, 7);
  EXPECT_EQ(u.day, 2);
  EXPECT_EQ(u.millisecond, 250);
}

TEST(DeviceTime, GpsTimeOnlyAfterFirstFixAndConsistentWithStartDate) {
  RegisterFile regs;
  DeviceTime t(2026.0);
  protocol::binary::TimeOutputs out;
  t.step(0.0, false, false, regs.get(32), 0, 0);
  t.fill(out);
  EXPECT_FALSE(out.status.timeOk());
  EXPECT_EQ(out.gps_ns, 0u);
  for (int k = 1; k <= 800000; ++k) {  // 1000 s
    t.step(k / 800.0, k == 400, true, regs.get(32), 0, 0);
  }
  t.step(1000.25, false, true, regs.get(32), 0, 0);
  t.fill(out);
  EXPECT_TRUE(out.status.timeOk() && out.status.dateOk() && out.status.utcTimeValid());
  // Python: (datetime(2026,1,1) - datetime(1980,1,6)).total_seconds() + 18 + 1000.25
  //   -> week 2399, TOW 346618.25 s; UTC 2026-01-01 00:16:40.250.
  EXPECT_EQ(out.gps_week, 2399);
  EXPECT_EQ(out.gps_tow_ns, 346618'250'000'000ull);
  EXPECT_EQ(out.gps_ns, 1451260818'000'000'000ull + 1000'250'000'000ull);
  EXPECT_EQ(out.utc.year, 26);
  EXPECT_EQ(out.utc.month, 1);
  EXPECT_EQ(out.utc.day, 1);
  EXPECT_EQ(out.utc.hour, 0);
  EXPECT_EQ(out.utc.minute, 16);
  EXPECT_EQ(out.utc.second, 40);
  EXPECT_EQ(out.utc.millisecond, 250);
  EXPECT_EQ(out.gps_pps_ns, 250'000'000u);  // time since the whole second
  EXPECT_EQ(out.startup_ns, 800001ull * 1'250'000ull);
}

TEST(DeviceTime, SyncOutCountsAtModeAndSkipFactor) {
  RegisterFile regs;
  ASSERT_TRUE(regs.write(32, "3,0,0,0,2,1,3,100000000,0", SerialPort::kOne).ok());  // IMU_READY, skip 3
  DeviceTime t;
  for (int k = 0; k < 800; ++k) t.step(k / 800.0, false, false, regs.get(32), 0, t.syncOutCount());
  EXPECT_EQ(t.syncOutCount(), 200u);  // every 4th of 800 events
  // A host write of 0 to register 33 resets it.
  t.step(1.0, false, false, regs.get(32), 0, 0);
  EXPECT_LE(t.syncOutCount(), 1u);
  ASSERT_TRUE(regs.write(32, "3,0,0,0,6,1,0,100000000,0", SerialPort::kOne).ok());  // GPS_PPS
  DeviceTime pps;
  for (int k = 0; k <= 800 * 10; ++k) pps.step(k / 800.0, k == 0, true, regs.get(32), 0, pps.syncOutCount());
  // Start at a whole second: pulses at 0 (time first known), 1, ..., 10 s.
  EXPECT_EQ(pps.syncOutCount(), 11u);
}

TEST(DeviceTime, SyncInOnlyByTriggersWithSkipFactor) {
  RegisterFile regs;
  ASSERT_TRUE(regs.write(32, "3,0,1,0,0,1,0,100000000,0", SerialPort::kOne).ok());  // skip 1
  DeviceTime t;
  for (int k = 0; k < 800; ++k) t.step(k / 800.0, false, false, regs.get(32), t.syncInCount(), 0);
  EXPECT_EQ(t.syncInCount(), 0u);
  t.trigger(4);
  EXPECT_EQ(t.syncInCount(), 2u);
  t.step(1.0, false, false, regs.get(32), t.syncInCount(), 0);
  EXPECT_EQ(t.syncInNs(), 1'250'000u);
}

TEST(DeviceTime, TimeStampsMonotonic) {
  RegisterFile regs;
  DeviceTime t;
  protocol::binary::TimeOutputs a, b;
  t.step(0.0, true, true, regs.get(32), 0, 0);
  t.fill(a);
  for (int k = 1; k < 5000; ++k) {
    t.step(k / 800.0, false, true, regs.get(32), 0, 0);
    t.fill(b);
    ASSERT_GT(b.startup_ns, a.startup_ns);
    ASSERT_GT(b.gps_ns, a.gps_ns);
    a = b;
  }
}

}  // namespace
}  // namespace vn::sim
