// The binary output configuration registers 75-77 (manual 4.2 and 5.2.11-13):
// their ASCII field list, the checks the device applies when they are
// written, the serial bandwidth a configuration needs, and names for fields.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vn/protocol/binary_layout.h"
#include "vn/protocol/error_code.h"
#include "vn/protocol/status.h"

namespace vn::protocol::binary {

// Binary Output Register 1, 2, 3.
inline constexpr std::array<std::uint8_t, 3> kBinaryOutputRegisters = {75, 76, 77};

// The rate RateDivisor divides (the IMU rate).
inline constexpr unsigned kImuRateHz = 800;

// The baud rates the Serial Baud Rate register (5) accepts.
inline constexpr std::array<std::uint32_t, 9> kBaudRates = {9600,   19200,  38400,  57600, 115200,
                                                            128000, 230400, 460800, 921600};

struct BinaryOutputConfig {
  // 0: not sent automatically; 1: serial port 1; 2: serial port 2; 3: both.
  std::uint16_t async_mode = 0;
  // Output rate = kImuRateHz / rate_divisor.  0 sends nothing at a fixed
  // rate (the message is only polled, or sent on SyncIn in ASYNC3 mode).
  std::uint16_t rate_divisor = 0;
  // Empty turns the message off, as the factory default "0,0,0".
  OutputSelection selection;
  friend bool operator==(const BinaryOutputConfig&, const BinaryOutputConfig&) = default;
};

// Errors from the functions below begin with the name of the error the
// device answers the same write with (errorName(), e.g. "Invalid Parameter:
// ..."); deviceError() recovers the code.
std::optional<ErrorCode> deviceError(const Status& status);

// Parses the register's fields after the register id, as the device prints
// them: decimal AsyncMode and RateDivisor, then hexadecimal OutputGroup and
// field words ("2,16,01,0029", "1,160,1D,0001,000C,8006,0001,0014").  Spaces
// around values are allowed (the manual prints "1, 16, 15, 0001, 000C, 0014")
// and hex digits need no zero padding ("2,4,1,8").  A group's field words
// follow their extension bits, so the number of words may exceed the number
// of groups; the number of word sequences must equal the number of groups
// (else Invalid Parameter).  The result is validate()d.
Result<BinaryOutputConfig> parseBinaryOutputConfig(std::string_view fields);

// The field list as the device prints it: OutputGroup as two hex digits and
// every field word as four ("2,16,01,0029"); an empty selection is "00".
std::string formatBinaryOutputConfig(const BinaryOutputConfig& config);

// AsyncMode 0-3 and no reserved group or field bits; failures are Invalid
// Parameter.
Status validate(const BinaryOutputConfig& config);

// True when `config` sends at a fixed rate on serial port `port` (1 or 2).
bool sendsOnPort(const BinaryOutputConfig& config, int port);

// Packets per second sent at a fixed rate: kImuRateHz / rate_divisor, or 0
// when AsyncMode is 0, the divisor is 0 or nothing is selected.
double outputRateHz(const BinaryOutputConfig& config);

// Serial bytes per second: whole packet size x outputRateHz, with `elements`
// satellites assumed in SatInfo and RawMeas (their size varies per packet;
// the manual does not say what the device assumes).
double bytesPerSecond(const BinaryOutputConfig& config, int elements = 0);

// The device's Insufficient Baud Rate check for one port: the bytes per
// second of every config sending on `port` must not exceed baud / 10 (8 data
// bits, start and stop bit).
Status checkBaudRate(std::span<const BinaryOutputConfig> configs, int port, std::uint32_t baud, int elements = 0);

// The smallest of kBaudRates that passes checkBaudRate, or Insufficient Baud
// Rate if even 921600 does not.
Result<std::uint32_t> minimumBaudRate(std::span<const BinaryOutputConfig> configs, int port, int elements = 0);

// "Imu.UncompAccel": the group prefix (Common, Time, Imu, Gnss, Attitude,
// Ins) and the manual's field name; empty for a reserved bit.
std::string fieldName(Group group, int bit);

// The selection naming these fields.  Matching ignores case, and the group
// may also be given as groupName() spells it ("IMU.Temp", "GNSS1.Fix").
Result<OutputSelection> selectionFromNames(std::span<const std::string_view> names);
// The same from one comma-separated list ("Common.YawPitchRoll, Imu.Temp").
Result<OutputSelection> selectionFromNames(std::string_view comma_separated);

// Every selected field's name, in packet order.
std::vector<std::string> fieldNames(const OutputSelection& selection);

}  // namespace vn::protocol::binary
