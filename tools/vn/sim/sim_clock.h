// Simulated time, tied to the monotonic clock at a fixed speed-up factor.
// Tick k always falls at start + k * period / speed, computed from the
// start and never from the previous wake-up, so hours of running add no
// drift however late individual wake-ups are.
#pragma once

#include <chrono>
#include <cstdint>

namespace vn::sim {

class SimClock {
 public:
  using Clock = std::chrono::steady_clock;

  // `speed` 1 = real time, 10 = ten times faster; 0 = as fast as possible
  // (no sleeping: for tests and offline generation).
  explicit SimClock(double tick_rate_hz, double speed = 1.0);

  double speed() const { return speed_; }
  double tickPeriod() const { return period_s_; }
  std::int64_t tick() const { return tick_; }
  double simTime() const { return static_cast<double>(tick_) * period_s_; }

  // Wall-clock instant at which tick `k` is due.
  Clock::time_point dueTime(std::int64_t k) const;
  // Advances to the next tick and returns when it is due (the caller sleeps
  // or polls until then).
  Clock::time_point advance();
  // Simulated seconds that correspond to a wall-clock instant (may be ahead
  // of simTime() while waiting for the next tick).
  double simTimeAt(Clock::time_point t) const;

 private:
  double period_s_;
  double speed_;
  Clock::time_point start_;
  std::int64_t tick_ = 0;
};

}  // namespace vn::sim
