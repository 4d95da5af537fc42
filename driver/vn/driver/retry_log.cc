#include "vn/driver/retry_log.h"

#include <cstdio>

namespace vn::driver {
namespace {

std::string seconds(RetryLog::Clock::duration d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f s", std::chrono::duration<double>(d).count());
  return buf;
}

std::string attempts(long n) { return std::to_string(n) + (n == 1 ? " attempt" : " attempts"); }

}  // namespace

std::string RetryLog::failed(const std::string& reason, Clock::time_point now) {
  ++failures_;
  ++since_logged_;
  std::string line;
  if (failures_ == 1) {
    first_ = now;
    line = reason + "; retrying with back-off (logged again when the reason changes, or every " + seconds(repeat_) +
           " while it lasts)";
  } else if (reason != reason_) {
    line = reason + " (the failure changed after " + attempts(failures_ - 1) + " over " + seconds(now - first_) +
           "; it was: " + reason_ + ")";
  } else if (now - last_logged_ >= repeat_) {
    line = "still failing after " + attempts(failures_) + " over " + seconds(now - first_) + " (" +
           std::to_string(since_logged_) + " since the last line): " + reason;
  } else {
    reason_ = reason;
    return {};
  }
  reason_ = reason;
  last_logged_ = now;
  since_logged_ = 0;
  return line;
}

std::string RetryLog::succeeded(Clock::time_point now) {
  if (failures_ == 0) return {};
  const std::string line =
      "connected after " + attempts(failures_) + " that failed over " + seconds(now - first_) + " (the last: " + reason_ + ")";
  failures_ = 0;
  since_logged_ = 0;
  reason_.clear();
  return line;
}

}  // namespace vn::driver
