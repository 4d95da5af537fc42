// The heave filter against vn-sim's `ship` scenario truth, in-process.  The
// input is what the navigator will give it: the simulated IMU specific force
// (with its bias and noise) rotated by the TRUE attitude, gravity removed, so
// this measures the heave filter and not an attitude estimate.
//
// Score: RMS error after the start-up (200 s), against the amplitude Hs / 2.
// Targets (issue 5): real time <= max(4 cm, 4 %), delayed <= max(1.5 cm, 1.5 %).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "vn/nav/heave_filter.h"
#include "vn/sim/physics.h"

namespace vn::nav {
namespace {

struct Score {
  double realtime_rms = 0.0, realtime_max = 0.0, rate_rms = 0.0;
  double delayed_rms = 0.0, delayed_max = 0.0;
  double tracked_period = 0.0;
  int delayed_count = 0;
  // Attribution: the same filter fed the noise-free true down acceleration
  // (what is left is the filter's own distortion), and the measured input's
  // error against that truth after its mean is removed.
  double noise_free_rms = 0.0, input_error_rms = 0.0;
  int no_sea_samples = 0;  // judged no sea (HeaveOptions::sea_detection), from the start: must be none
};

Score runShip(double hs, double tp, int seed, double duration = 500.0, double score_from = 200.0) {
  Score sc;
  const std::string yaml = "seed: " + std::to_string(seed) + "\nscenario: {name: ship, duration: " +
                           std::to_string(duration) + ", ship: {significant_wave_height: " + std::to_string(hs) +
                           ", peak_period: " + std::to_string(tp) + "}}\n";
  auto config = vn::sim::simConfigFromYamlText(yaml);
  EXPECT_TRUE(config.ok()) << config.message();
  if (!config.ok()) return sc;
  auto sim = vn::sim::PhysicsSimulation::create(*config, VN_DATA_DIR);
  EXPECT_TRUE(sim.ok()) << sim.message();
  if (!sim.ok()) return sc;
  HeaveFilter heave(HeaveOptions{}), noise_free(HeaveOptions{});
  double sn = 0.0, si = 0.0, si2 = 0.0;
  std::vector<double> truth_time, truth_heave;
  truth_time.reserve(static_cast<std::size_t>(duration * 800 + 10));
  truth_heave.reserve(truth_time.capacity());
  double se = 0.0, sr = 0.0, sd = 0.0;
  int n = 0;
  double last_delayed_time = -1.0;
  while (!sim->done()) {
    const vn::sim::PhysicsSample& s = sim->step();
    const vn::sim::TruthState& t = s.truth.truth;
    truth_time.push_back(t.time);
    truth_heave.push_back(t.heave);
    if (s.imu.dt <= 0.0) continue;
    const double a_down = (t.q_nb * s.imu.accel).z() + t.gravity_ned.z();
    heave.update(t.time, s.imu.dt, a_down);
    noise_free.update(t.time, s.imu.dt, t.acceleration_ned.z());
    const HeaveOutput& o = heave.output();
    if (!o.sea || !noise_free.output().sea) ++sc.no_sea_samples;
    if (t.time < score_from) continue;
    sn += (noise_free.output().heave - t.heave) * (noise_free.output().heave - t.heave);
    si += a_down - t.acceleration_ned.z();
    si2 += (a_down - t.acceleration_ned.z()) * (a_down - t.acceleration_ned.z());
    EXPECT_TRUE(o.valid);
    const double e = o.heave - t.heave;
    se += e * e;
    sr += (o.heave_rate - t.heave_rate) * (o.heave_rate - t.heave_rate);
    sc.realtime_max = std::max(sc.realtime_max, std::abs(e));
    ++n;
    if (o.has_delayed && o.delayed_time != last_delayed_time && o.delayed_time >= score_from) {
      last_delayed_time = o.delayed_time;
      // Truth at the delayed time stamp, linearly interpolated between IMU samples.
      const double idx = o.delayed_time * 800.0;
      const std::size_t i = static_cast<std::size_t>(std::floor(idx));
      if (i + 1 < truth_heave.size()) {
        const double f = idx - static_cast<double>(i);
        const double truth = truth_heave[i] + f * (truth_heave[i + 1] - truth_heave[i]);
        const double d = o.delayed_heave - truth;
        sd += d * d;
        sc.delayed_max = std::max(sc.delayed_max, std::abs(d));
        ++sc.delayed_count;
      }
    }
  }
  EXPECT_GT(n, 0);
  EXPECT_EQ(sc.no_sea_samples, 0) << "a ship sea judged no sea";
  sc.realtime_rms = std::sqrt(se / std::max(n, 1));
  sc.rate_rms = std::sqrt(sr / std::max(n, 1));
  sc.noise_free_rms = std::sqrt(sn / std::max(n, 1));
  const double mean_input_error = si / std::max(n, 1);
  sc.input_error_rms = std::sqrt(std::max(0.0, si2 / std::max(n, 1) - mean_input_error * mean_input_error));
  sc.delayed_rms = std::sqrt(sd / std::max(sc.delayed_count, 1));
  sc.tracked_period = heave.output().wave_period;
  return sc;
}

struct Case {
  double hs, tp;
  int seed;
};
// A stable name for ctest (the default prints the struct's bytes, padding included).
void PrintTo(const Case& c, std::ostream* os) { *os << "Hs " << c.hs << " m, Tp " << c.tp << " s, seed " << c.seed; }

class HeaveShip : public ::testing::TestWithParam<Case> {};

void print(const Case& c, const Score& s) {
  const double amplitude = c.hs / 2.0;
  std::printf("[ HEAVE ] Hs %.1f m Tp %4.1f s: real-time RMS %.4f m (max %.4f, limit %.4f), rate RMS %.4f m/s, "
              "delayed RMS %.4f m (max %.4f, limit %.4f, %d samples), tracked period %.2f s; noise-free input: "
              "real-time RMS %.4f m; input error (mean removed) RMS %.4f m/s^2\n",
              c.hs, c.tp, s.realtime_rms, s.realtime_max, std::max(0.04, 0.04 * amplitude), s.rate_rms,
              s.delayed_rms, s.delayed_max, std::max(0.015, 0.015 * amplitude), s.delayed_count, s.tracked_period,
              s.noise_free_rms, s.input_error_rms);
}

TEST_P(HeaveShip, DelayedHeaveWithinTheTarget) {
  const Case c = GetParam();
  const Score s = runShip(c.hs, c.tp, c.seed);
  print(c, s);
  EXPECT_GT(s.delayed_count, 100);
  EXPECT_LE(s.delayed_rms, std::max(0.015, 0.015 * c.hs / 2.0));
  // The delayed heave is the more accurate one.
  EXPECT_LT(s.delayed_rms, s.realtime_rms);
}

// The real-time target, per sea state: all 8 met since session 7 (a case not
// met would be kept with the bound, disabled: DISABLED_NotMet).
class HeaveShipRealTime : public ::testing::TestWithParam<Case> {};

TEST_P(HeaveShipRealTime, RealTimeHeaveWithinTheTarget) {
  const Case c = GetParam();
  const Score s = runShip(c.hs, c.tp, c.seed);
  print(c, s);
  EXPECT_LE(s.realtime_rms, std::max(0.04, 0.04 * c.hs / 2.0));
}

// Measured with the default real-time design (session 7): the oscillator
// Kalman filter (heave_wave_kalman.h), three zeros at s = 0, on the
// two-section model in JONSWAP's proportions about the delayed heave's
// zero-crossing frequency (wave_model_shape 1, heave_filter.h), RMS
// 200-500 s: Hs 0.5 m Tp 4 s 0.62 cm, 2 m / 4 s 1.06, 1 m / 6 s 1.05,
// 2 m / 8 s 2.19, 0.5 m / 20 s 2.89 (limit 4); 5 m / 10 s 4.03 (limit 10);
// 3 m / 14 s 5.55 (limit 6, not met before session 7); 5 m / 20 s 8.53
// (limit 10).  Session 8 (the filter stepped on 10 ms means, WaveKalman's
// measurement the change of z' over the step): the same but 2 m / 4 s 1.09
// (max 3.60 against 3.64 cm).  Session 6 (one section from the moments, wave_model_shape 0):
// 0.69, 1.22, 1.22, 2.42, 3.21, 4.67, 6.61 (NOT met), 9.21 cm.  With
// wave_model_fit 1 (session 6: fitted to the delayed heave's spectrum every
// 10 s, two double-resonator sections, heave_spectrum_fit.h; noise-free input
// in brackets): 0.73 (0.45), 1.29 (1.03), 1.21 (0.80), 2.46 (1.68), 3.10
// (2.56), 4.63 (3.07), 6.44 (4.64), 9.80 (6.94) cm.  Session 5 (two zeros,
// moments only): 0.74, 1.38, 1.36, 2.68, 3.31, 5.23, 7.13, 10.87 cm.
INSTANTIATE_TEST_SUITE_P(Met, HeaveShipRealTime,
                         ::testing::Values(Case{0.5, 4.0, 11}, Case{2.0, 4.0, 12}, Case{1.0, 6.0, 13},
                                           Case{5.0, 10.0, 15}, Case{2.0, 8.0, 14}, Case{0.5, 20.0, 18},
                                           Case{5.0, 20.0, 17}, Case{3.0, 14.0, 16}));
// Tried for 3 m / 14 s before session 7 (all 8 cases each, limit 6 cm):
// three zeros without the fit 6.70 cm (5/20: 9.06); two zeros with the fit
// 6.64 cm (5/20: 10.98); four zeros 6.24 cm with the fit but a 27 cm spike
// at 0.5 m / 4 s (7.07 without it); a bias walk of 3e-5 / 5e-5
// m/s^2/sqrt(s) with two zeros and the fit: 6.84 / 6.76 cm (5/20: 9.59 /
// 9.99).

// Delayed heave, default design (delayed_wiener: 1, heave_delayed_wiener.h:
// the double integral through a band-pass from the window's own spectrum),
// RMS of the delayed heave at delayed times 200-450 s, measured: Hs 0.5 m
// Tp 4 s 0.07 cm, Hs 2 m Tp 4 s 0.15 cm, Hs 1 m Tp 6 s 0.13 cm, Hs 2 m Tp 8 s
// 0.47 cm, Hs 3 m Tp 14 s 1.48 cm (limit 2.25), Hs 0.5 m Tp 20 s 1.14 cm,
// limit 1.5 cm; Hs 5 m Tp 10 s 0.72 cm, Hs 5 m Tp 20 s 1.52 cm, limit 3.75.
// (The quadratic detrend of sessions 3-5, delayed_wiener: 0: 1.505, 1.30,
// 0.82, 1.14, 1.85, 1.26, 1.62, 2.22 cm: double-integrated accelerometer
// noise from ~0.06 rad/s up was its floor on the small short sea.)
INSTANTIATE_TEST_SUITE_P(WavePeriodsAndHeights, HeaveShip,
                         ::testing::Values(Case{0.5, 4.0, 11}, Case{2.0, 4.0, 12}, Case{1.0, 6.0, 13},
                                           Case{2.0, 8.0, 14}, Case{5.0, 10.0, 15}, Case{3.0, 14.0, 16},
                                           Case{5.0, 20.0, 17}, Case{0.5, 20.0, 18}));

}  // namespace
}  // namespace vn::nav
