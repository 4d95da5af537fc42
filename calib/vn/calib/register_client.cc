#include "vn/calib/register_client.h"

#include "vn/calib/register_value.h"

#include <lcm/lcm-cpp.hpp>
#include <unistd.h>

#include <charconv>
#include <cmath>

#include "vn/calib/mag_calibration.h"

namespace vn::calib {
namespace {

std::int64_t nowMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Result<float> parseFloat(const std::string& text, std::size_t index) {
  float v = 0.0f;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto r = std::from_chars(begin, end, v);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) {
    return Status::Error("field " + std::to_string(index) + " '" + text + "' is not a finite number");
  }
  return v;
}

}  // namespace

RegisterClient::RegisterClient(lcm::LCM& lcm, RegisterClientOptions options)
    : lcm_(lcm), options_(std::move(options)) {
  // Unique across clients: the pid in the high half (reg_request_t.lcm).
  next_id_ = static_cast<std::int64_t>(::getpid()) << 32;
  subscription_ = lcm_.subscribe(options_.prefix + "_REG_REPLY", &RegisterClient::onReply, this);
}

RegisterClient::~RegisterClient() {
  if (subscription_) lcm_.unsubscribe(subscription_);
}

void RegisterClient::onReply(const lcm::ReceiveBuffer*, const std::string&, const reg_reply_t* reply) {
  if (reply->request_id == waiting_for_) reply_ = *reply;
}

Result<reg_reply_t> RegisterClient::send(reg_request_t request) {
  request.request_id = ++next_id_;
  request.utime = nowMicros();
  request.client = options_.client;
  request.n_values = static_cast<std::int16_t>(request.values.size());
  waiting_for_ = request.request_id;
  reply_.reset();
  if (lcm_.publish(options_.prefix + "_REG_REQ", &request) != 0) {
    return Status::Error("cannot publish on " + options_.prefix + "_REG_REQ (LCM not usable)");
  }
  const auto deadline = std::chrono::steady_clock::now() + options_.reply_timeout;
  while (!reply_) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    lcm_.handleTimeout(static_cast<int>(std::min<long long>(left.count(), 100)));
  }
  waiting_for_ = -1;
  if (!reply_) {
    return Status::Error("no reply on " + options_.prefix + "_REG_REPLY within " +
                         std::to_string(options_.reply_timeout.count()) +
                         " ms: is vn-driver running with --prefix " + options_.prefix + " on this LCM URL?");
  }
  return *reply_;
}

Result<std::vector<std::string>> RegisterClient::read(int register_id) {
  reg_request_t r{};
  r.op = reg_request_t::OP_READ;
  r.register_id = register_id;
  auto reply = send(r);
  if (!reply) return reply.status();
  if (!reply->ok) return Status::Error("reading register " + std::to_string(register_id) + ": " + reply->message);
  return reply->values;
}

Result<std::vector<std::string>> RegisterClient::write(int register_id, const std::vector<std::string>& values) {
  reg_request_t r{};
  r.op = reg_request_t::OP_WRITE;
  r.register_id = register_id;
  r.values = values;
  auto reply = send(r);
  if (!reply) return reply.status();
  if (!reply->ok) {
    return Status::Error("writing register " + std::to_string(register_id) + ": " + reply->message +
                         (reply->result == reg_reply_t::RESULT_INVALID_REQUEST ? " (is vn-driver run with --allow-writes?)"
                                                                               : ""));
  }
  return reply->values;
}

Status RegisterClient::writeSettings() {
  reg_request_t r{};
  r.op = reg_request_t::OP_WRITE_SETTINGS;
  auto reply = send(r);
  if (!reply) return reply.status();
  if (!reply->ok) return Status::Error("Write Settings: " + reply->message);
  return Status::Ok();
}

std::vector<std::string> compensationValues(const Eigen::Matrix3d& C, const Eigen::Vector3d& B) {
  std::vector<std::string> out;
  out.reserve(12);
  auto put = [&](double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(v));
    out.emplace_back(buf, r.ptr);
  };
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) put(C(r, c));
  for (int i = 0; i < 3; ++i) put(B(i));
  return out;
}

