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
constexpr double kKalmanStep = 0.01;     // s: ~100 Hz for the real-time oscillator filter (see updateKalman)
constexpr double kShortestPeriod = 1.0;  // s, the tracker's lower bound
constexpr double kMaxGap = 1.0;          // s without samples restarts the filter
constexpr double kMinFitTime = 30.0;     // s of delayed heave before the fit replaces the blend
constexpr double kMinRidge = 0.01;       // share of the fit's diagonal pulling it to the blend
constexpr double kPriorTime = 3.0;       // s of data the blend prior weighs at first
constexpr double kCutoffTimeConstant = 60.0;  // s, of the adaptive cut-off following the tracked period
constexpr double kMaxAcceleration = 1000.0;   // m/s^2: beyond any accelerometer's range (VN-200: 16 g); ignored
constexpr double kMinWaveDamping = 0.05, kMaxWaveDamping = 0.5;  // of the wave model's resonators
constexpr double kInitialBiasSigma = 0.05;    // m/s^2, bias + scale error x g, a factory-calibrated MEMS
constexpr double kMomentPriorTime = 10.0;     // s the initial period and amplitude weigh in the moments
constexpr std::size_t kModelBlocks = 20;  // blocks (1 s) between re-derivations of the wave model
constexpr double kMinDelayedMomentTime = 30.0;  // s of delayed heave before its moments replace the real-time ones
constexpr std::size_t kFitRecord = 4096;     // delayed heave samples (204.8 s) the wave model is fitted to
constexpr std::size_t kMinFitRecord = 1200;  // 60 s of them before the first fit
constexpr std::size_t kFitBlocks = 200;      // blocks (10 s) between fits
constexpr double kMaxFitDamping = 0.7;       // of a fitted section
// The two-section JONSWAP shape (HeaveOptions::wave_model_shape): frequencies
// as ratios of the zero-crossing frequency, dampings, the tail's share of the
// variance; the widths between which it is blended in.
constexpr double kPeakRatio = 0.784, kPeakDamping = 0.115;
constexpr double kTailRatio = 1.228, kTailDamping = 0.25, kTailShare = 0.33;
constexpr double kNarrowWidth = 0.4, kJonswapWidth = 0.6;
// Sea detection (HeaveOptions::sea_detection): shares of the delayed heave's
// variance beyond twice max_wave_period that declare no sea / a sea again
// (the ship seas measure <= 0.015).
constexpr double kNoSeaShare = 0.25, kSeaShare = 0.03;
constexpr std::size_t kSeaWindow = 2000;  // delayed heave samples (100 s) the shares are taken over

// Relative change of any two-section model parameter that re-derives the gain.
constexpr double kMinModelChange = 0.02;

