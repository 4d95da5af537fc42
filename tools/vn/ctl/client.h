// Register reads, verified writes and commands over a Transport, with every
// reply turned into a value or a Failure carrying vnctl's exit code.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "vn/ctl/outcome.h"
#include "vn/ctl/register_text.h"
#include "vn/ctl/transport.h"

namespace vn::ctl {

// The Failure a reply that is not ok means: device error -> kDeviceError,
// no device link or a device timeout -> kNoDevice, refused by the driver
// (nothing sent) -> kUsage.  `what` names the request ("write 23
// MagnetometerCompensation").
Failure replyFailure(const reg_reply_t& reply, const std::string& what);

class Client {
 public:
  explicit Client(Transport& transport) : transport_(transport) {}

  Expected<RegisterValue> read(const RegisterSpec& spec);
  // Sends the value, then reads the register back: the read-back must print
  // (as the device prints it) the same as what was written, else kMismatch.
  // Returns the read-back.
  Expected<RegisterValue> write(const RegisterValue& value);
  // Any other op (reg_request_t::OP_*), with its parameter values.
  Expected<reg_reply_t> command(std::int8_t op, std::vector<std::string> values = {});

  Transport& transport() { return transport_; }

 private:
  Transport& transport_;
};

}  // namespace vn::ctl
