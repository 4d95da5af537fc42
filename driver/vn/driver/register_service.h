// Serves register requests (VN200_REG_REQ) one at a time: each is checked,
// sent to the device with its timeout and retries, and answered exactly once
// with a reg_reply_t (VN200_REG_REPLY).  The LCM types are plain structs, so
// the service is driven and tested without LCM: submit() requests, serveOne()
// returns replies.
//
// Writes (and every command that changes the device's state) are refused
// unless allow_writes.  A write's values are validated against the register
// catalogue (parseWrite) before anything is sent.  A write the streaming
// depends on is followed through: register 5 moves the local baud with the
// device and checks it, registers 75-77 are read back and must equal what
// was written; the on_written hook then lets the driver adopt the change so
// a later reconfiguration re-applies it.
#pragma once
#include <chrono>
#include <cstddef>
#include <deque>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "vn/driver/device_session.h"
#include "vn/reg_reply_t.hpp"
#include "vn/reg_request_t.hpp"

namespace vn::driver {

struct RegisterServiceOptions {
  // Accept OP_WRITE and the state-changing commands.  Default false.
  bool allow_writes = false;
  // Wait per attempt when the request's timeout_ms is 0.  Default 300 ms;
  // Write Settings and the resets wait at least 1500 ms (manual 5.1.3: ~500 ms).
  std::chrono::milliseconds default_timeout{300};
  // Attempts after a timeout.  Default 2.
  int retries = 2;
  // Requests waiting beyond this are answered at once as refused.  Default 64.
  std::size_t max_queue = 64;
};

class RegisterService {
 public:
  // Called after the device accepted (and, for 5 and 75-77, the service
  // verified) a write: register id and the values written.
  using WrittenHook = std::function<void(int register_id, const std::vector<std::string>& values)>;

  explicit RegisterService(RegisterServiceOptions options = {});

  void setWrittenHook(WrittenHook hook) { on_written_ = std::move(hook); }
  // The outputs streaming needs, to refuse a baud write that could not carry them.
  void setOutputs(std::vector<OutputRequest> outputs) { outputs_ = std::move(outputs); }

  // Queues a request.  Returns a reply at once when the queue is full.
  std::optional<reg_reply_t> submit(const reg_request_t& request);
  bool pending() const { return !queue_.empty(); }
  std::size_t queued() const { return queue_.size(); }

  // Serves the oldest queued request; `session` null means no device link.
  std::optional<reg_reply_t> serveOne(DeviceSession* session);
  // Serves one request now (no queue).
  reg_reply_t serve(const reg_request_t& request, DeviceSession* session);

  std::uint64_t handled() const { return handled_; }
  std::uint64_t failed() const { return failed_; }
  // The Binary Output Register (1-3) of the last $VNBOM written since the
  // previous call, 0 if none: its answer arrives as a binary packet.
  int takeSentBinaryPoll() { return std::exchange(sent_binary_poll_, 0); }

 private:
  reg_reply_t finish(reg_reply_t reply);

  RegisterServiceOptions options_;
  std::deque<reg_request_t> queue_;
  std::vector<OutputRequest> outputs_;
  WrittenHook on_written_;
  std::uint64_t handled_ = 0;
  std::uint64_t failed_ = 0;
  int sent_binary_poll_ = 0;
};

}  // namespace vn::driver
