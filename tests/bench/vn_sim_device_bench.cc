// CPU cost of the virtual VN-200 per 800 Hz tick with three binary outputs
// on serial port 1 at 921600 baud: IMU (time, accel, gyro, delta theta and
// velocity) at 800 Hz, attitude (Ypr, quaternion, rates) at 400 Hz and INS
// at 50 Hz - about 70 % of the line - plus the factory-default ASCII INS
// output at 40 Hz.  At
// speed 0 the loop never sleeps, so time per tick x 800 is the share of a
// core the device needs in real time.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "vn/sim/sim_device.h"

namespace {

void BM_SimDeviceTick(benchmark::State& state) {
  std::string nvm = "/tmp/vn_sim_bench_nvm_" + std::to_string(::getpid());
  {
    std::ofstream out(nvm);
    out << "5@1,921600\n"
        << "75,1,1,05,0001,06C0\n"    // TimeStartup; DeltaTheta, DeltaVel, Accel, AngularRate
        << "76,1,2,01,0039\n"         // TimeStartup, Ypr, Qtn, AngularRate
        << "77,1,16,21,0001,0617\n";  // TimeStartup; InsStatus, PosLla, PosEcef, VelNed, PosU, VelU
  }
  vn::sim::SimConfig config = *vn::sim::simConfigFromYamlText("{scenario: {name: drive, duration: 3600}}");
  vn::sim::SimDeviceOptions options;
  options.port_path = "/tmp/vn_sim_bench_" + std::to_string(::getpid());
  options.nvm_path = nvm;
  options.data_dir = VN_DATA_DIR;
  options.speed = 0;
  auto device = vn::sim::SimDevice::create(config, options);
  if (!device) {
    state.SkipWithError(device.message().c_str());
    return;
  }
  for (auto _ : state) {
    if (!(*device)->step()) state.SkipWithError("scenario ended");
  }
  // Ticks per CPU second; 800 of them are one real-time second, so the
  // device's share of a core in real time is 800 / this rate.
  state.counters["ticks_per_cpu_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                         benchmark::Counter::kIsRate);
  std::remove(nvm.c_str());
}
BENCHMARK(BM_SimDeviceTick)->Unit(benchmark::kMicrosecond);

}  // namespace
BENCHMARK_MAIN();
