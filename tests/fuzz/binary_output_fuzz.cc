// libFuzzer target: decodePacket on arbitrary bytes must never read out of
// bounds, and whatever it accepts must re-encode to the same bytes, unless
// its header is non-canonical (a redundant zero extension word is legal
// input but never written) or it carries a quantity twice (group 1 and its
// own group share one member; the later copy wins).  The input's last two bytes are replaced by its
// CRC so the fuzzer gets past the CRC check into the field decoding.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "vn/protocol/binary_output.h"
#include "vn/protocol/checksum.h"
#include "fuzz_runner.h"

using namespace vn::protocol;
using namespace vn::protocol::binary;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auto out = std::make_unique<BinaryOutput>();
  static std::vector<std::uint8_t> buf(kMaxPacketSize);
  // An exactly sized heap copy, so ASan sees any read past the end.
  std::vector<std::uint8_t> packet(data, data + size);
  if (size >= 4) {
    std::uint16_t crc = crc16(std::span<const std::uint8_t>(packet.data() + 1, size - 3));
    packet[size - 2] = static_cast<std::uint8_t>(crc >> 8);
    packet[size - 1] = static_cast<std::uint8_t>(crc & 0xFF);
  }
  std::span<const std::uint8_t> bytes(packet.data(), size);
  if (!decodePacket(bytes, *out).ok()) return 0;
  auto n = encodePacket(out->present, *out, buf);
  if (!n.ok()) std::abort();
  HeaderInfo header;
  if (parseHeader(bytes, header) != Scan::kComplete) std::abort();
  OutputSelection twice;
  std::uint32_t common_mask = header.selection.fields[0];
  for (int bit = 0; bit < 16; ++bit)
    if ((common_mask >> bit) & 1u)
      for (int g = 1; g < kGroupCount; ++g) twice.fields[g] |= commonEquivalent(bit).fields[g] & header.selection.fields[g];
  if (!twice.empty()) return 0;
  const std::size_t canonical_header = packetSize(header.selection, 0) - header.selection.payloadSize(0) - 2;
  if (header.header_size == canonical_header && (*n != size || std::memcmp(buf.data(), bytes.data(), size) != 0))
    std::abort();
  return 0;
}

// Seeds: the manual's two example packets (4.3.7) and a packet of every
// group-3 field.
std::vector<std::vector<std::uint8_t>> vnFuzzSeeds() {
  std::vector<std::vector<std::uint8_t>> seeds = {
      {0xFA, 0x01, 0x08, 0x00, 0x93, 0x50, 0x2E, 0x42, 0x83, 0x3E, 0xF1, 0x3F, 0x48, 0xB5, 0x04, 0xBB, 0x92, 0x88},
      {0xFA, 0x05, 0x08, 0x00, 0x10, 0x00, 0xA4, 0x15, 0x02, 0x42, 0x4D, 0xDF, 0xEB, 0x3F,
       0xF6, 0x1A, 0x36, 0xBE, 0xBF, 0x2D, 0xA4, 0x41, 0xAF, 0x1A},
  };
  OutputSelection imu;
  imu.fields[static_cast<int>(Group::kImu)] = 0x07FF;
  std::vector<std::uint8_t> packet(packetSize(imu), 0);
  BinaryOutput values;
  auto n = encodePacket(imu, values, packet);
  if (!n.ok()) std::abort();
  packet.resize(*n);
  seeds.push_back(packet);
  return seeds;
}
