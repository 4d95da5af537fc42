// The input side of one of vn-sim's serial ports: host bytes in, the device's
// answers out (manual 3.5-3.8, 5.1, 8.1, 9.1).  Lines are assembled from any
// chunking, checked, parsed and answered exactly as the VN-200 answers them;
// what the device loop has to do afterwards (switch baud, reset, save to
// flash, poll a binary packet, ...) comes back as CommandEffects instead of
// being done here.
//
//   CommandProcessor port1(registers, SerialPort::kOne, &outputs);
//   port1.feed(bytes_from_pty);
//   while (auto answer = port1.next(now_s, buffer)) {
//     pty.write(answer->text);
//     apply(answer->effects);   // after the text: "reply first, then switch"
//   }
//
// Decisions where the manual is silent are in docs/manual-errata.md,
// section "vn-sim command processor".
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "vn/protocol/ascii_command.h"
#include "vn/protocol/ascii_message.h"
#include "vn/protocol/error_code.h"
#include "vn/sim/command_prompt.h"
#include "vn/sim/measurement_source.h"
#include "vn/sim/register_file.h"

namespace vn::sim {

// Measurement registers are read through MeasurementSource (measurement_source.h):
// when it has no value for an id, the processor answers with the register
// file's stored value.

// What the device loop must carry out after sending an answer's text.
struct CommandEffects {
  struct BaudChange {
    SerialPort port = SerialPort::kOne;
    std::uint32_t baud = 0;
  };
  // WRG 5 succeeded: switch `port` to `baud` after the reply went out.
  std::optional<BaudChange> baud_change;
  // RST: reload the non-volatile settings (RegisterFile::load) and
  // re-initialise the filter.
  bool reset = false;
  // RFS: RegisterFile::restoreFactory, erase the stored settings, then reset.
  bool restore_factory = false;
  // WNV: RegisterFile::save.  The answer carrying this comes ~500 ms after the
  // command (Options::write_settings_s); nothing else on this port is
  // answered in between.
  bool write_settings = false;
  // ASY: false pauses, true resumes the async outputs of this port only.
  std::optional<bool> async_enabled;
  // BOM N (1-3): send binary output register N's packet now on this port
  // (the answer has no text of its own).
  int binary_poll = 0;
  // KMD / KAD: the onboard filter's disturbance flags.
  std::optional<bool> known_magnetic_disturbance;
  std::optional<bool> known_acceleration_disturbance;
  // SGB: copy the gyro bias estimates into register 74; SFB: the filter bias
  // estimates.
  bool set_gyro_bias = false;
  bool set_filter_bias = false;
  // A successful WRG: which register changed (the output side re-reads it).
  std::optional<int> register_written;
  // WRG 26 succeeded: the new Reference Frame Rotation is stored but applies
  // only after WNV and a reset (manual 3.1.7); the IMU keeps the old one.
  bool reference_frame_pending = false;
  // FWU on serial port 1: the port is in the boot loader now; stop every
  // async output.  It answers nothing until the device is power cycled
  // (CommandProcessor::powerCycle).
  bool firmware_update = false;
  // ErrorMode 2 turned this port's ADOR (register 6) off after an error.
  bool async_output_disabled = false;
  // $VNCMD entered, or `exit` left, the command prompt on this port.
  std::optional<bool> command_prompt;

  bool any() const {
    return baud_change || reset || restore_factory || write_settings || async_enabled || binary_poll != 0 ||
           known_magnetic_disturbance || known_acceleration_disturbance || set_gyro_bias || set_filter_bias ||
           register_written || reference_frame_pending || firmware_update || async_output_disabled ||
           command_prompt;
  }
};

// One answer: the bytes to send (a view into the caller's buffer; may be
// empty, e.g. for BOM or an error ErrorMode 0 swallows) and the effects.
struct Answer {
  std::string_view text;
  CommandEffects effects;
};

class CommandProcessor {
 public:
  struct Options {
    // Time a Write Settings takes (manual 5.1.3: "~ 500ms").
    double write_settings_s = 0.5;
    // Complete lines that may wait to be answered (while a Write Settings
    // runs, or between feed() and next()).  A line arriving when all are
    // taken is lost and counted as a Serial Buffer Overflow.
    std::size_t max_pending_lines = 32;
  };

  // Answers are written into the caller's buffer: kMinOutputSize holds any
  // register reply and every command prompt screen.
  static constexpr std::size_t kMinOutputSize = 4096;
  static constexpr std::size_t kMaxPendingLines = 64;