bool modelMoved(const WaveModel& a, const WaveModel& b) {
  const auto moved = [](double x, double y) { return std::abs(x - y) > kMinModelChange * std::abs(y); };
  return moved(a.omega, b.omega) || moved(a.damping, b.damping) || moved(a.heave_variance, b.heave_variance) ||
         moved(a.second_omega, b.second_omega) || moved(a.second_damping, b.second_damping) ||
         moved(a.second_variance, b.second_variance);
}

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
                                {"delayed_wiener", &o.delayed_wiener, 0.0, 1.0},
                                {"adaptive_cutoff_ratio", &o.adaptive_cutoff_ratio, 0.0, 10.0},
                                {"min_cutoff_freq", &o.min_cutoff_freq, 0.0, 100.0},
                                {"bias_time_constant", &o.bias_time_constant, 0.0, 1e6},
                                {"fit_time_constant", &o.fit_time_constant, 0.0, 1e6},
                                {"realtime_kalman", &o.realtime_kalman, 0.0, 1.0},
                                {"wave_frequency_ratio", &o.wave_frequency_ratio, 0.0, 10.0},
                                {"wave_damping_per_width", &o.wave_damping_per_width, 0.0, 10.0},
                                {"wave_model_spread", &o.wave_model_spread, 0.0, 10.0},
                                {"wave_model_zeros", &o.wave_model_zeros, 1.0, 3.0},
                                {"moment_time_constant", &o.moment_time_constant, 0.0, 1e6},
                                {"wave_model_fit", &o.wave_model_fit, 0.0, 1.0},
                                {"wave_model_shape", &o.wave_model_shape, 0.0, 1.0},
                                {"sea_detection", &o.sea_detection, 0.0, 1.0},
                                {"accel_noise_density", &o.accel_noise_density, 0.0, 1.0},
                                {"accel_bias_walk", &o.accel_bias_walk, 0.0, 1.0}});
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
  if (o.delayed_wiener != 0.0 && o.delayed_wiener != 1.0)
    return Status::Error("heave.delayed_wiener must be 0 (quadratic detrend) or 1 (Wiener smoother)");
  if (!finite(o.adaptive_cutoff_ratio) || o.adaptive_cutoff_ratio <= 0.0 || o.adaptive_cutoff_ratio > 1.0)
    return Status::Error("heave.adaptive_cutoff_ratio must be within (0, 1]");
  if (!finite(o.min_cutoff_freq) || o.min_cutoff_freq < 0.0)
    return Status::Error("heave.min_cutoff_freq must be >= 0 rad/s");
  if (!finite(o.bias_time_constant) || o.bias_time_constant < 10.0)
    return Status::Error("heave.bias_time_constant must be >= 10 s");
  if (!finite(o.fit_time_constant) || (o.fit_time_constant != 0.0 && o.fit_time_constant < 30.0))
    return Status::Error("heave.fit_time_constant must be 0 (no fit) or >= 30 s");
  if (o.realtime_kalman != 0.0 && o.realtime_kalman != 1.0)
    return Status::Error("heave.realtime_kalman must be 0 (complementary chain) or 1 (oscillator Kalman filter)");
  if (!finite(o.wave_frequency_ratio) || o.wave_frequency_ratio < 0.2 || o.wave_frequency_ratio > 5.0)
    return Status::Error("heave.wave_frequency_ratio must be within [0.2, 5]");
  if (!finite(o.wave_damping_per_width) || o.wave_damping_per_width < 0.01 || o.wave_damping_per_width > 2.0)
    return Status::Error("heave.wave_damping_per_width must be within [0.01, 2]");
  if (o.wave_model_zeros != 1.0 && o.wave_model_zeros != 2.0 && o.wave_model_zeros != 3.0)
    return Status::Error("heave.wave_model_zeros must be 1, 2 or 3");
  if (!finite(o.wave_model_spread) || o.wave_model_spread < 0.0 || o.wave_model_spread > 1.0)
    return Status::Error("heave.wave_model_spread must be within [0, 1]");
  if (!finite(o.moment_time_constant) || o.moment_time_constant < 10.0)
    return Status::Error("heave.moment_time_constant must be >= 10 s");
  if (o.wave_model_fit != 0.0 && o.wave_model_fit != 1.0)
    return Status::Error("heave.wave_model_fit must be 0 (the moments' model) or 1 (fitted to the delayed heave)");
  if (o.wave_model_shape != 0.0 && o.wave_model_shape != 1.0)
    return Status::Error("heave.wave_model_shape must be 0 (one section) or 1 (JONSWAP's two sections for a wide sea)");
  if (o.sea_detection != 0.0 && o.sea_detection != 1.0)
    return Status::Error("heave.sea_detection must be 0 (always a sea) or 1 (no sea while the motion is terrain)");
  if (!finite(o.accel_noise_density) || o.accel_noise_density <= 0.0)
    return Status::Error("heave.accel_noise_density must be > 0 m/s^2/sqrt(Hz) (VN-200: 1.37e-3)");
  if (!finite(o.accel_bias_walk) || o.accel_bias_walk < 0.0)
    return Status::Error("heave.accel_bias_walk must be >= 0 m/s^2/sqrt(s)");
  return Status::Ok();
}

HeaveFilter::HeaveFilter(const HeaveOptions& options) : options_(options) {
  enabled_ = validate(options_).ok() && options_.initial_wave_period > 0.0;
  if (!enabled_) return;
  const std::size_t window = windowFor(options_);
  ring_.assign(window, Block{});
  work_.assign(window, 0.0);
  // The delayed heave refers to the window's centre block, (window - 1) / 2
  // blocks before the newest: a snapshot must live that long.
  snapshots_.assign((window - 1) / 2 + 2, Snapshot{});
  DelayedWienerOptions wiener;
  wiener.step = kDecimatedStep;
  wiener.noise_density = options_.accel_noise_density;
  wiener.bias_walk = options_.accel_bias_walk;
  wiener.cutoff_freq = options_.delayed_heave_cutoff_freq;
  wiener_.configure(window, wiener);
  fit_record_.assign(kFitRecord, 0.0);
  fit_work_.assign(kFitRecord, 0.0);
  fitter_ = HeaveSpectrumFitter(kFitRecord);
  sea_power_.configure(static_cast<int>(kSeaWindow));
  reset();
}

