// The magnetometer fit on 10 000 samples (target <= 50 ms, issue 6): the
// brief's strongest distortion, 1.5 mG noise, the whole sphere.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "vn/calib/mag_calibration.h"

namespace {

std::vector<Eigen::Vector3d> makeSamples(int n) {
  Eigen::Matrix3d S;
  S << 1.30, 0.20, -0.12, 0.20, 0.70, 0.15, -0.12, 0.15, 1.10;
  const Eigen::Vector3d B(0.5, -0.35, 0.25);
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d dir = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    out.push_back(S * (0.47 * dir) + B + 0.0015 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
  }
  return out;
}

void BM_MagCalibration(benchmark::State& state) {
  const auto samples = makeSamples(static_cast<int>(state.range(0)));
  vn::calib::MagCalibrationOptions o;
  o.reference_norm = 0.47;
  for (auto _ : state) {
    auto cal = vn::calib::calibrateMagnetometer(samples, o);
    benchmark::DoNotOptimize(cal);
    if (!cal || cal->result.verdict != vn::calib::Verdict::kAccept) state.SkipWithError("fit not accepted");
  }
}
BENCHMARK(BM_MagCalibration)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_EllipsoidFit(benchmark::State& state) {
  const auto samples = makeSamples(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto fit = vn::calib::fitEllipsoid(samples);
    benchmark::DoNotOptimize(fit);
  }
}
BENCHMARK(BM_EllipsoidFit)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
