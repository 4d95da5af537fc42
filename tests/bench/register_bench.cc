// Cost of the register codec on the async path: one VNYMR message's fields
// (register 27) parsed, formatted, and its binary form encoded/decoded.
#include <benchmark/benchmark.h>

#include <array>

#include "vn/protocol/register_catalogue.h"
#include "vn/protocol/register_value.h"

namespace vn::protocol {
namespace {

constexpr std::string_view kYmr =
    "+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,-0.001222,-0.000450,-0.001218";

void BM_ParseYmr(benchmark::State& state) {
  const RegisterSpec& spec = *findRegister(27);
  for (auto _ : state) {
    auto v = parseAsciiFields(spec, kYmr);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_ParseYmr);

void BM_FormatYmr(benchmark::State& state) {
  const RegisterSpec& spec = *findRegister(27);
  RegisterValue v = *parseAsciiFields(spec, kYmr);
  std::array<char, 256> out;
  for (auto _ : state) benchmark::DoNotOptimize(formatAsciiFields(v, out));
}
BENCHMARK(BM_FormatYmr);

void BM_BinaryRoundTripInsStateLla(benchmark::State& state) {
  const RegisterSpec& spec = *findRegister(72);
  RegisterValue v = factoryDefault(spec);
  std::array<std::uint8_t, 80> bytes;
  for (auto _ : state) {
    (void)encodeBinary(v, bytes);
    auto back = decodeBinary(spec, bytes);
    benchmark::DoNotOptimize(back);
  }
}
BENCHMARK(BM_BinaryRoundTripInsStateLla);

}  // namespace
}  // namespace vn::protocol

BENCHMARK_MAIN();
