// Throughput of StreamParser on a VN-200-like stream: mostly binary packets of
// the IMU-rate selections, some ASCII and NMEA lines, a little garbage.
//   build/tests/stream_parser_bench --benchmark_filter=StreamParser
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "../support/stream_samples.h"
#include "vn/protocol/checksum.h"
#include "vn/protocol/stream_parser.h"

namespace vn::protocol {
namespace {

struct Workload {
  samples::Bytes bytes;
  std::uint64_t messages = 0;
};

// `binary_percent` of the messages are binary packets; the rest split between
// VN ASCII (8-bit and CRC) and NMEA; garbage bursts before 1 in 50 messages.
Workload makeStream(std::size_t target_size, std::uint32_t binary_percent) {
  samples::Rng rng(2024);
  const std::vector<binary::OutputSelection> selections = samples::imuSelections();
  Workload w;
  while (w.bytes.size() < target_size) {
    samples::Bytes m;
    std::uint32_t pick = rng.below(100);
    if (pick < binary_percent) {
      m = samples::encodePacket(selections[rng.below(static_cast<std::uint32_t>(selections.size()))], rng);
    } else if (pick % 3 == 0) {
      m = samples::asciiLine(samples::randomVnBody(rng), false);
    } else if (pick % 3 == 1) {
      m = samples::asciiLine(samples::randomVnBody(rng), true);
    } else {
      m = samples::asciiLine(samples::randomNmeaBody(rng), false);
    }
    if (rng.chance(2)) {
      samples::Bytes junk = samples::garbage(rng, 1 + rng.below(64), samples::Garbage::kAnyByte);
      w.bytes.insert(w.bytes.end(), junk.begin(), junk.end());
    }
    w.bytes.insert(w.bytes.end(), m.begin(), m.end());
    ++w.messages;
  }
  return w;
}

void parseStream(benchmark::State& state, std::uint32_t binary_percent) {
  static const Workload mostly_binary = makeStream(8 << 20, 95);
  static const Workload mostly_ascii = makeStream(8 << 20, 10);
  const Workload& w = binary_percent >= 50 ? mostly_binary : mostly_ascii;
  const std::size_t chunk = static_cast<std::size_t>(state.range(0));
  StreamParser parser;
  std::uint64_t found = 0;
  for (auto _ : state) {
    for (std::size_t offset = 0; offset < w.bytes.size(); offset += chunk) {
      std::span<const std::uint8_t> rest(w.bytes.data() + offset, std::min(chunk, w.bytes.size() - offset));
      while (std::optional<Message> m = parser.next(rest)) {
        benchmark::DoNotOptimize(m->bytes.data());
        ++found;
      }
    }
  }
  const double iterations = static_cast<double>(state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(w.bytes.size()));
  state.counters["msgs"] = benchmark::Counter(static_cast<double>(found), benchmark::Counter::kIsRate);
  state.counters["binary"] = benchmark::Counter(
      static_cast<double>(parser.stats().messageCount(MessageKind::kBinary)), benchmark::Counter::kIsRate);
  state.counters["lost"] = static_cast<double>(w.messages) * iterations - static_cast<double>(found);
  state.counters["resyncs/iter"] = static_cast<double>(parser.stats().resyncs) / iterations;
}

void BM_StreamParserMostlyBinary(benchmark::State& state) { parseStream(state, 95); }
void BM_StreamParserMostlyAscii(benchmark::State& state) { parseStream(state, 10); }
BENCHMARK(BM_StreamParserMostlyBinary)->Arg(65536)->Arg(4096)->Arg(256)->Arg(16)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StreamParserMostlyAscii)->Arg(65536)->Arg(4096)->Unit(benchmark::kMillisecond);

// The ceiling: the CRC alone over the same bytes.
void BM_Crc16Alone(benchmark::State& state) {
  static const Workload w = makeStream(8 << 20, 95);
  for (auto _ : state) benchmark::DoNotOptimize(crc16(w.bytes));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(w.bytes.size()));
}
BENCHMARK(BM_Crc16Alone)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vn::protocol

BENCHMARK_MAIN();
