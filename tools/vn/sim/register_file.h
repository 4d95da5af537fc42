// The virtual device's registers: every register of the catalogue with its
// current value, the per-serial-port registers (baud rate, async output type
// and frequency exist once for each port), and the non-volatile copy that
// Write Settings stores and Reset / power-up reload.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "vn/protocol/register_value.h"

namespace vn::sim {

// Serial port 1 or 2 (the manual's numbering).
enum class SerialPort : int { kOne = 1, kTwo = 2 };

class RegisterFile {
 public:
  RegisterFile();  // factory defaults

  // A register's value as `port` reads it.  Invalid Register for IDs the
  // device does not have.
  protocol::RegisterResult<protocol::RegisterValue> read(int id, SerialPort port) const;
  // The current value without the per-port or validity dance, for the
  // device's own use; the ID must exist.
  const protocol::RegisterValue& get(int id, SerialPort port = SerialPort::kOne) const;

  // A host's $VNWRG: access, parameter count and the device's rules are
  // checked (protocol::parseWrite); registers 5, 6 and 7 go to the port named
  // by their optional serial-port parameter, else to `port`.  Returns the
  // value as the response should echo it.
  protocol::RegisterResult<protocol::RegisterValue> write(int id, std::string_view parameters, SerialPort port);

  // The device's own updates (measurements, status counters), not checked
  // against access rights.
  void set(const protocol::RegisterValue& value, SerialPort port = SerialPort::kOne);

  // Every register back to its factory default (Restore Factory Settings).
  void restoreFactory();

  // Non-volatile memory: a text file, one "<id>,<parameters>" line per
  // writable register (the per-port ones as "<id>@<port>,..."), replaced
  // through a FileReplacement so a crash never leaves half a file.
  protocol::Status save(const std::string& path) const;
  // Loads a file written by save(); on any error nothing is changed and the
  // message names the line and what was wrong with it.  A missing file is
  // not an error: the device has never stored settings (returns false).
  protocol::Result<bool> load(const std::string& path);

  static bool perPort(int id) { return id == 5 || id == 6 || id == 7; }

 private:
  static int slot(int id, SerialPort port) { return perPort(id) && port == SerialPort::kTwo ? 256 + id : id; }
  // 256 register IDs, plus port 2's copies of registers 5-7 at 256+id.
  std::array<std::optional<protocol::RegisterValue>, 256 + 8> values_;
};

}  // namespace vn::sim
