// Heave: the vertical displacement of a vessel from its mean surface, from the
// vertical linear acceleration (attitude-resolved specific force with gravity
// removed), positive down.  A real-time (causal) estimate with its rate and
// the tracked dominant wave period, and a delayed (non-causal, about 50 s)
// estimate that is more accurate, each with the device time it refers to.
// Parameters are those of the Heave Configuration register (116).
//
// Real time, default (realtime_kalman = 1): the oscillator Kalman filter of
// heave_wave_kalman.h on a wave model whose frequency and width follow the
// spectral moments of the delayed heave (see the options below), stepped
// once per ~10 ms of samples on their mean acceleration (1:1 up to 100 Hz),
// its heave carried forward on its rate and acceleration to each sample in
// between (the output is per sample, stamped with its time).  With
// realtime_kalman = 0, or a fixed heave_cutoff_freq (register 116):
// Real time: the bias-removed acceleration drives one fifth-order chain
// X = a / (s + w_c)^5; the heave is a fixed-pole filter on it,
//   heave = N(s) X,  N(s) = s^3 + c2 s^2 + c1 s + c0,
// exact double integration above the wave band (the s^3 term) and bounded
// below it.  By default N is the complementary blend of the double
// integration, high-passed by F = s^3 (s^2 + 5 w_c s + 10 w_c^2) / (s + w_c)^5,
// with the wave model a = -w0^2 z through 1 - F, which is exact at w0 and
// errs by (1 - F)(w^2 / w0^2 - 1) ~ 10 (w_c / w)^3 |...| elsewhere (the
// fourth-order chain before it: 6 (w_c / w)^2, 7 % at w_c = 0.11 w0).
// w0 tracks the zero-crossing period of the estimate.  The adaptive w_c is
// a ratio of w0 that grows for small and long seas (distortion ~ A r^3
// against noise ~ w_c^-1.5, least at r^9 ~ 1 / (A^2 w0^3)); it follows that
// target with a 60 s lag, since every change of w_c is a transient through
// the slow chain (register 116's fixed cut-offs override it).
// Optionally (fit_time_constant > 0; off by default, measured worse on the
// ship seas: it copies the delayed heave's own errors and the chain's
// transients) c0..c2 are fitted by least squares to the delayed heave of the
// same 20 Hz blocks, with the blend as the fit's prior (ridge).
// The bias is removed before the chain: a running mean at first, then the
// bias the delayed window's detrend finds (a bias left in the chain would
// ring through the slow (s + w_c)^5 transient at every retune of w_c).
// Delayed (delayed_wiener = 1, default, session 6): the mean-removed
// acceleration, decimated to 20 Hz, over a window of 2 x delay seconds, goes
// through the Wiener smoother of heave_delayed_wiener.h (the double
// integration weighted by the window's own signal-to-noise ratio, frequency
// by frequency); the value at the window centre is the delayed heave (zero
// phase).  Register 116's DelayedHeaveCutoffFreq is that filter's high-pass
// cut-off (-3 dB).  With delayed_wiener = 0 (sessions 3-5): the window is
// integrated twice and detrended by a Hann-tapered least-squares quadratic
// (the unknown initial heave, rate and residual bias), the cut-off set by
// the window alone (about 2 pi / (2 delay)); DelayedHeaveCutoffFreq unused.
// The detrend's quadratic also gives the real-time chain its bias, so it is
// still computed when the chain runs.
#pragma once
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vn/nav/boxcar.h"
#include "vn/nav/heave_delayed_wiener.h"
#include "vn/nav/heave_spectrum_fit.h"
#include "vn/nav/heave_wave_kalman.h"
#include "vn/nav/status.h"

