// Decode/encode cost of binary output packets: the manual's example 1, a
// typical 800 Hz IMU packet, and a worst-case RawMeas with 255 satellites.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "vn/protocol/binary_output.h"

namespace vn::protocol::binary {
namespace {

std::vector<std::uint8_t> makePacket(const OutputSelection& s, int sats) {
  BinaryOutput v;
  v.gnss.sat_info.num_sats = static_cast<std::uint8_t>(sats);
  v.gnss.raw_meas.num_sats = static_cast<std::uint8_t>(sats);
  std::vector<std::uint8_t> buf(kMaxPacketSize);
  auto n = encodePacket(s, v, buf);
  buf.resize(n.ok() ? *n : 0);
  return buf;
}

OutputSelection imuSelection() {
  OutputSelection s;
  s.set(Group::kCommon, common::kTimeStartup)
      .set(Group::kCommon, common::kImu)
      .set(Group::kCommon, common::kDeltaThetaVel)
      .set(Group::kImu, imu::kUncompMag)
      .set(Group::kImu, imu::kTemp)
      .set(Group::kImu, imu::kPres);
  return s;
}

OutputSelection rawMeasSelection() {
  OutputSelection s;
  s.set(Group::kGnss, gnss::kRawMeas);
  return s;
}

void decode(benchmark::State& state, std::vector<std::uint8_t> packet) {
  auto out = std::make_unique<BinaryOutput>();
  for (auto _ : state) {
    Status s = decodePacket(packet, *out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out.get());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * packet.size()));
}

void BM_DecodeManualExample1(benchmark::State& state) {
  OutputSelection s;
  s.set(Group::kCommon, common::kYawPitchRoll);
  decode(state, makePacket(s, 0));
}
void BM_DecodeImuPacket(benchmark::State& state) { decode(state, makePacket(imuSelection(), 0)); }
void BM_DecodeRawMeas255(benchmark::State& state) { decode(state, makePacket(rawMeasSelection(), 255)); }

void BM_EncodeImuPacket(benchmark::State& state) {
  auto values = std::make_unique<BinaryOutput>();
  std::vector<std::uint8_t> buf(kMaxPacketSize);
  OutputSelection s = imuSelection();
  for (auto _ : state) {
    auto n = encodePacket(s, *values, buf);
    benchmark::DoNotOptimize(n);
  }
}

BENCHMARK(BM_DecodeManualExample1);
BENCHMARK(BM_DecodeImuPacket);
BENCHMARK(BM_DecodeRawMeas255);
BENCHMARK(BM_EncodeImuPacket);

}  // namespace
}  // namespace vn::protocol::binary

BENCHMARK_MAIN();
