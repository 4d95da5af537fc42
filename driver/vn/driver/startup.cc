#include "vn/driver/startup.h"

#include "vn/protocol/ascii_command.h"
#include "vn/protocol/register_catalogue.h"

namespace vn::driver {

Result<DeviceIdentity> startDevice(DeviceSession& session, const StartupPlan& plan, const StepHook& on_step) {
  auto step = [&](std::string_view what) {
    if (on_step) on_step(what);
  };
  step("autobaud");
  auto found = session.autobaud(plan.baud);
  if (!found) return found.status();
  step("pause async output");
  if (Status s = session.pauseAsync(); !s) return s;
  // Check the bandwidth before moving the baud, so a refused plan leaves
  // the device as it was found.
  std::vector<protocol::binary::BinaryOutputConfig> configs;
  for (const auto& o : plan.outputs) configs.push_back(o.config);
  auto minimum = protocol::binary::minimumBaudRate(configs, session.options().device_port);
  if (!minimum) return Status::Error("the requested binary outputs: " + minimum.message());
  if (*minimum > plan.baud)
    return Status::Error("the requested binary outputs need at least " + std::to_string(*minimum) + " baud; " +
                         std::to_string(plan.baud) + " cannot carry them: raise baud or lower the rates");
  step("switch baud");
  if (Status s = session.switchBaud(plan.baud); !s) return s;
  step("read identity");
  auto identity = session.readIdentity();
  if (!identity) return identity.status();
  step("turn ASCII async output off");
  if (Exchange e = session.writeRegister(6, {"0"}); !e.ok())
    return Status::Error("writing register 6 (Async Data Output Type) = 0: " + e.message);
  step("write binary outputs");
  if (Status s = session.writeOutputs(plan.outputs); !s) return s;
  step("resume async output");
  if (Status s = session.resumeAsync(); !s) return s;
  return identity;
}

bool isAsyncAsciiHeader(std::string_view header) {
  if (header.size() < 3 || header.substr(0, 2) != "VN") return false;
  for (const auto& spec : protocol::allRegisters())
    if (!spec.async_header.empty() && spec.async_header == header) return true;
  return false;
}

}  // namespace vn::driver
