// HeaveFilter on synthetic signals with exact answers, and its options.
#include "vn/nav/heave_filter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "../support/allocation_counter.h"

namespace vn::nav {
namespace {

constexpr double kTwoPi = 6.283185307179586;

struct SineScore {
  double realtime_rms = 0.0, rate_rms = 0.0, delayed_rms = 0.0, period = 0.0;
};

// z = A cos(w t + 0.3) (down), a = z'', plus a constant bias; scored after `from`.
SineScore runSine(const HeaveOptions& o, double amplitude, double period, double bias, double duration,
                  double from) {
  HeaveFilter f(o);
  const double w = kTwoPi / period, dt = 1.0 / 800.0;
  double se = 0, sr = 0, sd = 0;
  int n = 0, nd = 0;
  double last_delayed = -1;
  for (int i = 1; i * dt <= duration; ++i) {
    const double t = i * dt;
    // The mean acceleration over the step, as an IMU delivers it (delta v / dt).
    const double a = -amplitude * w * (std::sin(w * t + 0.3) - std::sin(w * (t - dt) + 0.3)) / dt + bias;
    f.update(t, dt, a);
    const HeaveOutput& out = f.output();
    if (t < from) continue;
    EXPECT_TRUE(out.valid);
    se += std::pow(out.heave - amplitude * std::cos(w * t + 0.3), 2);
    sr += std::pow(out.heave_rate + amplitude * w * std::sin(w * t + 0.3), 2);
    ++n;
    if (out.has_delayed && out.delayed_time != last_delayed && out.delayed_time >= from) {
      last_delayed = out.delayed_time;
      sd += std::pow(out.delayed_heave - amplitude * std::cos(w * out.delayed_time + 0.3), 2);
      ++nd;
    }
  }
  SineScore s;
  s.realtime_rms = std::sqrt(se / n);
  s.rate_rms = std::sqrt(sr / n);
  s.delayed_rms = nd > 0 ? std::sqrt(sd / nd) : 1e9;
  s.period = f.output().wave_period;
  return s;
}

class HeaveSine : public ::testing::TestWithParam<double> {};

SineScore sineRun(double period) {
  const SineScore s = runSine(HeaveOptions{}, 1.0, period, 0.02, 400.0, 200.0);
  std::printf("[ HEAVE ] sine 1 m, %.0f s, bias 0.02 m/s^2: real-time RMS %.5f m, rate %.5f m/s, delayed %.5f m, "
              "period %.3f s\n",
              period, s.realtime_rms, s.rate_rms, s.delayed_rms, s.period);
  return s;
}

TEST_P(HeaveSine, TracksThePeriodAndTheDelayedHeaveIsExact) {
  const double period = GetParam();
  const SineScore s = sineRun(period);
  EXPECT_NEAR(s.period, period, 0.02 * period);
  EXPECT_LT(s.delayed_rms, 0.005);
}

// At the tracked period the blend has no phase error in steady state.
TEST_P(HeaveSine, RealTimeHeaveWithinOneCentimetre) {
  const SineScore s = sineRun(GetParam());
  EXPECT_LT(s.realtime_rms, 0.01);
}

// At 15 s (measured, defaults, RMS 200-400 s): delayed 0.69 mm with the
// Wiener smoother (session 6; the quadratic detrend of sessions 3-5 gave
// 8.6 mm against the 5 mm bound: its window's detrend takes part of a 15 s
// wave), real time 7.82 mm (session 7; the 4.4 mm once here was older code),
// tracked period 14.90 s (within its 2 %).
INSTANTIATE_TEST_SUITE_P(Periods, HeaveSine, ::testing::Values(4.0, 8.0));
INSTANTIATE_TEST_SUITE_P(LongPeriod, HeaveSine, ::testing::Values(15.0));

class HeaveSineLongPeriod : public ::testing::TestWithParam<double> {};

TEST_P(HeaveSineLongPeriod, RealTimeHeaveWithinOneCentimetre) {
  const SineScore s = sineRun(GetParam());
  EXPECT_LT(s.realtime_rms, 0.01);
}
INSTANTIATE_TEST_SUITE_P(Periods, HeaveSineLongPeriod, ::testing::Values(15.0));

// The oscillator filter steps once per 10 ms of samples (8 at 800 Hz); in
// between, the output is carried on the step's rate and acceleration: per
// sample it is stamped with the sample's time, and the change from one
// sample to the next follows the truth's (1 m, 8 s sine: 1 mm per sample)
// within 0.1 mm, at the steps' updates too.
TEST(HeaveFilter, OutputPerSampleIsContinuousBetweenTheFiltersSteps) {
  HeaveFilter f(HeaveOptions{});
  const double w = kTwoPi / 8.0, dt = 1.0 / 800.0;
  double last = 0.0, worst = 0.0;
  for (int i = 1; i <= 800 * 250; ++i) {
    const double t = i * dt;
    f.update(t, dt, -w * w * std::cos(w * t));
    ASSERT_EQ(f.output().time, t);
    const double z = f.output().heave;
    if (t > 200.0) worst = std::max(worst, std::abs((z - last) - (std::cos(w * t) - std::cos(w * (t - dt)))));
    last = z;
  }
  std::printf("[ HEAVE ] 1 m 8 s sine at 800 Hz: largest per-sample change of the heave off the truth's %.2e m\n",
              worst);
  EXPECT_TRUE(f.output().valid);
  EXPECT_LT(worst, 1e-4);
}

// Register 116: a non-zero HeaveCutoffFreq is "used instead of the adaptive
// cut-off frequency" whatever the design: the chain at that cut-off, the
// same output bit for bit as with the chain chosen explicitly.
TEST(HeaveFilter, FixedHeaveCutoffSelectsTheChainAtThatCutoff) {
  HeaveOptions fixed;
  fixed.heave_cutoff_freq = 0.1;
  HeaveOptions chain = fixed;
  chain.realtime_kalman = 0.0;
  HeaveFilter a(fixed), b(chain), kalman(HeaveOptions{});
  const double w = kTwoPi / 8.0, dt = 1.0 / 800.0;
  double differs_from_kalman = 0.0;
  for (int i = 1; i <= 800 * 120; ++i) {
    const double t = i * dt;
    const double acc = -w * w * std::cos(w * t) + 0.01;
    a.update(t, dt, acc);
    b.update(t, dt, acc);
    kalman.update(t, dt, acc);
    ASSERT_EQ(a.output().heave, b.output().heave) << i;
    ASSERT_EQ(a.output().heave_rate, b.output().heave_rate) << i;
    differs_from_kalman = std::max(differs_from_kalman, std::abs(a.output().heave - kalman.output().heave));
  }
  EXPECT_GT(differs_from_kalman, 1e-4);  // the default design is another filter
  auto bad = heaveOptionsFromYaml(YAML::Load("{realtime_kalman: 0.5}"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("heave.realtime_kalman"), std::string::npos) << bad.message();
}

// Allocation-free after construction, in both designs, through the wave
// model's changes (the tracked moments move every 20 Hz block), the delayed
// window's recomputation and a gap that restarts the filter.
TEST(HeaveFilter, UpdateIsAllocationFreeInBothDesigns) {
  for (const double design : {1.0, 0.0}) {
    HeaveOptions o;
    o.realtime_kalman = design;
    HeaveFilter f(o);
    const double dt = 1.0 / 800.0;
    double t = 0.0;
    const long before = vn::test::allocations();
    for (int i = 1; i <= 800 * 180; ++i) {
      t += (i == 800 * 60) ? 2.0 : dt;
      const double w = kTwoPi / (6.0 + 2.0 * std::sin(t / 50.0));
      f.update(t, dt, -w * w * std::cos(w * t));
    }
    EXPECT_EQ(vn::test::allocations() - before, 0) << design;
    EXPECT_TRUE(f.output().has_delayed) << design;
  }
}

// The complementary chain stays selectable (realtime_kalman: 0) and keeps
// meeting the pure-sine bound it met as the default.
TEST(HeaveFilter, ComplementaryChainStillMeetsTheSineBound) {
  HeaveOptions o;
  o.realtime_kalman = 0.0;
  for (const double period : {4.0, 8.0}) {
    const SineScore s = runSine(o, 1.0, period, 0.02, 400.0, 200.0);
    EXPECT_LT(s.realtime_rms, 0.01) << period;
    EXPECT_NEAR(s.period, period, 0.02 * period);
  }
}

}  // namespace
}  // namespace vn::nav

namespace vn::nav {
namespace {

TEST(HeaveOptions, Register116FieldsFromYamlAndRefusals) {
  EXPECT_TRUE(validate(HeaveOptions{}).ok());
  // Register 116's factory values (manual 8.4), apart from the recommended period.
  const HeaveOptions d;
  EXPECT_EQ(d.initial_wave_amplitude, 0.05);
  EXPECT_EQ(d.max_wave_period, 20.0);
  EXPECT_EQ(d.min_wave_amplitude, 0.05);
  EXPECT_EQ(d.delayed_heave_cutoff_freq, 0.08);
  EXPECT_EQ(d.heave_cutoff_freq, 0.0);
  EXPECT_EQ(d.heave_rate_cutoff_freq, 0.0);
  EXPECT_EQ(d.initial_wave_period, 5.0);
  EXPECT_EQ(d.delay, 50.0);
  auto o = heaveOptionsFromYaml(YAML::Load("{initial_wave_period: 8, max_wave_period: 25, heave_cutoff_freq: 0.1}"));
  ASSERT_TRUE(o.ok()) << o.message();
  EXPECT_EQ(o->initial_wave_period, 8.0);
  EXPECT_EQ(o->max_wave_period, 25.0);
  EXPECT_EQ(o->heave_cutoff_freq, 0.1);
  auto bad = heaveOptionsFromYaml(YAML::Load("{wave_period: 8}"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("heave.wave_period"), std::string::npos) << bad.message();
  auto range = heaveOptionsFromYaml(YAML::Load("{initial_wave_period: 30}"));  // above max_wave_period 20
  ASSERT_FALSE(range.ok());
  EXPECT_NE(range.message().find("max_wave_period"), std::string::npos) << range.message();
  auto neg = heaveOptionsFromYaml(YAML::Load("{heave_rate_cutoff_freq: -1}"));
  ASSERT_FALSE(neg.ok());
  EXPECT_NE(neg.message().find("heave.heave_rate_cutoff_freq"), std::string::npos) << neg.message();
  auto fit = heaveOptionsFromYaml(YAML::Load("{fit_time_constant: 10}"));  // 0 (off) or >= 30 s
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.message().find("heave.fit_time_constant"), std::string::npos) << fit.message();
}

TEST(HeaveFilter, InitialWavePeriodZeroTurnsHeaveOff) {
  HeaveOptions o;
  o.initial_wave_period = 0.0;  // the device's factory setting
  ASSERT_TRUE(validate(o).ok());
  HeaveFilter f(o);
  for (int i = 1; i < 800 * 200; ++i) f.update(i / 800.0, 1.0 / 800.0, std::sin(i / 800.0));
  EXPECT_FALSE(f.output().valid);
  EXPECT_FALSE(f.output().has_delayed);
  EXPECT_NEAR(f.output().time, (800 * 200 - 1) / 800.0, 1e-9);
}

TEST(HeaveFilter, GarbageAndTimeJumpsNeverProduceNaN) {
  HeaveFilter f(HeaveOptions{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inputs[] = {nan, std::numeric_limits<double>::infinity(), 1e300, -1e300, 0.0, 3.0};
  double t = 0.0;
  for (int i = 0; i < 800 * 120; ++i) {
    t += (i % 5000 == 0) ? 2.0 : 1.0 / 800.0;  // gaps restart the filter
    const double dt = (i % 777 == 0) ? -1.0 : 1.0 / 800.0;
    f.update(t, dt, inputs[i % 6] * ((i % 6 == 5) ? std::sin(t) : 1.0));
    if (i % 999 == 0) f.update(t - 5.0, 1.0 / 800.0, 1.0);  // out of order: ignored
    const HeaveOutput& o = f.output();
    ASSERT_TRUE(std::isfinite(o.heave) && std::isfinite(o.heave_rate) && std::isfinite(o.wave_period) &&
                std::isfinite(o.delayed_heave))
        << i;
  }
}

// vn-driver's imu_t carries the interval as a float: 0.00125f is
// 0.0012499999721 s.  The delayed heave's time stamp must still be the time
// its value refers to (a filter that counted 40 such intervals as short of
// 50 ms closed every block one sample late and stamped the delayed heave
// 1.25 s off: 0.45 m RMS error on the 2 m ship sea).
TEST(HeaveFilter, DelayedTimeStampHoldsWithFloatIntervals) {
  HeaveFilter f(HeaveOptions{});
  const double w = kTwoPi / 8.0, step = 1.0 / 800.0;
  const double dt = static_cast<double>(static_cast<float>(step));
  ASSERT_LT(dt, step);
  double sd = 0.0, last = -1.0;
  int nd = 0;
  for (int i = 1; i * step <= 300.0; ++i) {
    const double t = i * step;
    const double a = -w * (std::sin(w * t) - std::sin(w * (t - step))) / step;  // z = cos(w t)
    f.update(t, dt, a);
    const HeaveOutput& o = f.output();
    if (!o.has_delayed || o.delayed_time == last || o.delayed_time < 150.0) continue;
    last = o.delayed_time;
    sd += std::pow(o.delayed_heave - std::cos(w * o.delayed_time), 2);
    ++nd;
  }
  ASSERT_GT(nd, 1000);
  EXPECT_LT(std::sqrt(sd / nd), 0.005);
}

TEST(HeaveFilter, DelayedHeaveIsFiftySecondsOldWithItsOwnTimeStamp) {
  HeaveFilter f(HeaveOptions{});
  const double dt = 1.0 / 800.0;
  int i = 1;
  for (; i * dt < 99.0; ++i) f.update(i * dt, dt, 0.0);
  EXPECT_FALSE(f.output().has_delayed);  // the 100 s window is not full yet
  for (; i * dt < 120.0; ++i) f.update(i * dt, dt, 0.0);
  ASSERT_TRUE(f.output().has_delayed);
  // 50 s to the centre of the window's newest 20 Hz block (25 ms before its
  // end), plus up to one block (50 ms) since that block was completed.
  const double age = f.output().time - f.output().delayed_time;
  EXPECT_GE(age, 50.025 - 1e-9);
  EXPECT_LE(age, 50.075 + 1e-9);
}

}  // namespace
}  // namespace vn::nav
