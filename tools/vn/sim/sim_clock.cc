#include "vn/sim/sim_clock.h"

namespace vn::sim {

SimClock::SimClock(double tick_rate_hz, double speed)
    : period_s_(1.0 / tick_rate_hz), speed_(speed < 0 ? 0 : speed), start_(Clock::now()) {}

SimClock::Clock::time_point SimClock::dueTime(std::int64_t k) const {
  if (speed_ == 0) return start_;
  double wall_s = static_cast<double>(k) * period_s_ / speed_;
  return start_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wall_s));
}

SimClock::Clock::time_point SimClock::advance() { return dueTime(++tick_); }

double SimClock::simTimeAt(Clock::time_point t) const {
  if (speed_ == 0) return simTime();
  return std::chrono::duration<double>(t - start_).count() * speed_;
}

}  // namespace vn::sim
