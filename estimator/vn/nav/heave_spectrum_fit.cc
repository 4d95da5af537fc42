#include "vn/nav/heave_spectrum_fit.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "vn/nav/heave_wave_kalman.h"

namespace vn::nav {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr int kParams = 6;  // per section: ln omega, ln damping, ln intensity
constexpr int kGrid = HeaveSpectrumFitter::kFrequencies;
constexpr double kFloor = 1e-3;  // of the spectrum's peak, added to both sides of the log residual
constexpr int kMaxIterations = 60;

using Params = Eigen::Matrix<double, kParams, 1>;
using Residuals = Eigen::Matrix<double, kGrid, 1>;

struct Problem {
  double w[kGrid];
  double log_target[kGrid];
  double floor = 0.0;
  double lo[kParams], hi[kParams];
  int zeros = 2;
};

void clampParams(const Problem& p, Params& t) {
  for (int i = 0; i < kParams; ++i) t(i) = std::clamp(t(i), p.lo[i], p.hi[i]);
}

Residuals residuals(const Problem& p, const Params& t) {
  Residuals r;
  const double w1 = std::exp(t(0)), z1 = std::exp(t(1)), q1 = std::exp(t(2));
  const double w2 = std::exp(t(3)), z2 = std::exp(t(4)), q2 = std::exp(t(5));
  for (int j = 0; j < kGrid; ++j) {
    const double s = q1 * waveSectionSpectrum(p.w[j], w1, z1, p.zeros) +
                     q2 * waveSectionSpectrum(p.w[j], w2, z2, p.zeros);
    r(j) = std::log(s + p.floor) - p.log_target[j];
  }
  return r;
}

// Levenberg-Marquardt from `t`; returns the cost (half the sum of squares).
double levenbergMarquardt(const Problem& p, Params& t) {
  clampParams(p, t);
  Residuals r = residuals(p, t);
  double cost = 0.5 * r.squaredNorm();
  double lambda = 1e-3;
  for (int it = 0; it < kMaxIterations; ++it) {
    Eigen::Matrix<double, kGrid, kParams> jac;
    for (int i = 0; i < kParams; ++i) {
      Params tp = t;
      const double h = 1e-6 * std::max(1.0, std::abs(t(i)));
      tp(i) += h;
      jac.col(i) = (residuals(p, tp) - r) / h;
    }
    const Eigen::Matrix<double, kParams, kParams> jtj = jac.transpose() * jac;
    const Params g = jac.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix<double, kParams, kParams> a = jtj;
      for (int i = 0; i < kParams; ++i) a(i, i) += lambda * std::max(jtj(i, i), 1e-12);
      Params next = t - a.ldlt().solve(g);
      clampParams(p, next);
      const Residuals rn = residuals(p, next);
      const double cn = 0.5 * rn.squaredNorm();
      if (std::isfinite(cn) && cn < cost) {
        const double gain = cost - cn;
        t = next;
        r = rn;
        cost = cn;
        lambda = std::max(lambda / 3.0, 1e-9);
        improved = true;
        if (gain <= 1e-10 * cost) return cost;
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) break;
  }
  return cost;
}

double sectionVariance(double omega, double damping, int zeros) {
  WaveModel m;
  m.omega = omega;
  m.damping = damping;
  m.zeros = zeros;
  return std::pow(omega, 2 * zeros) * waveModelCovariance(m)(zeros, zeros);
}

}  // namespace

double waveSectionSpectrum(double w, double omega, double damping, int zeros) {
  const double re = omega * omega - w * w, im = 2.0 * damping * omega * w;
  const double d = re * re + im * im;
  // |w0^zeros (j w)^zeros / (D4(j w) (j w + w0)^(zeros - 1))|^2
  const double ow2 = (omega * w) * (omega * w), pole2 = w * w + omega * omega;
  double s = ow2 / (d * d);
  for (int k = 1; k < zeros; ++k) s *= ow2 / pole2;
  return s;
}

HeaveSpectrumFitter::HeaveSpectrumFitter(std::size_t max_samples)
    : forward_(max_samples, 0.0), backward_(max_samples, 0.0) {}

