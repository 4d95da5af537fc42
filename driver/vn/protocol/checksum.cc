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
//
// kCrcTables[k][x] is the state after byte x and then k zero bytes, from state
// 0.  The update is linear and the 16-bit state only ever meets the next two
// bytes, so eight bytes at once are eight independent lookups
// (slicing-by-8) instead of a chain of eight dependent ones: the CRC of the
// binary packets is most of the stream parser's work.
using CrcTables = std::array<std::array<std::uint16_t, 256>, 8>;
constexpr CrcTables makeTables() {
  CrcTables tables{};
  for (unsigned i = 0; i < 256; ++i) tables[0][i] = crcStep(0, static_cast<std::uint8_t>(i));
  for (int k = 1; k < 8; ++k) {
    for (unsigned i = 0; i < 256; ++i) {
      std::uint16_t prev = tables[k - 1][i];
      tables[k][i] = static_cast<std::uint16_t>(tables[0][prev >> 8] ^ (prev << 8));
    }
  }
  return tables;
}
constexpr CrcTables kCrcTables = makeTables();
constexpr const std::array<std::uint16_t, 256>& kCrcTable = kCrcTables[0];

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
  const std::uint8_t* p = bytes.data();
  std::size_t n = bytes.size();
  for (; n >= 8; n -= 8, p += 8) {
    // The state folds into the first two bytes.
    crc = static_cast<std::uint16_t>(
        kCrcTables[7][static_cast<std::uint8_t>((crc >> 8) ^ p[0])] ^
        kCrcTables[6][static_cast<std::uint8_t>(crc ^ p[1])] ^ kCrcTables[5][p[2]] ^ kCrcTables[4][p[3]] ^
        kCrcTables[3][p[4]] ^ kCrcTables[2][p[5]] ^ kCrcTables[1][p[6]] ^ kCrcTables[0][p[7]]);
  }
  for (std::uint8_t b : std::span<const std::uint8_t>(p, n)) {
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
