#include "vn/protocol/error_code.h"

namespace vn::protocol {

std::string_view errorName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kHardFault: return "Hard Fault";
    case ErrorCode::kSerialBufferOverflow: return "Serial Buffer Overflow";
    case ErrorCode::kInvalidChecksum: return "Invalid Checksum";
    case ErrorCode::kInvalidCommand: return "Invalid Command";
    case ErrorCode::kNotEnoughParameters: return "Not Enough Parameters";
    case ErrorCode::kTooManyParameters: return "Too Many Parameters";
    case ErrorCode::kInvalidParameter: return "Invalid Parameter";
    case ErrorCode::kInvalidRegister: return "Invalid Register";
    case ErrorCode::kUnauthorizedAccess: return "Unauthorized Access";
    case ErrorCode::kWatchdogReset: return "Watchdog Reset";
    case ErrorCode::kOutputBufferOverflow: return "Output Buffer Overflow";
    case ErrorCode::kInsufficientBaudRate: return "Insufficient Baud Rate";
    case ErrorCode::kErrorBufferOverflow: return "Error Buffer Overflow";
  }
  return "Unknown Error";
}

std::string_view errorName(std::uint8_t code) {
  auto known = errorCodeFromNumber(code);
  return known ? errorName(*known) : "Unknown Error";
}

std::optional<ErrorCode> errorCodeFromNumber(unsigned number) {
  if ((number >= 0x01 && number <= 0x0C) || number == 0xFF) return static_cast<ErrorCode>(number);
  return std::nullopt;
}

}  // namespace vn::protocol