namespace vn::nav {

struct HeaveOptions {
  // Register 116 (Heave Basic Configuration), factory default
  // 0.0, 0.05, 20.0, 0.05, 0.08, 0.0, 0.0.
  // s: wave period the real-time filter starts with.  The device's factory
  // value 0 turns heave off; 0 does the same here (output never valid).  The
  // default is the manual's recommended 5.0, since a HeaveFilter exists to run.
  double initial_wave_period = 5.0;
  double initial_wave_amplitude = 0.05;   // m, amplitude assumed at start
  double max_wave_period = 20.0;          // s, longest period the tracker accepts
  double min_wave_amplitude = 0.05;       // m, smaller oscillations do not retune the period
  double delayed_heave_cutoff_freq = 0.08;  // rad/s, -3 dB of the delayed heave's high-pass (see above)
  double heave_cutoff_freq = 0.0;         // rad/s, fixed real-time cut-off; 0: adaptive
  double heave_rate_cutoff_freq = 0.0;    // rad/s, fixed cut-off for the rate; 0: adaptive
  // Not in register 116: the manual's "50 seconds old".
  double delay = 50.0;                    // s, of the delayed heave
  // Delayed design: 1 the Wiener smoother (heave_delayed_wiener.h), 0 the
  // quadratic detrend of the double integral (sessions 3-5).
  double delayed_wiener = 1.0;
  // Adaptive cut-off = ratio * w0 with ratio = adaptive_cutoff_ratio (A^2 w0^3)^(-1/9)
  // (A the RMS heave in m, w0 in rad/s; within [0.1, 0.5]), never below min_cutoff_freq
  // (below it accelerometer noise, double integrated, dominates).
  double adaptive_cutoff_ratio = 0.18;  // at 1 m RMS heave and w0 = 1 rad/s; scaled by (A^2 w0^3)^(-1/9)
  double min_cutoff_freq = 0.06;          // rad/s
  double bias_time_constant = 200.0;      // s, of the acceleration mean removed as bias
  // s, memory of the least-squares fit of the real-time filter to the delayed
  // heave; 0 keeps the blend at the tracked period.
  double fit_time_constant = 0.0;
  // Real-time design.  1: the oscillator Kalman filter (heave_wave_kalman.h)
  // on a wave model at the tracked frequency; 0: the complementary chain
  // above.  A fixed heave_cutoff_freq (register 116) always selects the
  // chain at that cut-off, so the register's field keeps its meaning.
  double realtime_kalman = 1.0;
  // The wave model: natural frequency = wave_frequency_ratio * sqrt(m2 / m0),
  // the zero-crossing frequency of the delayed heave (of the real-time heave
  // before the delayed one exists), and the spread of the two resonators
  // about it (heave_wave_kalman.h).
  double wave_frequency_ratio = 1.0;
  // Each resonator's damping is wave_damping_per_width * eps (within
  // [0.05, 0.5]), eps = sqrt(1 - m2^2 / (m0 m4)) the spectral width of the
  // same heave: narrow for a swell (a sine: 0), 0.63 for the sim's JONSWAP.
  double wave_damping_per_width = 0.4;
  double wave_model_spread = 0.0;
  // Zeros at s = 0 in the model (heave_wave_kalman.h): 1, 2 or 3 (session 6:
  // 3, power falling as w^6 below the band; better than 2 in all 8 ship seas).
  double wave_model_zeros = 3.0;
  double moment_time_constant = 100.0;  // s, memory of the spectral moments m0, m2
  // 1: once 60 s of delayed heave exist, the wave model is the two-section
  // model fitted to its spectrum every 10 s (heave_spectrum_fit.h: a peak
  // and a tail section, frequencies, dampings and variances from the data);
  // the moments above give it only before that.  0: always the one section
  // from the moments.  Off by default (lead, session 6): on a land drive
  // (no sea; `scripts/demo`'s log offline) the fitted model drove the
  // real-time heave to 719 m (RMS 22 m) against 10.9 m (RMS 3.1 m) without
  // it, and on the ship seas it bought 0.16 cm on 3 m / 14 s only.
  double wave_model_fit = 0.0;
  // 1: once the delayed heave's moments are in use, a sea as wide as JONSWAP
  // (width eps >= 0.6) gets a two-section model in JONSWAP's proportions
  // about the zero-crossing frequency wz: a peak section at 0.784 wz
  // (damping 0.115, 67 % of the variance) and a tail one at 1.228 wz
  // (damping 0.25).  Those are the sections that gave the least predicted
  // real-time error through the steady-state filter (white noise and the
  // in-run bias included) on vn-sim's JONSWAP (gamma 3.3) seas: the same in
  // units of the peak frequency wp (0.97 wp and 1.52 wp) for Tp 4, 8, 14 and
  // 20 s, and wz = 1.238 wp for that spectrum.  A narrower sea moves
  // linearly to the one-section model above (reached at eps <= 0.4; a sine's
  // delayed heave measures 0-0.34, the ship seas 0.49-0.72), so a swell or a
  // sine keeps its model.  While two sections are in use, a re-derived model
  // that moved no parameter by 2 % keeps its gain (a 13-state Riccati solve).
  // 0: always the one section (session 6).
  double wave_model_shape = 1.0;
  // 1: no sea is declared while most of the delayed heave's variance lies at
  // periods beyond twice max_wave_period (a fourth-order low-pass at
  // 0.5 x 2 pi / max_wave_period: a land vehicle's terrain, which the
  // real-time filter would follow as metres of heave); then the real-time
  // heave is held at 0 and reported not valid.  The share over the last
  // 100 s of delayed heave: above 0.25 declares no sea, below 0.03 a sea
  // again (measured: the 8 ship seas <= 0.015; vn-sim drives mostly 0.15-0.7,
  // but some dip below 0.03 on a stretch and count as a sea again there).
  // Until 100 s of delayed heave exist (150 s after a start), a sea.
  // 0: always a sea.
  double sea_detection = 1.0;
  double accel_noise_density = 1.37e-3;  // m/s^2/sqrt(Hz), white (VN-200: 0.14 mg/sqrt(Hz))
  double accel_bias_walk = 1e-4;         // m/s^2/sqrt(s), the bias state's random walk
};

// Reads the `heave` mapping (unknown keys are an error naming the key).
Result<HeaveOptions> heaveOptionsFromYaml(const YAML::Node& node);
Status validate(const HeaveOptions& options);

struct HeaveOutput {
  bool valid = false;          // false while the filter initialises
  double time = 0.0;           // s, device time of the newest sample
  double heave = 0.0;          // m, positive down
  double heave_rate = 0.0;     // m/s, positive down
  double wave_period = 0.0;    // s, tracked dominant period; 0 while unknown
  bool has_delayed = false;    // false until the delay line has filled
  double delayed_time = 0.0;   // s, device time the delayed heave refers to
  double delayed_heave = 0.0;  // m, positive down
  // false while the delayed heave shows no sea (see HeaveOptions::sea_detection):
  // the real-time heave and rate are then held at 0 and `valid` is false.
  bool sea = true;
};

class HeaveFilter {
 public:
  explicit HeaveFilter(const HeaveOptions& options);
  // One sample: `accel_down` is the linear acceleration along NED down
  // (gravity removed) [m/s^2] at device time `time` [s], `dt` since the last.
  // Allocation-free after construction.  Non-finite input, dt <= 0 or a time
  // going backwards is ignored; a gap longer than 1 s restarts the filter.
  void update(double time, double dt, double accel_down);
  void reset();
  const HeaveOutput& output() const { return output_; }

