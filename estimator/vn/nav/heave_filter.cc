#include "vn/nav/heave_filter.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "vn/nav/option_yaml.h"

namespace vn::nav {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kDecimatedStep = 0.05;  // s: 20 Hz for the delayed heave (waves are below 1 Hz)
constexpr double kShortestPeriod = 1.0;  // s, the tracker's lower bound
constexpr double kMaxGap = 1.0;          // s without samples restarts the filter

std::size_t windowFor(const HeaveOptions& o) {
  return static_cast<std::size_t>(std::ceil(2.0 * o.delay / kDecimatedStep)) + 1;
}

}  // namespace

Result<HeaveOptions> heaveOptionsFromYaml(const YAML::Node& node) {
  HeaveOptions o;
  if (Status s = readNumberMap(node, "heave",
                               {{"initial_wave_period", &o.initial_wave_period, 0.0, 1000.0},
                                {"initial_wave_amplitude", &o.initial_wave_amplitude, 0.0, 100.0},
                                {"max_wave_period", &o.max_wave_period, 0.0, 1000.0},
                                {"min_wave_amplitude", &o.min_wave_amplitude, 0.0, 100.0},
                                {"delayed_heave_cutoff_freq", &o.delayed_heave_cutoff_freq, 0.0, 100.0},
                                {"heave_cutoff_freq", &o.heave_cutoff_freq, 0.0, 100.0},
                                {"heave_rate_cutoff_freq", &o.heave_rate_cutoff_freq, 0.0, 100.0},
                                {"delay", &o.delay, 0.0, 1000.0},
                                {"adaptive_cutoff_ratio", &o.adaptive_cutoff_ratio, 0.0, 10.0},
                                {"min_cutoff_freq", &o.min_cutoff_freq, 0.0, 100.0},
                                {"bias_time_constant", &o.bias_time_constant, 0.0, 1e6}});
      !s.ok())
    return s;
  if (Status s = validate(o); !s.ok()) return s;
  return o;
}

Status validate(const HeaveOptions& o) {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(o.initial_wave_period) || o.initial_wave_period < 0.0)
    return Status::Error("heave.initial_wave_period must be >= 0 s (0 turns heave off; recommended 5.0)");
  if (o.initial_wave_period > 0.0 && o.initial_wave_period < kShortestPeriod)
    return Status::Error("heave.initial_wave_period must be 0 (off) or >= 1 s");
  if (!finite(o.max_wave_period) || o.max_wave_period < std::max(kShortestPeriod, o.initial_wave_period))
    return Status::Error("heave.max_wave_period must be >= 1 s and >= initial_wave_period");
  if (!finite(o.initial_wave_amplitude) || o.initial_wave_amplitude < 0.0)
    return Status::Error("heave.initial_wave_amplitude must be >= 0 m");
  if (!finite(o.min_wave_amplitude) || o.min_wave_amplitude < 0.0)
    return Status::Error("heave.min_wave_amplitude must be >= 0 m");
  if (!finite(o.delayed_heave_cutoff_freq) || o.delayed_heave_cutoff_freq <= 0.0)
    return Status::Error("heave.delayed_heave_cutoff_freq must be > 0 rad/s (factory 0.08)");
  if (!finite(o.heave_cutoff_freq) || o.heave_cutoff_freq < 0.0)
    return Status::Error("heave.heave_cutoff_freq must be >= 0 rad/s (0: adaptive)");
  if (!finite(o.heave_rate_cutoff_freq) || o.heave_rate_cutoff_freq < 0.0)
    return Status::Error("heave.heave_rate_cutoff_freq must be >= 0 rad/s (0: adaptive)");
  if (!finite(o.delay) || o.delay < 5.0 || o.delay > 300.0)
    return Status::Error("heave.delay must be within [5, 300] s (the manual's is 50)");
  if (!finite(o.adaptive_cutoff_ratio) || o.adaptive_cutoff_ratio <= 0.0 || o.adaptive_cutoff_ratio > 1.0)
    return Status::Error("heave.adaptive_cutoff_ratio must be within (0, 1]");
  if (!finite(o.min_cutoff_freq) || o.min_cutoff_freq < 0.0)
    return Status::Error("heave.min_cutoff_freq must be >= 0 rad/s");
  if (!finite(o.bias_time_constant) || o.bias_time_constant < 10.0)
    return Status::Error("heave.bias_time_constant must be >= 10 s");
  return Status::Ok();
}

