// HeaveFilter::update per 800 Hz sample, including the delayed heave's window
// work (one recomputation per 20 Hz decimated sample, amortised) and the
// oscillator filter's 10 ms steps (one per 8 samples); and one AhrsFilter
// propagate + accel + mag update.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "vn/nav/ahrs_filter.h"
#include "vn/nav/heave_filter.h"
#include "vn/sim/jonswap.h"

namespace {

// state.range(0): the real-time design, 1 the oscillator Kalman filter (the
// default), 0 the complementary chain.
void BM_HeaveUpdate(benchmark::State& state) {
  vn::nav::HeaveOptions options;
  options.realtime_kalman = static_cast<double>(state.range(0));
  vn::nav::HeaveFilter f(options);
  const double dt = 1.0 / 800.0, w = 6.283185307179586 / 8.0;
  double t = 0.0;
  // Fill the delay line first so every sample pays the full cost.
  for (int i = 0; i < 800 * 110; ++i) {
    t += dt;
    f.update(t, dt, -w * w * std::cos(w * t));
  }
  for (auto _ : state) {
    t += dt;
    f.update(t, dt, -w * w * std::cos(w * t));
    benchmark::DoNotOptimize(f.output().heave);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HeaveUpdate)->Arg(1)->Arg(0);

// The default design on a sea as wide as JONSWAP (vn-sim's Hs 3 m, Tp 14 s
// components), where the wave model has two sections once the delayed
// heave's moments exist (a sine keeps one section: BM_HeaveUpdate).
// state.range(0): wave_model_shape (1 the default, 0 one section).
void BM_HeaveUpdateSea(benchmark::State& state) {
  vn::nav::HeaveOptions options;
  options.wave_model_shape = static_cast<double>(state.range(0));
  vn::nav::HeaveFilter f(options);
  const auto waves = vn::sim::jonswapComponents(3.0, 14.0, 3.3, 96, 16);
  const double dt = 1.0 / 800.0;
  double t = 0.0;
  const auto accel = [&waves](double time) {
    double a = 0.0;
    for (const auto& c : waves) a -= c.amplitude * c.omega * c.omega * std::cos(c.omega * time + c.phase);
    return a;
  };
  // The input is tabulated for 200 s (the sum of 96 sinusoids would cost
  // more than the filter), then repeats.
  std::vector<double> table(static_cast<std::size_t>(200.0 / dt));
  for (std::size_t i = 0; i < table.size(); ++i) table[i] = accel(static_cast<double>(i) * dt);
  std::size_t i = 0;
  for (int k = 0; k < 800 * 110; ++k) {
    t += dt;
    f.update(t, dt, table[i]);
    i = (i + 1) % table.size();
  }
  for (auto _ : state) {
    t += dt;
    f.update(t, dt, table[i]);
    i = (i + 1) % table.size();
    benchmark::DoNotOptimize(f.output().heave);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HeaveUpdateSea)->Arg(1)->Arg(0);

// The first 60 s after a start, per 800 Hz sample (the length of
// estimator_offline_bench's log): the wave model's 30 s time-varying start
// (a covariance step per filter step) and no delayed heave yet.
void BM_HeaveUpdateFirstMinute(benchmark::State& state) {
  vn::nav::HeaveFilter f{vn::nav::HeaveOptions{}};
  const double dt = 1.0 / 800.0, w = 6.283185307179586 / 8.0;
  for (auto _ : state) {
    f.reset();
    double t = 0.0;
    for (int i = 0; i < 800 * 60; ++i) {
      t += dt;
      f.update(t, dt, -w * w * std::cos(w * t));
    }
    benchmark::DoNotOptimize(f.output().heave);
  }
  state.SetItemsProcessed(state.iterations() * 800 * 60);
}
BENCHMARK(BM_HeaveUpdateFirstMinute)->Unit(benchmark::kMillisecond);

void BM_AhrsPropagateAndUpdate(benchmark::State& state) {
  vn::nav::AhrsFilter ahrs(vn::nav::AhrsOptions{});
  const Eigen::Vector3d ref(0.21, 0.01, 0.42);
  (void)ahrs.initialize(Eigen::Vector3d(0, 0, -9.81), ref, ref);
  const Eigen::Vector3d dtheta(1e-5, -2e-5, 3e-5);
  for (auto _ : state) {
    ahrs.propagate(dtheta, 1.0 / 800.0);
    ahrs.updateAccel(Eigen::Vector3d(0.01, -0.02, -9.8), 9.81);
    ahrs.updateMag(ref, ref);
    benchmark::DoNotOptimize(ahrs.attitude().coeffs());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AhrsPropagateAndUpdate);

}  // namespace

BENCHMARK_MAIN();