 private:
  // One fifth-order chain X = a / (s + w)^5: X and its first four derivatives.
  struct Chain {
    double x[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
  };
  // The real-time filter's state at a block centre, normalised to metres
  // (q_k = x_k w_c^(3 - k)), kept until the delayed heave of that block exists.
  struct Snapshot {
    double q[4] = {0.0, 0.0, 0.0, 0.0};
  };
  double cutoff(double fixed) const;
  double targetCutoff() const;
  // The real-time designs, per sample: the oscillator filter (stepped every
  // ~10 ms of samples, the output carried between steps) or the chain.
  void updateKalman(double time, double dt, double accel_down);
  void updateChain(double time, double dt, double accel_down);
  double chainInput(double accel_down) const;
  static void stepChain(Chain& c, double w, double dt, double raw);
  double rateChain(double dt, double accel_down, double wr);  // the rate on its own cut-off
  void trackPeriod(double time, double heave);
  void pushDelayed(double time, double accel, double bias);
  void computeDelayed();
  double detrendDelayed();  // the quadratic detrend's centre value; sets window_bias_
  void fitToDelayed(double delayed_heave);
  void blendCoefficients(double w, double g[3]) const;
  bool useKalman() const;
  WaveModel waveModel() const;
  double zeroCrossingFrequency() const;
  void recordDelayedForFit();
  void updateMoments(double dt, double z, double rate, double accel);
  void updateSeaDetection(double step);