bool HeaveSpectrumFitter::fit(double* x, std::size_t n, double dt, double omega_z, double min_omega,
                              double max_omega, double min_damping, double max_damping,
                              const HeaveSpectrumFit* start, HeaveSpectrumFit& out) {
  if (!(omega_z > 0.0) || !(dt > 0.0) || n > forward_.size() || !(min_omega > 0.0) || !(max_omega > min_omega))
    return false;
  // The record's own mean square (mean removed) sets the level.
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += x[i];
  mean /= static_cast<double>(std::max<std::size_t>(n, 1));
  double ms = 0.0;
  for (std::size_t i = 0; i < n; ++i) ms += (x[i] - mean) * (x[i] - mean);
  ms /= static_cast<double>(std::max<std::size_t>(n, 1));
  // About ten samples per zero-crossing period, by block means.
  const double tz = 2.0 * kPi / omega_z;
  const std::size_t d = std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(0.1 * tz / dt)), 1, 64);
  const std::size_t m = n / d;
  if (m < 6 * kArOrder || !(ms > 0.0)) return false;
  const double step = static_cast<double>(d) * dt;
  const std::size_t skip = n - m * d;  // the oldest remainder
  for (std::size_t i = 0; i < m; ++i) {
    double s = 0.0;
    for (std::size_t k = 0; k < d; ++k) s += x[skip + i * d + k];
    x[i] = s / static_cast<double>(d) - mean;
  }
  // Burg: reflection coefficients from forward and backward prediction errors.
  double* f = forward_.data();
  double* b = backward_.data();
  double e = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    f[i] = b[i] = x[i];
    e += x[i] * x[i];
  }
  e /= static_cast<double>(m);
  double a[kArOrder + 1] = {1.0};
  for (int k = 1; k <= kArOrder; ++k) {
    const std::size_t kk = static_cast<std::size_t>(k);
    double num = 0.0, den = 0.0;
    for (std::size_t i = kk; i < m; ++i) {
      num += f[i] * b[i - 1];
      den += f[i] * f[i] + b[i - 1] * b[i - 1];
    }
    if (!(den > 0.0)) return false;
    const double refl = -2.0 * num / den;
    double prev[kArOrder + 1];
    std::copy(a, a + kArOrder + 1, prev);
    for (int i = 1; i < k; ++i) a[i] = prev[i] + refl * prev[k - i];
    a[k] = refl;
    for (std::size_t i = m - 1; i >= kk; --i) {
      const double fi = f[i];
      f[i] = fi + refl * b[i - 1];
      b[i] = b[i - 1] + refl * fi;
    }
    e *= 1.0 - refl * refl;
  }
  // The AR spectrum on the grid, the block mean's response divided out.
  Problem p;
  p.zeros = out.zeros;
  const double w_lo = std::max(0.35 * omega_z, 0.5 * min_omega);
  const double w_hi = std::min(3.0 * omega_z, 0.6 * kPi / step);
  if (!(w_hi > w_lo)) return false;
  double peak = 0.0, peak_w = omega_z;
  for (int j = 0; j < kGrid; ++j) {
    const double w = w_lo * std::pow(w_hi / w_lo, static_cast<double>(j) / (kGrid - 1));
    double re = 0.0, im = 0.0;
    for (int i = 0; i <= kArOrder; ++i) {
      re += a[i] * std::cos(w * i * step);
      im -= a[i] * std::sin(w * i * step);
    }
    double boxcar = 1.0;
    if (d > 1) {
      const double num = std::sin(0.5 * w * step), den = static_cast<double>(d) * std::sin(0.5 * w * dt);
      boxcar = (num * num) / (den * den);
    }
    const double s = e * step / ((re * re + im * im) * std::max(boxcar, 1e-3));
    p.w[j] = w;
    p.log_target[j] = s;  // the log is taken below, once the floor is known
    if (s > peak) {
      peak = s;
      peak_w = w;
    }
  }
  if (!(peak > 0.0) || !std::isfinite(peak)) return false;
  p.floor = kFloor * peak;
  for (int j = 0; j < kGrid; ++j) p.log_target[j] = std::log(p.log_target[j] + p.floor);
  for (int s = 0; s < 2; ++s) {
    p.lo[3 * s] = std::log(min_omega);
    p.hi[3 * s] = std::log(max_omega);
    p.lo[3 * s + 1] = std::log(min_damping);
    p.hi[3 * s + 1] = std::log(max_damping);
    p.lo[3 * s + 2] = -80.0;
    p.hi[3 * s + 2] = 80.0;
  }
  // From the AR peak (a peak section and a wider one above it), and from
  // the previous fit: the better of the two.
  const auto interpolate = [&p](double w) {
    int j = 0;
    while (j + 1 < kGrid && p.w[j + 1] < w) ++j;
    return std::exp(p.log_target[j]) - p.floor;
  };
  Params fresh;
  const double w2 = std::min(1.6 * peak_w, max_omega);
  fresh << std::log(peak_w), std::log(0.15), std::log(0.8 * peak / waveSectionSpectrum(peak_w, peak_w, 0.15, p.zeros)),
      std::log(w2), std::log(0.3),
      std::log(std::max(0.3 * interpolate(w2), 1e-6 * peak) / waveSectionSpectrum(w2, w2, 0.3, p.zeros));
  double best = levenbergMarquardt(p, fresh);
  Params t = fresh;
  if (start != nullptr && start->intensity[0] > 0.0 && start->intensity[1] > 0.0) {
    Params again;
    again << std::log(start->omega[0]), std::log(start->damping[0]), std::log(start->intensity[0]),
        std::log(start->omega[1]), std::log(start->damping[1]), std::log(start->intensity[1]);
    const double c = levenbergMarquardt(p, again);
    if (c < best) {
      best = c;
      t = again;
    }
  }
  if (!std::isfinite(best) || !t.allFinite()) return false;
  HeaveSpectrumFit result;
  result.zeros = p.zeros;
  double total = 0.0;
  for (int s = 0; s < 2; ++s) {
    result.omega[s] = std::exp(t(3 * s));
    result.damping[s] = std::exp(t(3 * s + 1));
    result.intensity[s] = std::exp(t(3 * s + 2));
    result.variance[s] = result.intensity[s] * sectionVariance(result.omega[s], result.damping[s], p.zeros);
    total += result.variance[s];
  }
  if (!(total > 0.0) || !std::isfinite(total)) return false;
  for (double& v : result.variance) v *= ms / total;
  // The lower section first, so successive fits keep each section's place.
  if (result.omega[1] < result.omega[0]) {
    std::swap(result.omega[0], result.omega[1]);
    std::swap(result.damping[0], result.damping[1]);
    std::swap(result.variance[0], result.variance[1]);
    std::swap(result.intensity[0], result.intensity[1]);
  }
  result.log_rms = std::sqrt(2.0 * best / kGrid);
  out = result;
  return true;
}

}  // namespace vn::nav
