#include "vn/nav/heave_delayed_wiener.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace vn::nav {
namespace {

constexpr double kPi = 3.141592653589793;
// Periodogram bins (of the FFT, twice the window) averaged each side by a
// triangular kernel: the Hann main lobe is +-4 such bins wide already.
constexpr int kSmoothBins = 3;
// Share of each half of the band-pass in the cosine roll-off to zero: 1 is
// a Hann taper over the whole window (measured against a Tukey 0.3 on the
// ship seas: 3 m / 14 s 1.54 against 2.25 cm, 5 m / 20 s 1.53 against
// 5.3 cm; the same on the short seas).
constexpr double kEdgeTaper = 1.0;
// The Wiener gain is widened to the largest within +-kDilateBins FFT bins
// and then smoothed by a triangle of +-kGainSmoothBins (0.03 rad/s a bin at
// 50 s delay); 2 and 2 measured best of 1-5 on the ship seas.
constexpr int kDilateBins = 2, kGainSmoothBins = 2;
// The band where the white-noise level is read (share of the Nyquist frequency).
constexpr double kNoiseBandLow = 0.6, kNoiseBandHigh = 0.95;
// The noise is subtracted this many times over: a smoothed periodogram of
// noise alone scatters about its mean (about 7 degrees of freedom), and
// 1 - noise / P would pass up to half of it where the window holds no sea;
// above three times the noise it is signal at 99.7 %.
constexpr double kOverSubtraction = 3.0;

}  // namespace

void DelayedWiener::configure(std::size_t window, const DelayedWienerOptions& options) {
  options_ = options;
  window_ = std::max<std::size_t>(5, window | 1);
  half_ = (window_ - 1) / 2;
  fft_size_ = 2 * std::bit_ceil(window_);
  samples_.assign(2 * window_, 0.0);
  weights_.assign(window_, 0.0);
  band_.assign(half_ + 1, 0.0);
  time_.assign(fft_size_, 0.0);
  spectrum_of_.assign(fft_size_, 0.0);
  forward();  // makes Eigen's plan (twiddles, factors) for this size now, not in a design
  spectrum_.assign(fft_size_ / 2 + 1, 0.0);
  smoothed_.assign(fft_size_ / 2 + 1, 0.0);
  hann_.resize(window_);
  detrended_.assign(window_, 0.0);
  for (std::size_t i = 0; i < window_; ++i) {
    const double s = std::sin(kPi * static_cast<double>(i) / static_cast<double>(window_ - 1));
    hann_[i] = s * s;
  }
  edge_taper_.resize(half_ + 1);
  const double flat = (1.0 - kEdgeTaper) * static_cast<double>(half_);
  for (std::size_t k = 0; k <= half_; ++k) {
    const double x = static_cast<double>(k);
    edge_taper_[k] =
        x <= flat ? 1.0 : 0.5 * (1.0 + std::cos(kPi * (x - flat) / (static_cast<double>(half_) + 1.0 - flat)));
  }
  reset();
}

void DelayedWiener::reset() {
  std::fill(samples_.begin(), samples_.end(), 0.0);
  std::fill(weights_.begin(), weights_.end(), 0.0);
  head_ = count_ = since_design_ = 0;
  designed_ = false;
}

void DelayedWiener::push(double accel) {
  // The newest sample goes to the end of the contiguous view: position
  // head_ + window_ - 1 (and its twin window_ earlier), then the view moves on.
  const std::size_t slot = head_;
  samples_[slot] = samples_[slot + window_] = accel;
  head_ = (head_ + 1) % window_;
  count_ = std::min(count_ + 1, window_);
  if (!full()) return;
  if (!designed_ || ++since_design_ >= options_.redesign_samples) {
    design();
    since_design_ = 0;
    designed_ = true;
  }
}

double DelayedWiener::centre() const {
  if (!designed_) return 0.0;
  const double* x = samples_.data() + head_;  // oldest first
  double z = 0.0;
  for (std::size_t i = 0; i < window_; ++i) z += weights_[i] * x[i];
  return z;
}

double DelayedWiener::response(double omega) const {
  // Real part about the centre sample (the imaginary part is the weights'
  // asymmetry, zero for the ideal double integration of a sine).
  double r = 0.0;
  for (std::size_t i = 0; i < window_; ++i)
    r += weights_[i] * std::cos(omega * options_.step * (static_cast<double>(i) - static_cast<double>(half_)));
  return r;
}

