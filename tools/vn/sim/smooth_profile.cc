#include "vn/sim/smooth_profile.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace vn::sim {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double step(double u) { return u - std::sin(kTwoPi * u) / kTwoPi; }
double stepRate(double u) { return 1.0 - std::cos(kTwoPi * u); }   // dS/du
double stepAccel(double u) { return kTwoPi * std::sin(kTwoPi * u); }  // d2S/du2
// Integral of S from 0 to u.
double stepIntegral(double u) {
  return 0.5 * u * u + (std::cos(kTwoPi * u) - 1.0) / (kTwoPi * kTwoPi);
}

}  // namespace

double SmoothProfile::moveTo(double start, double duration, double target) {
  assert(duration > 0.0);
  assert(start >= endTime());
  start = std::max(start, endTime());
  const double from = finalValue();
  const double integral_at_start =
      segments_.empty() ? from * start
                        : segments_.back().integral_at_start +
                              segments_.back().duration *
                                  (segments_.back().from +
                                   (segments_.back().to - segments_.back().from) * stepIntegral(1.0)) +
                              from * (start - endTime());
  segments_.push_back({start, duration, from, target, integral_at_start});
  return start + duration;
}

const SmoothProfile::Segment* SmoothProfile::find(double t) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double x, const Segment& s) { return x < s.start; });
  return it == segments_.begin() ? nullptr : &*(it - 1);
}

double SmoothProfile::value(double t) const {
  const Segment* s = find(t);
  if (!s) return initial_;
  const double u = (t - s->start) / s->duration;
  if (u >= 1.0) return s->to;
  return s->from + (s->to - s->from) * step(u);
}

double SmoothProfile::rate(double t) const {
  const Segment* s = find(t);
  if (!s) return 0.0;
  const double u = (t - s->start) / s->duration;
  if (u >= 1.0) return 0.0;
  return (s->to - s->from) * stepRate(u) / s->duration;
}

double SmoothProfile::acceleration(double t) const {
  const Segment* s = find(t);
  if (!s) return 0.0;
  const double u = (t - s->start) / s->duration;
  if (u >= 1.0) return 0.0;
  return (s->to - s->from) * stepAccel(u) / (s->duration * s->duration);
}

double SmoothProfile::integral(double t) const {
  const Segment* s = find(t);
  if (!s) return initial_ * t;
  const double u = (t - s->start) / s->duration;
  const double delta = s->to - s->from;
  if (u >= 1.0) {
    return s->integral_at_start + s->duration * (s->from + delta * stepIntegral(1.0)) +
           s->to * (t - s->start - s->duration);
  }
  return s->integral_at_start + s->duration * (s->from * u + delta * stepIntegral(u));
}

}  // namespace vn::sim
