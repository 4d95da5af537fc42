// The whole Xsens multi-position calibration (issue 6's speed target: <= 0.4 s
// on one core, file reading included): both text files read and parsed,
// static detection with the threshold scan, accelerometer fit, gyro fit.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "vn/calib/imu_calibration.h"
#include "vn/calib/text_samples.h"

namespace {

const std::string kDir = VN_TEST_DATA_DIR "/imu_tk/";

void BM_XsensAccelGyroCalibration(benchmark::State& state) {
  vn::calib::ImuCalibrationOptions o;
  o.accel.gravity = 9.81744;
  for (auto _ : state) {
    auto accel = vn::calib::readTextSamples(kDir + "xsens_acc.mat");
    auto gyro = vn::calib::readTextSamples(kDir + "xsens_gyro.mat");
    if (!accel || !gyro) {
      state.SkipWithError("cannot read the Xsens files");
      return;
    }
    auto c = vn::calib::calibrateImu(*accel, *gyro, o);
    if (!c) {
      state.SkipWithError(c.message().c_str());
      return;
    }
    benchmark::DoNotOptimize(c->gyro.result.C);
    state.counters["intervals"] = static_cast<double>(c->intervals.size());
    state.counters["accel_rms_mps2"] = c->accel.result.residual_rms_after;
    state.counters["gyro_rms_deg"] = c->gyro.result.residual_rms_after * 57.29577951308232;
  }
}
BENCHMARK(BM_XsensAccelGyroCalibration)->Unit(benchmark::kMillisecond);

void BM_XsensReadFiles(benchmark::State& state) {
  for (auto _ : state) {
    auto accel = vn::calib::readTextSamples(kDir + "xsens_acc.mat");
    auto gyro = vn::calib::readTextSamples(kDir + "xsens_gyro.mat");
    benchmark::DoNotOptimize(accel);
    benchmark::DoNotOptimize(gyro);
  }
}
BENCHMARK(BM_XsensReadFiles)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
