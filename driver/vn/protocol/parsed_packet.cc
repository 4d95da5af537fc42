#include "vn/protocol/parsed_packet.h"

namespace vn::protocol {

Status decodeParsedPacket(const Message& message, binary::BinaryOutput& out) {
  if (message.kind != MessageKind::kBinary)
    return Status::Error("message is not a binary packet; expected a kBinary message from StreamParser");
  return message.header.header_size != 0 ? binary::decodeVerifiedPacket(message.bytes, message.header, out)
                                         : binary::decodePacket(message.bytes, out);
}

}  // namespace vn::protocol