void HeaveFilter::reset() {
  output_ = HeaveOutput{};
  started_ = false;
  last_time_ = elapsed_ = bias_ = 0.0;
  heave_chain_ = rate_chain_ = Chain{};
  omega0_ = enabled_ ? kTwoPi / options_.initial_wave_period : 0.0;
  heave_ms_ = options_.initial_wave_amplitude * options_.initial_wave_amplitude;
  adaptive_cutoff_ = enabled_ ? targetCutoff() : 0.0;
  last_crossing_ = -1.0;
  peak_ = 0.0;
  was_positive_ = false;
  block_sum_ = block_time_ = block_bias_ = 0.0;
  step_sum_ = step_dt_ = 0.0;
  step_time_ = step_heave_ = step_rate_ = step_accel_ = 0.0;
  ring_head_ = ring_count_ = 0;
  if (enabled_) wiener_.reset();
  window_bias_ = 0.0;
  have_window_bias_ = false;
  blocks_ = 0;
  snapshot_taken_ = false;
  for (auto& row : fit_m_) row[0] = row[1] = row[2] = 0.0;
  fit_b_[0] = fit_b_[1] = fit_b_[2] = 0.0;
  fit_time_ = 0.0;
  fitted_ = false;
  frozen_cutoff_ = 0.0;
  freeze_block_ = 0;
  if (enabled_) blendCoefficients(cutoff(options_.heave_cutoff_freq), g_);
  // The wave model starts from register 116's initial period and amplitude.
  m0_ = 0.5 * options_.initial_wave_amplitude * options_.initial_wave_amplitude;
  m2_ = m0_ * omega0_ * omega0_;
  // A start as wide as the JONSWAP sea (eps 0.63).
  m4_ = m2_ * omega0_ * omega0_ / (1.0 - 0.63 * 0.63);
  moment_time_ = 0.0;
  moments_from_delayed_ = false;
  delayed_moment_time_ = dm0_ = dm2_ = dm4_ = 0.0;
  last_delayed_ = last_delayed_rate_ = 0.0;
  delayed_history_ = 0;
  fit_head_ = fit_count_ = 0;
  fit_record_time_ = -1.0;
  for (double& x : long_x_) x = 0.0;
  sea_power_.clear();
  fit_ = HeaveSpectrumFit{};
  fit_.zeros = static_cast<int>(options_.wave_model_zeros);
  have_fit_ = false;
  if (enabled_) kalman_.reset(waveModel(), 0.0, kInitialBiasSigma);
}

bool HeaveFilter::useKalman() const {
  return options_.realtime_kalman != 0.0 && options_.heave_cutoff_freq <= 0.0;
}

double HeaveFilter::zeroCrossingFrequency() const {
  const double m0 = moments_from_delayed_ ? dm0_ : m0_;
  const double m2 = moments_from_delayed_ ? dm2_ : m2_;
  return std::sqrt(std::max(m2, 1e-12) / std::max(m0, 1e-12));
}