HeaveFilter::HeaveFilter(const HeaveOptions& options) : options_(options) {
  enabled_ = validate(options_).ok() && options_.initial_wave_period > 0.0;
  if (!enabled_) return;
  const std::size_t window = windowFor(options_);
  ring_.assign(window, Block{});
  work_.assign(window, 0.0);
  reset();
}

void HeaveFilter::reset() {
  output_ = HeaveOutput{};
  started_ = false;
  last_time_ = elapsed_ = bias_ = 0.0;
  heave_chain_ = rate_chain_ = Chain{};
  omega0_ = enabled_ ? kTwoPi / options_.initial_wave_period : 0.0;
  last_crossing_ = -1.0;
  peak_ = 0.0;
  was_positive_ = false;
  block_sum_ = block_time_ = block_bias_ = 0.0;
  ring_head_ = ring_count_ = 0;
  window_bias_ = 0.0;
  have_window_bias_ = false;
}

double HeaveFilter::cutoff(double fixed) const {
  if (fixed > 0.0) return fixed;
  return std::max(options_.min_cutoff_freq, options_.adaptive_cutoff_ratio * omega0_);
}

void HeaveFilter::update(double time, double dt, double accel_down) {
  if (!enabled_) {
    output_.time = time;
    return;
  }
  if (!std::isfinite(time) || !std::isfinite(dt) || !std::isfinite(accel_down) || dt <= 0.0 || dt > kMaxGap)
    return;
  if (started_ && time <= last_time_) return;  // out of order or duplicated
  if (started_ && time - last_time_ > kMaxGap) reset();
  started_ = true;
  last_time_ = time;
  elapsed_ += dt;

  // The mean of the input is sensor bias (wave acceleration averages to zero):
  // a running mean at first, then exponential.
  const double tau = std::min(options_.bias_time_constant, elapsed_);
  bias_ += dt / tau * (accel_down - bias_);
  const double a = accel_down - bias_;

  // The chains see the raw input: their high-pass branch removes a constant
  // bias by itself, and feeding them a bias estimate that still drifts would
  // amplify its rate.  Only the wave-model branch passes the bias (as
  // -bias / w0^2), so the estimate is subtracted there.
  // Before the first delayed window the running mean is the bias estimate;
  // after it, the window's own (see computeDelayed), which does not wander
  // with the waves.
  const double raw = accel_down - (have_window_bias_ ? window_bias_ : bias_);
  const auto step = [raw, dt](Chain& c, double w) {
    const double w2 = w * w;
    const double x4 = raw - 4.0 * w * c.x3 - 6.0 * w2 * c.x2 - 4.0 * w2 * w * c.x1 - w2 * w2 * c.x;
    c.x3 += dt * x4;
    c.x2 += dt * c.x3;
    c.x1 += dt * c.x2;
    c.x += dt * c.x1;
  };
  const double wh = cutoff(options_.heave_cutoff_freq);
  const double wr = cutoff(options_.heave_rate_cutoff_freq);
  step(heave_chain_, wh);
  step(rate_chain_, wr);
  const double inv_w02 = 1.0 / (omega0_ * omega0_);
  const Chain& h = heave_chain_;
  const Chain& r = rate_chain_;
  // X = a / (s + w)^4.  Double integration: s (s + 4w) X = X'' + 4w X'.
  // Wave model: (1 - F1) a = (6w^2 s^2 + 4w^3 s + w^4) X, times -1 / w0^2.
  const double wh2 = wh * wh, wr2 = wr * wr;
  output_.heave = h.x2 + 4.0 * wh * h.x1 - (6.0 * wh2 * h.x2 + 4.0 * wh2 * wh * h.x1 + wh2 * wh2 * h.x) * inv_w02;
  // The rate is s times the same blend, on its own chain.
  output_.heave_rate =
      r.x3 + 4.0 * wr * r.x2 - (6.0 * wr2 * r.x3 + 4.0 * wr2 * wr * r.x2 + wr2 * wr2 * r.x1) * inv_w02;
  output_.time = time;
  // Valid once the chain's start-up transient (time constant 1 / w_c) is gone.
  output_.valid = elapsed_ >= 5.0 / std::min(wh, wr);
  trackPeriod(time);
  output_.wave_period = kTwoPi / omega0_;

  block_sum_ += a * dt;
  block_bias_ += bias_ * dt;
  block_time_ += dt;
  // A block closes at the sample nearest to kDecimatedStep: dt arrives as a
  // float (0.00125f is 0.0012499999721 s), so "block_time >= step" would wait
  // for a 41st sample at 800 Hz and stretch every block by 2.5 %.  Each block
  // keeps its own centre time, so the delayed stamp never assumes the step.
  if (block_time_ + 0.5 * dt >= kDecimatedStep) {
    pushDelayed(time - 0.5 * block_time_, block_sum_ / block_time_, block_bias_ / block_time_);
    block_bias_ = 0.0;
    block_sum_ = block_time_ = 0.0;
  }
}

