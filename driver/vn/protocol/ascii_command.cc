#include "vn/protocol/ascii_command.h"

#include <algorithm>
#include <string>

#include "vn/protocol/register_catalogue.h"

namespace vn::protocol::ascii {
namespace {

struct CommandInfo {
  CommandId id;
  std::string_view header;
  std::string_view name;
  Parameters parameters;
  ArgumentRange range;
};

constexpr std::array<CommandInfo, 13> kCommands = {{
    {CommandId::kReadRegister, "VNRRG", "Read Register", Parameters::kRegister, {}},
    {CommandId::kWriteRegister, "VNWRG", "Write Register", Parameters::kRegisterValues, {}},
    {CommandId::kWriteSettings, "VNWNV", "Write Settings", Parameters::kNone, {}},
    {CommandId::kRestoreFactorySettings, "VNRFS", "Restore Factory Settings", Parameters::kNone, {}},
    {CommandId::kReset, "VNRST", "Reset", Parameters::kNone, {}},
    {CommandId::kFirmwareUpdate, "VNFWU", "Firmware Update", Parameters::kNone, {}},
    {CommandId::kCommandPrompt, "VNCMD", "Serial Command Prompt", Parameters::kNone, {}},
    {CommandId::kAsyncPause, "VNASY", "Asynchronous Output Pause", Parameters::kArgument, {0, 1}},
    {CommandId::kBinaryOutputPoll, "VNBOM", "Binary Output Poll", Parameters::kArgument, {1, 3}},
    {CommandId::kKnownMagneticDisturbance, "VNKMD", "Known Magnetic Disturbance", Parameters::kArgument, {0, 1}},
    {CommandId::kKnownAccelerationDisturbance, "VNKAD", "Known Acceleration Disturbance", Parameters::kArgument,
     {0, 1}},
    {CommandId::kSetGyroBias, "VNSGB", "Set Gyro Bias", Parameters::kNone, {}},
    {CommandId::kSetFilterBias, "VNSFB", "Set Filter Bias", Parameters::kNone, {}},
}};

const CommandInfo& info(CommandId id) { return kCommands[static_cast<std::size_t>(id)]; }

constexpr std::string_view kErrorHeader = "VNERR";
constexpr std::size_t kMaxRegisterDigits = 3;

template <typename T>
ParseResult<T> fail(ErrorCode code, std::string message) {
  return ParseResult<T>(code, Status::Error(std::move(message)));
}

std::string quoted(std::string_view text) { return "'" + std::string(text.substr(0, 32)) + "'"; }

// The register id field: decimal, leading zeros allowed, 0-255.
template <typename T>
std::optional<ParseResult<T>> parseRegisterId(std::string_view text, std::string_view header, Command& command) {
  std::uint64_t value = 0;
  if (!parseUnsigned(text, UINT64_MAX, value) || text.size() > 8) {
    return fail<T>(ErrorCode::kInvalidParameter,
                   std::string(header) + " register id " + quoted(text) + " is not a decimal number");
  }
  if (value > 255) {
    return fail<T>(ErrorCode::kInvalidRegister, std::string(header) + " register id " + std::to_string(value) +
                                                    ": register ids are 0-255");
  }
  command.register_id = static_cast<std::uint8_t>(value);
  command.register_digits = static_cast<std::uint8_t>(std::min(text.size(), kMaxRegisterDigits));
  return std::nullopt;
}

// Only registers whose last field is the optional serial port (5, 6, 7)
// take a port on a read.
bool takesSerialPort(const RegisterSpec& spec) { return !spec.fields.empty() && spec.fields.back().optional; }

// A read's serial-port parameter.
template <typename T>
std::optional<ParseResult<T>> parseReadPort(std::string_view text, Command& command) {
  const RegisterSpec* spec = findRegister(command.register_id);
  // Built only on an error: a good read allocates nothing.
  auto reg = [&] { return "VNRRG register " + std::to_string(command.register_id); };
  if (spec == nullptr) return fail<T>(ErrorCode::kInvalidRegister, reg() + " does not exist");
  if (!takesSerialPort(*spec)) {
    return fail<T>(ErrorCode::kTooManyParameters,
                   reg() + " takes the register id alone (a serial port only for registers 5, 6 and 7)");
  }
  std::uint64_t port = 0;
  if (!parseUnsigned(text, 2, port) || port < 1) {
    return fail<T>(ErrorCode::kInvalidParameter, reg() + " serial port " + quoted(text) + " must be 1 or 2");
  }
  command.port = static_cast<std::uint8_t>(port);
  return std::nullopt;
}

// The parameters after the header, shared by commands and replies.  A reply
// to RRG carries values (a command must not); everything else is the same.
template <typename T>
std::optional<ParseResult<T>> parseParameters(CommandId id, const FieldList& fields, bool is_reply,
                                              Command& command) {
  const CommandInfo& c = info(id);
  const std::string header(c.header);
  command.id = id;
  auto count_error = [&](std::size_t expected_min, std::size_t expected_max) -> std::optional<ParseResult<T>> {
    if (fields.size() < expected_min) {
      return fail<T>(ErrorCode::kNotEnoughParameters,
                     header + " has " + std::to_string(fields.size()) + " parameters, needs " +
                         std::to_string(expected_min) + (expected_max > expected_min ? " or more" : ""));
    }
    if (fields.size() > expected_max) {
      return fail<T>(ErrorCode::kTooManyParameters,
                     header + " has " + std::to_string(fields.size()) + " parameters, takes " +
                         (expected_max == 0 ? std::string("none") : "at most " + std::to_string(expected_max)));
    }
    return std::nullopt;
  };

  switch (c.parameters) {
    case Parameters::kNone:
      return count_error(0, 0);
    case Parameters::kRegister:
    case Parameters::kRegisterValues: {
      const bool with_values = c.parameters == Parameters::kRegisterValues || is_reply;
      if (auto e = with_values ? count_error(2, FieldList::kCapacity) : count_error(1, 2)) return e;
      if (auto e = parseRegisterId<T>(fields[0], c.header, command)) return e;
      if (!with_values && fields.size() == 2) return parseReadPort<T>(fields[1], command);
      for (std::string_view v : fields.from(1)) command.values.push_back(v);
      return std::nullopt;
    }
    case Parameters::kArgument: {
      if (auto e = count_error(1, 1)) return e;
      std::uint64_t value = 0;
      if (!parseUnsigned(fields[0], 255, value) || value < c.range.min || value > c.range.max) {
        return fail<T>(ErrorCode::kInvalidParameter, header + " parameter " + quoted(fields[0]) + " must be " +
                                                         std::to_string(c.range.min) + "-" +
                                                         std::to_string(c.range.max));
      }
      command.argument = static_cast<std::uint8_t>(value);
      return std::nullopt;
    }
  }
  return std::nullopt;
}

// Writes header and parameters; values only where the command kind has them.
void writeCommand(LineWriter& w, const Command& command, bool is_reply) {
  const CommandInfo& c = info(command.id);
  w.header(c.header);
  switch (c.parameters) {
    case Parameters::kNone: break;
    case Parameters::kRegister:
    case Parameters::kRegisterValues:
      w.fieldUnsigned(command.register_id, command.register_digits);
      if (c.parameters == Parameters::kRegisterValues || is_reply) {
        for (std::string_view v : command.values) w.field(v);
      } else if (command.port != 0) {
        w.fieldUnsigned(command.port);
      }
      break;
    case Parameters::kArgument: w.fieldUnsigned(command.argument); break;
  }
}

}  // namespace

std::string_view commandHeader(CommandId id) { return info(id).header; }
std::string_view commandName(CommandId id) { return info(id).name; }
Parameters commandParameters(CommandId id) { return info(id).parameters; }
ArgumentRange argumentRange(CommandId id) { return info(id).range; }

std::optional<CommandId> commandFromHeader(std::string_view header) {
  for (const CommandInfo& c : kCommands) {
    if (c.header == header) return c.id;
  }
  return std::nullopt;
}

Command readRegister(std::uint8_t register_id, std::uint8_t port) {
  Command c;
  c.id = CommandId::kReadRegister;
  c.register_id = register_id;
  c.port = port;
  return c;
}

Command writeRegister(std::uint8_t register_id, std::initializer_list<std::string_view> values) {
  Command c;
  c.id = CommandId::kWriteRegister;
  c.register_id = register_id;
  c.values = FieldList(values);
  return c;
}

Command simpleCommand(CommandId id, std::uint8_t argument) {
  Command c;
  c.id = id;
  c.argument = argument;
  return c;
}

ParseResult<Command> parseCommand(const Line& line) {
  const auto id = commandFromHeader(line.header);
  if (!id) {
    return fail<Command>(ErrorCode::kInvalidCommand,
                         "unknown command " + quoted(line.header) +
                             ": expected VNRRG VNWRG VNWNV VNRFS VNRST VNFWU VNCMD VNASY VNBOM VNKMD VNKAD VNSGB VNSFB");
  }
  Command command;
  if (auto e = parseParameters<Command>(*id, line.fields, /*is_reply=*/false, command)) return std::move(*e);
  return command;
}

ParseResult<Command> parseCommand(std::string_view text, const ParseOptions& options) {
  auto line = parseLine(text, options);
  if (!line) return ParseResult<Command>(line.errorCode(), line.status());
  return parseCommand(*line);
}

Result<std::string_view> formatCommand(const Command& command, Checksum checksum, std::span<char> out) {
  const Parameters p = info(command.id).parameters;
  if (p == Parameters::kRegisterValues && command.values.empty()) {
    return Status::Error("VNWRG needs at least one value after the register id");
  }
  if (p == Parameters::kRegister && command.port != 0) {
    const RegisterSpec* spec = findRegister(command.register_id);
    if (command.port > 2 || spec == nullptr || !takesSerialPort(*spec)) {
      return Status::Error("VNRRG," + std::to_string(command.register_id) + " with serial port " +
                           std::to_string(command.port) + ": only registers 5, 6 and 7 take a port, 1 or 2");
    }
  }
  if (p == Parameters::kArgument) {
    const ArgumentRange r = argumentRange(command.id);
    if (command.argument < r.min || command.argument > r.max) {
      return Status::Error(std::string(commandHeader(command.id)) + " argument " +
                           std::to_string(command.argument) + " must be " + std::to_string(r.min) + "-" +
                           std::to_string(r.max));
    }
  }
  LineWriter w(out);
  writeCommand(w, command, /*is_reply=*/false);
  return w.finish(checksum);
}

std::optional<ErrorCode> Response::error() const {
  if (kind != Kind::kError) return std::nullopt;
  return errorCodeFromNumber(error_number);
}

Response reply(const Command& command) {
  Response r;
  r.kind = Response::Kind::kReply;
  r.command = command;
  return r;
}

Response errorResponse(ErrorCode code) {
  Response r;
  r.kind = Response::Kind::kError;
  r.error_number = static_cast<std::uint8_t>(code);
  return r;
}

Response registerReply(CommandId id, std::uint8_t register_id, std::initializer_list<std::string_view> values) {
  Response r;
  r.command.id = id;
  r.command.register_id = register_id;
  r.command.values = FieldList(values);
  return r;
}

bool isResponseHeader(std::string_view header) {
  if (header == kErrorHeader) return true;
  const auto id = commandFromHeader(header);
  return id && *id != CommandId::kBinaryOutputPoll;
}

ParseResult<Response> parseResponse(const Line& line) {
  Response response;
  if (line.header == kErrorHeader) {
    response.kind = Response::Kind::kError;
    if (line.fields.size() != 1) {
      return fail<Response>(line.fields.empty() ? ErrorCode::kNotEnoughParameters : ErrorCode::kTooManyParameters,
                            "VNERR carries exactly one error code, got " + std::to_string(line.fields.size()) +
                                " fields");
    }
    std::uint64_t number = 0;
    if (line.fields[0].size() > 2 || !parseHex(line.fields[0], 0xFF, number)) {
      return fail<Response>(ErrorCode::kInvalidParameter,
                            "VNERR code " + quoted(line.fields[0]) + " is not 1-2 hex digits (e.g. 03, 0A, FF)");
    }
    response.error_number = static_cast<std::uint8_t>(number);
    return response;
  }
  const auto id = commandFromHeader(line.header);
  if (!id || *id == CommandId::kBinaryOutputPoll) {
    return fail<Response>(ErrorCode::kInvalidCommand,
                          quoted(line.header) + " is not a command reply or VNERR" +
                              (id ? " (BOM is answered with a binary packet)" : ""));
  }
  response.kind = Response::Kind::kReply;
  if (auto e = parseParameters<Response>(*id, line.fields, /*is_reply=*/true, response.command)) {
    return std::move(*e);
  }
  return response;
}

ParseResult<Response> parseResponse(std::string_view text, const ParseOptions& options) {
  auto line = parseLine(text, options);
  if (!line) return ParseResult<Response>(line.errorCode(), line.status());
  return parseResponse(*line);
}

Result<std::string_view> formatResponse(const Response& response, Checksum checksum, std::span<char> out) {
  LineWriter w(out);
  if (response.kind == Response::Kind::kError) {
    w.header(kErrorHeader);
    w.fieldHex(response.error_number, 2);
    return w.finish(checksum);
  }
  const Command& c = response.command;
  if (c.id == CommandId::kBinaryOutputPoll) {
    return Status::Error("BOM is answered with a binary packet, not an ASCII reply");
  }
  const Parameters p = info(c.id).parameters;
  if ((p == Parameters::kRegister || p == Parameters::kRegisterValues) && c.values.empty()) {
    return Status::Error(std::string(commandHeader(c.id)) + " reply needs the register's values");
  }
  writeCommand(w, c, /*is_reply=*/true);
  return w.finish(checksum);
}

Result<std::string_view> formatError(ErrorCode code, Checksum checksum, std::span<char> out) {
  return formatResponse(errorResponse(code), checksum, out);
}

}  // namespace vn::protocol::ascii
