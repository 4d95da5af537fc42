// ClockOffset on synthetic links: a device clock 20 ppm slow against the
// host, receive delays exponentially distributed (mean 500 us) with rare
// 20 ms scheduling stalls; the truth is the host time of each device instant
// computed here from the generator's own parameters.  The lower-hull fit
// recovers the envelope to a few µs: far below the 500 µs jitter.
#include "vn/driver/clock_offset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

namespace vn::driver {
namespace {

struct Link {
  std::int64_t host_epoch_us = 1'765'000'000'000'000;  // host time at device time 0
  double drift_ppm = 20.0;        // host runs this much faster than the device
  double mean_delay_us = 500.0;   // exponential receive delay
  double stall_probability = 0.002;
  double stall_us = 20'000.0;
  std::mt19937_64 rng{42};

  // The true host time [µs] of device instant `device_ns`.
  double truth(std::int64_t device_ns) const {
    return static_cast<double>(host_epoch_us) + static_cast<double>(device_ns) * 1e-3 * (1.0 + drift_ppm * 1e-6);
  }
  std::int64_t receive(std::int64_t device_ns) {
    std::exponential_distribution<double> delay(1.0 / mean_delay_us);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double d = delay(rng);
    if (u(rng) < stall_probability) d += stall_us;
    return static_cast<std::int64_t>(std::floor(truth(device_ns) + d));
  }
};

struct Errors {
  double max_abs = 0;
  double sum_sq = 0;
  int n = 0;
  void add(double e) {
    max_abs = std::max(max_abs, std::abs(e));
    sum_sq += e * e;
    ++n;
  }
  double rms() const { return n ? std::sqrt(sum_sq / n) : 0; }
};

// Feeds `seconds` of packets at `rate_hz` from device time `start_ns`,
// measuring map() error after `warmup_s`.
Errors run(ClockOffset& clock, Link& link, double rate_hz, double seconds, double warmup_s,
           std::int64_t start_ns = 1'000'000'000) {
  Errors err;
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate_hz);
  const auto n = static_cast<std::int64_t>(seconds * rate_hz);
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int64_t d = start_ns + i * period_ns;
    clock.add(link.receive(d), d);
    if (static_cast<double>(i) / rate_hz >= warmup_s) {
      err.add(static_cast<double>(*clock.map(d)) - link.truth(d));
    }
  }
  return err;
}

