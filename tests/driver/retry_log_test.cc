// RetryLog (retry_log.h): which failed connection attempts reach the log, on
// times given by the test.
#include "vn/driver/retry_log.h"

#include <gtest/gtest.h>

namespace vn::driver {
namespace {

using namespace std::chrono_literals;
using Clock = RetryLog::Clock;

TEST(RetryLog, FirstFailureThenOnlyAChangedReasonOrOnceAnInterval) {
  RetryLog log(60s);
  const Clock::time_point t0{};
  const std::string missing = "cannot open /dev/ttyUSB0: No such file or directory";
  const std::string denied = "cannot open /dev/ttyUSB0: Permission denied";
  EXPECT_EQ(log.succeeded(t0), "") << "nothing failed: nothing to say";

  const std::string first = log.failed(missing, t0);
  EXPECT_EQ(first.rfind(missing + "; retrying with back-off", 0), 0u) << first;
  EXPECT_NE(first.find("every 60 s"), std::string::npos) << "the interval is named: " << first;
  // An unplugged device at the longest back-off (5 s): 11 more tries in the minute, none logged.
  for (int i = 1; i <= 11; ++i) EXPECT_EQ(log.failed(missing, t0 + i * 5s), "") << "try " << i;
  const std::string minute = log.failed(missing, t0 + 60s);
  EXPECT_EQ(minute, "still failing after 13 attempts over 60 s (12 since the last line): " + missing);
  EXPECT_EQ(log.failed(missing, t0 + 65s), "");

  const std::string changed = log.failed(denied, t0 + 70s);
  EXPECT_EQ(changed.rfind(denied + " (the failure changed after 14 attempts over 70 s; it was: " + missing + ")", 0),
            0u)
      << changed;
  EXPECT_EQ(log.failed(denied, t0 + 75s), "") << "the interval counts from the last line";
  EXPECT_EQ(log.failures(), 16);

  EXPECT_EQ(log.succeeded(t0 + 80s), "connected after 16 attempts that failed over 80 s (the last: " + denied + ")");
  EXPECT_EQ(log.succeeded(t0 + 81s), "") << "the recovery is logged once";
  EXPECT_EQ(log.failures(), 0);

  // A new outage starts over: its first failure is logged again at once.
  const std::string again = log.failed(missing, t0 + 90s);
  EXPECT_EQ(again.rfind(missing + "; retrying", 0), 0u) << again;
}

}  // namespace
}  // namespace vn::driver
