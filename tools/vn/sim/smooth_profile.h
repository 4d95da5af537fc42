// A scalar that holds constant values joined by smooth transitions, with its
// exact rate, second derivative and running integral: the building block of
// the scenarios' speed, turn-rate and attitude commands.
//
// A transition from v0 to v1 over [t0, t0 + T] follows the cycloidal step
// S(u) = u - sin(2 pi u) / (2 pi), u = (t - t0) / T, whose first and second
// derivatives vanish at both ends: the value is C2, so velocities built from
// it have continuous accelerations (and jerk-free joints), as real vehicles do.
// Transitions must not overlap; evaluation is O(log n).
#pragma once

#include <vector>

namespace vn::sim {

class SmoothProfile {
 public:
  explicit SmoothProfile(double initial_value = 0.0) : initial_(initial_value) {}

  // Moves to `value` over [start, start + duration].  start must be at or
  // after the end of the previous transition; duration > 0.  Returns the end
  // time, so calls chain.  (Building, not per sample: may allocate.)
  double moveTo(double start, double duration, double value);

  double value(double t) const;
  double rate(double t) const;
  double acceleration(double t) const;
  // Integral of value from 0 to t (t >= 0).
  double integral(double t) const;

  // The value after the last transition, and when that transition ends.
  double finalValue() const { return segments_.empty() ? initial_ : segments_.back().to; }
  double endTime() const { return segments_.empty() ? 0.0 : segments_.back().start + segments_.back().duration; }

 private:
  struct Segment {
    double start, duration, from, to;
    double integral_at_start;  // of the whole profile from 0 to start
  };
  // The last segment starting at or before t, or nullptr before the first.
  const Segment* find(double t) const;

  double initial_;
  std::vector<Segment> segments_;
};

}  // namespace vn::sim