WaveModel HeaveFilter::waveModel() const {
  WaveModel m;
  const double m0 = moments_from_delayed_ ? dm0_ : m0_;
  const double m2 = moments_from_delayed_ ? dm2_ : m2_;
  const double m4 = moments_from_delayed_ ? dm4_ : m4_;
  const double width = std::sqrt(std::max(0.0, 1.0 - m2 * m2 / std::max(m0 * m4, 1e-24)));
  m.omega = std::clamp(options_.wave_frequency_ratio * zeroCrossingFrequency(), kTwoPi / options_.max_wave_period,
                       kTwoPi / kShortestPeriod);
  m.damping = std::clamp(options_.wave_damping_per_width * width, kMinWaveDamping, kMaxWaveDamping);
  m.spread = options_.wave_model_spread;
  m.zeros = static_cast<int>(options_.wave_model_zeros);
  m.heave_variance = std::max(m0, 0.5 * options_.min_wave_amplitude * options_.min_wave_amplitude);
  if (options_.wave_model_shape != 0.0 && moments_from_delayed_ && !have_fit_) {
    // JONSWAP's proportions (see HeaveOptions::wave_model_shape), reached
    // linearly in the width between a swell and the JONSWAP sea.
    const double s = std::clamp((width - kNarrowWidth) / (kJonswapWidth - kNarrowWidth), 0.0, 1.0);
    if (s > 0.0) {
      const double wz = zeroCrossingFrequency();
      const double max_omega = kTwoPi / kShortestPeriod, min_omega = 0.5 * kTwoPi / options_.max_wave_period;
      const double variance = m.heave_variance;
      m.omega = std::clamp(wz * (1.0 + s * (kPeakRatio - 1.0)), min_omega, max_omega);
      m.damping = m.damping + s * (kPeakDamping - m.damping);
      m.heave_variance = variance * (1.0 - s * kTailShare);
      m.second_omega = std::clamp(wz * kTailRatio, min_omega, max_omega);
      m.second_damping = kTailDamping;
      m.second_variance = variance * s * kTailShare;
    }
  }
  if (have_fit_) {
    // The fitted sections replace the moments' one (same zeros, no spread).
    const double min_variance = 0.25 * options_.min_wave_amplitude * options_.min_wave_amplitude;
    m.omega = fit_.omega[0];
    m.damping = fit_.damping[0];
    m.spread = 0.0;
    m.heave_variance = std::max(fit_.variance[0], min_variance);
    m.second_omega = fit_.omega[1];
    m.second_damping = fit_.damping[1];
    m.second_variance = fit_.variance[1];
  }
  m.noise_density = options_.accel_noise_density;
  m.bias_walk = options_.accel_bias_walk;
  return m;
}

void HeaveFilter::updateMoments(double dt, double z, double rate, double accel) {
  // Running means at first (after a prior worth kMomentPriorTime), then
  // exponential with the configured memory.
  moment_time_ += dt;
  const double tau = std::clamp(moment_time_ + kMomentPriorTime, kMomentPriorTime, options_.moment_time_constant);
  m0_ += dt / tau * (z * z - m0_);
  m2_ += dt / tau * (rate * rate - m2_);
  m4_ += dt / tau * (accel * accel - m4_);
}

void HeaveFilter::blendCoefficients(double w, double g[3]) const {
  // N(s) = s^3 + 5w s^2 + 10w^2 s - (10w^3 s^2 + 5w^4 s + w^5) / w0^2, on the
  // normalised states: g_k = c_k / w^(3 - k), r2 = (w / w0)^2.
  const double r2 = (w * w) / (omega0_ * omega0_);
  g[0] = -r2;
  g[1] = 10.0 - 5.0 * r2;
  g[2] = 5.0 - 10.0 * r2;
}

double HeaveFilter::targetCutoff() const {
  // Distortion grows as A r^3 (r = w_c / w0), noise as w_c^-1.5 whatever the
  // sea: their sum is least at r^9 ~ 1 / (A^2 w0^3), so small and long
  // waves want a higher cut-off than large short ones (A: the RMS heave).
  const double a2w3 = std::max(heave_ms_, 1e-6) * omega0_ * omega0_ * omega0_;
  const double r = std::clamp(options_.adaptive_cutoff_ratio * std::pow(a2w3, -1.0 / 9.0), 0.1, 0.5);
  return std::max(options_.min_cutoff_freq, r * omega0_);
}

double HeaveFilter::cutoff(double fixed) const {
  if (fixed > 0.0) return fixed;
  if (frozen_cutoff_ > 0.0) return frozen_cutoff_;
  return adaptive_cutoff_;
}

