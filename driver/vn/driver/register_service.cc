#include "vn/driver/register_service.h"

#include <algorithm>

#include "vn/protocol/register_catalogue.h"
#include "vn/protocol/register_value.h"

namespace vn::driver {

namespace ascii = protocol::ascii;
namespace binary = protocol::binary;
using std::chrono::milliseconds;

namespace {

reg_reply_t replyFor(const reg_request_t& request) {
  reg_reply_t r{};
  r.request_id = request.request_id;
  r.op = request.op;
  r.register_id = request.register_id;
  r.ok = false;
  r.result = reg_reply_t::RESULT_INVALID_REQUEST;
  r.error_code = 0;
  r.n_values = 0;
  return r;
}

reg_reply_t refuse(reg_reply_t r, std::string message) {
  r.ok = false;
  r.result = reg_reply_t::RESULT_INVALID_REQUEST;
  r.message = std::move(message);
  return r;
}

bool changesDevice(std::int8_t op) {
  switch (op) {
    case reg_request_t::OP_READ:
    case reg_request_t::OP_BINARY_POLL: return false;
    default: return true;
  }
}

std::string_view opName(std::int8_t op) {
  switch (op) {
    case reg_request_t::OP_READ: return "read";
    case reg_request_t::OP_WRITE: return "write";
    case reg_request_t::OP_WRITE_SETTINGS: return "write settings";
    case reg_request_t::OP_RESET: return "reset";
    case reg_request_t::OP_RESTORE_FACTORY: return "restore factory settings";
    case reg_request_t::OP_KNOWN_MAG_DISTURBANCE: return "known magnetic disturbance";
    case reg_request_t::OP_KNOWN_ACCEL_DISTURBANCE: return "known acceleration disturbance";
    case reg_request_t::OP_SET_GYRO_BIAS: return "set gyro bias";
    case reg_request_t::OP_SET_FILTER_BIAS: return "set filter bias";
    case reg_request_t::OP_ASYNC_PAUSE: return "async pause";
    case reg_request_t::OP_BINARY_POLL: return "binary output poll";
    case reg_request_t::OP_RAW: return "raw command";
    default: return "unknown";
  }
}

// The field names a reply carries, from the catalogue.
std::string fieldName(const protocol::RegisterSpec* spec, std::size_t i) {
  if (!spec || spec->fields.empty()) return "";
  if (i >= spec->fields.size()) return spec->repeats_last ? std::string(spec->fields.back().name) : "";
  return std::string(spec->fields[i].name);
}

}  // namespace

RegisterService::RegisterService(RegisterServiceOptions options) : options_(options) {}

std::optional<reg_reply_t> RegisterService::submit(const reg_request_t& request) {
  if (queue_.size() >= options_.max_queue)
    return finish(refuse(replyFor(request), "request queue full (" + std::to_string(options_.max_queue) +
                                                " waiting); retry after the replies to earlier requests"));
  queue_.push_back(request);
  return std::nullopt;
}

std::optional<reg_reply_t> RegisterService::serveOne(DeviceSession* session) {
  if (queue_.empty()) return std::nullopt;
  reg_request_t request = std::move(queue_.front());
  queue_.pop_front();
  return serve(request, session);
}

reg_reply_t RegisterService::finish(reg_reply_t reply) {
  reply.utime = hostMicros();
  reply.n_values = static_cast<std::int16_t>(reply.values.size());
  reply.field_names.resize(reply.values.size());
  ++handled_;
  if (!reply.ok) ++failed_;
  return reply;
}

reg_reply_t RegisterService::serve(const reg_request_t& request, DeviceSession* session) {
  reg_reply_t reply = replyFor(request);
  const auto op = request.op;
  if (op < reg_request_t::OP_READ || op > reg_request_t::OP_RAW)
    return finish(refuse(reply, "unknown op " + std::to_string(op) + "; ops are 0 (read) to 11 (raw)"));
  if (static_cast<std::size_t>(std::max<std::int16_t>(request.n_values, 0)) != request.values.size())
    return finish(refuse(reply, "n_values " + std::to_string(request.n_values) + " but " +
                                    std::to_string(request.values.size()) + " values"));

  // Raw reads are harmless; everything else raw is treated as a write.
  bool raw_read = false;
  if (op == reg_request_t::OP_RAW) {
    auto header = std::string_view(request.raw_command).substr(0, request.raw_command.find(','));
    raw_read = header == "VNRRG";
  }
  if (changesDevice(op) && !raw_read && !options_.allow_writes)
    return finish(refuse(reply, std::string(opName(op)) +
                                    " refused: the driver runs without --allow-writes (reads and binary polls only)"));

  const protocol::RegisterSpec* spec = nullptr;
  ascii::Command command;
  if (op == reg_request_t::OP_READ || op == reg_request_t::OP_WRITE) {
    if (request.register_id < 0 || request.register_id > 255)
      return finish(refuse(reply, "register_id " + std::to_string(request.register_id) + " must be 0-255"));
    spec = protocol::findRegister(request.register_id);
    command.register_id = static_cast<std::uint8_t>(request.register_id);
  }
  std::vector<std::string_view> views(request.values.begin(), request.values.end());
  switch (op) {
    case reg_request_t::OP_READ: command.id = ascii::CommandId::kReadRegister; break;
    case reg_request_t::OP_WRITE: {
      auto lookup = protocol::lookupRegister(request.register_id);
      if (!lookup) return finish(refuse(reply, lookup.message()));
      auto value = protocol::parseWrite(**lookup, views);
      if (!value)
        return finish(refuse(reply, "register " + std::to_string(request.register_id) + " (" +
                                        std::string(spec->name) + "): " + value.message()));
      if (request.register_id == 5) {
        auto baud = static_cast<std::uint32_t>(value->integer(std::size_t{0}));
        if (!termiosSupportsBaud(baud))
          return finish(refuse(reply, "baud " + std::to_string(baud) +
                                          " cannot be set on this host's termios; choose another accepted rate"));
        std::vector<binary::BinaryOutputConfig> configs;
        for (const auto& o : outputs_) configs.push_back(o.config);
        auto minimum = binary::minimumBaudRate(configs, session ? session->options().device_port : 1);
        if (minimum && *minimum > baud)
          return finish(refuse(reply, "baud " + std::to_string(baud) + " cannot carry the configured outputs; they need " +
                                          std::to_string(*minimum) + " or more"));
      }
      command.id = ascii::CommandId::kWriteRegister;
      for (auto v : views) (void)command.values.push_back(v);
      break;
    }
    case reg_request_t::OP_WRITE_SETTINGS: command = ascii::simpleCommand(ascii::CommandId::kWriteSettings); break;
    case reg_request_t::OP_RESET: command = ascii::simpleCommand(ascii::CommandId::kReset); break;
    case reg_request_t::OP_RESTORE_FACTORY: command = ascii::simpleCommand(ascii::CommandId::kRestoreFactorySettings); break;
    case reg_request_t::OP_SET_GYRO_BIAS: command = ascii::simpleCommand(ascii::CommandId::kSetGyroBias); break;
    case reg_request_t::OP_SET_FILTER_BIAS: command = ascii::simpleCommand(ascii::CommandId::kSetFilterBias); break;
    case reg_request_t::OP_KNOWN_MAG_DISTURBANCE:
    case reg_request_t::OP_KNOWN_ACCEL_DISTURBANCE:
    case reg_request_t::OP_ASYNC_PAUSE:
    case reg_request_t::OP_BINARY_POLL: {
      ascii::CommandId id = op == reg_request_t::OP_KNOWN_MAG_DISTURBANCE     ? ascii::CommandId::kKnownMagneticDisturbance
                            : op == reg_request_t::OP_KNOWN_ACCEL_DISTURBANCE ? ascii::CommandId::kKnownAccelerationDisturbance
                            : op == reg_request_t::OP_ASYNC_PAUSE            ? ascii::CommandId::kAsyncPause
                                                                              : ascii::CommandId::kBinaryOutputPoll;
      auto range = ascii::argumentRange(id);
      std::uint64_t argument = 0;
      if (views.size() != 1 || !ascii::parseUnsigned(views[0], range.max, argument) || argument < range.min)
        return finish(refuse(reply, std::string(opName(op)) + " takes one value, " + std::to_string(range.min) + "-" +
                                        std::to_string(range.max)));
      command = ascii::simpleCommand(id, static_cast<std::uint8_t>(argument));
      break;
    }
    default: break;  // OP_RAW
  }

  if (!session || !session->port().isOpen()) {
    reply.result = reg_reply_t::RESULT_NOT_CONNECTED;
    reply.message = "no device link (port closed or the device not found yet); retry later";
    return finish(std::move(reply));
  }

  milliseconds timeout = request.timeout_ms > 0 ? milliseconds(request.timeout_ms) : options_.default_timeout;
  if (op == reg_request_t::OP_WRITE_SETTINGS || op == reg_request_t::OP_RESET ||
      op == reg_request_t::OP_RESTORE_FACTORY)
    timeout = std::max(timeout, milliseconds(1500));

  Exchange e;
  if (op == reg_request_t::OP_BINARY_POLL) {
    // The answer is a binary packet on the data channels, not an ASCII line.
    std::array<char, ascii::kMaxLineLength> text{};
    auto line = ascii::formatCommand(command, ascii::Checksum::k8Bit, text);
    reply.sent_utime = hostMicros();
    Status s = line ? session->port().write(*line) : line.status();
    reply.ok = s.ok();
    reply.result = s.ok() ? reg_reply_t::RESULT_OK : reg_reply_t::RESULT_NOT_CONNECTED;
    reply.message = s.ok() ? "polled; the packet arrives on the data channels" : s.message();
    if (s.ok()) sent_binary_poll_ = command.argument;
    return finish(std::move(reply));
  }
  if (op == reg_request_t::OP_RAW)
    e = session->raw(request.raw_command, timeout, options_.retries);
  else
    e = session->command(command, timeout, options_.retries);

  reply.sent_utime = e.sent_utime;
  reply.response = e.response;
  reply.message = e.message;
  switch (e.outcome) {
    case Exchange::Outcome::kOk: reply.result = reg_reply_t::RESULT_OK; break;
    case Exchange::Outcome::kDeviceError:
      reply.result = reg_reply_t::RESULT_DEVICE_ERROR;
      reply.error_code = e.error_number;
      reply.error_name = std::string(protocol::errorName(e.error_number));
      break;
    case Exchange::Outcome::kTimeout: reply.result = reg_reply_t::RESULT_TIMEOUT; break;
    case Exchange::Outcome::kLinkLost: reply.result = reg_reply_t::RESULT_NOT_CONNECTED; break;
    case Exchange::Outcome::kBadResponse: reply.result = reg_reply_t::RESULT_BAD_RESPONSE; break;
    case Exchange::Outcome::kInvalid: reply.result = reg_reply_t::RESULT_INVALID_REQUEST; break;
  }
  reply.values = e.values;
  for (std::size_t i = 0; i < reply.values.size(); ++i) reply.field_names.push_back(fieldName(spec, i));
  reply.ok = reply.result == reg_reply_t::RESULT_OK;

  if (reply.ok && op == reg_request_t::OP_WRITE) {
    // Keep the stream alive: follow a baud change, verify an output change.
    if (request.register_id == 5) {
      if (Status s = session->followBaud(static_cast<std::uint32_t>(std::stoul(request.values.at(0)))); !s) {
        reply.ok = false;
        reply.result = reg_reply_t::RESULT_BAD_RESPONSE;
        reply.message = "the device accepted the baud, but: " + s.message();
        return finish(std::move(reply));
      }
    } else if (request.register_id >= 75 && request.register_id <= 77) {
      Exchange back = session->readRegister(static_cast<std::uint8_t>(request.register_id));
      std::string want, got;
      for (const auto& v : request.values) want += (want.empty() ? "" : ",") + v;
      for (const auto& v : back.values) got += (got.empty() ? "" : ",") + v;
      auto a = binary::parseBinaryOutputConfig(want);
      auto b = binary::parseBinaryOutputConfig(got);
      if (!back.ok() || !a || !b || !(*a == *b)) {
        reply.ok = false;
        reply.result = reg_reply_t::RESULT_BAD_RESPONSE;
        reply.message = "register " + std::to_string(request.register_id) + " reads back '" + got + "' after writing '" +
                        want + "'" + (back.ok() ? "" : ": " + back.message);
        return finish(std::move(reply));
      }
    }
    if (on_written_) on_written_(request.register_id, request.values);
  }
  return finish(std::move(reply));
}

}  // namespace vn::driver
