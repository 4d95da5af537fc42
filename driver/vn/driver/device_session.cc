#include "vn/driver/device_session.h"

#include <algorithm>
#include <array>
#include <string_view>

#include "vn/protocol/register_catalogue.h"
#include "vn/protocol/register_value.h"

namespace vn::driver {

namespace ascii = protocol::ascii;
namespace binary = protocol::binary;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

std::int64_t hostMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string_view outcomeName(Exchange::Outcome outcome) {
  switch (outcome) {
    case Exchange::Outcome::kOk: return "ok";
    case Exchange::Outcome::kDeviceError: return "device error";
    case Exchange::Outcome::kTimeout: return "timeout";
    case Exchange::Outcome::kLinkLost: return "link lost";
    case Exchange::Outcome::kBadResponse: return "bad response";
    case Exchange::Outcome::kInvalid: return "invalid command";
  }
  return "?";
}

DeviceSession::DeviceSession(SerialPort port, SessionOptions options)
    : port_(std::move(port)), options_(options) {}

namespace {

std::string_view lineText(const protocol::Message& m) {
  std::string_view text(reinterpret_cast<const char*>(m.bytes.data()), m.bytes.size());
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.remove_suffix(1);
  return text;
}

std::string_view bodyOf(std::string_view line) {  // between '$' and '*'
  if (!line.empty() && line.front() == '$') line.remove_prefix(1);
  if (std::size_t star = line.rfind('*'); star != std::string_view::npos) line = line.substr(0, star);
  return line;
}

bool isRegisterCommand(ascii::CommandId id) {
  return id == ascii::CommandId::kReadRegister || id == ascii::CommandId::kWriteRegister;
}

}  // namespace

bool DeviceSession::takeResponse(const protocol::Message& m, const ascii::Command* expect,
                                 std::string_view expect_header, Exchange& out) {
  if (m.kind != protocol::MessageKind::kAsciiVn) return false;
  std::string_view text = lineText(m);
  std::string_view body = bodyOf(text);
  std::string_view header = body.substr(0, body.find(','));
  if (header != "VNERR" && header != expect_header) return false;
  auto parsed = ascii::parseResponse(text);
  if (parsed && parsed->kind == ascii::Response::Kind::kError) {
    ++device_errors_;
    out.outcome = Exchange::Outcome::kDeviceError;
    out.error_number = parsed->error_number;
    out.response = std::string(body);
    out.message = "device answered $VNERR," + std::to_string(parsed->error_number) + " (" +
                  std::string(protocol::errorName(parsed->error_number)) + ")";
    return true;
  }
  bool matches = parsed && (!expect || parsed->command.id == expect->id) &&
                 (!expect || !isRegisterCommand(expect->id) || parsed->command.register_id == expect->register_id);
  if (matches) {
    out.outcome = Exchange::Outcome::kOk;
    out.response = std::string(body);
    out.values.clear();
    for (std::string_view v : parsed->command.values) out.values.emplace_back(v);
    out.message = "ok";
    return true;
  }
  if (!parsed && header == expect_header) {
    out.outcome = Exchange::Outcome::kBadResponse;
    out.response = std::string(body);
    out.message = "response '" + std::string(body) + "' does not parse: " + parsed.message();
    return true;
  }
  return false;
}

bool DeviceSession::awaitResponse(const ascii::Command* expect, std::string_view expect_header,
                                  Clock::time_point deadline, Exchange& out) {
  if (reader_mode_) {
    // The reader thread parses; exchangeLine registered what to wait for
    // before writing the line.
    std::unique_lock lock(sync_->mutex);
    sync_->answered.wait_until(lock, deadline, [&] { return sync_->awaited->done || sync_->lost; });
    if (sync_->awaited->done) return true;
    if (sync_->lost) {
      out.outcome = Exchange::Outcome::kLinkLost;
      out.message = sync_->lost_message;
      return true;
    }
    return false;
  }
  while (true) {
    auto left = std::chrono::duration_cast<milliseconds>(deadline - Clock::now());
    if (left.count() < 0) return false;
    auto n = port_.read(buffer_, std::max(left, milliseconds(0)));
    if (!n) {
      out.outcome = port_.lost() ? Exchange::Outcome::kLinkLost : Exchange::Outcome::kBadResponse;
      out.message = n.message();
      return true;
    }
    std::span<const std::uint8_t> rest(buffer_.data(), *n);
    if (on_raw_ && *n > 0) on_raw_(rest);
    bool done = false;
    while (auto m = parser_.next(rest)) {
      last_message_utime_ = hostMicros();
      if (!done && takeResponse(*m, expect, expect_header, out)) {
        done = true;
        continue;
      }
      if (on_message_) on_message_(*m);
    }
    if (done) return true;
  }
}

Exchange DeviceSession::exchangeLine(std::string_view line, const ascii::Command* expect, std::string_view body,
                                     milliseconds timeout, int retries) {
  Exchange out;
  if (timeout.count() <= 0) timeout = options_.response_timeout;
  if (retries < 0) retries = options_.retries;
  std::string_view header = body.substr(0, body.find(','));
  for (int attempt = 0; attempt <= retries; ++attempt) {
    out.attempts = attempt + 1;
    out.sent_utime = hostMicros();
    if (reader_mode_) {
      // Registered before the write: the answer may be parsed before write() returns.
      std::lock_guard lock(sync_->mutex);
      sync_->awaited = Awaited{expect, header, &out, false};
    }
    if (Status s = port_.write(line); !s) {
      if (reader_mode_) {
        std::lock_guard lock(sync_->mutex);
        sync_->awaited.reset();
      }
      out.outcome = port_.lost() ? Exchange::Outcome::kLinkLost : Exchange::Outcome::kTimeout;
      out.message = s.message();
      return out;
    }
    const bool answered = awaitResponse(expect, header, Clock::now() + timeout, out);
    if (reader_mode_) {
      std::lock_guard lock(sync_->mutex);
      sync_->awaited.reset();
    }
    if (answered) {
      if (out.outcome == Exchange::Outcome::kOk || out.outcome == Exchange::Outcome::kDeviceError ||
          out.outcome == Exchange::Outcome::kLinkLost)
        return out;
    }
  }
  if (out.outcome != Exchange::Outcome::kBadResponse) {
    out.outcome = Exchange::Outcome::kTimeout;
    out.message = "no response to $" + std::string(body) + " within " + std::to_string(timeout.count()) + " ms (" +
                  std::to_string(out.attempts) + " attempts at " + std::to_string(port_.baud()) + " baud)";
  }
  return out;
}

Exchange DeviceSession::command(const ascii::Command& cmd, milliseconds timeout, int retries) {
  std::array<char, ascii::kMaxLineLength + 8> text{};
  auto line = ascii::formatCommand(cmd, ascii::Checksum::k8Bit, text);
  if (!line) {
    Exchange out;
    out.outcome = Exchange::Outcome::kInvalid;
    out.message = line.message();
    return out;
  }
  return exchangeLine(*line, &cmd, bodyOf(*line), timeout, retries);
}

Exchange DeviceSession::raw(std::string_view body, milliseconds timeout, int retries) {
  std::array<char, ascii::kMaxLineLength + 8> text{};
  auto line = ascii::formatLine(body, ascii::Checksum::k8Bit, text);
  if (!line) {
    Exchange out;
    out.outcome = Exchange::Outcome::kInvalid;
    out.message = "raw command '" + std::string(body) + "': " + line.message();
    return out;
  }
  std::string_view formatted(text.data(), *line);
  // A command the library understands is matched exactly (register id too);
  // anything else by its header.
  auto parsed = ascii::parseCommand(formatted);
  if (parsed) return exchangeLine(formatted, &*parsed, body, timeout, retries);
  return exchangeLine(formatted, nullptr, body, timeout, retries);
}

Exchange DeviceSession::readRegister(std::uint8_t id) { return command(ascii::readRegister(id)); }

Exchange DeviceSession::writeRegister(std::uint8_t id, const std::vector<std::string>& values) {
  ascii::Command cmd;
  cmd.id = ascii::CommandId::kWriteRegister;
  cmd.register_id = id;
  for (const auto& v : values) {
    if (!cmd.values.push_back(v)) {
      Exchange out;
      out.outcome = Exchange::Outcome::kInvalid;
      out.message = "register " + std::to_string(id) + ": more than " + std::to_string(ascii::FieldList::kCapacity) +
                    " values";
      return out;
    }
  }
  return command(cmd);
}

Result<std::uint32_t> DeviceSession::autobaud(std::uint32_t first) {
  std::vector<std::uint32_t> order;
  auto add = [&](std::uint32_t b) {
    if (termiosSupportsBaud(b) && std::find(order.begin(), order.end(), b) == order.end()) order.push_back(b);
  };
  add(port_.baud());
  add(first);
  for (std::uint32_t b : binary::kBaudRates) add(b);
  const ascii::Command probe = ascii::readRegister(1);
  std::string tried;
  for (std::uint32_t baud : order) {
    if (Status s = port_.setBaud(baud); !s) return s;
    port_.discardInput();
    parser_.reset();
    // The probe as the brief and manual 3.8.1 allow: checksum bypassed, so a
    // device whose checksum mode differs still answers.
    Exchange e = exchangeLine("$VNRRG,01*XX\r\n", &probe, "VNRRG,01", options_.autobaud_timeout, 1);
    if (e.outcome == Exchange::Outcome::kLinkLost) return Status::Error(e.message);
    if (e.ok()) return baud;
    tried += (tried.empty() ? "" : ", ") + std::to_string(baud);
  }
  return Status::Error(port_.path() + ": no VN-200 answered $VNRRG,01 at any baud rate (tried " + tried +
                       "); check the cable, the port and that the device is powered");
}

Status DeviceSession::followBaud(std::uint32_t baud) {
  if (Status s = port_.setBaud(baud); !s) return s;
  if (reader_mode_) {
    std::lock_guard lock(sync_->mutex);  // the reader's parser
    parser_.reset();
  } else {
    parser_.reset();
  }
  Exchange check = readRegister(5);
  if (!check.ok()) return Status::Error("after switching to " + std::to_string(baud) + " baud: " + check.message);
  if (check.values.empty() || check.values[0] != std::to_string(baud))
    return Status::Error("register 5 reads '" + check.response + "' after switching, expected " +
                         std::to_string(baud));
  return Status::Ok();
}

Status DeviceSession::switchBaud(std::uint32_t baud) {
  if (port_.baud() == baud) return Status::Ok();
  Exchange w = writeRegister(5, {std::to_string(baud)});
  if (!w.ok()) return Status::Error("writing register 5 = " + std::to_string(baud) + ": " + w.message);
  return followBaud(baud);
}

Result<DeviceIdentity> DeviceSession::readIdentity() {
  DeviceIdentity id;
  for (std::uint8_t reg : {std::uint8_t{1}, std::uint8_t{2}, std::uint8_t{3}, std::uint8_t{4}}) {
    Exchange e = readRegister(reg);
    if (!e.ok() || e.values.empty())
      return Status::Error("reading identity register " + std::to_string(reg) + ": " + e.message);
    switch (reg) {
      case 1: id.model = e.values[0]; break;
      case 2: {
        std::uint64_t v = 0;
        if (ascii::parseUnsigned(e.values[0], 0x7FFFFFFF, v)) id.hardware_revision = static_cast<std::int32_t>(v);
        break;
      }
      case 3: id.serial_number = e.values[0]; break;
      default: {
        id.firmware = e.values[0];
        for (std::size_t i = 1; i < e.values.size(); ++i) id.firmware += "." + e.values[i];
      }
    }
  }
  return id;
}

Status DeviceSession::pauseAsync() {
  Exchange e = command(ascii::simpleCommand(ascii::CommandId::kAsyncPause, 0));
  return e.ok() ? Status::Ok() : Status::Error("$VNASY,0 (pause async output): " + e.message);
}

Status DeviceSession::resumeAsync() {
  Exchange e = command(ascii::simpleCommand(ascii::CommandId::kAsyncPause, 1));
  return e.ok() ? Status::Ok() : Status::Error("$VNASY,1 (resume async output): " + e.message);
}

Status DeviceSession::writeOutputs(std::span<const OutputRequest> outputs) {
  std::vector<binary::BinaryOutputConfig> configs;
  for (const auto& o : outputs) configs.push_back(o.config);
  auto minimum = binary::minimumBaudRate(configs, options_.device_port);
  if (!minimum) return Status::Error("the requested binary outputs: " + minimum.message());
  if (*minimum > port_.baud())
    return Status::Error("the requested binary outputs need at least " + std::to_string(*minimum) +
                         " baud on serial port " + std::to_string(options_.device_port) + "; the link runs at " +
                         std::to_string(port_.baud()) + ": raise baud or lower the rates");
  for (const auto& o : outputs) {
    std::string fields = binary::formatBinaryOutputConfig(o.config);
    Exchange w = raw("VNWRG," + std::to_string(o.register_id) + "," + fields);
    if (!w.ok()) return Status::Error("writing register " + std::to_string(o.register_id) + ": " + w.message);
    Exchange r = readRegister(o.register_id);
    if (!r.ok()) return Status::Error("reading back register " + std::to_string(o.register_id) + ": " + r.message);
    std::string joined;
    for (const auto& v : r.values) joined += (joined.empty() ? "" : ",") + v;
    auto back = binary::parseBinaryOutputConfig(joined);
    if (!back || !(*back == o.config))
      return Status::Error("register " + std::to_string(o.register_id) + " reads back '" + joined +
                           "' after writing '" + fields + "'");
  }
  return Status::Ok();
}

Status DeviceSession::pump(milliseconds timeout) {
  auto n = port_.read(buffer_, timeout);
  if (!n) return n.status();
  deliver(*n);
  return Status::Ok();
}

Status DeviceSession::startReaderMode(milliseconds wake) {
  if (wake.count() <= 0) return Status::Error("reader mode needs a wake-up period above 0 ms");
  if (Status s = port_.setBlockingReads(wake); !s) return s;
  std::lock_guard lock(sync_->mutex);
  sync_->awaited.reset();
  sync_->lost = false;
  sync_->lost_message.clear();
  reader_mode_ = true;
  return Status::Ok();
}

void DeviceSession::stopReaderMode() {
  reader_mode_ = false;
  // Back to poll-and-read; a port already lost keeps its error for the caller.
  if (port_.isOpen() && !port_.lost()) [[maybe_unused]] Status s = port_.setBlockingReads(milliseconds(0));
}

Status DeviceSession::pumpBlocking() {
  auto n = port_.readBlocking(buffer_);
  std::unique_lock lock(sync_->mutex);
  if (!n) {
    sync_->lost = true;
    sync_->lost_message = n.message();
    lock.unlock();
    sync_->answered.notify_all();
    return n.status();
  }
  const bool answered = deliver(*n);
  lock.unlock();
  if (answered) sync_->answered.notify_all();
  return Status::Ok();
}

bool DeviceSession::deliver(std::size_t n) {
  if (n == 0) return false;
  std::span<const std::uint8_t> rest(buffer_.data(), n);
  if (on_raw_) on_raw_(rest);
  // One clock read per chunk: every message in it arrived by this instant.
  const std::int64_t now = hostMicros();
  bool answered = false;
  Awaited* awaited = reader_mode_ && sync_->awaited && !sync_->awaited->done ? &*sync_->awaited : nullptr;
  while (auto m = parser_.next(rest)) {
    last_message_utime_ = now;
    if (m->kind == protocol::MessageKind::kAsciiVn) {
      if (awaited != nullptr && !awaited->done && takeResponse(*m, awaited->expect, awaited->header, *awaited->out)) {
        awaited->done = answered = true;
        continue;
      }
      std::string_view body = bodyOf(lineText(*m));
      if (body.substr(0, 5) == "VNERR") ++device_errors_;
    }
    if (on_message_) on_message_(*m);
  }
  return answered;
}

}  // namespace vn::driver
