// Adaptive measurement noise from innovation statistics: the idea behind the
// manual's Vector Processing Engine (3.3.2), which estimates the uncertainty of
// its own inputs and retunes the attitude filter with it.
//
// Each aiding sensor (accelerometer as a gravity reference, magnetometer as a
// heading reference) keeps one AdaptiveNoise.  Every update feeds it the
// normalised innovation squared of the sensor's full residual vector,
//   e = r^T S^-1 r / m,   S = H P H^T + sigma_base^2 I,
// which is 1 on average when the sensor sees only its specified noise.  A
// magnetic disturbance (a field the attitude cannot explain: wrong magnitude
// or dip) or a vehicle acceleration (specific force that is not gravity) makes
// e grow; its average then scales R up, so the filter tunes the sensor out
// until the statistics return to normal.
//
// Options mirror the meaning of the VPE tuning registers (Magnetometer /
// Accelerometer Basic Tuning, registers 36 and 37, whose tables the VN-200
// manual omits; docs/manual-errata.md):
//   BaseTuning        -> base_sigma: the confidence when nothing is disturbed;
//   AdaptiveTuning    -> adaptive_gain: how strongly excess residual inflates R;
//   AdaptiveFiltering -> time_constant: how long the statistics are averaged.
#pragma once

namespace vn::nav {

struct AdaptiveNoiseOptions {
  // 1 sigma per axis of one measurement when undisturbed, in the sensor's
  // unit (m/s^2 or Gauss).  Must be > 0.
  double base_sigma = 0.05;
  // R = base R * (1 + adaptive_gain * max(0, averaged e - threshold)).
  // 0 keeps R fixed (a statically tuned filter).
  double adaptive_gain = 10.0;
  // e below this counts as undisturbed (chi-square/m of a 3-vector stays under
  // 4 for 99% of undisturbed samples).
  double threshold = 4.0;
  // s: how fast the average follows a rise of e (a disturbance is tuned out
  // within a few of these; long enough that single chi-square outliers of
  // undisturbed noise at 100 Hz do not reach the threshold) and how slowly it
  // decays again afterwards.
  double attack_time = 0.05;
  double time_constant = 2.0;
  // Upper bound of the R scale (keeps the filter numerically sane).
  double max_scale = 1e6;
  // A sensor tuned out (scale >= rejection_scale) for longer than
  // max_rejection_time seconds is more likely right than the filter: a large
  // attitude error with a small covariance also looks like a disturbance.
  // The owner then reopens the uncertainty the sensor observes.  0: never.
  double rejection_scale = 100.0;
  double max_rejection_time = 30.0;
};

class AdaptiveNoise {
 public:
  explicit AdaptiveNoise(const AdaptiveNoiseOptions& options) : options_(options) {}

  // One normalised innovation squared `e` (>= 0) observed `dt` seconds after
  // the previous one.  Non-finite e counts as a large disturbance.  Returns
  // the new scale of R.
  double update(double e, double dt);
  // The current scale of R (>= 1).
  double scale() const { return scale_; }
  // The averaged normalised innovation squared.
  double average() const { return average_; }
  // True once the sensor has been tuned out for max_rejection_time.
  bool rejectedTooLong() const {
    return options_.max_rejection_time > 0.0 && rejected_time_ >= options_.max_rejection_time;
  }
  const AdaptiveNoiseOptions& options() const { return options_; }
  void reset();

 private:
  AdaptiveNoiseOptions options_;
  double average_ = 1.0;
  double scale_ = 1.0;
  double rejected_time_ = 0.0;  // s in a row with scale >= rejection_scale
};

}  // namespace vn::nav