Result<std::pair<Eigen::Matrix3d, Eigen::Vector3d>> parseCompensationValues(const std::vector<std::string>& values) {
  if (values.size() != 12) {
    return Status::Error("a compensation register has 12 fields (C row-major, then B); got " +
                         std::to_string(values.size()));
  }
  Eigen::Matrix3d C;
  Eigen::Vector3d B;
  for (std::size_t i = 0; i < 12; ++i) {
    auto v = parseFloat(values[i], i);
    if (!v) return v.status();
    if (i < 9) C(static_cast<int>(i / 3), static_cast<int>(i % 3)) = *v;
    else B(static_cast<int>(i - 9)) = *v;
  }
  return std::make_pair(C, B);
}

Result<Eigen::Matrix3d> parseRotationValues(const std::vector<std::string>& values) {
  if (values.size() != 9) {
    return Status::Error("register 26 has 9 fields (a row-major rotation); got " + std::to_string(values.size()));
  }
  Eigen::Matrix3d R;
  for (std::size_t i = 0; i < 9; ++i) {
    auto v = parseFloat(values[i], i);
    if (!v) return v.status();
    R(static_cast<int>(i / 3), static_cast<int>(i % 3)) = *v;
  }
  return R;
}

Result<RecordingRegisters> readRecordingRegisters(RegisterClient& client, SensorKind kind) {
  const int reg = compensationRegister(kind);
  auto current = client.read(reg);
  if (!current) return current.status();
  auto value = parseCompensationValues(*current);
  if (!value) return Status::Error("register " + std::to_string(reg) + " as read: " + value.message());
  auto rotation_text = client.read(26);
  if (!rotation_text) return rotation_text.status();
  auto rotation = parseRotationValues(*rotation_text);
  if (!rotation) return Status::Error("register 26 as read: " + rotation.message());
  RecordingRegisters rec;
  rec.C = value->first;
  rec.B = value->second;
  rec.rotation = *rotation;
  return rec;
}

Result<ApplyReport> applyCompensation(RegisterClient& client, const CompensationResult& fit,
                                      const ApplyOptions& options) {
  const int reg = compensationRegister(fit.kind);
  if (fit.verdict != Verdict::kAccept && !options.force) {
    return Status::Error(std::string("refusing to write register ") + std::to_string(reg) + ": the verdict is " +
                         verdictName(fit.verdict) + " (" + fit.reason + "); record again, or force it");
  }
  if (!fit.C.allFinite() || !fit.B.allFinite()) {
    return Status::Error("refusing to write register " + std::to_string(reg) + ": C or B is not finite");
  }
  if (!fit.recorded_with && !options.recorded_with_current) {
    auto unknown = registerValueFor(fit);  // the error naming what is missing
    return Status::Error("refusing to write register " + std::to_string(reg) + ": " + unknown.message());
  }
  auto now = readRecordingRegisters(client, fit.kind);
  if (!now) return now.status();
  auto composed = registerValueFor(fit, *now);
  if (!composed) return composed.status();

  ApplyReport report;
  report.C_before = now->C;
  report.B_before = now->B;
  report.C_written = composed->C;
  report.B_written = composed->B;
  report.values = compensationValues(report.C_written, report.B_written);
  auto echoed = client.write(reg, report.values);
  if (!echoed) return echoed.status();
  auto read_back = client.read(reg);
  if (!read_back) return read_back.status();
  if (read_back->size() != report.values.size()) {
    return Status::Error("register " + std::to_string(reg) + " read back " + std::to_string(read_back->size()) +
                         " fields, expected 12");
  }
  for (std::size_t i = 0; i < report.values.size(); ++i) {
    auto want = parseFloat(report.values[i], i);
    auto got = parseFloat((*read_back)[i], i);
    if (!got || *got != *want) {
      return Status::Error("register " + std::to_string(reg) + " read back field " + std::to_string(i) + " as '" +
                           (*read_back)[i] + "', written '" + report.values[i] + "': the write did not take");
    }
  }
  if (options.save) {
    if (Status s = client.writeSettings(); !s.ok()) return s;
    report.saved = true;
  }
  return report;
}

}  // namespace vn::calib
