// The delayed heave's Wiener smoother (heave_delayed_wiener.h) on synthetic
// windows whose answers are known independently: the double integration
// -1/w^2 inside the band the window has power in, nothing outside it, and
// register 116's DelayedHeaveCutoffFreq as the -3 dB point of its high-pass.
#include "vn/nav/heave_delayed_wiener.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "vn/nav/heave_filter.h"

namespace vn::nav {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// A window of 20 Hz samples: `count` sines of acceleration amplitude 1 at
// random frequencies in [low, high] with random phases (a stationary
// irregular sea, not a pulse train) in white noise of the given density
// (sample sigma density / sqrt(step)).
DelayedWiener filled(double low, double high, int count, double density, std::uint64_t seed) {
  DelayedWienerOptions o;
  o.noise_density = density;
  DelayedWiener f;
  f.configure(2001, o);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> omegas, phases;
  for (int j = 0; j < count; ++j) {
    omegas.push_back(low + (high - low) * uniform(rng));
    phases.push_back(kTwoPi * uniform(rng));
  }
  std::normal_distribution<double> normal(0.0, density / std::sqrt(o.step));
  for (int i = 0; i < 2001; ++i) {
    double a = normal(rng);
    for (int j = 0; j < count; ++j) a += std::cos(omegas[j] * i * o.step + phases[j]);
    f.push(a);
  }
  return f;
}

// Inside a band of several components the weights are the double
// integration; where the window holds only noise (far below and far above
// the band) they pass almost nothing, and a constant not at all.
TEST(DelayedWiener, DoubleIntegrationInTheBandNothingOutside) {
  const DelayedWiener f = filled(0.8, 2.0, 40, 1.37e-3, 1);
  ASSERT_TRUE(f.full());
  for (const double w : {1.0, 1.4, 1.8}) {
    const double ideal = -1.0 / (w * w);
    std::printf("[ WIENER ] response at %.2f rad/s: %.5f s^2 (double integration %.5f)\n", w, f.response(w), ideal);
    EXPECT_NEAR(f.response(w) / ideal, 1.0, 0.01) << w;
  }
  // Double integration would weigh 0.2 rad/s by 25 s^2 and 8 rad/s by 0.016.
  EXPECT_LT(std::abs(f.response(0.2)), 0.05 * 25.0);
  EXPECT_LT(std::abs(f.response(8.0)), 0.05 / 64.0);
  EXPECT_NEAR(f.response(0.0), 0.0, 1e-9);
}

// The delayed heave of a known double-integrated signal: a 1 m, 6 s sine in
// the sensor's white noise comes out at the window centre within 1 mm, where
// the noise double integrated over the window alone is centimetres.
TEST(DelayedWiener, CentreValueOfANoisySine) {
  DelayedWienerOptions o;
  DelayedWiener f;
  f.configure(2001, o);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, o.noise_density / std::sqrt(o.step));
  const double w = kTwoPi / 6.0;
  double se = 0.0;
  int n = 0;
  for (int i = 0; i < 6000; ++i) {
    const double t = i * o.step;
    f.push(-w * w * std::cos(w * t) + normal(rng));
    if (!f.full()) continue;
    const double centre_time = (i - 1000) * o.step;
    const double e = f.centre() - std::cos(w * centre_time);
    se += e * e;
    ++n;
  }
  ASSERT_GT(n, 3000);
  std::printf("[ WIENER ] 1 m 6 s sine in 0.14 mg/sqrt(Hz) noise: centre RMS error %.5f m\n", std::sqrt(se / n));
  EXPECT_LT(std::sqrt(se / n), 0.001);
}

// Register 116's DelayedHeaveCutoffFreq is the delayed heave filter's cut-off
// frequency: a sea at that frequency comes through at -3 dB (1/sqrt 2), one
// at twice it whole, one at half it attenuated (4th order: 1/sqrt(257)).
TEST(HeaveFilter, DelayedHeaveCutoffFreqIsTheMinus3dBPointOfTheDelayedHeave) {
  HeaveOptions o;
  o.delayed_heave_cutoff_freq = 0.6;  // rad/s
  const double dt = 1.0 / 800.0;
  for (const double ratio : {0.5, 1.0, 2.0}) {
    const double w = ratio * o.delayed_heave_cutoff_freq;
    HeaveFilter f(o);
    double sc = 0.0, ss = 0.0, sn = 0.0;  // least-squares amplitude of the delayed heave against cos(w t)
    double last = -1.0;
    for (int i = 1; i * dt <= 400.0; ++i) {
      const double t = i * dt;
      // The mean acceleration over the step of z = cos(w t).
      f.update(t, dt, -w * (std::sin(w * t) - std::sin(w * (t - dt))) / dt);
      const HeaveOutput& out = f.output();
      if (!out.has_delayed || out.delayed_time == last || out.delayed_time < 150.0) continue;
      last = out.delayed_time;
      sc += out.delayed_heave * std::cos(w * out.delayed_time);
      ss += out.delayed_heave * std::sin(w * out.delayed_time);
      sn += 1.0;
    }
    ASSERT_GT(sn, 1000.0);
    // Over whole periods sum cos^2 = n / 2.
    const double gain = 2.0 * std::hypot(sc, ss) / sn;
    const double expected = 1.0 / std::sqrt(1.0 + std::pow(1.0 / ratio, 8));
    std::printf("[ WIENER ] cut-off %.2f rad/s, sea at %.2f rad/s: delayed gain %.4f (Butterworth %.4f)\n",
                o.delayed_heave_cutoff_freq, w, gain, expected);
    EXPECT_NEAR(gain, expected, 0.03) << ratio;
  }
}

// delayed_wiener selects the design (0: the quadratic detrend of sessions 3-5)
// and anything else is refused by name.
TEST(HeaveOptions, DelayedWienerIsZeroOrOne) {
  EXPECT_EQ(HeaveOptions{}.delayed_wiener, 1.0);
  auto detrend = heaveOptionsFromYaml(YAML::Load("{delayed_wiener: 0}"));
  ASSERT_TRUE(detrend.ok()) << detrend.message();
  EXPECT_EQ(detrend->delayed_wiener, 0.0);
  auto bad = heaveOptionsFromYaml(YAML::Load("{delayed_wiener: 0.5}"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("heave.delayed_wiener"), std::string::npos) << bad.message();
}

}  // namespace
}  // namespace vn::nav
