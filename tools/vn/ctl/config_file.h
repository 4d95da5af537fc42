// A device configuration as YAML: what `vnctl dump` writes and `vnctl load`
// reads.  Registers are keyed by their short name, fields by the manual's
// field names, so the file reads like the manual and a typo is caught by
// name:
//
//   device: {model: VN-200T-CR, serial: "0100011981", firmware: 2.0.0.1}
//   registers:            # writable configuration: what load writes back
//     SerialBaudRate:
//       BaudRate: 921600
//     BinaryOutput1:
//       AsyncMode: 1
//       RateDivisor: 2
//       OutputGroup: "01"
//       OutputField: ["0029"]   # the repeating field is a list
//   read_only:            # identity, measurements and state; load ignores it
//     ModelNumber:
//       Model: VN-200T-CR
#pragma once
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vn/ctl/outcome.h"
#include "vn/ctl/register_text.h"

namespace vn::ctl {

// True for the registers `load` writes back: writable ones that hold
// configuration, not state (register 33's counters are state).
bool isConfiguration(const RegisterSpec& spec);

// The YAML text for these values (each either configuration or not, placed
// under `registers` or `read_only` accordingly); `header` lines become
// comments at the top.
std::string dumpYaml(std::span<const RegisterValue> values, std::span<const std::string> header = {});

// One register a file asks for, with the line it starts on (1-based).
struct ConfigEntry {
  RegisterValue value;
  int line = 0;
};

// Every register under `registers`, validated as a write would be, in the
// order load writes them (by ID, Serial Baud Rate last since it moves the
// link).  A typo, an unknown register or field, a read-only register, a
// missing field or a value the device would refuse is one Failure (kUsage):
// "<origin> line 12: unknown field 'c0' of 23 MagnetometerCompensation; did you mean c00?".
Expected<std::vector<ConfigEntry>> parseConfigYaml(const std::string& text, const std::string& origin);
Expected<std::vector<ConfigEntry>> readConfigFile(const std::string& path);

}  // namespace vn::ctl
