// HeaveFilter on synthetic signals with exact answers, and its options.
#include "vn/nav/heave_filter.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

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

TEST(HeaveFilter, PureSinusoidIsTrackedInRealTimeAndDelayed) {
  for (double period : {4.0, 8.0, 15.0}) {
    const SineScore s = runSine(HeaveOptions{}, 1.0, period, 0.02, 400.0, 200.0);
    std::printf("[ HEAVE ] sine 1 m, %.0f s, bias 0.02 m/s^2: real-time RMS %.5f m, rate %.5f m/s, delayed %.5f m, "
                "period %.3f s\n",
                period, s.realtime_rms, s.rate_rms, s.delayed_rms, s.period);
    // At the tracked period the real-time blend has no phase error.
    EXPECT_NEAR(s.period, period, 0.02 * period);
    EXPECT_LT(s.realtime_rms, 0.01);
    EXPECT_LT(s.delayed_rms, 0.005);
  }
}

}  // namespace
}  // namespace vn::nav