void HeaveFilter::trackPeriod(double time) {
  const double z = output_.heave;
  peak_ = std::max(peak_, std::abs(z));
  const bool positive = z > 0.0;
  if (positive == was_positive_) return;
  was_positive_ = positive;
  // A crossing: half a wave since the previous one, if the oscillation in
  // between was a wave and not noise.
  if (last_crossing_ >= 0.0 && peak_ >= options_.min_wave_amplitude && output_.valid) {
    const double period = 2.0 * (time - last_crossing_);
    if (period >= kShortestPeriod && period <= options_.max_wave_period) {
      const double current = kTwoPi / omega0_;
      omega0_ = kTwoPi / (current + 0.1 * (period - current));
    }
  }
  last_crossing_ = time;
  peak_ = 0.0;
}

void HeaveFilter::pushDelayed(double time, double accel, double bias) {
  ring_[ring_head_] = Block{time, accel, bias};
  ring_head_ = (ring_head_ + 1) % ring_.size();
  ring_count_ = std::min(ring_count_ + 1, ring_.size());
  if (ring_count_ == ring_.size()) computeDelayed();
}

void HeaveFilter::computeDelayed() {
  const std::size_t n = ring_.size();
  const auto at = [this, n](std::size_t i) -> const Block& { return ring_[(ring_head_ + i) % n]; };
  // Double integration (trapezoidal, on the blocks' own times) of the window,
  // oldest first.
  double v = 0.0, z = 0.0;
  work_[0] = 0.0;
  for (std::size_t i = 1; i < n; ++i) {
    const double h = at(i).time - at(i - 1).time;
    const double v_new = v + 0.5 * h * (at(i - 1).accel + at(i).accel);
    z += 0.5 * h * (v + v_new);
    v = v_new;
    work_[i] = z;
  }
  // Remove the quadratic that the unknown initial heave and rate and the
  // residual bias leave in the integral, fitted by least squares with a Hann
  // taper: the taper keeps the waves' own projection on the polynomial (the
  // leakage that shifts the centre value) at ~(period / window)^3 instead of
  // ~period / window.  Zero phase by construction: the centre value uses the
  // window symmetrically.
  const double t0 = at(0).time, span = at(n - 1).time - t0;
  const std::size_t centre = (n - 1) / 2;
  const double tc = 2.0 * (at(centre).time - t0) / span - 1.0;
  double s[5] = {0, 0, 0, 0, 0}, b[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const double u = (at(i).time - t0) / span;
    const double t = 2.0 * u - 1.0;
    const double taper = std::sin(kPi * u) * std::sin(kPi * u);
    double p = taper;
    for (int k = 0; k < 5; ++k) {
      s[k] += p;
      if (k < 3) b[k] += p * work_[i];
      p *= t;
    }
  }
  // Normal equations [s0 s1 s2; s1 s2 s3; s2 s3 s4] c = b, by Cramer's rule;
  // the polynomial is needed at the centre block only.
  const auto det3 = [](double a11, double a12, double a13, double a21, double a22, double a23, double a31,
                       double a32, double a33) {
    return a11 * (a22 * a33 - a23 * a32) - a12 * (a21 * a33 - a23 * a31) + a13 * (a21 * a32 - a22 * a31);
  };
  const double d = det3(s[0], s[1], s[2], s[1], s[2], s[3], s[2], s[3], s[4]);
  const double c0 = det3(b[0], s[1], s[2], b[1], s[2], s[3], b[2], s[3], s[4]) / d;
  const double c1 = det3(s[0], b[0], s[2], s[1], b[1], s[3], s[2], b[2], s[4]) / d;
  const double c2 = det3(s[0], s[1], b[0], s[1], s[2], b[1], s[2], s[3], b[2]) / d;
  output_.delayed_heave = work_[centre] - (c0 + tc * (c1 + tc * c2));
  // The quadratic's t^2 term is the bias left in the window (z = b tau^2 / 2,
  // tau = (t + 1) span / 2): with the mean of the running estimate removed
  // from the ring, the window's bias for the real-time chains.
  double mean_bias = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean_bias += at(i).bias;
  window_bias_ = mean_bias / static_cast<double>(n) + 8.0 * c2 / (span * span);
  have_window_bias_ = true;
  output_.delayed_time = at(centre).time;
  output_.has_delayed = true;
}

}  // namespace vn::nav
