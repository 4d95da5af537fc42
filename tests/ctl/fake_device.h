// An in-process stand-in for the device behind a Transport: registers start
// at their factory defaults and are read and written with the device's own
// rules (protocol::parseWrite), so client and command tests need no process.
// Knobs make it misbehave the ways a real link can.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "vn/ctl/transport.h"
#include "vn/protocol/register_value.h"

namespace vn::ctl::testing {

class FakeDevice : public Transport {
 public:
  FakeDevice() {
    for (const auto& spec : protocol::allRegisters()) registers.emplace(spec.id, protocol::factoryDefault(spec));
  }

  // Knobs.
  bool silent = false;           // nothing answers (no driver)
  bool refuse_writes = false;    // the driver runs without --allow-writes
  int corrupt_register = -1;     // a write to it is stored with its first field + 1
  std::uint8_t device_error = 0; // every request answered $VNERR with this code

  // What was asked (answered or not).
  int attempts = 0;
  std::vector<reg_request_t> requests;
  int writes() const {
    int n = 0;
    for (const auto& r : requests) n += r.op == reg_request_t::OP_WRITE;
    return n;
  }

  std::map<int, protocol::RegisterValue> registers;

  void set(int id, std::string_view fields) {
    auto v = protocol::parseAsciiFields(*protocol::findRegister(id), fields);
    registers.insert_or_assign(id, *v);
  }

  Expected<reg_reply_t> exchange(reg_request_t request) override {
    ++attempts;
    if (silent) return Failure{Exit::kNoDevice, "no driver answered (fake)"};
    requests.push_back(request);
    reg_reply_t reply{};
    reply.request_id = request.request_id;
    reply.op = request.op;
    reply.register_id = request.register_id;
    reply.result = reg_reply_t::RESULT_OK;
    if (refuse_writes && request.op != reg_request_t::OP_READ) {
      reply.result = reg_reply_t::RESULT_INVALID_REQUEST;
      reply.message = "write refused: the driver runs without --allow-writes (reads and binary polls only)";
    } else if (device_error != 0) {
      reply.result = reg_reply_t::RESULT_DEVICE_ERROR;
      reply.error_code = device_error;
      reply.error_name = std::string(protocol::errorName(device_error));
    } else if (request.op == reg_request_t::OP_READ || request.op == reg_request_t::OP_WRITE) {
      auto it = registers.find(request.register_id);
      if (it == registers.end()) {
        reply.result = reg_reply_t::RESULT_DEVICE_ERROR;
        reply.error_code = 8;
        reply.error_name = "Invalid Register";
      } else if (request.op == reg_request_t::OP_WRITE) {
        std::vector<std::string_view> views(request.values.begin(), request.values.end());
        auto value = protocol::parseWrite(it->second.spec(), views);
        if (!value) {
          reply.result = reg_reply_t::RESULT_DEVICE_ERROR;
          reply.error_code = static_cast<std::int16_t>(value.code());
        } else {
          if (request.register_id == corrupt_register) value->setInteger(std::size_t{0}, value->integer(std::size_t{0}) + 1),
                                                      value->setReal(std::size_t{0}, value->real(std::size_t{0}) + 1);
          it->second = *value;
        }
      }
      if (reply.result == reg_reply_t::RESULT_OK) reply.values = split(protocol::formatAsciiFields(it->second), it->second);
    }
    reply.ok = reply.result == reg_reply_t::RESULT_OK;
    reply.n_values = static_cast<std::int16_t>(reply.values.size());
    return reply;
  }
  std::string describe() const override { return "fake device"; }

 private:
  // The device's comma-separated print as the reply's values (text registers are one value).
  static std::vector<std::string> split(const std::string& text, const protocol::RegisterValue& v) {
    if (!v.spec().fields.empty() && v.spec().fields[0].type == protocol::FieldType::kChars) return {text};
    std::vector<std::string> out;
    std::size_t start = 0;
    for (;;) {
      std::size_t comma = text.find(',', start);
      out.push_back(text.substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    return out;
  }
};

}  // namespace vn::ctl::testing
