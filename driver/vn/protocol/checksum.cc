#include "vn/protocol/checksum.h"

#include <array>

namespace vn::protocol {
namespace {

// The manual's bitwise update, unrolled into a table once: byte-at-a-time
// CRC is the stream parser's inner loop.
constexpr std::uint16_t crcStep(std::uint16_t crc, std::uint8_t byte) {
  crc = static_cast<std::uint16_t>(static_cast<std::uint8_t>(crc >> 8) | (crc << 8));
  crc = static_cast<std::uint16_t>(crc ^ byte);
  crc = static_cast<std::uint16_t>(crc ^ (static_cast<std::uint8_t>(crc & 0xff) >> 4));
  crc = static_cast<std::uint16_t>(crc ^ (crc << 12));
  crc = static_cast<std::uint16_t>(crc ^ ((crc & 0x00ff) << 5));
  return crc;
}

// With crc = (hi << 8 | lo), one step is: swap, xor byte into the low half,
// then a function of the new low byte alone is xored in.
constexpr std::array<std::uint16_t, 256> makeTable() {
  std::array<std::uint16_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) table[i] = crcStep(0, static_cast<std::uint8_t>(i));
  return table;
}
constexpr auto kCrcTable = makeTable();

}  // namespace

std::uint8_t checksum8(std::span<const std::uint8_t> bytes) {
  std::uint8_t sum = 0;
  for (std::uint8_t b : bytes) sum ^= b;
  return sum;
}

std::uint8_t checksum8(std::string_view text) {
  std::uint8_t sum = 0;
  for (char c : text) sum ^= static_cast<std::uint8_t>(c);
  return sum;
}

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (std::uint8_t b : bytes) {
    // crcStep(crc, b) == crcStep(0, (crc >> 8) ^ b) ^ (crc << 8): the update is
    // linear in the state, and the low byte only ever gets shifted up.
    crc = static_cast<std::uint16_t>(kCrcTable[static_cast<std::uint8_t>((crc >> 8) ^ b)] ^ (crc << 8));
  }
  return crc;
}

std::uint16_t crc16(std::string_view text, std::uint16_t crc) {
  return crc16(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), crc);
}

}  // namespace vn::protocol
