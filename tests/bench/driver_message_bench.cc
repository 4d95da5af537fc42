// vn-driver's per-packet cost for a typical 800 Hz IMU packet: decode the
// bytes, build imu_t, LCM-encode it into a kept buffer.
// At 800 Hz the budget is 1250 µs per packet; this is the share the driver's
// own code takes.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "vn/driver/message_builder.h"
#include "vn/protocol/binary_output.h"
#include "vn/protocol/stream_parser.h"

namespace vn::driver {
namespace {

namespace bin = vn::protocol::binary;

// Common TimeStartup, AngularRate, Accel, Imu, MagPres, DeltaThetaVel: the
// compensated and uncompensated IMU set with its integrals and time stamp.
bin::OutputSelection imuSelection() {
  bin::OutputSelection s;
  s.set(bin::Group::kCommon, bin::common::kTimeStartup)
      .set(bin::Group::kCommon, bin::common::kAngularRate)
      .set(bin::Group::kCommon, bin::common::kAccel)
      .set(bin::Group::kCommon, bin::common::kImu)
      .set(bin::Group::kCommon, bin::common::kMagPres)
      .set(bin::Group::kCommon, bin::common::kDeltaThetaVel);
  return s;
}

std::vector<std::uint8_t> imuPacket() {
  auto v = std::make_unique<bin::BinaryOutput>();
  v->time.startup_ns = 123'456'789'000;
  v->imu.accel = {0.1f, -0.2f, -9.8f};
  v->imu.angular_rate = {0.01f, 0.02f, -0.03f};
  v->imu.temperature = 25.0f;
  v->imu.pressure = 101.3f;
  std::vector<std::uint8_t> buf(bin::kMaxPacketSize);
  auto n = bin::encodePacket(imuSelection(), *v, buf);
  buf.resize(n.ok() ? *n : 0);
  return buf;
}

void BM_DecodeImuPacket(benchmark::State& state) {
  const auto packet = imuPacket();
  auto out = std::make_unique<bin::BinaryOutput>();
  for (auto _ : state) {
    auto s = bin::decodePacket(packet, *out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out.get());
  }
}
BENCHMARK(BM_DecodeImuPacket);

// What the driver does since session 5: the stream parser frames the packet
// (header scan + CRC, once) and the decoder takes its verified header
// (decodeVerifiedPacket) - against the parser followed by decodePacket,
// which scans the header and checks the CRC a second time.  Per packet of
// a stream of back-to-back IMU packets.
void parseAndDecode(benchmark::State& state, bool verified) {
  const auto packet = imuPacket();
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 64; ++i) stream.insert(stream.end(), packet.begin(), packet.end());
  auto out = std::make_unique<bin::BinaryOutput>();
  protocol::StreamParser parser;
  std::int64_t decoded = 0;
  for (auto _ : state) {
    std::span<const std::uint8_t> rest(stream);
    while (auto m = parser.next(rest)) {
      const bool ok = verified ? bin::decodeVerifiedPacket(m->bytes, m->header, *out).ok()
                               : bin::decodePacket(m->bytes, *out).ok();
      decoded += ok ? 1 : 0;
    }
    benchmark::DoNotOptimize(out.get());
  }
  if (decoded == 0) state.SkipWithError("nothing decoded");
  state.SetItemsProcessed(decoded);
}
void BM_ParseThenDecodePacket(benchmark::State& state) { parseAndDecode(state, false); }
void BM_ParseThenDecodeVerifiedPacket(benchmark::State& state) { parseAndDecode(state, true); }
BENCHMARK(BM_ParseThenDecodePacket);
BENCHMARK(BM_ParseThenDecodeVerifiedPacket);

void BM_BuildImuMessage(benchmark::State& state) {
  const auto packet = imuPacket();
  auto out = std::make_unique<bin::BinaryOutput>();
  if (!bin::decodePacket(packet, *out).ok()) state.SkipWithError("packet does not decode");
  MessageBuilder builder;
  std::int64_t utime = 1'765'000'000'000'000;
  for (auto _ : state) {
    MessageSet made = builder.build(*out, utime++);
    benchmark::DoNotOptimize(made);
    benchmark::DoNotOptimize(&builder.imu());
  }
}
BENCHMARK(BM_BuildImuMessage);

void BM_EncodeImuMessage(benchmark::State& state) {
  const auto packet = imuPacket();
  auto out = std::make_unique<bin::BinaryOutput>();
  if (!bin::decodePacket(packet, *out).ok()) state.SkipWithError("packet does not decode");
  MessageBuilder builder;
  builder.build(*out, 1);
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(builder.imu().getEncodedSize()));
  for (auto _ : state) {
    int n = builder.imu().encode(buf.data(), 0, static_cast<int>(buf.size()));
    benchmark::DoNotOptimize(n);
    benchmark::DoNotOptimize(buf.data());
  }
  state.counters["bytes"] = static_cast<double>(buf.size());
}
BENCHMARK(BM_EncodeImuMessage);

// The whole per-packet path as DriverRuntime runs it: bytes -> BinaryOutput ->
// imu_t -> LCM bytes (timing_t is encoded only for a packet that makes no
// other message, DriverRuntimeOptions::time_for_every_packet = false).
void BM_DecodeBuildEncodeImuPacket(benchmark::State& state) {
  const auto packet = imuPacket();
  auto out = std::make_unique<bin::BinaryOutput>();
  MessageBuilder builder;
  std::vector<std::uint8_t> imu_buf(4096), time_buf(1024);
  std::int64_t utime = 1'765'000'000'000'000;
  for (auto _ : state) {
    if (!bin::decodePacket(packet, *out).ok()) {
      state.SkipWithError("packet does not decode");
      break;
    }
    MessageSet made = builder.build(*out, utime++);
    int n = 0;
    if (made.has(Message::kImu)) n += builder.imu().encode(imu_buf.data(), 0, static_cast<int>(imu_buf.size()));
    if (made == MessageSet{}.add(Message::kTiming))
      n += builder.timing().encode(time_buf.data(), 0, static_cast<int>(time_buf.size()));
    benchmark::DoNotOptimize(n);
    benchmark::DoNotOptimize(imu_buf.data());
  }
  state.counters["packet_bytes"] = static_cast<double>(packet.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_DecodeBuildEncodeImuPacket);

}  // namespace
}  // namespace vn::driver

BENCHMARK_MAIN();
