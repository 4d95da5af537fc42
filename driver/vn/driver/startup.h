// The start-up sequence vn-driver runs on every (re)connection: find the
// device's baud, pause async output, move to the configured baud, read the
// identity, turn the factory ASCII output off (so its return later reveals a
// reset), write and verify registers 75-77, resume.
#pragma once
#include <functional>
#include <span>
#include <string_view>

#include "vn/driver/device_session.h"

namespace vn::driver {

struct StartupPlan {
  std::uint32_t baud = 921600;
  std::vector<OutputRequest> outputs;
};

// Progress for logs: called before each step with what it does.
using StepHook = std::function<void(std::string_view step)>;

// Returns the identity read; the error names the step that failed.  On error
// async output may still be paused: the next attempt starts over.
Result<DeviceIdentity> startDevice(DeviceSession& session, const StartupPlan& plan, const StepHook& on_step = {});

// True for an async ASCII output header ("VNINS", "VNYMR", ...): what a
// device sends after a reset, once the driver has turned ASCII output off.
bool isAsyncAsciiHeader(std::string_view header);

}  // namespace vn::driver