void DelayedWiener::forward() {
  fft_.fwd(spectrum_of_.data(), time_.data(), static_cast<Eigen::Index>(fft_size_));
}

void DelayedWiener::periodogram(const double* x, int power, double* out) {
  // One-sided power spectral density, (m/s^2)^2 / Hz, of the window tapered
  // by hann^power (its weighted line removed before).
  double sw2 = 0.0;
  for (std::size_t i = 0; i < window_; ++i) {
    const double w = power == 1 ? hann_[i] : hann_[i] * hann_[i];
    time_[i] = w * x[i];
    sw2 += w * w;
  }
  std::fill(time_.begin() + static_cast<std::ptrdiff_t>(window_), time_.end(), 0.0);
  forward();
  const double scale = 2.0 * options_.step / sw2;
  for (std::size_t m = 0; m <= fft_size_ / 2; ++m) out[m] = scale * std::norm(spectrum_of_[m]);
}

void DelayedWiener::design() {
  const double* x = samples_.data() + head_;
  const double h = options_.step;
  // The Hann-weighted least-squares line (a bias and its drift) comes out
  // first: tapered, it would leak into the lowest bins and read as signal.
  double sw = 0.0, swx = 0.0, swt2 = 0.0, swtx = 0.0;
  for (std::size_t i = 0; i < window_; ++i) {
    const double t = static_cast<double>(i) - static_cast<double>(half_);
    sw += hann_[i];
    swx += hann_[i] * x[i];
    swt2 += hann_[i] * t * t;
    swtx += hann_[i] * t * x[i];
  }
  const double mean = swx / sw, slope = swtx / swt2;
  for (std::size_t i = 0; i < window_; ++i)
    detrended_[i] = x[i] - mean - slope * (static_cast<double>(i) - static_cast<double>(half_));
  // Two periodograms, the lower of them per bin: Hann resolves the band's
  // edges (main lobe +-2 bins of the window) but leaks at -18 dB/octave, so
  // a sea 1e6 above the noise reads as signal everywhere below it; Hann^2
  // leaks at -30 dB/octave (-92 dB 10 bins away) with a main lobe of +-3.
  periodogram(detrended_.data(), 1, spectrum_.data());
  const std::size_t bins = fft_size_ / 2;
  // The white-noise level: the configured density or what the band above
  // any sea shows (Hann: the minimum of two would read low), whichever is higher.
  double floor_sum = 0.0;
  std::size_t floor_n = 0;
  for (auto m = static_cast<std::size_t>(kNoiseBandLow * static_cast<double>(bins));
       m <= static_cast<std::size_t>(kNoiseBandHigh * static_cast<double>(bins)); ++m) {
    floor_sum += spectrum_[m];
    ++floor_n;
  }
  const double white = std::max(2.0 * options_.noise_density * options_.noise_density,
                                floor_n ? floor_sum / static_cast<double>(floor_n) : 0.0);
  periodogram(detrended_.data(), 2, smoothed_.data());
  for (std::size_t m = 0; m <= bins; ++m) spectrum_[m] = std::min(spectrum_[m], smoothed_[m]);
  for (std::size_t m = 0; m <= bins; ++m) {
    double s = 0.0, wsum = 0.0;
    for (int j = -kSmoothBins; j <= kSmoothBins; ++j) {
      const auto idx = static_cast<std::ptrdiff_t>(m) + j;
      const std::size_t at = static_cast<std::size_t>(
          std::min<std::ptrdiff_t>(std::abs(idx), static_cast<std::ptrdiff_t>(bins)));
      const double w = static_cast<double>(kSmoothBins + 1 - std::abs(j));
      s += w * spectrum_[at];
      wsum += w;
    }
    smoothed_[m] = s / wsum;
  }
  const double walk = 2.0 * options_.bias_walk * options_.bias_walk;
  const double wc = options_.cutoff_freq;
  // C(w) on the FFT grid, even in w, as the real input of the inverse transform.
  const double dw = 2.0 * kPi / (static_cast<double>(fft_size_) * h);
  // The Wiener gain per bin, then widened (the largest within +-kDilateBins)
  // and smoothed (+-kGainSmoothBins): the weights are 2 x delay long, so
  // their response is the ideal one seen through the taper's main lobe; a
  // gain that is 1 only on the signal's own bins, with steep edges, comes
  // out low there and rings (a 1 m 6 s sine: 12 mm at the centre).
  for (std::size_t m = 0; m <= bins; ++m) {
    const double w = dw * static_cast<double>(m);
    const double noise = m == 0 ? 1e300 : white + walk / (w * w);
    spectrum_[m] = std::max(0.0, 1.0 - kOverSubtraction * noise / std::max(smoothed_[m], 1e-300));
  }
  const auto clampBin = [bins](std::ptrdiff_t i) {
    return static_cast<std::size_t>(std::min<std::ptrdiff_t>(std::abs(i), static_cast<std::ptrdiff_t>(bins)));
  };
  for (std::size_t m = 0; m <= bins; ++m) {
    double g = 0.0;
    for (int j = -kDilateBins; j <= kDilateBins; ++j)
      g = std::max(g, spectrum_[clampBin(static_cast<std::ptrdiff_t>(m) + j)]);
    smoothed_[m] = g;
  }
  for (std::size_t m = 0; m <= bins; ++m) {
    double g = 0.0, wsum = 0.0;
    for (int j = -kGainSmoothBins; j <= kGainSmoothBins; ++j) {
      const double w = static_cast<double>(kGainSmoothBins + 1 - std::abs(j));
      g += w * smoothed_[clampBin(static_cast<std::ptrdiff_t>(m) + j)];
      wsum += w;
    }
    spectrum_[m] = g / wsum;
  }
  // The band-pass B = G HP (dimensionless, at most 1) on the FFT grid, even
  // in w, as the real input of the inverse transform.  It is applied to the
  // double integral of the window, not folded into -1/w^2 first: truncated to
  // the window, the weights' response is the ideal one smeared by the taper's
  // sidelobes, and -B/w^2 (25 s^2 at 0.2 rad/s) smeared onto a 15 s sea at
  // 0.42 rad/s (5.7 s^2) was 5 cm wrong on a 1 m sine; B's own values are <= 1.
  time_[0] = 0.0;
  for (std::size_t m = 1; m <= bins; ++m) {
    const double w = dw * static_cast<double>(m);
    const double r = wc / w, r2 = r * r, r4 = r2 * r2;
    const double high_pass = 1.0 / std::sqrt(1.0 + r4 * r4);
    const double half_angle = 0.5 * w * h;
    const double block_mean = std::sin(half_angle) / half_angle;
    time_[m] = spectrum_[m] * high_pass / block_mean;
  }
  for (std::size_t m = 1; m < bins; ++m) time_[fft_size_ - m] = time_[m];
  forward();  // even and real: the forward transform is the inverse (times n)
  // b, symmetric about the centre sample, tapered, then made blind to
  // 1 and tau^2 (and tau, tau^3 by symmetry): the double integral's unknown
  // start heave and rate, a constant bias and its linear drift.
  double s0 = 0.0, s2 = 0.0, s4 = 0.0, sb = 0.0, sb2 = 0.0;
  for (std::size_t k = 0; k <= half_; ++k) {
    const double b = edge_taper_[k] * spectrum_of_[k].real() / static_cast<double>(fft_size_);
    band_[k] = b;
    const double twice = k == 0 ? 1.0 : 2.0, k2 = static_cast<double>(k) * static_cast<double>(k);
    const double t = edge_taper_[k];
    s0 += twice * t;
    s2 += twice * t * k2;
    s4 += twice * t * k2 * k2;
    sb += twice * b;
    sb2 += twice * b * k2;
  }
  // b -= taper (alpha + beta k^2) with sum b = sum b k^2 = 0.
  const double det = s0 * s4 - s2 * s2;
  const double alpha = (sb * s4 - sb2 * s2) / det, beta = (s0 * sb2 - s2 * sb) / det;
  for (std::size_t k = 0; k <= half_; ++k) {
    const double k2 = static_cast<double>(k) * static_cast<double>(k);
    band_[k] -= edge_taper_[k] * (alpha + beta * k2);
  }
  // The delayed heave is b . Z a, Z the trapezoidal double integration of the
  // window from its first sample; as weights on a: c = Z^T b = T^T T^T b,
  // (T^T y)_j = h sum_(i > j) y_i + h / 2 y_j (h / 2 sum_(i > 0) y_i at j = 0).
  for (std::size_t i = 0; i < window_; ++i)
    weights_[i] = band_[i >= half_ ? i - half_ : half_ - i];
  for (int pass = 0; pass < 2; ++pass) {
    double suffix = 0.0;
    for (std::size_t j = window_; j-- > 0;) {
      const double y = weights_[j];
      weights_[j] = j == 0 ? 0.5 * h * suffix : h * suffix + 0.5 * h * y;
      suffix += y;
    }
  }
}

}  // namespace vn::nav
