// One 800 Hz tick of vn-sim's output side: three binary outputs at 800 Hz
// with IMU fields (delta theta/velocity included) plus async ASCII YMR at
// 200 Hz, the port buffers drained every tick as the pty writer does.
#include <benchmark/benchmark.h>

#include <memory>

#include "../sim/sim_test_snapshot.h"
#include "vn/protocol/register_value.h"
#include "vn/sim/output_generator.h"

namespace vn::sim {
namespace {

namespace bin = protocol::binary;

void BM_OutputTick(benchmark::State& state) {
  auto snapshot = testing::makeSnapshot();
  snapshot->tick_delta_theta = {1e-4, -2e-4, 3e-4};
  snapshot->tick_delta_v = {1e-3, 2e-3, -9.8 / 800};
  auto regs = std::make_unique<RegisterFile>();
  (void)regs->write(6, "14", SerialPort::kOne);
  (void)regs->write(7, "200", SerialPort::kOne);
  (void)regs->write(6, "0", SerialPort::kTwo);
  bin::OutputSelection imu;
  imu.set(bin::Group::kCommon, bin::common::kTimeStartup)
      .set(bin::Group::kImu, bin::imu::kUncompAccel)
      .set(bin::Group::kImu, bin::imu::kUncompGyro)
      .set(bin::Group::kImu, bin::imu::kTemp)
      .set(bin::Group::kImu, bin::imu::kDeltaTheta)
      .set(bin::Group::kImu, bin::imu::kDeltaVel)
      .set(bin::Group::kImu, bin::imu::kAccel)
      .set(bin::Group::kImu, bin::imu::kAngularRate);
  for (int n = 1; n <= 3; ++n) {
    regs->set(protocol::binaryOutputValue(*protocol::findRegister(74 + n),
                                          bin::BinaryOutputConfig{static_cast<std::uint16_t>(n), 1, imu}));
  }
  auto out = std::make_unique<PortOutputs>();
  OutputGenerator gen;
  std::int64_t tick = 0;
  std::size_t bytes = 0;
  for (auto _ : state) {
    out->clear();
    snapshot->tick = tick++;
    gen.tick(*snapshot, *regs, *out);
    bytes += out->ports[0].size() + out->ports[1].size();
    benchmark::DoNotOptimize(out->ports[0].bytes().data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  state.counters["bytes/tick"] = static_cast<double>(bytes) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_OutputTick);

}  // namespace
}  // namespace vn::sim

BENCHMARK_MAIN();
