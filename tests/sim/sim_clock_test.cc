#include "vn/sim/sim_clock.h"

#include <gtest/gtest.h>

#include <chrono>

namespace vn::sim {
namespace {

using namespace std::chrono_literals;

TEST(SimClock, TickTimesComeFromTheStartNotFromWakeUps) {
  SimClock clock(800.0, 10.0);
  auto t0 = clock.dueTime(0);
  // 8 000 000 ticks = 10 000 simulated s = 1 000 wall s at 10x, exactly.
  EXPECT_EQ(clock.dueTime(8'000'000) - t0, std::chrono::duration_cast<SimClock::Clock::duration>(1000s));
  for (int i = 0; i < 800; ++i) clock.advance();
  EXPECT_DOUBLE_EQ(clock.simTime(), 1.0);
  EXPECT_EQ(clock.tick(), 800);
}

TEST(SimClock, SimTimeAtScalesWallTimeBySpeed) {
  SimClock clock(800.0, 4.0);
  auto t = clock.dueTime(0) + 250ms;
  EXPECT_NEAR(clock.simTimeAt(t), 1.0, 1e-9);
}

TEST(SimClock, SpeedZeroNeverWaits) {
  SimClock clock(800.0, 0.0);
  EXPECT_EQ(clock.advance(), clock.dueTime(0));
  EXPECT_DOUBLE_EQ(clock.simTime(), 1.0 / 800.0);
}

}  // namespace
}  // namespace vn::sim
