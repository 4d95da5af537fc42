#include "vn/nav/adaptive_noise.h"

#include <algorithm>
#include <cmath>

namespace vn::nav {

double AdaptiveNoise::update(double e, double dt) {
  // A residual that is not even a number is the strongest evidence of a
  // disturbance there is; cap it so the average stays finite.
  const double kLargest = 1e6;
  if (!std::isfinite(e) || e > kLargest) e = kLargest;
  e = std::max(e, 0.0);
  if (!std::isfinite(dt) || dt < 0.0) dt = 0.0;
  // Fast attack, slow release: a disturbance is tuned out at once, and trust
  // returns only after the statistics have been normal for a while.
  const double tau = e > average_ ? options_.attack_time : options_.time_constant;
  const double alpha = tau > 0.0 ? dt / (tau + dt) : 1.0;
  average_ += alpha * (e - average_);
  const double excess = std::max(0.0, average_ - options_.threshold);
  scale_ = std::clamp(1.0 + options_.adaptive_gain * excess, 1.0, std::max(1.0, options_.max_scale));
  rejected_time_ = scale_ >= options_.rejection_scale ? rejected_time_ + dt : 0.0;
  return scale_;
}

void AdaptiveNoise::reset() {
  average_ = 1.0;
  scale_ = 1.0;
  rejected_time_ = 0.0;
}

}  // namespace vn::nav
