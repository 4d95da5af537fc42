// Injected device faults: the three system errors of manual 3.7 that no host
// can provoke, at a simulated time, so hosts can be tested against them.
//
//   hard:START            Hard Fault (01): $VNERR,01, then a restart
//   watchdog:START        Watchdog Reset (0A): the processor hangs, the
//                         watchdog restarts it, the restarted unit sends $VNERR,0A
//   error-overflow:START  Error Buffer Overflow (FF): $VNERR,FF, no restart
//
// START is in simulated seconds since the scenario began.  What SimDevice
// does with each (the sequence the manual leaves open) is in
// docs/manual-errata.md, section "vn-sim device faults".
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "vn/protocol/error_code.h"
#include "vn/protocol/status.h"

namespace vn::sim {

enum class FaultKind : std::uint8_t { kHardFault, kWatchdogReset, kErrorBufferOverflow };

struct DeviceFault {
  FaultKind kind = FaultKind::kHardFault;
  double start = 0.0;  // s since the scenario started

  friend bool operator==(const DeviceFault&, const DeviceFault&) = default;
};

// "hard:START", "watchdog:START" or "error-overflow:START" (START >= 0 s);
// the error names the text and the accepted forms.
protocol::Result<DeviceFault> parseDeviceFault(std::string_view text);

// The error code the fault is reported with.
protocol::ErrorCode faultErrorCode(FaultKind kind);
// "hard", "watchdog", "error-overflow".
std::string_view faultName(FaultKind kind);
// Whether the processor restarts (hard fault, watchdog reset).
bool faultRestarts(FaultKind kind);

// Manual 3.7: the processor restarts "within 50 ms" of a hard fault, and the
// watchdog resets it "within 50 ms of the error".  vn-sim takes the bound,
// the longest silence a host must live with.
inline constexpr double kFaultRestartDelay = 0.050;  // s

}  // namespace vn::sim
