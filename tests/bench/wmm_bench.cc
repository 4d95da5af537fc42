// One World Magnetic Model evaluation (the estimator calls it at low rate, at
// start-up and when the position moved), plus the LLA -> ECEF it contains.
#include <string>

#include <benchmark/benchmark.h>

#include "vn/nav/wgs84.h"
#include "vn/nav/wmm.h"

namespace {

void BM_WmmField(benchmark::State& state) {
  const auto model = vn::nav::MagneticModel::load(std::string(VN_DATA_DIR) + "/wmm/WMM2025.COF");
  if (!model.ok()) {
    state.SkipWithError(model.message().c_str());
    return;
  }
  double lat = 0.7;
  for (auto _ : state) {
    const vn::nav::MagneticField b = model->field(lat, -1.3, 250.0, 2026.3);
    benchmark::DoNotOptimize(b);
    lat = lat > 0.8 ? 0.7 : lat + 1e-6;  // defeat caching of the point
  }
}
BENCHMARK(BM_WmmField);

void BM_LlaToEcefToLla(benchmark::State& state) {
  Eigen::Vector3d lla(0.7, -1.3, 250.0);
  for (auto _ : state) {
    lla = vn::nav::llaFromEcef(vn::nav::ecefFromLla(lla));
    benchmark::DoNotOptimize(lla);
  }
}
BENCHMARK(BM_LlaToEcefToLla);

}  // namespace

BENCHMARK_MAIN();
