// vn-driver's configuration: what the device is asked to send and how the
// driver talks to it.  Read from YAML (every key optional, unknown keys
// refused); flags override it in main().
//
//   port: /dev/ttyUSB0
//   baud: 921600
//   prefix: VN200
//   outputs:                 # up to three: Binary Output Registers 75, 76, 77 in order
//     - name: imu
//       rate_hz: 400
//       fields: [Time.TimeStartup, Imu.UncompAccel, ...]   # binary_output_config.h names
#pragma once
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "vn/driver/device_session.h"
#include "vn/protocol/binary_output_config.h"
#include "vn/protocol/status.h"

namespace vn::driver {

struct OutputSpec {
  std::string name;                 // for logs: "imu", "gnss", "ins"
  double rate_hz = 0;               // must divide 800 Hz (RateDivisor = 800 / rate_hz)
  std::vector<std::string> fields;  // "Group.Field" names
};

struct DriverConfig {
  std::string port;                 // no default: the flag or the file must give it
  // Link rate the driver switches the device to.  Default 921600: the
  // default outputs need 921600 (binary::minimumBaudRate).
  std::uint32_t baud = 921600;
  // Channel prefix: <prefix>_IMU, <prefix>_STATUS, ...  Default "VN200".
  std::string prefix = "VN200";
  // Serial port of the device the host is wired to.  Default 1.
  int device_port = 1;
  // Per-attempt response wait and retries of each command.  Defaults 300 ms, 2.
  int response_timeout_ms = 300;
  int retries = 2;
  // No intact message for this long while streaming: the link is stalled and
  // the driver starts over (autobaud, configure).  Default 2000 ms.
  int stall_timeout_ms = 2000;
  // Longest wait between reconnect attempts (the back-off doubles from
  // 250 ms up to this).  Default 5000 ms.
  int max_backoff_ms = 5000;
  // Defaults: raw IMU at 400 Hz, GNSS PVT at 5 Hz, the device INS at 50 Hz.
  std::vector<OutputSpec> outputs = defaultOutputs();

  static std::vector<OutputSpec> defaultOutputs();
};

// Parses YAML text; an unknown key, a wrong type or a bad value is an error
// naming the key and what is accepted.
Result<DriverConfig> driverConfigFromYaml(const std::string& text);
Result<DriverConfig> loadDriverConfig(const std::string& path);

// Checks every value (baud accepted by register 5, rates dividing 800 Hz,
// field names known, at most three outputs) and builds the register writes.
Result<std::vector<OutputRequest>> outputRequests(const DriverConfig& config);

SessionOptions sessionOptions(const DriverConfig& config);

}  // namespace vn::driver
