// Which of a run of failed connection attempts reach the log.  A vehicle
// whose VN-200 is unplugged retries the port for hours, every back-off (up to
// max_backoff_ms, 5 s): one line per attempt ("cannot open /dev/ttyUSB0: No
// such file or directory", 720 an hour) buried everything else.  Now:
//
// - the first failure is logged with its reason;
// - then one only when the reason changes (the adapter is back but the
//   device does not answer, or the port turns unreadable), or once every
//   `repeat` while the same failure lasts, with the attempts since;
// - the first success after logged failures is logged once, with how long
//   it took.
//
// DriverRuntime logs the first three at warning level, the recovery at info.
// Plain logic on times it is given, so it is tested without waiting.
#pragma once
#include <chrono>
#include <string>

namespace vn::driver {

class RetryLog {
 public:
  using Clock = std::chrono::steady_clock;
  explicit RetryLog(Clock::duration repeat) : repeat_(repeat) {}

  // A failed attempt for `reason` at `now`: the line to log, or empty when
  // it would only repeat the last one.
  std::string failed(const std::string& reason, Clock::time_point now);
  // A successful attempt: after failures, the line that says the link is back
  // (once); empty when nothing had failed.
  std::string succeeded(Clock::time_point now);

  // Failed attempts since the last success.
  long failures() const { return failures_; }

 private:
  Clock::duration repeat_;
  std::string reason_;  // of the last failure; empty: none since the last success
  Clock::time_point first_{}, last_logged_{};
  long failures_ = 0, since_logged_ = 0;
};

}  // namespace vn::driver
