// First-order Gauss-Markov process, x' = -x / T + w, sampled exactly:
// x[k+1] = phi x[k] + sqrt(1 - phi^2) sigma n,  phi = exp(-dt / T).
// Started in its stationary distribution, so the statistics are the same at
// t = 0 as after an hour.  Its Allan deviation peaks at tau ~ 1.89 T with the
// value kGaussMarkovAllanPeak * sigma, which is how the sensor models turn a
// datasheet "in-run bias stability" into sigma.
#pragma once

#include <cmath>
#include <random>

namespace vn::sim {

// max over x of sqrt((2x - 3 + 4 e^-x - e^-2x) / x^2), the Allan deviation of a
// unit-variance Gauss-Markov process at averaging time x = tau / T (at x = 1.8926).
inline constexpr double kGaussMarkovAllanPeak = 0.617364;

class GaussMarkov {
 public:
  GaussMarkov() = default;
  GaussMarkov(double sigma, double correlation_time, double dt)
      : sigma_(sigma),
        phi_(correlation_time > 0.0 ? std::exp(-dt / correlation_time) : 0.0),
        drive_(sigma * std::sqrt(1.0 - phi_ * phi_)) {}

  void start(std::mt19937_64& rng) { value_ = sigma_ * normal_(rng); }
  double step(std::mt19937_64& rng) {
    value_ = phi_ * value_ + drive_ * normal_(rng);
    return value_;
  }
  double value() const { return value_; }

 private:
  double sigma_ = 0.0;
  double phi_ = 0.0;
  double drive_ = 0.0;
  double value_ = 0.0;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace vn::sim
