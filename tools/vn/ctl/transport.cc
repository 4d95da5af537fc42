#include "vn/ctl/transport.h"

#include <unistd.h>

#include <lcm/lcm-cpp.hpp>

#include "vn/driver/device_session.h"
#include "vn/protocol/cli_checks.h"
#include "vn/driver/register_service.h"

namespace vn::ctl {

namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

// Unique across clients sharing the channels (reg_request_t): pid in the high bits.
std::int64_t requestId(std::int64_t counter) {
  return (static_cast<std::int64_t>(::getpid()) << 32) | (counter & 0xFFFFFFFF);
}

// How long the device side of a request can take: the driver's attempts
// (3, its default) at its per-attempt wait.
milliseconds deviceTime(const reg_request_t& r) {
  const bool slow = r.op == reg_request_t::OP_WRITE_SETTINGS || r.op == reg_request_t::OP_RESET ||
                    r.op == reg_request_t::OP_RESTORE_FACTORY;
  milliseconds attempt = r.timeout_ms > 0 ? milliseconds(r.timeout_ms) : milliseconds(300);
  if (slow) attempt = std::max(attempt, milliseconds(1500));
  // Registers 5 and 75-77 are followed by a read-back in the driver.
  return 3 * attempt * ((r.op == reg_request_t::OP_WRITE) ? 2 : 1);
}

}  // namespace

// ---- LCM ----------------------------------------------------------------------

LcmTransport::LcmTransport(const LcmOptions& options, std::unique_ptr<lcm::LCM> lcm)
    : options_(options), lcm_(std::move(lcm)) {
  const std::string p = options_.prefix.empty() ? "" : options_.prefix + "_";
  request_channel_ = p + "REG_REQ";
  reply_channel_ = p + "REG_REPLY";
  lcm_->subscribeFunction(
      reply_channel_,
      +[](const lcm::ReceiveBuffer*, const std::string&, const reg_reply_t* reply, LcmTransport* self) {
        if (reply->request_id == self->awaited_id_) self->reply_ = *reply;
      },
      this);
}

LcmTransport::~LcmTransport() = default;

Expected<std::unique_ptr<LcmTransport>> LcmTransport::open(const LcmOptions& options) {
  auto lcm = std::make_unique<lcm::LCM>(options.url);
  if (!lcm->good())
    return Failure{Exit::kNoDevice, "cannot reach LCM at '" + (options.url.empty() ? std::string("the default URL") : options.url) +
                                        "': check --lcm-url / LCM_DEFAULT_URL and the multicast route"};
  return std::unique_ptr<LcmTransport>(new LcmTransport(options, std::move(lcm)));
}

std::string LcmTransport::describe() const { return "vn-driver on " + request_channel_; }

Expected<reg_reply_t> LcmTransport::exchange(reg_request_t request) {
  request.request_id = requestId(++next_id_);
  request.client = options_.client;
  request.utime = driver::hostMicros();
  request.n_values = static_cast<std::int16_t>(request.values.size());
  awaited_id_ = request.request_id;
  reply_.reset();
  if (lcm_->publish(request_channel_, &request) != 0)
    return Failure{Exit::kNoDevice, "cannot publish on " + request_channel_ + ": check --lcm-url and the network"};
  const milliseconds wait = std::max(options_.timeout, deviceTime(request) + milliseconds(1000));
  const auto deadline = Clock::now() + wait;
  while (!reply_) {
    auto left = std::chrono::ceil<milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) break;
    lcm_->handleTimeout(static_cast<int>(std::min<long long>(left, 100)));
  }
  awaited_id_ = -1;
  if (!reply_) {
    char seconds[16];
    std::snprintf(seconds, sizeof seconds, "%g", static_cast<double>(wait.count()) / 1000.0);
    return Failure{Exit::kNoDevice, "no driver answered on " + request_channel_ + " within " + seconds +
                                        " s: is vn-driver running with this --prefix/--lcm-url?"};
  }
  return *reply_;
}

// ---- Direct port -----------------------------------------------------------------

PortTransport::PortTransport(std::unique_ptr<driver::DeviceSession> session,
                             std::unique_ptr<driver::RegisterService> service)
    : session_(std::move(session)), service_(std::move(service)) {}

PortTransport::~PortTransport() = default;

Expected<std::unique_ptr<PortTransport>> PortTransport::open(const PortOptions& options) {
  const std::uint32_t first = options.baud != 0 ? options.baud : 115200;
  if (auto bad = cli::notASerialPort(options.port); !bad.empty()) return Failure{Exit::kUsage, "--port " + bad};
  auto port = driver::SerialPort::open(options.port, first);
  if (!port)
    return Failure{Exit::kNoDevice, port.message() + " (if vn-driver runs on this port, drop --port to go through it)"};
  driver::SessionOptions session_options;
  session_options.response_timeout = options.response_timeout;
  auto session = std::make_unique<driver::DeviceSession>(std::move(*port), session_options);
  driver::RegisterServiceOptions service_options;
  service_options.allow_writes = true;
  service_options.default_timeout = options.response_timeout;
  auto transport = std::unique_ptr<PortTransport>(
      new PortTransport(std::move(session), std::make_unique<driver::RegisterService>(service_options)));
  transport->first_baud_ = first;
  return transport;
}

std::string PortTransport::describe() const {
  return session_->port().path() + " at " + std::to_string(session_->port().baud()) + " baud";
}

Expected<reg_reply_t> PortTransport::exchange(reg_request_t request) {
  request.request_id = requestId(++next_id_);
  request.client = "vnctl";
  request.utime = driver::hostMicros();
  request.n_values = static_cast<std::int16_t>(request.values.size());
  if (!found_) {
    // Found at the first request, so a command refused before sending sends nothing at all.
    auto baud = session_->autobaud(first_baud_);
    if (!baud)
      return Failure{Exit::kNoDevice, "no VN-200 answered on " + session_->port().path() + ": " + baud.message()};
    found_ = true;
  }
  return service_->serve(request, session_.get());
}

}  // namespace vn::ctl
