// What vn-driver counts about its serial stream in VN200_STATUS
// (docs/channels.md): the stream parser's counters summed over the
// connections of a run, and the verdict on each CRC-verified binary packet -
// published, or dropped as undecodable, unexpected or implausible.
#pragma once

#include <cstdint>
#include <span>

#include "vn/driver/device_session.h"
#include "vn/driver/message_builder.h"
#include "vn/protocol/binary_output.h"
#include "vn/protocol/stream_parser.h"
#include "vn/status_t.hpp"

namespace vn::driver {

// What happens to one binary packet the stream parser reported.
enum class PacketVerdict : std::uint8_t {
  kPublish = 0,      // decoded, one of the configured outputs, plausible
  kUndecodable = 1,  // CRC verified, but the payload does not decode against its header
  kUnexpected = 2,   // its field selection is none of the configured outputs'
  kImplausible = 3,  // values out of range or TimeStartup off the output's grid
};

// Decodes each binary packet and decides whether it is published.  Holds the
// plausibility check's time lines; allocation-free for packets it publishes.
class PacketGate {
 public:
  explicit PacketGate(PlausibilityLimits limits = {}) : plausibility_(limits) {}

  // Decodes `packet` (sync byte through CRC) into `out` and checks it against
  // `outputs` (registers 75-77 as configured) and PlausibilityCheck.  On any
  // verdict but kPublish, `out` may be partly overwritten.
  PacketVerdict admit(std::span<const std::uint8_t> packet, std::span<const OutputRequest> outputs,
                      protocol::binary::BinaryOutput& out);
  // The same for a binary packet the StreamParser verified: decoded with
  // the parser's header (decodeVerifiedPacket), without scanning it again.
  PacketVerdict admit(const protocol::Message& packet, std::span<const OutputRequest> outputs,
                      protocol::binary::BinaryOutput& out);

  PlausibilityCheck& plausibility() { return plausibility_; }

 private:
  // The configured-output match and plausibility of a decoded packet.
  PacketVerdict judge(std::span<const OutputRequest> outputs, const protocol::binary::BinaryOutput& out);
  PlausibilityCheck plausibility_;
};

// Adds one to the status_t counter of a dropped packet's verdict
// (packets_undecodable, packets_unexpected, packets_implausible); nothing for
// kPublish.
void countVerdict(PacketVerdict verdict, vn::status_t& status);

// Sums the parser counters of one connection into the run's totals.
void addStreamStats(protocol::StreamStats& total, const protocol::StreamStats& s);

// Sets status_t's stream counters (bytes_received, bytes_discarded,
// crc_failures, checksum_failures, resyncs, packets_unframed) to `earlier`
// (closed connections) plus `current` (the open one).
void fillStreamCounters(const protocol::StreamStats& earlier, const protocol::StreamStats& current,
                        vn::status_t& status);

}  // namespace vn::driver
