// The delayed heave as a Wiener smoother over the delay window.
//
// The window holds the decimated vertical acceleration a = z'' + n + b (n the
// accelerometer's white noise, b its slowly wandering bias).  The heave at
// the window's centre is a zero-phase band-pass B applied to the window's
// trapezoidal double integral,
//   z_c = sum_k b_k Z(a)_(c + k),   B(w) = G(w) HP(w) <= 1,
// folded into one weight vector on a (a dot product per sample).  G is the
// Wiener gain S_wave / (S_wave + S_noise) of the non-causal smoother, from
// the window's own spectrum P = S_wave + S_noise (the lower, per bin, of a
// Hann and a Hann^2 periodogram of the window with its weighted line
// removed): G = 1 - 3 S_noise / P, at least 0, widened and smoothed by a few
// bins so the truncated weights reproduce 1 on the signal's bins.  S_noise is
// the accelerometer's white noise (noise_density, or the level the spectrum
// shows at 6-9.5 Hz where no sea has power, if higher) plus the bias random
// walk's 2 q^2 / w^2.  So the double-integrated noise outside the wave band,
// which a double integration with a detrend passes from ~0.06 rad/s up (the
// floor of the small short seas), is rejected, and inside the band
// (signal-to-noise 1e4-1e6 for any sea the tracker accepts) the weighting is
// the double integration.  HP is a fourth-order Butterworth high-pass
// magnitude at register 116's DelayedHeaveCutoffFreq, 1 / sqrt(1 + (w_c / w)^8):
// the delayed heave filter's cut-off (-3 dB there).  The block mean's
// sinc(w h / 2) is divided out.  b is Hann-tapered to the window and made
// blind to 1 and tau^2 about the centre (tau and tau^3 by symmetry): the
// double integral's unknown start heave and rate, a constant bias and its
// linear drift contribute nothing.  The weights are re-derived every
// `redesign_samples` samples (three FFTs of twice the window, O(n) else).
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

#include <unsupported/Eigen/FFT>

namespace vn::nav {

struct DelayedWienerOptions {
  double step = 0.05;               // s between window samples (the decimated rate)
  // m/s^2/sqrt(Hz), white; the sample sigma is density / sqrt(step), the
  // convention of HeaveOptions::accel_noise_density and vn-sim.
  double noise_density = 1.37e-3;
  double bias_walk = 1e-4;          // m/s^2/sqrt(s), of the bias
  double cutoff_freq = 0.08;        // rad/s, -3 dB of the high-pass (register 116)
  std::size_t redesign_samples = 100;  // samples between re-derivations of the weights (5 s)
};

class DelayedWiener {
 public:
  // `window` samples (odd, >= 5; the estimate is at the centre one).  All
  // buffers are allocated here; nothing allocates afterwards.
  void configure(std::size_t window, const DelayedWienerOptions& options);
  void reset();
  // One sample; when the window is full the weights are (re-)derived at once
  // and then every redesign_samples samples.
  void push(double accel);
  bool full() const { return count_ == window_; }
  // The estimate at the centre sample [m, the double integral's sign]; 0
  // until the window is full.
  double centre() const;
  // The designed filter's frequency response at w [rad/s] (s^2), for tests.
  double response(double omega) const;

 private:
  void design();
  void periodogram(const double* x, int power, double* out);  // into out[0 .. fft_size_ / 2]
  void forward();  // spectrum_of_ = the DFT of time_, size fft_size_

  DelayedWienerOptions options_;
  std::size_t window_ = 0, half_ = 0, fft_size_ = 0;
  // The window twice over (each sample written at i and i + window), so the
  // newest `window_` samples are always contiguous from head_.
  std::vector<double> samples_;
  std::size_t head_ = 0, count_ = 0, since_design_ = 0;
  bool designed_ = false;
  std::vector<double> weights_;  // c on the window, oldest first
  std::vector<double> band_;     // b_0 .. b_half, the band-pass on the double integral
  // Design work: Eigen's FFT (its plan for fft_size_ is made in configure(),
  // so a design allocates nothing), its buffers, periodogram, tapers.
  Eigen::FFT<double> fft_;
  std::vector<std::complex<double>> time_, spectrum_of_;
  std::vector<double> spectrum_, smoothed_, hann_, edge_taper_, detrended_;
};

}  // namespace vn::nav
