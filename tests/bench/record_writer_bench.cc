// vn-estimator --record's writer: lcm::LogFile (before session 5) against
// vn::lcmlog::LcmLogWriter (now), one event of an IMU message's size per
// iteration, with --record's once-a-second flush (flushNow every 4000 events:
// a second of the 10x demo's IMU).  Both write the same bytes
// (EstimatorRecord.*, LcmLogIo.WritesTheBytesLcmWrites).
#include <benchmark/benchmark.h>
#include <lcm/lcm-cpp.hpp>
#include <unistd.h>

#include <cstdint>
#include <string>
#include <vector>

#include "vn/lcm_log_io.h"

namespace {

constexpr int kEventBytes = 400;
constexpr int kFlushEvery = 4000;

std::string tempPath(const char* tag) { return "/tmp/vn_record_bench_" + std::string(tag) + "_" + std::to_string(::getpid()) + ".lcm"; }

void BM_LcmLogFileWrite(benchmark::State& state) {
  const std::string path = tempPath("lcm");
  std::vector<std::uint8_t> data(kEventBytes, 7);
  {
    lcm::LogFile log(path, "w");
    std::int64_t t = 0;
    for (auto _ : state) {
      lcm::LogEvent e;
      e.eventnum = 0;
      e.timestamp = ++t;
      e.channel = "VN200_IMU";
      e.datalen = kEventBytes;
      e.data = data.data();
      benchmark::DoNotOptimize(log.writeEvent(&e));
    }
  }
  ::unlink(path.c_str());
  state.SetBytesProcessed(state.iterations() * kEventBytes);
}
// A fixed count, so callgrind totals compare: (total - a run with --benchmark_filter=None) / 400000.
BENCHMARK(BM_LcmLogFileWrite)->Iterations(400000);

void BM_LcmLogWriterWrite(benchmark::State& state) {
  const std::string path = tempPath("vn");
  std::vector<std::uint8_t> data(kEventBytes, 7);
  auto writer = vn::lcmlog::LcmLogWriter::create(path);
  if (!writer) {
    state.SkipWithError(writer.message().c_str());
    return;
  }
  std::int64_t t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize((*writer)->write("VN200_IMU", ++t, data.data(), kEventBytes));
    if (t % kFlushEvery == 0) (*writer)->flushNow();
  }
  (*writer)->close();
  ::unlink(path.c_str());
  state.SetBytesProcessed(state.iterations() * kEventBytes);
}
BENCHMARK(BM_LcmLogWriterWrite)->Iterations(400000);

}  // namespace

BENCHMARK_MAIN();
