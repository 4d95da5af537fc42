// The serial command prompt ($VNCMD, manual 3.5.3, 5.1.7, 5.5, 6.4, 7.5,
// 10.4, 11.3): human commands typed on a terminal ("system info", "imu meas")
// answered with the screens the manual shows, filled with the device's
// current values.  Text goes into a caller's buffer; lines end with "\r\n".
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "vn/sim/device_snapshot.h"
#include "vn/sim/register_file.h"

namespace vn::sim {

// Errors by their $VNERR number (index 0-255).
using ErrorCounts = std::array<std::uint32_t, 256>;

// What `system comm` reports.  Index 0 is serial port 1, 1 is port 2.
struct CommStats {
  std::uint32_t serial_messages_parsed = 0;  // lines that parsed as a command
  std::uint32_t max_serial_rx_usage = 0;     // most characters held by the input buffer
  std::uint32_t max_serial_tx_usage = 0;     // longest answer, characters
  // TX bandwidth usage in percent of the port's baud.  Negative: never
  // measured, and `system comm` shows the configured outputs' usage instead.
  std::array<double, 2> tx_usage_current{-1.0, -1.0};
  std::array<double, 2> tx_usage_max{-1.0, -1.0};
  std::array<double, 2> tx_usage_min{-1.0, -1.0};
};

struct PromptContext {
  const RegisterFile& registers;
  SerialPort port;
  const ErrorCounts& errors;
  const CommStats& stats;
  const DeviceSnapshot* snapshot = nullptr;  // null: measurements print as zero
};

struct PromptAnswer {
  std::string_view text;     // into the caller's buffer
  bool exit = false;         // `exit`: back to the ASCII protocol
  bool reset = false;        // `system reset`
  bool save = false;         // `system save`
  bool restore = false;      // `system restore`
};

class CommandPrompt {
 public:
  // One typed line (without its line end).  Words are separated by spaces
  // or tabs and compared ignoring case ("hsi plotInput" as the manual lists
  // it, "hsi plotinput" as it types it).  Unknown words get a one-line help.
  PromptAnswer answer(std::string_view line, const PromptContext& context, std::span<char> out) const;
};

}  // namespace vn::sim
