// One IMU step of the physical simulation (800 per simulated second): the
// truth generator per scenario, and the sensor models.  Real time needs
// well under 1.25 ms per step for everything.
#include <benchmark/benchmark.h>

#include "vn/sim/environment.h"
#include "vn/sim/gnss_model.h"
#include "vn/sim/imu_error_model.h"
#include "vn/sim/mag_model.h"
#include "vn/sim/sim_config.h"

namespace {

void truthStep(benchmark::State& state, const char* scenario) {
  vn::sim::SimConfig c;
  c.scenario = scenario;
  c.scenario_options.duration = 1e6;
  auto env = vn::sim::loadEnvironment(VN_DATA_DIR, c.scenario_options.decimal_year);
  auto gen = vn::sim::TruthGenerator::create(*vn::sim::makeMotion(c), c.scenario_options, *env);
  for (auto _ : state) benchmark::DoNotOptimize(gen->step());
}
BENCHMARK_CAPTURE(truthStep, static, "static");
BENCHMARK_CAPTURE(truthStep, drive, "drive");
BENCHMARK_CAPTURE(truthStep, flight, "flight");
BENCHMARK_CAPTURE(truthStep, ship, "ship");
BENCHMARK_CAPTURE(truthStep, calibration, "calibration");

void sensorModels(benchmark::State& state) {
  auto imu = vn::sim::ImuErrorModel::create({}, 1);
  auto mag = vn::sim::MagModel::create({}, 1);
  auto gnss = vn::sim::GnssModel::create({}, 1);
  vn::sim::ImuTruthSample t;
  vn::sim::TruthState truth;
  for (auto _ : state) {
    benchmark::DoNotOptimize(imu->apply(t));
    benchmark::DoNotOptimize(mag->measure(truth.mag_body));
    benchmark::DoNotOptimize(gnss->update(truth));
    truth.time += 1.0 / 800.0;
  }
}
BENCHMARK(sensorModels);

}  // namespace

BENCHMARK_MAIN();