void HeaveFilter::update(double time, double dt, double accel_down) {
  if (!enabled_) {
    output_.time = time;
    return;
  }
  if (!std::isfinite(time) || !std::isfinite(dt) || !std::isfinite(accel_down) || dt <= 0.0 || dt > kMaxGap ||
      std::abs(accel_down) > kMaxAcceleration)
    return;
  if (started_ && time <= last_time_) return;  // out of order or duplicated
  if (started_ && time - last_time_ > kMaxGap) reset();
  started_ = true;
  last_time_ = time;
  elapsed_ += dt;

  // The mean of the input is sensor bias (wave acceleration averages to zero):
  // a running mean at first, then exponential.  Per sample: it is removed
  // from the delayed heave's blocks, which stay exact at any step.
  const double tau = std::min(options_.bias_time_constant, elapsed_);
  bias_ += dt / tau * (accel_down - bias_);
  const double a = accel_down - bias_;

  if (useKalman()) {
    updateKalman(time, dt, accel_down);
  } else {
    updateChain(time, dt, accel_down);
  }
  // No sea (a land vehicle: see HeaveOptions::sea_detection): the filters
  // keep running, so a sea that appears is followed at once, but what they
  // report is the terrain.
  if (!output_.sea) {
    output_.heave = output_.heave_rate = 0.0;
    output_.valid = false;
  }

  block_sum_ += a * dt;
  block_bias_ += bias_ * dt;
  block_time_ += dt;
  // The block's centre (its delayed heave's time) is the sample half way in.
  if (!snapshot_taken_ && block_time_ + 0.5 * dt >= 0.5 * kDecimatedStep) {
    const double* h = heave_chain_.x;
    const double wh = cutoff(options_.heave_cutoff_freq);
    Snapshot& snap = snapshots_[blocks_ % snapshots_.size()];
    snap.q[0] = h[0] * wh * wh * wh;
    snap.q[1] = h[1] * wh * wh;
    snap.q[2] = h[2] * wh;
    snap.q[3] = h[3];
    snapshot_taken_ = true;
  }
  // A block closes at the sample nearest to kDecimatedStep: dt arrives as a
  // float (0.00125f is 0.0012499999721 s), so "block_time >= step" would wait
  // for a 41st sample at 800 Hz and stretch every block by 2.5 %.  Each block
  // keeps its own centre time, so the delayed stamp never assumes the step.
  if (block_time_ + 0.5 * dt >= kDecimatedStep) {
    pushDelayed(time - 0.5 * block_time_, block_sum_ / block_time_, block_bias_ / block_time_);
    // The model follows moments with a 100 s memory: re-deriving it (a 25x25
    // Lyapunov solve and a matrix exponential) once a second instead of at
    // every 20 Hz block costs nothing in accuracy and most of the filter's
    // time (0.66 us per 800 Hz sample in vn-estimator --log).
    const bool kalman = useKalman();
    if (kalman) recordDelayedForFit();
    if (kalman && blocks_ % kModelBlocks == 0) {
      // Two sections make a model change a 13-state Riccati solve (by
      // doubling) and matrix exponential; one that moved every parameter by
      // less than kMinModelChange keeps the gain it has.
      const WaveModel next = waveModel();
      if (next.second_variance <= 0.0 || kalman_.model().second_variance <= 0.0 ||
          modelMoved(next, kalman_.model()))
        kalman_.setModel(next);
    }
    block_bias_ = 0.0;
    block_sum_ = block_time_ = 0.0;
    snapshot_taken_ = false;
  }
}

void HeaveFilter::updateKalman(double time, double dt, double accel_down) {
  // The oscillator filter, the moments, the adaptive cut-off and the period
  // tracker run once per kKalmanStep of samples, on their mean acceleration
  // (waves are below ~1.6 Hz: 800 Hz buys them nothing; WaveKalman::update
  // takes the mean as the change of z' over the step, so its filter does not
  // depend on the step, and its noise variance density^2 / step is that of a
  // mean of the samples); 1:1 up to 1 / kKalmanStep Hz.  The step
  // closes at the sample nearest to kKalmanStep (as the blocks do: 8 samples
  // at 800 Hz, 5 steps to a 20 Hz block).
  step_sum_ += accel_down * dt;
  step_dt_ += dt;
  if (step_dt_ + 0.5 * dt >= kKalmanStep) {
    const double step = step_dt_;
    kalman_.update(step, step_sum_ / step);
    step_sum_ = step_dt_ = 0.0;
    step_time_ = time;
    step_heave_ = kalman_.heave();
    step_rate_ = kalman_.heaveRate();
    step_accel_ = kalman_.waveAcceleration();
    updateMoments(step, step_heave_, step_rate_, step_accel_);
    // The cut-off is the chain's; here it sets only when the output is valid.
    if (output_.valid) heave_ms_ += step / kCutoffTimeConstant * (step_heave_ * step_heave_ - heave_ms_);
    adaptive_cutoff_ += step / kCutoffTimeConstant * (targetCutoff() - adaptive_cutoff_);
    trackPeriod(time, step_heave_);
    // The tracked period is the zero-crossing one (the wave model's centre
    // is wave_frequency_ratio times its frequency).
    output_.wave_period = kTwoPi / std::clamp(zeroCrossingFrequency(), kTwoPi / options_.max_wave_period,
                                              kTwoPi / kShortestPeriod);
  }
  // Between steps the output is the last step's heave carried forward on its
  // rate and acceleration (at most 10 ms: 0.5 a s^2 <= 3e-5 m for a 1 m wave
  // at 1 rad/s), so it stays continuous and stamped with the sample's time.
  const double s = time - step_time_;
  output_.heave = step_heave_ + s * (step_rate_ + 0.5 * s * step_accel_);
  const double wh = cutoff(options_.heave_cutoff_freq);
  const double wr = cutoff(options_.heave_rate_cutoff_freq);
  if (options_.heave_rate_cutoff_freq <= 0.0) {
    output_.heave_rate = step_rate_ + s * step_accel_;
  } else {
    output_.heave_rate = rateChain(dt, accel_down, wr);
  }
  output_.time = time;
  output_.valid = elapsed_ >= 5.0 / std::min(wh, wr);
}

