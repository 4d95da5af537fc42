// The two integrity checks of the VN-200 serial protocol (manual 3.8).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace vn::protocol {

// XOR of every byte (ASCII messages: the bytes between '$' and '*').
std::uint8_t checksum8(std::span<const std::uint8_t> bytes);
std::uint8_t checksum8(std::string_view text);

// CRC16-CCITT as the manual's reference code computes it (polynomial 0x1021,
// initial value 0, no reflection).  `crc` continues a running computation.
// Over a binary packet after the sync byte, including its CRC, the result is 0.
std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0);
std::uint16_t crc16(std::string_view text, std::uint16_t crc = 0);

}  // namespace vn::protocol
