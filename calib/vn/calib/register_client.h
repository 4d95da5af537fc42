// A minimal client of vn-driver's register service (VN200_REG_REQ /
// VN200_REG_REPLY, lcmtypes/reg_request_t.lcm): one request at a time,
// waiting for the reply with the same request_id.  Just what vn-calib
// --apply needs (read, write, write settings); vnctl has its own, fuller one.
#pragma once
#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vn/calib/calibration_result.h"
#include "vn/reg_reply_t.hpp"
#include "vn/reg_request_t.hpp"

namespace lcm { class LCM; class Subscription; struct ReceiveBuffer; }

namespace vn::calib {

struct RegisterClientOptions {
  std::string prefix = "VN200";    // channels <prefix>_REG_REQ / <prefix>_REG_REPLY.  Default VN200.
  std::string client = "vn-calib"; // the request's client field
  // Longest wait for one reply.  Default 5 s: the driver retries a silent
  // device (3 x 300 ms) and Write Settings takes ~0.5 s, after any queued requests.
  std::chrono::milliseconds reply_timeout{5000};
};

class RegisterClient {
 public:
  // `lcm` must outlive the client; other subscriptions on it keep being
  // dispatched while the client waits.
  RegisterClient(lcm::LCM& lcm, RegisterClientOptions options = {});
  ~RegisterClient();
  RegisterClient(const RegisterClient&) = delete;
  RegisterClient& operator=(const RegisterClient&) = delete;

  // Sends `request` (request_id, utime and client are filled in) and returns
  // the reply, which may itself report a failure (reply.ok false).  Errors:
  // no reply within reply_timeout (is vn-driver running with this prefix?).
  Result<reg_reply_t> send(reg_request_t request);

  // Read a register's values as text; errors carry the reply's message.
  Result<std::vector<std::string>> read(int register_id);
  // Write every field of a register (needs vn-driver --allow-writes); returns the echoed values.
  Result<std::vector<std::string>> write(int register_id, const std::vector<std::string>& values);
  // $VNWNV: save the registers to non-volatile memory.
  Status writeSettings();

 private:
  void onReply(const lcm::ReceiveBuffer*, const std::string&, const reg_reply_t* reply);

  lcm::LCM& lcm_;
  RegisterClientOptions options_;
  lcm::Subscription* subscription_ = nullptr;
  std::int64_t next_id_ = 0;
  std::int64_t waiting_for_ = -1;
  std::optional<reg_reply_t> reply_;
};

// Register 23/25/84 values: C row-major then B, each the shortest text that
// round-trips the float the device stores.
std::vector<std::string> compensationValues(const Eigen::Matrix3d& C, const Eigen::Vector3d& B);
// The other way; errors name the field that is not a number or the count.
Result<std::pair<Eigen::Matrix3d, Eigen::Vector3d>> parseCompensationValues(const std::vector<std::string>& values);
// Register 26 (Reference Frame Rotation): 9 values, row-major.
Result<Eigen::Matrix3d> parseRotationValues(const std::vector<std::string>& values);

struct ApplyOptions {
  bool save = false;   // also Write Settings (non-volatile).  Default false.
  bool force = false;  // apply a verdict other than accept.  Default false.
  // For a result without recorded_with: compose with the registers the
  // device holds now (the caller knows the recording was made with them).
  // Default false: such a result is refused before anything is sent.
  bool recorded_with_current = false;
};

struct ApplyReport {
  Eigen::Matrix3d C_before, C_written;
  Eigen::Vector3d B_before, B_written;
  std::vector<std::string> values;  // as written
  bool saved = false;
};

// Reads the registers a fit of `kind` is relative to (register_value.h):
// the compensation register and register 26.
Result<RecordingRegisters> readRecordingRegisters(RegisterClient& client, SensorKind kind);

// Writes `fit` to the device: composes the register value with
// fit.recorded_with (or, with options.recorded_with_current, with the
// registers read now) through registerValueFor, writes it, reads it back
// and compares every field as the float the device holds, then Write
// Settings when options.save.  Refuses, before sending anything, a verdict
// other than accept unless options.force, and a result whose recording
// registers are unknown unless options.recorded_with_current.
Result<ApplyReport> applyCompensation(RegisterClient& client, const CompensationResult& fit,
                                      const ApplyOptions& options = {});

}  // namespace vn::calib
