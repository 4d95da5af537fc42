#include "vn/sim/command_processor.h"

#include <algorithm>
#include <cctype>

#include "vn/protocol/register_value.h"
#include "vn/sim/output_bandwidth.h"

namespace vn::sim {
namespace {

namespace ascii = protocol::ascii;
using ascii::CommandId;
using protocol::ErrorCode;
using protocol::RegisterValue;

// Registers whose write changes what a port must carry: baud, ASCII async
// type and rate, register 30 (checksum and appended T/S lengthen every
// message), binary outputs, NMEA outputs.
bool affectsBandwidth(int id) {
  return id == 5 || id == 6 || id == 7 || id == 30 || id == 75 || id == 76 || id == 77 || id == 101 || id == 102;
}

// Splits "a,b,c" into views; always at least one field (an empty user tag
// is one empty parameter).
void splitFields(std::string_view text, ascii::FieldList& fields) {
  fields.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    fields.push_back(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool equalsIgnoringCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

}  // namespace

CommandProcessor::CommandProcessor(RegisterFile& registers, SerialPort port, MeasurementSource* measurements)
    : CommandProcessor(registers, port, measurements, Options{}) {}

CommandProcessor::CommandProcessor(RegisterFile& registers, SerialPort port, MeasurementSource* measurements,
                                   Options options)
    : registers_(registers), port_(port), measurements_(measurements), options_(options) {
  options_.max_pending_lines = std::clamp<std::size_t>(options_.max_pending_lines, 1, kMaxPendingLines);
}

void CommandProcessor::powerCycle() {
  line_size_ = 0;
  in_line_ = false;
  dropping_ = false;
  input_mode_ = InputMode::kAscii;
  pending_head_ = 0;
  pending_count_ = 0;
  busy_until_ = -1.0;
  write_settings_due_ = false;
  prompt_active_ = false;
  firmware_update_ = false;
}

void CommandProcessor::noteTxUsage(SerialPort port, double percent) {
  const std::size_t i = port == SerialPort::kOne ? 0 : 1;
  stats_.tx_usage_current[i] = percent;
  if (stats_.tx_usage_max[i] < 0 || percent > stats_.tx_usage_max[i]) stats_.tx_usage_max[i] = percent;
  if (stats_.tx_usage_min[i] < 0 || percent < stats_.tx_usage_min[i]) stats_.tx_usage_min[i] = percent;
}

void CommandProcessor::feed(std::string_view bytes) {
  constexpr std::size_t kCapacity = ascii::kMaxLineLength;
  for (const char c : bytes) {
    if (input_mode_ == InputMode::kBootLoader) return;  // the boot loader's own protocol is not simulated
    const bool line_end = c == '\r' || c == '\n';
    if (dropping_) {
      if (line_end) dropping_ = false;
      continue;
    }
    if (line_end) {
      if (in_line_ && line_size_ > 0) pushLine(input_mode_ == InputMode::kPrompt ? LineKind::kPrompt : LineKind::kCommand);
      line_size_ = 0;
      in_line_ = false;
      continue;
    }
    if (input_mode_ == InputMode::kAscii) {
      // A '$' starts a command; whatever came before it on the line (noise,
      // a half-sent command the host abandoned) is dropped.
      if (c == '$') {
        line_size_ = 0;
        in_line_ = true;
      } else if (!in_line_) {
        continue;
      }
    } else {
      in_line_ = true;
    }
    // The line and its terminator must fit the 256-character buffer.
    if (line_size_ + 1 >= kCapacity) {
      pushLine(LineKind::kOverflow);
      line_size_ = 0;
      in_line_ = false;
      dropping_ = true;
      continue;
    }
    line_[line_size_++] = c;
    stats_.max_serial_rx_usage = std::max(stats_.max_serial_rx_usage, static_cast<std::uint32_t>(line_size_));
  }
}

void CommandProcessor::pushLine(LineKind kind) {
  std::string_view text(line_.data(), kind == LineKind::kOverflow ? 0 : line_size_);
  if (kind == LineKind::kPrompt) {
    const std::string_view typed = trim(text);
    if (!typed.empty() && typed.front() == '$') {
      // A host program talking to a port left in the prompt: the command
      // leaves the prompt and is answered normally.
      kind = LineKind::kCommand;
      text = typed;
      input_mode_ = InputMode::kAscii;
    } else if (equalsIgnoringCase(typed, "exit")) {
      input_mode_ = InputMode::kAscii;
    }
  }
  if (kind == LineKind::kCommand) {
    auto command = ascii::parseCommand(text, ascii::ParseOptions::fromHost());
    if (command && command->id == CommandId::kCommandPrompt) input_mode_ = InputMode::kPrompt;
    if (command && command->id == CommandId::kFirmwareUpdate && port_ == SerialPort::kOne) {
      input_mode_ = InputMode::kBootLoader;
    }
  }
  if (pending_count_ >= options_.max_pending_lines) {
    ++errors_[static_cast<std::size_t>(ErrorCode::kSerialBufferOverflow)];  // lost: no room to even queue the error
    return;
  }
  PendingLine& slot = pending_[(pending_head_ + pending_count_) % kMaxPendingLines];
  std::copy(text.begin(), text.end(), slot.text.begin());
  slot.size = static_cast<std::uint16_t>(text.size());
  slot.kind = kind;
  ++pending_count_;
}

ascii::Checksum CommandProcessor::responseChecksum() const {
  ascii::Checksum checksum = ascii::Checksum::k8Bit;
  const auto mode = static_cast<unsigned>(registers_.get(30).integer("SerialChecksum"));
  if (!ascii::checksumFromRegister30(mode, checksum)) checksum = ascii::Checksum::k8Bit;
  return checksum;
}

std::optional<Answer> CommandProcessor::next(double now_s, std::span<char> out) {
  if (write_settings_due_) {
    if (now_s < busy_until_) return std::nullopt;
    write_settings_due_ = false;
    Answer answer;
    echo(ascii::simpleCommand(CommandId::kWriteSettings), out, answer);
    answer.effects.write_settings = true;
    return answer;
  }
  if (pending_count_ == 0) return std::nullopt;
  const PendingLine& line = pending_[pending_head_];
  pending_head_ = (pending_head_ + 1) % kMaxPendingLines;
  --pending_count_;
  const std::string_view text(line.text.data(), line.size);

  Answer answer;
  switch (line.kind) {
    case LineKind::kOverflow: answerError(ErrorCode::kSerialBufferOverflow, out, answer); break;
    case LineKind::kPrompt: answerPrompt(text, out, answer); break;
    case LineKind::kCommand: {
      if (prompt_active_) {
        prompt_active_ = false;
        answer.effects.command_prompt = false;
      }
      auto parsed = ascii::parseLine(text, ascii::ParseOptions::fromHost());
      if (!parsed) {
        answerError(parsed.errorCode(), out, answer);
        break;
      }
      auto command = ascii::parseCommand(*parsed);
      if (!command) {
        answerError(command.errorCode(), out, answer);
        break;
      }
      ++stats_.serial_messages_parsed;
      answerCommand(*parsed, *command, now_s, out, answer);
      break;
    }
  }
  // A Write Settings just began: its answer comes when it completes.
  if (write_settings_due_ && answer.text.empty() && !answer.effects.any()) return std::nullopt;
  stats_.max_serial_tx_usage = std::max(stats_.max_serial_tx_usage, static_cast<std::uint32_t>(answer.text.size()));
  return answer;
}

void CommandProcessor::answerPrompt(std::string_view line, std::span<char> out, Answer& answer) {
  const PromptContext context{registers_, port_, errors_, stats_, snapshot_};
  const PromptAnswer typed = prompt_.answer(line, context, out);
  answer.text = typed.text;
  if (typed.exit) {
    prompt_active_ = false;
    answer.effects.command_prompt = false;
  }
  answer.effects.reset = typed.reset;
  answer.effects.write_settings = typed.save;
  answer.effects.restore_factory = typed.restore;
}

void CommandProcessor::answerError(ErrorCode code, std::span<char> out, Answer& answer) {
  ++errors_[static_cast<std::size_t>(code)];
  const auto mode = registers_.get(30).integer("ErrorMode");
  if (mode == 0) return;  // counted, not sent
  auto text = ascii::formatError(code, responseChecksum(), out);
  if (text) answer.text = *text;
  if (mode == 2) {
    RegisterValue ador = registers_.get(6, port_);
    ador.setInteger(0, 0);
    registers_.set(ador, port_);
    answer.effects.async_output_disabled = true;
  }
}

Answer CommandProcessor::raiseError(ErrorCode code, std::span<char> out) {
  Answer answer;
  answerError(code, out, answer);
  return answer;
}

void CommandProcessor::inheritRestartCauses(const CommandProcessor& before) {
  for (ErrorCode cause : {ErrorCode::kHardFault, ErrorCode::kWatchdogReset}) {
    const auto i = static_cast<std::size_t>(cause);
    errors_[i] = before.errors_[i];
  }
}

void CommandProcessor::echo(const ascii::Command& command, std::span<char> out, Answer& answer) {
  auto text = ascii::formatResponse(ascii::reply(command), responseChecksum(), out);
  if (text) answer.text = *text;
}

void CommandProcessor::answerCommand(const ascii::Line& line, const ascii::Command& command, double now_s,
                                     std::span<char> out, Answer& answer) {
  CommandEffects& fx = answer.effects;
  switch (command.id) {
    case CommandId::kReadRegister: readRegister(command, out, answer); return;
    case CommandId::kWriteRegister: writeRegister(line, command, out, answer); return;
    case CommandId::kWriteSettings:
      // Flash is written now; the reply, and anything after it, waits.
      busy_until_ = now_s + options_.write_settings_s;
      write_settings_due_ = true;
      return;
    case CommandId::kRestoreFactorySettings:
      echo(command, out, answer);
      fx.restore_factory = true;
      return;
    case CommandId::kReset:
      echo(command, out, answer);
      fx.reset = true;
      return;
    case CommandId::kFirmwareUpdate:
      if (port_ != SerialPort::kOne) {  // manual 5.1.6: only serial port 1 has the boot loader
        answerError(ErrorCode::kInvalidCommand, out, answer);
        return;
      }
      echo(command, out, answer);
      firmware_update_ = true;
      fx.firmware_update = true;
      return;
    case CommandId::kCommandPrompt:
      echo(command, out, answer);
      prompt_active_ = true;
      fx.command_prompt = true;
      return;
    case CommandId::kAsyncPause:
      echo(command, out, answer);
      fx.async_enabled = command.argument == 1;
      return;
    case CommandId::kBinaryOutputPoll: {
      // Nothing configured in the register: there is no packet to send.
      auto config = protocol::binaryOutputConfig(registers_.get(74 + command.argument));
      if (!config || config->selection.empty()) {
        answerError(ErrorCode::kInvalidParameter, out, answer);
        return;
      }
      fx.binary_poll = command.argument;
      return;
    }
    case CommandId::kKnownMagneticDisturbance:
      echo(command, out, answer);
      fx.known_magnetic_disturbance = command.argument == 1;
      return;
    case CommandId::kKnownAccelerationDisturbance:
      echo(command, out, answer);
      fx.known_acceleration_disturbance = command.argument == 1;
      return;
    case CommandId::kSetGyroBias:
      echo(command, out, answer);
      fx.set_gyro_bias = true;
      return;
    case CommandId::kSetFilterBias:
      echo(command, out, answer);
      fx.set_filter_bias = true;
      return;
  }
}

void CommandProcessor::readRegister(const ascii::Command& command, std::span<char> out, Answer& answer) {
  const int id = command.register_id;
  const protocol::RegisterSpec* spec = protocol::findRegister(id);
  if (spec == nullptr) {
    answerError(ErrorCode::kInvalidRegister, out, answer);
    return;
  }
  const ascii::Checksum checksum = responseChecksum();
  if (!spec->async_header.empty() && measurements_ != nullptr) {
    ascii::LineWriter w(out);
    w.header(ascii::commandHeader(CommandId::kReadRegister));
    w.fieldUnsigned(command.register_id, command.register_digits);
    if (measurements_->writeRegisterFields(id, w)) {
      auto text = w.finish(checksum);
      if (text) {
        answer.text = *text;
        return;
      }
    }
  }
  // A read naming a serial port (registers 5-7) answers for that port and
  // names it, as a write's reply does (docs/manual-errata.md).
  const SerialPort target = command.port == 0 ? port_ : command.port == 2 ? SerialPort::kTwo : SerialPort::kOne;
  auto value = registers_.read(id, target);
  if (!value) {
    answerError(value.code(), out, answer);
    return;
  }
  if (command.port != 0 && value->resize(spec->maxFields())) value->setInteger(value->size() - 1, command.port);
  std::array<char, 1024> scratch{};
  const std::size_t n = protocol::formatAsciiFields(*value, scratch);
  ascii::Command reply = command;
  splitFields(std::string_view(scratch.data(), n), reply.values);
  auto text = ascii::formatResponse(ascii::reply(reply), checksum, out);
  if (text) answer.text = *text;
}

void CommandProcessor::writeRegister(const ascii::Line& line, const ascii::Command& command, std::span<char> out,
                                     Answer& answer) {
  const int id = command.register_id;
  // Everything after "VNWRG,<id>," is the register's parameter text.
  const std::size_t offset = line.header.size() + 1 + line.fields[0].size() + 1;
  const std::string_view parameters = offset <= line.body.size() ? line.body.substr(offset) : std::string_view();

  // Kept to undo a write the ports' baud rates cannot carry (registers 5-7
  // have a value per port; the others one).
  const bool bandwidth = affectsBandwidth(id);
  // A write to register 30 is answered in the mode it arrived under, as a
  // baud change is answered at the old baud.
  const ascii::Checksum checksum = responseChecksum();
  std::optional<RegisterValue> before_one, before_two;
  if (bandwidth) {
    before_one = registers_.get(id, SerialPort::kOne);
    if (RegisterFile::perPort(id)) before_two = registers_.get(id, SerialPort::kTwo);
  }

  auto written = registers_.write(id, parameters, port_);
  if (!written) {
    answerError(written.code(), out, answer);
    return;
  }
  if (bandwidth && (!checkOutputBandwidth(registers_, SerialPort::kOne).ok() ||
                    !checkOutputBandwidth(registers_, SerialPort::kTwo).ok())) {
    registers_.set(*before_one, SerialPort::kOne);
    if (before_two) registers_.set(*before_two, SerialPort::kTwo);
    answerError(ErrorCode::kInsufficientBaudRate, out, answer);
    return;
  }

  std::array<char, 1024> scratch{};
  const std::size_t n = protocol::formatAsciiFields(*written, scratch);
  ascii::Command reply = command;
  splitFields(std::string_view(scratch.data(), n), reply.values);
  auto text = ascii::formatResponse(ascii::reply(reply), checksum, out);
  if (text) answer.text = *text;

  CommandEffects& fx = answer.effects;
  fx.register_written = id;
  if (id == 26) fx.reference_frame_pending = true;
  if (id == 5) {
    SerialPort target = port_;
    if (written->size() > written->spec().requiredFields()) {
      target = written->integer(written->size() - 1) == 2 ? SerialPort::kTwo : SerialPort::kOne;
    }
    fx.baud_change = CommandEffects::BaudChange{target, static_cast<std::uint32_t>(written->integer(0))};
  }
}

}  // namespace vn::sim