double HeaveFilter::chainInput(double accel_down) const {
  // The chain sees the input with the bias estimate removed (a bias left in
  // it rests as b / w_c^5 and rings at every change of w_c): before the first
  // delayed window the running mean, after it the window's own (see
  // computeDelayed), which does not wander with the waves.
  return accel_down - (have_window_bias_ ? window_bias_ : bias_);
}

void HeaveFilter::stepChain(Chain& c, double w, double dt, double raw) {
  double* x = c.x;
  const double w2 = w * w, w3 = w2 * w;
  const double x5 =
      raw - 5.0 * w * x[4] - 10.0 * w2 * x[3] - 10.0 * w3 * x[2] - 5.0 * w2 * w2 * x[1] - w3 * w2 * x[0];
  x[4] += dt * x5;
  x[3] += dt * x[4];
  x[2] += dt * x[3];
  x[1] += dt * x[2];
  x[0] += dt * x[1];
}

double HeaveFilter::rateChain(double dt, double accel_down, double wr) {
  // A rate cut-off of its own (register 116): the blend on its own chain.
  stepChain(rate_chain_, wr, dt, chainInput(accel_down));
  double gr[3];
  blendCoefficients(wr, gr);
  const double* r = rate_chain_.x;
  return r[4] + gr[2] * wr * r[3] + gr[1] * wr * wr * r[2] + gr[0] * wr * wr * wr * r[1];
}

void HeaveFilter::updateChain(double time, double dt, double accel_down) {
  // The adaptive cut-off follows the tracked period slowly: every change of
  // w_c is a transient through the slow (s + w_c)^5 chain (a cut-off that
  // moved with each zero crossing of an irregular sea kept the chain ringing:
  // 27 cm RMS against 6 cm with it fixed, Hs 5 m Tp 10 s, noise-free input).
  if (output_.valid) heave_ms_ += dt / kCutoffTimeConstant * (output_.heave * output_.heave - heave_ms_);
  adaptive_cutoff_ += dt / kCutoffTimeConstant * (targetCutoff() - adaptive_cutoff_);
  const double wh = cutoff(options_.heave_cutoff_freq);
  const double wr = cutoff(options_.heave_rate_cutoff_freq);
  stepChain(heave_chain_, wh, dt, chainInput(accel_down));
  if (!fitted_) blendCoefficients(wh, g_);
  const double* h = heave_chain_.x;
  const double c0 = g_[0] * wh * wh * wh, c1 = g_[1] * wh * wh, c2 = g_[2] * wh;
  output_.heave = h[3] + c2 * h[2] + c1 * h[1] + c0 * h[0];
  if (wr == wh) {
    // The rate is s times the heave filter: the same coefficients one
    // derivative up the same chain.
    output_.heave_rate = h[4] + c2 * h[3] + c1 * h[2] + c0 * h[1];
  } else {
    output_.heave_rate = rateChain(dt, accel_down, wr);
  }
  output_.time = time;
  // Valid once the chain's start-up transient (time constant 1 / w_c) is gone.
  output_.valid = elapsed_ >= 5.0 / std::min(wh, wr);
  trackPeriod(time, output_.heave);
  output_.wave_period = kTwoPi / omega0_;
}

