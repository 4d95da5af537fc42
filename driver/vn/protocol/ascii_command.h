// The serial ASCII commands (host -> device) and their responses (device ->
// host): manual 5.1 (RRG WRG WNV RFS RST FWU CMD ASY BOM), 8.1 (KMD KAD SGB),
// 9.1 (SFB) and the error message $VNERR,<code> (3.7).
//
// Register values stay text here: the register catalogue gives them types.
// Every view in a parsed Command or Response points into the parsed line.
#pragma once

#include <array>
#include <concepts>
#include <string>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string_view>

#include "vn/protocol/ascii_message.h"
#include "vn/protocol/error_code.h"
#include "vn/protocol/status.h"

namespace vn::protocol::ascii {

enum class CommandId : std::uint8_t {
  kReadRegister,                  // $VNRRG,<reg>[,<port>]        5.1.1
  kWriteRegister,                 // $VNWRG,<reg>,<values...>     5.1.2
  kWriteSettings,                 // $VNWNV                       5.1.3
  kRestoreFactorySettings,        // $VNRFS                       5.1.4
  kReset,                         // $VNRST                       5.1.5
  kFirmwareUpdate,                // $VNFWU                       5.1.6
  kCommandPrompt,                 // $VNCMD                       5.1.7
  kAsyncPause,                    // $VNASY,<0 pause|1 resume>    5.1.8
  kBinaryOutputPoll,              // $VNBOM,<1-3>                 5.1.9
  kKnownMagneticDisturbance,      // $VNKMD,<0|1>                 8.1.1
  kKnownAccelerationDisturbance,  // $VNKAD,<0|1>                 8.1.2
  kSetGyroBias,                   // $VNSGB                       8.1.3
  kSetFilterBias,                 // $VNSFB                       9.1.1
};
inline constexpr std::array<CommandId, 13> kAllCommands = {
    CommandId::kReadRegister,       CommandId::kWriteRegister,  CommandId::kWriteSettings,
    CommandId::kRestoreFactorySettings, CommandId::kReset,      CommandId::kFirmwareUpdate,
    CommandId::kCommandPrompt,      CommandId::kAsyncPause,     CommandId::kBinaryOutputPoll,
    CommandId::kKnownMagneticDisturbance, CommandId::kKnownAccelerationDisturbance,
    CommandId::kSetGyroBias,        CommandId::kSetFilterBias,
};

std::string_view commandHeader(CommandId id);  // "VNRRG"
std::string_view commandName(CommandId id);    // "Read Register"
std::optional<CommandId> commandFromHeader(std::string_view header);

// What a command carries besides its header.
enum class Parameters : std::uint8_t {
  kNone,      // WNV RFS RST FWU CMD SGB SFB
  kRegister,  // RRG: the register id (and, for registers 5-7, the optional serial port)
  kRegisterValues,  // WRG: the register id and one or more values
  kArgument,  // ASY BOM KMD KAD: one small number
};
Parameters commandParameters(CommandId id);
// The accepted range of a kArgument command: ASY, KMD, KAD 0-1; BOM 1-3.
struct ArgumentRange {
  std::uint8_t min = 0;
  std::uint8_t max = 0;
};
ArgumentRange argumentRange(CommandId id);

struct Command {
  CommandId id = CommandId::kReadRegister;
  std::uint8_t register_id = 0;      // RRG, WRG (0-255)
  // Zero-padded width of the register id.  The manual prints both "5" and
  // "08"; a parse keeps what it read so a re-format is byte-exact.
  std::uint8_t register_digits = 2;
  std::uint8_t argument = 0;         // ASY, BOM, KMD, KAD
  // RRG of a register with the optional serial-port parameter (5, 6, 7):
  // the port to read (1, 2); 0 = not given, the port the command came in on.
  // The reply then carries the port too (5.2.6-5.2.8; docs/manual-errata.md).
  std::uint8_t port = 0;
  FieldList values;                  // WRG (and register replies): the register's fields as text

  friend bool operator==(const Command&, const Command&) = default;
};

// `port` 1 or 2 reads another port's register 5, 6 or 7; 0 leaves it out.
Command readRegister(std::uint8_t register_id, std::uint8_t port = 0);
Command writeRegister(std::uint8_t register_id, std::initializer_list<std::string_view> values);
// A command of kind kNone or kArgument.
Command simpleCommand(CommandId id, std::uint8_t argument = 0);

// Host command -> typed.  Errors carry the device's code: an unknown header
// is Invalid Command, a missing parameter Not Enough Parameters, an extra one
// Too Many Parameters, a non-number or out-of-range argument Invalid
// Parameter, a register id above 255 Invalid Register (whether a register
// exists or may be written is the register catalogue's to say).  A read's
// second parameter is the serial port of registers 5, 6 and 7 (1 or 2, else
// Invalid Parameter); after any other register it is Too Many Parameters, and
// after an ID the catalogue lacks Invalid Register.
ParseResult<Command> parseCommand(const Line& line);
ParseResult<Command> parseCommand(std::string_view text, const ParseOptions& options = ParseOptions::fromHost());
template <typename S>  // the values would dangle: parse a string that outlives the result
  requires std::same_as<S, std::string>
ParseResult<Command> parseCommand(S&& temporary, const ParseOptions& options = ParseOptions::fromHost()) = delete;

Result<std::string_view> formatCommand(const Command& command, Checksum checksum, std::span<char> out);

// Device -> host: a command's reply or an error message.
struct Response {
  enum class Kind : std::uint8_t { kReply, kError };
  Kind kind = Kind::kReply;
  // kReply: the command answered.  RRG and WRG replies carry the register's
  // values; the other commands are echoed as sent (5.1).
  Command command;
  // kError: the number after $VNERR, hexadecimal on the wire ("03", "0A", "FF").
  std::uint8_t error_number = 0;

  // kError with a code the manual lists; nullopt otherwise.
  std::optional<ErrorCode> error() const;
  friend bool operator==(const Response&, const Response&) = default;
};

Response reply(const Command& command);
Response errorResponse(ErrorCode code);
// The reply of a register read or write: register id and its values.
Response registerReply(CommandId id, std::uint8_t register_id, std::initializer_list<std::string_view> values);

// True for the headers parseResponse understands (command replies, VNERR);
// false for async outputs, NMEA sentences and anything else.
bool isResponseHeader(std::string_view header);

// BOM is answered with a binary packet, so $VNBOM is not a response.
ParseResult<Response> parseResponse(const Line& line);
ParseResult<Response> parseResponse(std::string_view text,
                                    const ParseOptions& options = ParseOptions::fromDevice());
template <typename S>  // the values would dangle: parse a string that outlives the result
  requires std::same_as<S, std::string>
ParseResult<Response> parseResponse(S&& temporary, const ParseOptions& options = ParseOptions::fromDevice()) = delete;

Result<std::string_view> formatResponse(const Response& response, Checksum checksum, std::span<char> out);
Result<std::string_view> formatError(ErrorCode code, Checksum checksum, std::span<char> out);

}  // namespace vn::protocol::ascii