  CommandProcessor(RegisterFile& registers, SerialPort port, MeasurementSource* measurements = nullptr);
  CommandProcessor(RegisterFile& registers, SerialPort port, MeasurementSource* measurements, Options options);

  // Raw host bytes, any chunking.  Lines end at "\r\n", "\r" or "\n"; bytes
  // before a '$' are ignored (in the command prompt every byte counts).
  void feed(std::string_view bytes);

  // The next answer due at `now_s` (seconds, the device loop's clock), or
  // nullopt when nothing is pending or a Write Settings is running (also
  // right after the $VNWNV is taken: its answer comes when it completes).
  // `out` should hold kMinOutputSize characters; a smaller one may truncate
  // a command prompt screen (the text is cut at a line end).
  std::optional<Answer> next(double now_s, std::span<char> out);

  // The time until which the port is busy with a Write Settings (answers wait
  // for it); <= now when idle.
  double busyUntil() const { return busy_until_; }
  bool inCommandPrompt() const { return prompt_active_; }
  bool inFirmwareUpdate() const { return firmware_update_; }
  // Forget everything partial and leave the prompt and boot loader: the
  // device was power cycled or reset.  Counters survive a reset (the loop
  // may clear them by constructing a new processor).
  void powerCycle();

  // An error the device raised itself, not an answer to a host line (a hard
  // fault, a watchdog reset, an error buffer overflow: device_fault.h):
  // counted, and sent as `$VNERR,<code>` as register 30's ErrorMode says
  // (0 nothing, 2 also this port's ADOR off).  `out` as for next().
  Answer raiseError(protocol::ErrorCode code, std::span<char> out);
  // A restarted device's processor keeps the counts of restart causes (hard
  // faults, watchdog resets) of the one before: they say why it restarted
  // (docs/manual-errata.md, "vn-sim device faults").  The others start at 0.
  void inheritRestartCauses(const CommandProcessor& before);

  // Errors by code (index = the $VNERR number), counted whether or not
  // ErrorMode sends them.
  const ErrorCounts& errorCounts() const { return errors_; }
  const CommStats& commStats() const { return stats_; }
  // The loop's measured TX usage of a port in percent (for `system comm`).
  void noteTxUsage(SerialPort port, double percent);
  void setSnapshot(const DeviceSnapshot* snapshot) { snapshot_ = snapshot; }

 private:
  // How a completed line is to be answered: decided when it completes, so
  // lines after "$VNCMD" in the same chunk already go to the prompt.
  enum class LineKind : std::uint8_t { kCommand, kPrompt, kOverflow };
  enum class InputMode : std::uint8_t { kAscii, kPrompt, kBootLoader };
  struct PendingLine {
    std::array<char, protocol::ascii::kMaxLineLength> text{};
    std::uint16_t size = 0;
    LineKind kind = LineKind::kCommand;
  };

  void pushLine(LineKind kind);
  void answerPrompt(std::string_view line, std::span<char> out, Answer& answer);
  void answerCommand(const protocol::ascii::Line& line, const protocol::ascii::Command& command, double now_s,
                     std::span<char> out, Answer& answer);
  void answerError(protocol::ErrorCode code, std::span<char> out, Answer& answer);
  void readRegister(const protocol::ascii::Command& command, std::span<char> out, Answer& answer);
  void writeRegister(const protocol::ascii::Line& line, const protocol::ascii::Command& command,
                     std::span<char> out, Answer& answer);
  void echo(const protocol::ascii::Command& command, std::span<char> out, Answer& answer);
  protocol::ascii::Checksum responseChecksum() const;

  RegisterFile& registers_;
  SerialPort port_;
  MeasurementSource* measurements_;
  Options options_;
  const DeviceSnapshot* snapshot_ = nullptr;
  CommandPrompt prompt_;

  // The line being assembled.
  std::array<char, protocol::ascii::kMaxLineLength> line_{};
  std::size_t line_size_ = 0;
  bool in_line_ = false;     // a '$' was seen (or the prompt takes every byte)
  bool dropping_ = false;    // overflowed: drop up to the next line end
  InputMode input_mode_ = InputMode::kAscii;

  std::array<PendingLine, kMaxPendingLines> pending_{};
  std::size_t pending_head_ = 0;
  std::size_t pending_count_ = 0;

  // A Write Settings running until busy_until_: its answer is sent then.
  double busy_until_ = -1.0;
  bool write_settings_due_ = false;

  bool prompt_active_ = false;
  bool firmware_update_ = false;
  ErrorCounts errors_{};
  CommStats stats_{};
};

}  // namespace vn::sim