TEST(ClockOffset, EmptyUntilTheFirstSample) {
  ClockOffset clock;
  EXPECT_FALSE(clock.valid());
  EXPECT_FALSE(clock.map(0).has_value());
  EXPECT_EQ(clock.add(1'000'500, 1'000'000'000), ClockEvent::kInitialised);
  ASSERT_TRUE(clock.map(1'000'000'000).has_value());
  // One sample: its offset, exactly (host 1'000'500 us at device 1 s).
  EXPECT_EQ(*clock.map(1'000'000'000), 1'000'500);
  EXPECT_EQ(*clock.map(1'001'000'000), 1'001'500);
}

TEST(ClockOffset, MappedErrorFarBelowJitterAt800Hz) {
  ClockOffset clock;
  Link link;
  Errors err = run(clock, link, 800.0, 60.0, 16.0);
  // Jitter: mean 500 us, standard deviation 500 us, stalls of 20 ms.
  ASSERT_GT(err.n, 30000);
  EXPECT_LT(err.max_abs, 10.0);  // measured 2.25 us
  EXPECT_LT(err.rms(), 3.0);     // measured 0.83 us
  EXPECT_NEAR(clock.driftPpm(), 20.0, 0.5);
  EXPECT_EQ(clock.restarts(), 0);
}

TEST(ClockOffset, NegativeDriftAndLowRate) {
  ClockOffset clock;
  Link link;
  link.drift_ppm = -20.0;
  Errors err = run(clock, link, 50.0, 120.0, 16.0);
  // 25 packets a bucket: each minimum is ~20 us late on average, the
  // hull's lowest ones much less.
  ASSERT_GT(err.n, 5000);
  EXPECT_LT(err.max_abs, 40.0);  // measured 13.5 us
  EXPECT_LT(err.rms(), 10.0);    // measured 3.6 us
  EXPECT_NEAR(clock.driftPpm(), -20.0, 0.5);
}

TEST(ClockOffset, EarlyEstimateIsTheLeastDelayedSample) {
  ClockOffset clock;
  Link link;
  // 0.25 s at 800 Hz (200 packets): only the first bucket exists yet.
  Errors err = run(clock, link, 800.0, 0.25, 0.05);
  EXPECT_LT(err.max_abs, 60.0);  // the minimum of 40+ delays of mean 500 us; measured 5 us
  EXPECT_EQ(clock.driftPpm(), 0.0);
}

TEST(ClockOffset, DeviceResetReinitialises) {
  ClockOffset clock;
  Link link;
  run(clock, link, 800.0, 20.0, 16.0);
  // The device restarts: TimeStartup begins again near 0 while the host
  // clock runs on; the new device epoch sits 25 s later on the host.
  Link after;
  after.host_epoch_us = link.host_epoch_us + 25'000'000;
  after.rng.seed(7);
  EXPECT_EQ(clock.add(after.receive(1'000'000), 1'000'000), ClockEvent::kDeviceReset);
  EXPECT_EQ(clock.restarts(), 1);
  // Right after the reset the estimate is the new sample's (one delay off).
  EXPECT_LT(std::abs(static_cast<double>(*clock.map(1'000'000)) - after.truth(1'000'000)), 10'000.0);
  Errors err = run(clock, after, 800.0, 40.0, 16.0, 2'000'000);
  EXPECT_LT(err.max_abs, 10.0);
  EXPECT_EQ(clock.restarts(), 1);
}

TEST(ClockOffset, EqualAndSlightlyOutOfOrderStampsAreNotResets) {
  ClockOffset clock;
  EXPECT_EQ(clock.add(10'000, 5'000'000'000), ClockEvent::kInitialised);
  EXPECT_EQ(clock.add(10'300, 5'000'000'000), ClockEvent::kSample);  // another output, same tick
  EXPECT_EQ(clock.add(10'400, 4'999'500'000), ClockEvent::kSample);  // 0.5 ms back
  EXPECT_EQ(clock.restarts(), 0);
  EXPECT_EQ(clock.add(10'500, 4'990'000'000), ClockEvent::kDeviceReset);  // 10 ms back
}

TEST(ClockOffset, HostStepBackReinitialisesAtOnce) {
  ClockOffset clock;
  Link link;
  run(clock, link, 800.0, 20.0, 16.0);
  link.host_epoch_us -= 500'000;  // NTP steps the host clock back 0.5 s
  const std::int64_t d = 1'000'000'000 + std::int64_t{16'000} * 1'250'000;
  EXPECT_EQ(clock.add(link.receive(d), d), ClockEvent::kHostStepBack);
  Errors err = run(clock, link, 800.0, 30.0, 16.0, d + 1'250'000);
  EXPECT_LT(err.max_abs, 10.0);
  EXPECT_EQ(clock.restarts(), 1);
}

TEST(ClockOffset, HostStepForwardReinitialisesAfterConfirmation) {
  ClockOffset clock;
  Link link;
  run(clock, link, 800.0, 20.0, 16.0);
  link.host_epoch_us += 1'000'000;  // host clock steps forward 1 s
  const std::int64_t start = 1'000'000'000 + std::int64_t{16'000} * 1'250'000;
  int steps = 0;
  std::int64_t step_at = 0;
  for (std::int64_t i = 0; i < 4 * 800; ++i) {
    const std::int64_t d = start + i * 1'250'000;
    if (clock.add(link.receive(d), d) == ClockEvent::kHostStepForward) {
      ++steps;
      step_at = d - start;
    }
  }
  EXPECT_EQ(steps, 1);
  // Confirmed after step_confirm_ns (2 s) of late samples, not before.
  EXPECT_GE(step_at, 2'000'000'000);
  EXPECT_LT(step_at, 2'100'000'000);
  Errors err = run(clock, link, 800.0, 30.0, 16.0, start + std::int64_t{4 * 800} * 1'250'000);
  EXPECT_LT(err.max_abs, 10.0);
}

TEST(ClockOffset, ABurstOfLateSamplesIsNotAStep) {
  ClockOffset clock;
  Link link;
  run(clock, link, 800.0, 20.0, 16.0);
  // 1 s of packets all 300 ms late (a stalled reader), then normal again.
  const std::int64_t start = 1'000'000'000 + std::int64_t{16'000} * 1'250'000;
  for (std::int64_t i = 0; i < 800; ++i) {
    const std::int64_t d = start + i * 1'250'000;
    EXPECT_EQ(clock.add(link.receive(d) + 300'000, d), ClockEvent::kSample);
  }
  Errors err = run(clock, link, 800.0, 10.0, 0.0, start + std::int64_t{800} * 1'250'000);
  EXPECT_LT(err.max_abs, 10.0);
  EXPECT_EQ(clock.restarts(), 0);
}

TEST(ClockOffset, FixedLatencyIsSubtracted) {
  ClockOffsetOptions o;
  o.fixed_latency_us = 123.0;
  ClockOffset clock(o);
  clock.add(2'000'000, 1'000'000'000);
  EXPECT_EQ(*clock.map(1'000'000'000), 2'000'000 - 123);
  EXPECT_DOUBLE_EQ(*clock.offsetUs(1'000'000'000), 2'000'000.0 - 1'000'000.0 - 123.0);
}

}  // namespace
}  // namespace vn::driver
