#include "vn/ctl/client.h"

#include <cstdio>

#include "vn/ctl/register_lookup.h"

namespace vn::ctl {

Failure replyFailure(const reg_reply_t& reply, const std::string& what) {
  switch (reply.result) {
    case reg_reply_t::RESULT_DEVICE_ERROR: {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02X", static_cast<unsigned>(reply.error_code));
      return {Exit::kDeviceError, what + ": the device answered error " + code + " " + reply.error_name};
    }
    case reg_reply_t::RESULT_TIMEOUT:
      return {Exit::kNoDevice, what + ": the device did not answer: " + reply.message};
    case reg_reply_t::RESULT_NOT_CONNECTED:
      return {Exit::kNoDevice, what + ": no device link: " + reply.message};
    case reg_reply_t::RESULT_INVALID_REQUEST: {
      std::string hint;
      if (reply.message.find("--allow-writes") != std::string::npos)
        hint = "; restart vn-driver with --allow-writes to change the device";
      return {Exit::kUsage, what + ": refused by the driver, nothing sent: " + reply.message + hint};
    }
    case reg_reply_t::RESULT_BAD_RESPONSE:
    default:
      return {Exit::kDeviceError, what + ": unexpected device response: " + reply.message};
  }
}

Expected<RegisterValue> Client::read(const RegisterSpec& spec) {
  reg_request_t r{};
  r.op = reg_request_t::OP_READ;
  r.register_id = spec.id;
  auto reply = transport_.exchange(r);
  if (!reply) return reply.failure();
  if (!reply->ok) return replyFailure(*reply, "read " + registerTitle(spec));
  return parseReplyValues(spec, reply->values);
}

Expected<RegisterValue> Client::write(const RegisterValue& value) {
  const RegisterSpec& spec = value.spec();
  const std::string what = "write " + registerTitle(spec);
  reg_request_t r{};
  r.op = reg_request_t::OP_WRITE;
  r.register_id = spec.id;
  r.values = fieldTexts(value);
  auto reply = transport_.exchange(r);
  if (!reply) return reply.failure();
  const bool bad_response = !reply->ok && reply->result == reg_reply_t::RESULT_BAD_RESPONSE;
  if (!reply->ok && !bad_response) return replyFailure(*reply, what);
  // Read back in every case the device took the write (a driver-reported
  // mismatch on 75-77 is a bad response): what it holds decides.
  auto back = read(spec);
  if (!back) return bad_response ? replyFailure(*reply, what) : back.failure();
  const std::string want = devicePrint(value), got = devicePrint(*back);
  if (want != got)
    return Failure{Exit::kMismatch, what + ": reads back " + got + " after writing " + want + " (" +
                                        fieldChanges(value, *back) + ")"};
  if (bad_response) return replyFailure(*reply, what);
  return *back;
}

Expected<reg_reply_t> Client::command(std::int8_t op, std::vector<std::string> values) {
  reg_request_t r{};
  r.op = op;
  r.values = std::move(values);
  auto reply = transport_.exchange(r);
  if (!reply) return reply.failure();
  if (!reply->ok) {
    std::string what;
    switch (op) {
      case reg_request_t::OP_WRITE_SETTINGS: what = "save (Write Settings, $VNWNV)"; break;
      case reg_request_t::OP_RESET: what = "reset ($VNRST)"; break;
      case reg_request_t::OP_RESTORE_FACTORY: what = "factory-reset ($VNRFS)"; break;
      case reg_request_t::OP_KNOWN_MAG_DISTURBANCE: what = "kmd ($VNKMD)"; break;
      case reg_request_t::OP_KNOWN_ACCEL_DISTURBANCE: what = "kad ($VNKAD)"; break;
      case reg_request_t::OP_SET_GYRO_BIAS: what = "set-gyro-bias ($VNSGB)"; break;
      case reg_request_t::OP_SET_FILTER_BIAS: what = "set-filter-bias ($VNSFB)"; break;
      default: what = "command " + std::to_string(op); break;
    }
    return replyFailure(*reply, what);
  }
  return *reply;
}

}  // namespace vn::ctl
