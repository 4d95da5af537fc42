#include "vn/sim/device_fault.h"

#include <array>
#include <utility>

#include "vn/sim/yaml_options.h"

namespace vn::sim {

using protocol::ErrorCode;
using protocol::Result;
using protocol::Status;

namespace {

struct FaultInfo {
  FaultKind kind;
  std::string_view name;
  ErrorCode code;
  bool restarts;
};

constexpr std::array<FaultInfo, 3> kFaults = {{
    {FaultKind::kHardFault, "hard", ErrorCode::kHardFault, true},
    {FaultKind::kWatchdogReset, "watchdog", ErrorCode::kWatchdogReset, true},
    {FaultKind::kErrorBufferOverflow, "error-overflow", ErrorCode::kErrorBufferOverflow, false},
}};

const FaultInfo& info(FaultKind kind) { return kFaults[static_cast<std::size_t>(kind)]; }

}  // namespace

Result<DeviceFault> parseDeviceFault(std::string_view text) {
  const std::string quoted = "fault '" + std::string(text) + "'";
  const auto colon = text.find(':');
  if (colon == std::string_view::npos) {
    return Status::Error(quoted + ": expected KIND:START (hard, watchdog or error-overflow, START in simulated "
                                  "seconds), e.g. hard:30");
  }
  const std::string_view name = text.substr(0, colon);
  DeviceFault fault;
  bool known = false;
  for (const FaultInfo& f : kFaults) {
    if (f.name == name) {
      fault.kind = f.kind;
      known = true;
    }
  }
  if (!known) {
    return Status::Error(quoted + ": unknown kind '" + std::string(name) +
                         "'; expected hard, watchdog or error-overflow");
  }
  if (!yaml::parseFiniteDouble(text.substr(colon + 1), fault.start) || fault.start < 0.0) {
    return Status::Error(quoted + ": START must be a number of simulated seconds >= 0, e.g. " + std::string(name) +
                         ":30");
  }
  return fault;
}

ErrorCode faultErrorCode(FaultKind kind) { return info(kind).code; }
std::string_view faultName(FaultKind kind) { return info(kind).name; }
bool faultRestarts(FaultKind kind) { return info(kind).restarts; }

}  // namespace vn::sim
