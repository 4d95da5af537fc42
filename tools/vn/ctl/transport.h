// How vnctl reaches the device: through a running vn-driver over LCM
// (<prefix>_REG_REQ -> <prefix>_REG_REPLY), or straight to the serial port
// when no driver runs.  Both answer a reg_request_t with a reg_reply_t, so
// every command works the same over either.
#pragma once
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "vn/ctl/outcome.h"
#include "vn/reg_reply_t.hpp"
#include "vn/reg_request_t.hpp"

namespace lcm {
class LCM;
}

namespace vn::driver {
class DeviceSession;
class RegisterService;
}  // namespace vn::driver

namespace vn::ctl {

class Transport {
 public:
  virtual ~Transport() = default;
  // The reply to `request` (request_id, client and utime are filled in
  // here).  A Failure (kNoDevice) only when nothing answered at all; the
  // device's or the driver's refusals come back as replies.
  virtual Expected<reg_reply_t> exchange(reg_request_t request) = 0;
  // "vn-driver on VN200_REG_REQ" or "/dev/ttyUSB0 at 115200 baud", for messages.
  virtual std::string describe() const = 0;
};

struct LcmOptions {
  // Channel prefix the driver runs with: requests go to <prefix>_REG_REQ.  Default "VN200".
  std::string prefix = "VN200";
  // LCM URL; "" uses $LCM_DEFAULT_URL or LCM's default.
  std::string url;
  // How long to wait for the driver's reply before deciding no driver runs.
  // Commands the device takes longer over (Write Settings, resets) get their
  // device time on top.  Default 2 s.
  std::chrono::milliseconds timeout{2000};
  // reg_request_t::client, for the driver's log.  Default "vnctl".
  std::string client = "vnctl";
};

class LcmTransport : public Transport {
 public:
  // Failure (kNoDevice) when LCM cannot be reached at the URL.
  static Expected<std::unique_ptr<LcmTransport>> open(const LcmOptions& options);
  ~LcmTransport() override;
  Expected<reg_reply_t> exchange(reg_request_t request) override;
  std::string describe() const override;

 private:
  LcmTransport(const LcmOptions& options, std::unique_ptr<lcm::LCM> lcm);
  LcmOptions options_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::string request_channel_, reply_channel_;
  std::int64_t next_id_ = 0;
  std::int64_t awaited_id_ = -1;
  std::optional<reg_reply_t> reply_;
};

struct PortOptions {
  std::string port;  // e.g. /dev/ttyUSB0
  // The rate to try first; the device's rate is then found by autobaud.  0 = 115200 (factory default).
  std::uint32_t baud = 0;
  // Per-attempt response wait (writes to flash and resets wait at least 1.5 s).  Default 300 ms.
  std::chrono::milliseconds response_timeout{300};
};

// Direct to the device.  Writes are allowed (whoever runs vnctl on the port
// owns it); validation, refusals and replies are the driver's register
// service's, so the answers are those a driver would give.
class PortTransport : public Transport {
 public:
  // Failure (kNoDevice) when the port cannot be opened (missing, or held by a
  // running vn-driver) or no device answers at any accepted baud.
  static Expected<std::unique_ptr<PortTransport>> open(const PortOptions& options);
  ~PortTransport() override;
  Expected<reg_reply_t> exchange(reg_request_t request) override;
  std::string describe() const override;

 private:
  PortTransport(std::unique_ptr<driver::DeviceSession> session, std::unique_ptr<driver::RegisterService> service);
  std::unique_ptr<driver::DeviceSession> session_;
  std::unique_ptr<driver::RegisterService> service_;
  std::int64_t next_id_ = 0;
  std::uint32_t first_baud_ = 115200;
  bool found_ = false;
};

}  // namespace vn::ctl
