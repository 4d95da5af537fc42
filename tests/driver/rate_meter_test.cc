// RateMeter / ChannelRates: steady streams read their exact rate (the
// expected values are the generators' rates), silence decays to 0 within a
// window, a young meter divides by its age, a host clock step back restarts,
// and status_t's rate list is filled in registration order.
#include "vn/driver/rate_meter.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace vn::driver {
namespace {

constexpr std::int64_t kT0 = 1'765'000'000'000'000;  // a host time [µs]

TEST(RateMeter, SteadyStreamsReadTheirRate) {
  RateMeter imu, gnss;
  // 800 Hz = every 1250 µs; 5 Hz = every 200 ms; 10 s of each.
  for (std::int64_t i = 0; i < 8000; ++i) imu.count(kT0 + i * 1250);
  for (std::int64_t i = 0; i < 50; ++i) gnss.count(kT0 + i * 200'000);
  const std::int64_t now = kT0 + 10'000'000;
  EXPECT_FLOAT_EQ(imu.rateHz(now), 800.0f);
  EXPECT_FLOAT_EQ(gnss.rateHz(now), 5.0f);
  EXPECT_EQ(imu.total(), 8000);
}

TEST(RateMeter, WindowSlidesAcrossARateChange) {
  RateMeter m;
  // 400 Hz for 5 s, then 100 Hz for 5 s.
  std::int64_t t = kT0;
  for (int i = 0; i < 2000; ++i, t += 2500) m.count(t);
  EXPECT_FLOAT_EQ(m.rateHz(t), 400.0f);
  for (int i = 0; i < 500; ++i, t += 10'000) m.count(t);
  EXPECT_FLOAT_EQ(m.rateHz(t), 100.0f);
  // Half a window after the change: half of each.
  RateMeter h;
  t = kT0;
  for (int i = 0; i < 2000; ++i, t += 2500) h.count(t);
  for (int i = 0; i < 50; ++i, t += 10'000) h.count(t);
  EXPECT_FLOAT_EQ(h.rateHz(t), 250.0f);
}

TEST(RateMeter, SilenceDecaysToZero) {
  RateMeter m;
  for (std::int64_t i = 0; i < 800; ++i) m.count(kT0 + i * 1250);
  EXPECT_FLOAT_EQ(m.rateHz(kT0 + 1'000'000), 800.0f);
  EXPECT_FLOAT_EQ(m.rateHz(kT0 + 1'500'000), 400.0f);  // half the window silent
  EXPECT_FLOAT_EQ(m.rateHz(kT0 + 2'000'000), 0.0f);
  EXPECT_FLOAT_EQ(m.rateHz(kT0 + 60'000'000), 0.0f);
}

TEST(RateMeter, YoungMeterDividesByItsAge) {
  RateMeter m;
  EXPECT_EQ(m.rateHz(kT0), 0.0f);
  // 200 Hz for 0.3 s: the complete slots so far are the first three.
  for (std::int64_t i = 0; i < 60; ++i) m.count(kT0 + i * 5000);
  EXPECT_FLOAT_EQ(m.rateHz(kT0 + 300'000), 200.0f);
  EXPECT_EQ(m.rateHz(kT0 + 50'000), 0.0f);  // no complete slot yet
}

TEST(RateMeter, HostClockStepBackRestarts) {
  RateMeter m;
  for (std::int64_t i = 0; i < 800; ++i) m.count(kT0 + i * 1250);
  // The host clock steps back 10 s; the stream goes on at 100 Hz.
  const std::int64_t t1 = kT0 - 10'000'000;
  for (std::int64_t i = 0; i < 200; ++i) m.count(t1 + i * 10'000);
  EXPECT_FLOAT_EQ(m.rateHz(t1 + 2'000'000), 100.0f);
  EXPECT_EQ(m.total(), 1000);
}

TEST(RateMeter, OtherWindows) {
  RateMeterOptions o;
  o.window_us = 5'000'000;
  o.slots = 5;
  RateMeter m(o);
  for (std::int64_t i = 0; i < 100; ++i) m.count(kT0 + i * 100'000, 3);  // 10 Hz of 3 each
  // Counts in 0 .. 9.9 s, 1 s slots: at 10 s the window is slots 5-9, all full.
  EXPECT_FLOAT_EQ(m.rateHz(kT0 + 10'000'000), 30.0f);
  EXPECT_FLOAT_EQ(m.rateHz(kT0 + 12'000'000), 18.0f);  // slots 7-11: three full, 3 x 10 x 3 / 5
  EXPECT_FLOAT_EQ(m.rateHz(kT0 + 15'000'000), 0.0f);
}

TEST(ChannelRates, FillsStatusInRegistrationOrder) {
  ChannelRates rates;
  const int imu = rates.add("VN200_IMU");
  const int gnss = rates.add("VN200_GNSS");
  EXPECT_EQ(rates.add("VN200_IMU"), imu);
  EXPECT_EQ(rates.find("VN200_GNSS"), gnss);
  EXPECT_EQ(rates.find("VN200_INS"), -1);
  EXPECT_EQ(rates.size(), 2);
  for (std::int64_t i = 0; i < 2000; ++i) rates.count(imu, kT0 + i * 1250);
  for (std::int64_t i = 0; i < 13; ++i) rates.count(gnss, kT0 + i * 200'000);
  rates.count(7, kT0);  // not registered: ignored
  vn::status_t status{};
  rates.fill(kT0 + 2'500'000, status);
  ASSERT_EQ(status.n_rates, 2);
  ASSERT_EQ(status.rate_names.size(), 2u);
  ASSERT_EQ(status.rates_hz.size(), 2u);
  EXPECT_EQ(status.rate_names[0], "VN200_IMU");
  EXPECT_EQ(status.rate_names[1], "VN200_GNSS");
  EXPECT_FLOAT_EQ(status.rates_hz[0], 800.0f);
  EXPECT_FLOAT_EQ(status.rates_hz[1], 5.0f);  // packets at 1.6, 1.8, 2.0, 2.2, 2.4 s
  EXPECT_EQ(rates.rateHz(-1, kT0), 0.0f);
}

}  // namespace
}  // namespace vn::driver
