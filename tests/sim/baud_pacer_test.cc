#include "vn/sim/baud_pacer.h"

#include <gtest/gtest.h>

namespace vn::sim {
namespace {

// A sender with an endless backlog, woken every `dt`, for `seconds`.
double measuredBytesPerSecond(BaudPacer& pacer, double seconds, double dt) {
  std::size_t sent = 0;
  double t = 0;
  for (; t + dt <= seconds; t += dt) {
    std::size_t n = pacer.allowance(t);
    pacer.consume(t, n, /*backlog=*/true);
    sent += n;
  }
  // The last call may hand over bytes up to its lookahead past `t`.
  return static_cast<double>(sent) / (t - dt + 0.002);
}

TEST(BaudPacer, CarriesBaudOverTenBytesPerSecond) {
  for (int baud : {9600, 115200, 921600}) {
    for (double dt : {0.0001, 0.001, 0.0107}) {
      BaudPacer pacer(baud);
      double rate = measuredBytesPerSecond(pacer, 20.0, dt);
      EXPECT_NEAR(rate, baud / 10.0, baud / 10.0 * 0.002) << baud << " baud, step " << dt;
    }
  }
}

TEST(BaudPacer, LateWakeupsDoNotLowerTheRateWhileBytesWait) {
  // Woken every 50 ms with a 2 ms lookahead, a backlogged line still
  // carries its full rate: the queue kept it busy in between.
  BaudPacer pacer(115200, 0.002);
  EXPECT_NEAR(measuredBytesPerSecond(pacer, 20.0, 0.05), 11520.0, 11520.0 * 0.002);
}

TEST(BaudPacer, IdleLineSavesNoCredit) {
  BaudPacer pacer(9600, 0.002);
  pacer.consume(0.0, 10);
  // After 10 s idle, only the lookahead's worth may go at once.
  EXPECT_EQ(pacer.allowance(10.0), 1u);  // 2 ms at 960 B/s = 1.92 bytes
}

TEST(BaudPacer, BusyLineRefusesUntilDrained) {
  BaudPacer pacer(115200, 0.0);
  pacer.consume(0.0, 11520);  // one second of bytes
  EXPECT_EQ(pacer.allowance(0.5), 0u);
  EXPECT_NEAR(pacer.busyUntil(), 1.0, 1e-9);
  EXPECT_EQ(pacer.allowance(1.5), 0u);  // idle from 1.0, but no lookahead
}

TEST(BaudPacer, BaudChangeTakesEffectForLaterBytes) {
  BaudPacer pacer(9600, 0.0);
  pacer.consume(0.0, 96);  // 0.1 s at 9600
  pacer.setBaud(921600);
  pacer.consume(0.1, 9216);  // 0.1 s at 921600
  EXPECT_NEAR(pacer.busyUntil(), 0.2, 1e-9);
}

}  // namespace
}  // namespace vn::sim
