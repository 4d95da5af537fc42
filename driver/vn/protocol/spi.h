// The SPI transaction codec (manual 3.6): request and response packets with
// their 4-byte headers, and what register 30 (Communication Protocol Control)
// appends to responses.  Register payloads are raw little-endian bytes here;
// the register catalogue knows what they mean.
//
// A transaction is two packets, each framed by SPI_CS:
//   request  (master -> device):  [command, argument, 0, 0] + payload
//   response (device -> master):  [0, command, argument, error] + payload
//                                 [+ status u16][+ count u32][+ checksum]
// The master clocks in responseLength() bytes for the response packet.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "vn/protocol/error_code.h"
#include "vn/protocol/status.h"

namespace vn::protocol::spi {

inline constexpr std::size_t kHeaderSize = 4;

// Command IDs as the manual's command sections print them (hex, "shown as
// hex"): 5.1.1-5.1.5, 8.1.1-8.1.3 and 9.1.1.  Firmware Update (5.1.6) has no
// SPI form; ID 5 is not a VN-200 command.
enum class Command : std::uint8_t {
  kReadRegister = 0x01,
  kWriteRegister = 0x02,
  kWriteSettings = 0x03,
  kRestoreFactorySettings = 0x04,
  kReset = 0x06,
  kKnownMagneticDisturbance = 0x08,      // argument: 0 no disturbance, 1 disturbance present
  kKnownAccelerationDisturbance = 0x09,  // argument: 0 / 1 as above
  kSetGyroBias = 0x0C,
  kSetFilterBias = 0x11,
};

// "Read Register", "Write Settings", ...; "Unknown Command" otherwise.
std::string_view commandName(Command command);
std::optional<Command> commandFromNumber(unsigned number);

// True for the two commands whose packets carry a register payload.
constexpr bool carriesRegister(Command command) {
  return command == Command::kReadRegister || command == Command::kWriteRegister;
}

// The device's answer to a write to a read-only register.  The manual's
// error example says "Error ID of 8 ... Invalid Register"; 0x09 Unauthorized
// Access is the code whose own description fits ("does not have permission
// to write to this register"), so vnstack uses 9 (docs/manual-errata.md).
inline constexpr ErrorCode kReadOnlyWriteError = ErrorCode::kUnauthorizedAccess;

// What register 30's SPICount, SPIStatus and SPIChecksum fields append to
// every response packet.  The defaults append nothing.
enum class CountMode : std::uint8_t {
  kOff = 0,
  kSyncInCount = 1,
  kSyncInTime = 2,
  kSyncOutCount = 3,
  kGpsPps = 4,
};
enum class StatusMode : std::uint8_t { kOff = 0, kVpeStatus = 1, kInsStatus = 2 };
enum class ChecksumMode : std::uint8_t { kOff = 0, kChecksum8 = 1, kCrc16 = 3 };

struct ResponseOptions {
  CountMode count = CountMode::kOff;       // appends a u32 from the Synchronization Status register
  StatusMode status = StatusMode::kOff;    // appends the u16 VPE or INS status word
  ChecksumMode checksum = ChecksumMode::kOff;  // appends an 8-bit XOR or a big-endian CRC16

  // Bytes appended after the payload: 2 (status) + 4 (count) + 1 or 2 (checksum).
  std::size_t trailerSize() const;
  friend bool operator==(const ResponseOptions&, const ResponseOptions&) = default;
};

// Register 30 fields 2, 3 and 5 (SPICount, SPIStatus, SPIChecksum); an
// error names the field and the values it accepts.
Result<ResponseOptions> responseOptionsFromRegister(std::uint8_t spi_count, std::uint8_t spi_status,
                                                    std::uint8_t spi_checksum);

struct Request {
  Command command = Command::kReadRegister;
  std::uint8_t argument = 0;                 // register ID, disturbance flag, or 0
  std::span<const std::uint8_t> payload;     // write register: the register's bytes; else empty
};

// Writes the request packet into `out`; returns its length.  Refuses an
// argument a command does not take and a payload on a command without one.
Result<std::size_t> encodeRequest(const Request& request, std::span<std::uint8_t> out);

// The device side: splits a request packet.  The payload points into
// `packet`.  On failure, `device_error` (if given) receives the code the
// device answers with (Invalid Command, Invalid Parameter, Not Enough /
// Too Many Parameters).  Whether a write's payload has the register's size
// is for the register catalogue to check.
Result<Request> decodeRequest(std::span<const std::uint8_t> packet, ErrorCode* device_error = nullptr);

// What a response carries besides its header.
struct Response {
  Command command = Command::kReadRegister;
  std::uint8_t argument = 0;
  std::uint8_t error = 0;                      // 0 when the request succeeded, else an ErrorCode number
  std::span<const std::uint8_t> payload;       // register bytes for read/write register; empty on error
  std::optional<std::uint16_t> status;         // present when ResponseOptions::status is on
  std::optional<std::uint32_t> count;          // present when ResponseOptions::count is on

  bool ok() const { return error == 0; }
  std::string_view errorName() const { return vn::protocol::errorName(error); }
};

// Writes the response packet the device sends; returns its length.  An
// error response is the header alone (the manual: "a non-zero error code ...
// with no payload"); a successful one appends what `options` asks for, and
// needs `status`/`count` set when those are on.
Result<std::size_t> encodeResponse(const Response& response, const ResponseOptions& options,
                                   std::span<std::uint8_t> out);

// Bytes the master clocks in for the response to `command`: the header, the
// register's bytes for read/write register, and the trailer.
std::size_t responseLength(Command command, std::size_t register_size, const ResponseOptions& options = {});

// The master side: checks the response header against the request it
// answers and splits the packet.  `payload_size` is the register's size for
// read/write register (0 for other commands, or to check only the header of
// a write's response).  A device error is a decoded Response with
// error != 0 (bytes after the header are then not looked at); the Result
// fails only when the bytes are not the response expected.
Result<Response> decodeResponse(std::span<const std::uint8_t> packet, Command command, std::uint8_t argument,
                                std::size_t payload_size, const ResponseOptions& options = {});

// A failed Status naming the device error of `response`, e.g. "device
// answered Write Register 8 with error 9 (Unauthorized Access)"; Ok when the
// response has no error.
Status deviceStatus(const Response& response);

}  // namespace vn::protocol::spi
