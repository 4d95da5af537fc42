#include "vn/protocol/spi.h"

#include <string>

#include "vn/protocol/checksum.h"

namespace vn::protocol::spi {
namespace {

std::string hexByte(unsigned value) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string text = "0x00";
  text[2] = kDigits[(value >> 4) & 0xF];
  text[3] = kDigits[value & 0xF];
  return text;
}

std::string hexWord(unsigned value) { return hexByte(value >> 8) + hexByte(value & 0xFF).substr(2); }

std::string describe(Command command, std::uint8_t argument) {
  std::string text(commandName(command));
  if (carriesRegister(command)) text += " " + std::to_string(argument);
  return text;
}

// Why an argument is wrong for a command, or empty when it is right.
std::string argumentProblem(Command command, std::uint8_t argument) {
  switch (command) {
    case Command::kReadRegister:
    case Command::kWriteRegister:
      return {};  // any register ID; whether it exists is the catalogue's question
    case Command::kKnownMagneticDisturbance:
    case Command::kKnownAccelerationDisturbance:
      if (argument <= 1) return {};
      return std::string(commandName(command)) + " argument is " + std::to_string(argument) +
             "; expected 0 (no disturbance) or 1 (disturbance present)";
    default:
      if (argument == 0) return {};
      return std::string(commandName(command)) + " takes no argument; header byte 1 is " +
             std::to_string(argument) + ", expected 0";
  }
}

void putLe16(std::uint8_t* out, std::uint16_t value) {
  out[0] = static_cast<std::uint8_t>(value);
  out[1] = static_cast<std::uint8_t>(value >> 8);
}
void putLe32(std::uint8_t* out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

Status tooSmall(std::size_t have, std::size_t need) {
  return Status::Error("output buffer holds " + std::to_string(have) + " bytes; the packet needs " +
                       std::to_string(need));
}

}  // namespace

std::string_view commandName(Command command) {
  switch (command) {
    case Command::kReadRegister: return "Read Register";
    case Command::kWriteRegister: return "Write Register";
    case Command::kWriteSettings: return "Write Settings";
    case Command::kRestoreFactorySettings: return "Restore Factory Settings";
    case Command::kReset: return "Reset";
    case Command::kKnownMagneticDisturbance: return "Known Magnetic Disturbance";
    case Command::kKnownAccelerationDisturbance: return "Known Acceleration Disturbance";
    case Command::kSetGyroBias: return "Set Gyro Bias";
    case Command::kSetFilterBias: return "Set Filter Bias";
  }
  return "Unknown Command";
}

std::optional<Command> commandFromNumber(unsigned number) {
  switch (number) {
    case 0x01: case 0x02: case 0x03: case 0x04: case 0x06: case 0x08: case 0x09: case 0x0C: case 0x11:
      return static_cast<Command>(number);
    default:
      return std::nullopt;
  }
}

std::size_t ResponseOptions::trailerSize() const {
  std::size_t size = 0;
  if (status != StatusMode::kOff) size += 2;
  if (count != CountMode::kOff) size += 4;
  if (checksum == ChecksumMode::kChecksum8) size += 1;
  if (checksum == ChecksumMode::kCrc16) size += 2;
  return size;
}

Result<ResponseOptions> responseOptionsFromRegister(std::uint8_t spi_count, std::uint8_t spi_status,
                                                    std::uint8_t spi_checksum) {
  ResponseOptions options;
  if (spi_count > 4) {
    return Status::Error("SPICount is " + std::to_string(spi_count) +
                         "; expected 0 (off), 1 (SyncIn count), 2 (SyncIn time), 3 (SyncOut count) or 4 (GPS PPS)");
  }
  if (spi_status > 2) {
    return Status::Error("SPIStatus is " + std::to_string(spi_status) +
                         "; expected 0 (off), 1 (VPE status) or 2 (INS status)");
  }
  if (spi_checksum != 0 && spi_checksum != 1 && spi_checksum != 3) {
    return Status::Error("SPIChecksum is " + std::to_string(spi_checksum) +
                         "; expected 0 (off), 1 (8-bit checksum) or 3 (16-bit CRC)");
  }
  options.count = static_cast<CountMode>(spi_count);
  options.status = static_cast<StatusMode>(spi_status);
  options.checksum = static_cast<ChecksumMode>(spi_checksum);
  return options;
}

Result<std::size_t> encodeRequest(const Request& request, std::span<std::uint8_t> out) {
  if (!commandFromNumber(static_cast<unsigned>(request.command))) {
    return Status::Error("SPI command " + hexByte(static_cast<unsigned>(request.command)) +
                         " is not a VN-200 command; expected one of 0x01-0x04, 0x06, 0x08, 0x09, 0x0C, 0x11");
  }
  if (auto problem = argumentProblem(request.command, request.argument); !problem.empty()) {
    return Status::Error(std::move(problem));
  }
  if (request.command == Command::kWriteRegister && request.payload.empty()) {
    return Status::Error("Write Register " + std::to_string(request.argument) +
                         " has no payload; expected the register's bytes");
  }
  if (request.command != Command::kWriteRegister && !request.payload.empty()) {
    return Status::Error(std::string(commandName(request.command)) + " request has a " +
                         std::to_string(request.payload.size()) + "-byte payload; expected none");
  }
  const std::size_t length = kHeaderSize + request.payload.size();
  if (out.size() < length) return tooSmall(out.size(), length);
  out[0] = static_cast<std::uint8_t>(request.command);
  out[1] = request.argument;
  out[2] = 0;
  out[3] = 0;
  for (std::size_t i = 0; i < request.payload.size(); ++i) out[kHeaderSize + i] = request.payload[i];
  return length;
}

Result<Request> decodeRequest(std::span<const std::uint8_t> packet, ErrorCode* device_error) {
  auto fail = [device_error](ErrorCode code, std::string message) -> Result<Request> {
    if (device_error) *device_error = code;
    return Status::Error(std::move(message));
  };
  if (packet.size() < kHeaderSize) {
    return fail(ErrorCode::kNotEnoughParameters, "request packet has " + std::to_string(packet.size()) +
                                                     " bytes; expected at least the 4-byte header");
  }
  auto command = commandFromNumber(packet[0]);
  if (!command) {
    return fail(ErrorCode::kInvalidCommand, "request command ID " + hexByte(packet[0]) +
                                                " is not a VN-200 command; expected one of 0x01-0x04, "
                                                "0x06, 0x08, 0x09, 0x0C, 0x11");
  }
  if (packet[2] != 0 || packet[3] != 0) {
    return fail(ErrorCode::kInvalidParameter, "request header bytes 2-3 are " + hexByte(packet[2]) + " " +
                                                  hexByte(packet[3]) + "; the manual says they are always zero");
  }
  if (auto problem = argumentProblem(*command, packet[1]); !problem.empty()) {
    return fail(ErrorCode::kInvalidParameter, std::move(problem));
  }
  Request request;
  request.command = *command;
  request.argument = packet[1];
  request.payload = packet.subspan(kHeaderSize);
  if (request.command == Command::kWriteRegister && request.payload.empty()) {
    return fail(ErrorCode::kNotEnoughParameters,
                "Write Register " + std::to_string(request.argument) + " request has no payload; expected the "
                                                                       "register's bytes after the header");
  }
  if (request.command != Command::kWriteRegister && !request.payload.empty()) {
    return fail(ErrorCode::kTooManyParameters, describe(request.command, request.argument) + " request has " +
                                                   std::to_string(request.payload.size()) +
                                                   " bytes after the header; expected none");
  }
  return request;
}

Result<std::size_t> encodeResponse(const Response& response, const ResponseOptions& options,
                                   std::span<std::uint8_t> out) {
  if (!commandFromNumber(static_cast<unsigned>(response.command))) {
    return Status::Error("SPI command " + hexByte(static_cast<unsigned>(response.command)) +
                         " is not a VN-200 command");
  }
  if (response.error != 0) {
    if (out.size() < kHeaderSize) return tooSmall(out.size(), kHeaderSize);
    out[0] = 0;
    out[1] = static_cast<std::uint8_t>(response.command);
    out[2] = response.argument;
    out[3] = response.error;
    return kHeaderSize;
  }
  if (!carriesRegister(response.command) && !response.payload.empty()) {
    return Status::Error(std::string(commandName(response.command)) + " response has a " +
                         std::to_string(response.payload.size()) + "-byte payload; expected none");
  }
  if (options.status != StatusMode::kOff && !response.status) {
    return Status::Error("SPIStatus is on but the response has no status word to append");
  }
  if (options.count != CountMode::kOff && !response.count) {
    return Status::Error("SPICount is on but the response has no count to append");
  }
  const std::size_t length = kHeaderSize + response.payload.size() + options.trailerSize();
  if (out.size() < length) return tooSmall(out.size(), length);
  out[0] = 0;
  out[1] = static_cast<std::uint8_t>(response.command);
  out[2] = response.argument;
  out[3] = 0;
  std::size_t at = kHeaderSize;
  for (std::uint8_t b : response.payload) out[at++] = b;
  if (options.status != StatusMode::kOff) {
    putLe16(&out[at], *response.status);
    at += 2;
  }
  if (options.count != CountMode::kOff) {
    putLe32(&out[at], *response.count);
    at += 4;
  }
  // The leading zero byte changes neither an XOR nor a zero-seeded CRC, so
  // covering the whole packet and covering it after byte 0 agree.
  if (options.checksum == ChecksumMode::kChecksum8) {
    out[at] = checksum8(out.first(at));
    at += 1;
  } else if (options.checksum == ChecksumMode::kCrc16) {
    const std::uint16_t crc = crc16(out.first(at));
    out[at] = static_cast<std::uint8_t>(crc >> 8);
    out[at + 1] = static_cast<std::uint8_t>(crc);
    at += 2;
  }
  return at;
}

std::size_t responseLength(Command command, std::size_t register_size, const ResponseOptions& options) {
  return kHeaderSize + (carriesRegister(command) ? register_size : 0) + options.trailerSize();
}

Result<Response> decodeResponse(std::span<const std::uint8_t> packet, Command command, std::uint8_t argument,
                                std::size_t payload_size, const ResponseOptions& options) {
  if (packet.size() < kHeaderSize) {
    return Status::Error("response packet has " + std::to_string(packet.size()) +
                         " bytes; expected at least the 4-byte header");
  }
  if (packet[0] != 0) {
    return Status::Error("response header byte 0 is " + hexByte(packet[0]) +
                         "; the device always sends 0x00 there (is this a request packet?)");
  }
  if (packet[1] != static_cast<std::uint8_t>(command) || packet[2] != argument) {
    std::string got = "command " + hexByte(packet[1]) + " argument " + std::to_string(packet[2]);
    return Status::Error("response header echoes " + got + "; expected " + describe(command, argument) +
                         " (command " + hexByte(static_cast<unsigned>(command)) + " argument " +
                         std::to_string(argument) + "): a stale or out-of-step response");
  }
  Response response;
  response.command = command;
  response.argument = argument;
  response.error = packet[3];
  if (!response.ok()) return response;

  if (!carriesRegister(command) && payload_size != 0) {
    return Status::Error(std::string(commandName(command)) + " has no payload; payload_size must be 0, not " +
                         std::to_string(payload_size));
  }
  if (command == Command::kWriteRegister && payload_size == 0) {
    return response;  // the manual: four bytes suffice to see that a write took effect
  }
  const std::size_t expected = kHeaderSize + payload_size + options.trailerSize();
  if (packet.size() < expected) {
    return Status::Error("response to " + describe(command, argument) + " has " + std::to_string(packet.size()) +
                         " bytes; expected " + std::to_string(expected) + " (4 header + " +
                         std::to_string(payload_size) + " payload + " + std::to_string(options.trailerSize()) +
                         " appended by register 30)");
  }
  std::size_t at = kHeaderSize;
  response.payload = packet.subspan(at, payload_size);
  at += payload_size;
  if (options.status != StatusMode::kOff) {
    response.status = static_cast<std::uint16_t>(packet[at] | (packet[at + 1] << 8));
    at += 2;
  }
  if (options.count != CountMode::kOff) {
    std::uint32_t value = 0;
    for (int i = 0; i < 4; ++i) value |= static_cast<std::uint32_t>(packet[at + i]) << (8 * i);
    response.count = value;
    at += 4;
  }
  if (options.checksum == ChecksumMode::kChecksum8) {
    const std::uint8_t want = checksum8(packet.first(at));
    if (packet[at] != want) {
      return Status::Error("response checksum byte is " + hexByte(packet[at]) + "; the XOR of the " +
                           std::to_string(at) + " bytes before it is " + hexByte(want));
    }
  } else if (options.checksum == ChecksumMode::kCrc16) {
    if (crc16(packet.first(at + 2)) != 0) {
      const std::uint16_t want = crc16(packet.first(at));
      const unsigned got = static_cast<unsigned>(packet[at] << 8 | packet[at + 1]);
      return Status::Error("response CRC is " + hexWord(got) + "; the CRC16 of the " + std::to_string(at) +
                           " bytes before it is " + hexWord(want));
    }
  }
  return response;
}

Status deviceStatus(const Response& response) {
  if (response.ok()) return Status::Ok();
  return Status::Error("device answered " + describe(response.command, response.argument) + " with error " +
                       std::to_string(response.error) + " (" + std::string(response.errorName()) + ")");
}

}  // namespace vn::protocol::spi