void HeaveFilter::recordDelayedForFit() {
  if (options_.wave_model_fit == 0.0 || !output_.has_delayed || output_.delayed_time == fit_record_time_) return;
  fit_record_time_ = output_.delayed_time;
  fit_record_[fit_head_] = output_.delayed_heave;
  fit_head_ = (fit_head_ + 1) % fit_record_.size();
  fit_count_ = std::min(fit_count_ + 1, fit_record_.size());
  if (fit_count_ < kMinFitRecord || blocks_ % kFitBlocks != 0) return;
  const std::size_t n = fit_record_.size(), first = (fit_head_ + n - fit_count_) % n;
  for (std::size_t i = 0; i < fit_count_; ++i) fit_work_[i] = fit_record_[(first + i) % n];
  HeaveSpectrumFit next = fit_;
  // A sea whose zero-crossing period is max_wave_period has its peak and
  // its longest waves beyond it: the sections may go down to half the
  // frequency.
  if (fitter_.fit(fit_work_.data(), fit_count_, kDecimatedStep, zeroCrossingFrequency(),
                  0.5 * kTwoPi / options_.max_wave_period, kTwoPi / kShortestPeriod, kMinWaveDamping, kMaxFitDamping,
                  have_fit_ ? &fit_ : nullptr, next)) {
    fit_ = next;
    have_fit_ = true;
  }
}

void HeaveFilter::trackPeriod(double time, double z) {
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
  ++blocks_;
  ring_[ring_head_] = Block{time, accel, bias};
  ring_head_ = (ring_head_ + 1) % ring_.size();
  ring_count_ = std::min(ring_count_ + 1, ring_.size());
  // The smoother is blind to a constant and a linear drift by itself; the
  // running mean is added back, since its ripple at the wave frequency
  // (amplitude 1 / (w tau) of the wave's: 0.6 % at 8 s) would be heave error.
  if (options_.delayed_wiener != 0.0) wiener_.push(accel + bias);
  if (ring_count_ == ring_.size()) computeDelayed();
}

void HeaveFilter::computeDelayed() {
  const std::size_t n = ring_.size();
  const auto at = [this, n](std::size_t i) -> const Block& { return ring_[(ring_head_ + i) % n]; };
  const std::size_t centre = (n - 1) / 2;
  // The detrend is the delayed heave of delayed_wiener = 0, and the bias of
  // the real-time chains whenever one runs.
  const bool wiener = options_.delayed_wiener != 0.0;
  if (!wiener || !useKalman() || options_.heave_rate_cutoff_freq > 0.0) {
    const double detrended = detrendDelayed();
    if (!wiener) output_.delayed_heave = detrended;
  }
  if (wiener) output_.delayed_heave = wiener_.centre();
  // The delayed heave's spectral moments, for the real-time wave model.
  // (rate and acceleration by differences at 20 Hz: 0.1 % low at 4 s).
  if (delayed_history_ > 0) {
    const double step = at(centre).time - output_.delayed_time;
    if (step > 0.0) {
      const double rate = (output_.delayed_heave - last_delayed_) / step;
      if (delayed_history_ > 1) {
        const double accel = (rate - last_delayed_rate_) / step;
        delayed_moment_time_ += step;
        const double tau = std::min(delayed_moment_time_, options_.moment_time_constant);
        dm0_ += step / tau * (output_.delayed_heave * output_.delayed_heave - dm0_);
        dm2_ += step / tau * (rate * rate - dm2_);
        dm4_ += step / tau * (accel * accel - dm4_);
        if (delayed_moment_time_ >= kMinDelayedMomentTime) moments_from_delayed_ = true;
        updateSeaDetection(step);
      }
      last_delayed_rate_ = rate;
    }
  }
  last_delayed_ = output_.delayed_heave;
  delayed_history_ = std::min(delayed_history_ + 1, 2);
  output_.delayed_time = at(centre).time;
  output_.has_delayed = true;
  fitToDelayed(output_.delayed_heave);
}

