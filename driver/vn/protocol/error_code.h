// The device's system error codes (manual 3.7), as sent in $VNERR and in the
// error byte of an SPI response header.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace vn::protocol {

enum class ErrorCode : std::uint8_t {
  kHardFault = 0x01,
  kSerialBufferOverflow = 0x02,
  kInvalidChecksum = 0x03,
  kInvalidCommand = 0x04,
  kNotEnoughParameters = 0x05,
  kTooManyParameters = 0x06,
  kInvalidParameter = 0x07,
  kInvalidRegister = 0x08,
  kUnauthorizedAccess = 0x09,
  kWatchdogReset = 0x0A,
  kOutputBufferOverflow = 0x0B,
  kInsufficientBaudRate = 0x0C,
  kErrorBufferOverflow = 0xFF,
};

// The manual's name of the error ("Invalid Checksum"); "Unknown Error" for a
// code the manual does not list.
std::string_view errorName(ErrorCode code);
std::string_view errorName(std::uint8_t code);

// The code for a number the manual lists, nullopt otherwise.
std::optional<ErrorCode> errorCodeFromNumber(unsigned number);

}  // namespace vn::protocol
