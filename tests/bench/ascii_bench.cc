// Cost of the ASCII parse and format paths on typical lines.
#include <benchmark/benchmark.h>

#include <string_view>

#include "vn/protocol/ascii_command.h"
#include "vn/protocol/async_ascii.h"

namespace {
using namespace vn::protocol::ascii;

constexpr std::string_view kYmr =
    "$VNYMR,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,-0.001222,-0.000450,"
    "-0.001218*67\r\n";
constexpr std::string_view kCommand = "$VNWRG,75,1,160,1D,0001,000C,8006,0001,0014*XX\r\n";

void BM_ParseAsyncYmr(benchmark::State& state) {
  for (auto _ : state) {
    auto m = parseAsync(kYmr);
    benchmark::DoNotOptimize(m);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * kYmr.size()));
}
BENCHMARK(BM_ParseAsyncYmr);

void BM_FormatAsyncYmr(benchmark::State& state) {
  auto m = parseAsync(kYmr);
  if (!m.ok()) {
    state.SkipWithError(m.message().c_str());
    return;
  }
  char out[kMaxLineLength];
  for (auto _ : state) {
    auto line = formatAsync(*m, out);
    benchmark::DoNotOptimize(line);
  }
}
BENCHMARK(BM_FormatAsyncYmr);

void BM_ParseCommand(benchmark::State& state) {
  for (auto _ : state) {
    auto c = parseCommand(kCommand);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_ParseCommand);

}  // namespace

BENCHMARK_MAIN();