void HeaveFilter::updateSeaDetection(double step) {
  if (options_.sea_detection == 0.0) return;
  // Fourth-order Butterworth low-pass (sections of damping 0.383 and 0.924)
  // at half the lowest wave frequency the tracker accepts: a JONSWAP sea at
  // max_wave_period has its peak at twice that frequency (1/257 of the power
  // passes there) and nothing below 0.6 of its peak.  Semi-implicit Euler:
  // w step ~ 0.01.
  const double w = 0.5 * kTwoPi / options_.max_wave_period;
  double u = output_.delayed_heave;
  for (int k = 0; k < 2; ++k) {
    const double zeta = k == 0 ? 0.3827 : 0.9239;
    double& x = long_x_[2 * k];
    double& v = long_x_[2 * k + 1];
    v += step * (w * w * (u - x) - 2.0 * zeta * w * v);
    x += step * v;
    u = x;
  }
  // Both mean squares over the same last kSeaWindow samples (a box, not an
  // exponential memory: the terrain's metres leave it whole when a sea
  // begins, instead of decaying for several memories).
  const double z = output_.delayed_heave;
  const Eigen::Vector2d power = sea_power_.add(Eigen::Vector2d(u * u, z * z));
  if (!sea_power_.full()) return;
  const double share = power(0) / std::max(power(1), 1e-12 / static_cast<double>(kSeaWindow));
  if (output_.sea && share > kNoSeaShare) output_.sea = false;
  if (!output_.sea && share < kSeaShare) output_.sea = true;
}

double HeaveFilter::detrendDelayed() {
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
  const double detrended = work_[centre] - (c0 + tc * (c1 + tc * c2));
  // The quadratic's t^2 term is the bias left in the window (z = b tau^2 / 2,
  // tau = (t + 1) span / 2): with the mean of the running estimate removed
  // from the ring, the window's bias for the real-time chains.
  double mean_bias = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean_bias += at(i).bias;
  window_bias_ = mean_bias / static_cast<double>(n) + 8.0 * c2 / (span * span);
  have_window_bias_ = true;
  return detrended;
}

void HeaveFilter::fitToDelayed(double delayed_heave) {
  if (options_.fit_time_constant <= 0.0 || !output_.valid) return;
  // The fit needs the states to mean the same thing for its whole memory:
  // the adaptive cut-off stops moving at the first delayed heave, and only
  // blocks after that are paired.
  if (frozen_cutoff_ <= 0.0) {
    frozen_cutoff_ = cutoff(0.0);
    freeze_block_ = blocks_;
  }
  // The centre block, (n - 1) / 2, closed this many blocks before the newest.
  const std::size_t back = (ring_.size() - 1) - (ring_.size() - 1) / 2;
  if (blocks_ < back + 1) return;
  if (blocks_ - 1 - back < freeze_block_) return;
  const Snapshot& snap = snapshots_[(blocks_ - 1 - back) % snapshots_.size()];
  const double decay = std::exp(-kDecimatedStep / options_.fit_time_constant);
  const double y = delayed_heave - snap.q[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) fit_m_[i][j] = decay * fit_m_[i][j] + snap.q[i] * snap.q[j];
    fit_b_[i] = decay * fit_b_[i] + snap.q[i] * y;
  }
  fit_time_ += kDecimatedStep;
  if (fit_time_ < kMinFitTime) return;
  // Ridge towards the blend: strong while few waves have been seen, then a
  // small fixed share of each diagonal (it keeps the 3 x 3 system regular
  // when the states are nearly collinear).
  double prior[3];
  blendCoefficients(cutoff(options_.heave_cutoff_freq), prior);
  const double ridge = std::max(kMinRidge, kPriorTime / fit_time_);
  double m[3][3], b[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[i][j] = fit_m_[i][j];
    m[i][i] += ridge * fit_m_[i][i];
    b[i] = fit_b_[i] + ridge * fit_m_[i][i] * prior[i];
  }
  const auto det3 = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double d = det3(m);
  if (!(std::abs(d) > 0.0) || !std::isfinite(d)) return;
  double g[3];
  for (int k = 0; k < 3; ++k) {
    double mk[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) mk[i][j] = j == k ? b[i] : m[i][j];
    g[k] = det3(mk) / d;
  }
  if (!std::isfinite(g[0]) || !std::isfinite(g[1]) || !std::isfinite(g[2])) return;
  g_[0] = g[0];
  g_[1] = g[1];
  g_[2] = g[2];
  fitted_ = true;
}

}  // namespace vn::nav
