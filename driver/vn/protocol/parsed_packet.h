// Decoding a binary packet as StreamParser delivers it.  The parser has
// already sized the packet from its header and checked its CRC, and carries
// that header in Message::header, so the decode need not scan or check it
// again (binary::decodeVerifiedPacket).  A Message built without the parser
// (header_size 0) gets decodePacket's full checks instead.
#pragma once

#include "vn/protocol/binary_output.h"
#include "vn/protocol/status.h"
#include "vn/protocol/stream_parser.h"

namespace vn::protocol {

// Decodes `message` (kind kBinary) into `out`; any other kind is an error.
Status decodeParsedPacket(const Message& message, binary::BinaryOutput& out);

}  // namespace vn::protocol
