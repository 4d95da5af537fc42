#include "vn/driver/stream_health.h"

#include <algorithm>

#include "vn/protocol/parsed_packet.h"

namespace vn::driver {

PacketVerdict PacketGate::admit(std::span<const std::uint8_t> packet, std::span<const OutputRequest> outputs,
                                protocol::binary::BinaryOutput& out) {
  if (!protocol::binary::decodePacket(packet, out).ok()) return PacketVerdict::kUndecodable;
  return judge(outputs, out);
}

PacketVerdict PacketGate::admit(const protocol::Message& packet, std::span<const OutputRequest> outputs,
                                protocol::binary::BinaryOutput& out) {
  if (!protocol::decodeParsedPacket(packet, out).ok()) return PacketVerdict::kUndecodable;
  return judge(outputs, out);
}

PacketVerdict PacketGate::judge(std::span<const OutputRequest> outputs, const protocol::binary::BinaryOutput& out) {
  // Only the selections of registers 75-77 as the driver configured them
  // (or a tool changed them through it) are published: a sync byte inside
  // corrupted bytes passes the CRC-16 by chance once in 65536 candidates,
  // and such a packet would also have to carry one of these headers.
  const auto match = std::find_if(outputs.begin(), outputs.end(),
                                  [&out](const OutputRequest& o) { return o.config.selection == out.present; });
  if (match == outputs.end()) return PacketVerdict::kUnexpected;
  // Values out of the sensors' ranges or a time stamp off the output's grid:
  // a corrupted packet whose CRC matched by chance (message_builder.h).
  // A polled output ($VNBOM, async mode 0) has no time grid.
  const std::int64_t period_ns = match->config.rate_divisor == 0 || match->config.async_mode == 0
                                     ? 0
                                     : std::int64_t{match->config.rate_divisor} * 1'000'000'000 /
                                           protocol::binary::kImuRateHz;
  if (!plausibility_.check(out, match->register_id - 75, period_ns)) return PacketVerdict::kImplausible;
  return PacketVerdict::kPublish;
}

void countVerdict(PacketVerdict verdict, vn::status_t& status) {
  switch (verdict) {
    case PacketVerdict::kPublish: break;
    case PacketVerdict::kUndecodable: ++status.packets_undecodable; break;
    case PacketVerdict::kUnexpected: ++status.packets_unexpected; break;
    case PacketVerdict::kImplausible: ++status.packets_implausible; break;
  }
}

void addStreamStats(protocol::StreamStats& total, const protocol::StreamStats& s) {
  total.bytes_received += s.bytes_received;
  total.bytes_discarded += s.bytes_discarded;
  total.binary_crc_failures += s.binary_crc_failures;
  total.ascii_checksum_failures += s.ascii_checksum_failures;
  total.binary_unframed += s.binary_unframed;
  total.resyncs += s.resyncs;
}

void fillStreamCounters(const protocol::StreamStats& earlier, const protocol::StreamStats& current,
                        vn::status_t& status) {
  status.bytes_received = static_cast<std::int64_t>(earlier.bytes_received + current.bytes_received);
  status.bytes_discarded = static_cast<std::int64_t>(earlier.bytes_discarded + current.bytes_discarded);
  status.crc_failures = static_cast<std::int64_t>(earlier.binary_crc_failures + current.binary_crc_failures);
  status.checksum_failures =
      static_cast<std::int64_t>(earlier.ascii_checksum_failures + current.ascii_checksum_failures);
  status.resyncs = static_cast<std::int64_t>(earlier.resyncs + current.resyncs);
  status.packets_unframed = static_cast<std::int64_t>(earlier.binary_unframed + current.binary_unframed);
}

}  // namespace vn::driver