  HeaveOptions options_;
  HeaveOutput output_;
  bool enabled_ = true;
  bool started_ = false;
  double last_time_ = 0.0;
  double elapsed_ = 0.0;        // s since (re)start
  double bias_ = 0.0;           // m/s^2, running mean of the input
  Chain heave_chain_, rate_chain_;
  double omega0_ = 0.0;         // rad/s, tracked wave frequency
  double adaptive_cutoff_ = 0.0;  // rad/s, following targetCutoff()
  double heave_ms_ = 0.0;         // m^2, mean square of the real-time heave
  // Zero-crossing tracker (downward crossings of the real-time heave).
  double last_crossing_ = -1.0;
  double peak_ = 0.0;           // m, largest |heave| since the last crossing
  bool was_positive_ = false;
  // Delayed heave: decimated samples in a ring, and work buffers.
  struct Block {
    double time = 0.0;   // s, centre of the block
    double accel = 0.0;  // m/s^2, its mean-removed mean acceleration
    double bias = 0.0;   // m/s^2, the running mean removed from it
  };
  double block_sum_ = 0.0, block_time_ = 0.0, block_bias_ = 0.0;
  double window_bias_ = 0.0;      // m/s^2, bias from the last delayed window
  bool have_window_bias_ = false;
  std::vector<Block> ring_;     // decimated mean-removed acceleration
  std::size_t ring_head_ = 0, ring_count_ = 0;
  std::vector<double> work_;
  DelayedWiener wiener_;        // the default delayed design, on the same blocks
  // Fit of the real-time coefficients g (normalised c) to the delayed heave.
  std::vector<Snapshot> snapshots_;  // by block number modulo its size
  std::size_t blocks_ = 0;           // blocks closed since (re)start
  bool snapshot_taken_ = false;      // for the block being accumulated
  double fit_m_[3][3] = {};          // exponentially weighted sum of q q^T
  double fit_b_[3] = {};             // ... of q (delayed heave - q3)
  double fit_time_ = 0.0;            // s of pairs accumulated
  double g_[3] = {0.0, 0.0, 0.0};    // coefficients in use (on q0, q1, q2)
  bool fitted_ = false;
  double frozen_cutoff_ = 0.0;       // rad/s, adaptive cut-off held for the fit; 0: moving
  std::size_t freeze_block_ = 0;     // first block whose snapshot used it
  // Oscillator Kalman filter and the spectral moments its model follows.
  WaveKalman kalman_;
  double step_sum_ = 0.0, step_dt_ = 0.0;  // the step being accumulated: sum of a dt, of dt
  // The last step: its sample's time, and the filter's heave, rate and wave
  // acceleration there (the output between steps is carried from them).
  double step_time_ = 0.0, step_heave_ = 0.0, step_rate_ = 0.0, step_accel_ = 0.0;
  double m0_ = 0.0, m2_ = 0.0, m4_ = 0.0;  // mean squares of heave, rate, acceleration
  double moment_time_ = 0.0;         // s accumulated in m0_, m2_
  bool moments_from_delayed_ = false;
  double delayed_moment_time_ = 0.0;  // s of delayed heave accumulated
  double dm0_ = 0.0, dm2_ = 0.0, dm4_ = 0.0;  // the delayed heave's moments
  double last_delayed_ = 0.0, last_delayed_rate_ = 0.0;
  int delayed_history_ = 0;           // delayed values seen (0, 1, 2+)
  // The delayed heave's recent record (a ring, 20 Hz) and the wave model
  // fitted to its spectrum.
  std::vector<double> fit_record_, fit_work_;
  std::size_t fit_head_ = 0, fit_count_ = 0;
  double fit_record_time_ = -1.0;     // delayed time of the newest recorded value
  HeaveSpectrumFitter fitter_{0};
  HeaveSpectrumFit fit_;
  bool have_fit_ = false;
  // Sea detection: the delayed heave through two second-order low-pass
  // sections (x, x' each); the mean squares of the result and of the
  // delayed heave over the last 100 s.
  double long_x_[4] = {0.0, 0.0, 0.0, 0.0};
  Boxcar<2> sea_power_;  // (low-passed^2, delayed heave^2), m^2
};

}  // namespace vn::nav
