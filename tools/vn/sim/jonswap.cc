#include "vn/sim/jonswap.h"

#include <cmath>
#include <numbers>
#include <random>

namespace vn::sim {

double jonswapShape(double w, double wp, double gamma) {
  if (w <= 0.0) return 0.0;
  const double sigma = w <= wp ? 0.07 : 0.09;
  const double peak = std::exp(-(w - wp) * (w - wp) / (2.0 * sigma * sigma * wp * wp));
  const double g = 9.80665;
  return g * g * std::pow(w, -5.0) * std::exp(-1.25 * std::pow(wp / w, 4.0)) * std::pow(gamma, peak);
}

std::vector<WaveComponent> jonswapComponents(double hs, double tp, double gamma, int count,
                                             std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double wp = 2.0 * std::numbers::pi / tp;
  const double lo = 0.5 * wp, hi = 3.5 * wp;
  const double dw = (hi - lo) / count;
  std::vector<WaveComponent> out;
  out.reserve(static_cast<std::size_t>(count));
  double m0 = 0.0;
  for (int i = 0; i < count; ++i) {
    const double w = lo + (i + u(rng)) * dw;
    const double a = std::sqrt(2.0 * jonswapShape(w, wp, gamma) * dw);
    out.push_back({a, w, 2.0 * std::numbers::pi * u(rng)});
    m0 += 0.5 * a * a;
  }
  const double scale = m0 > 0.0 ? (hs / 4.0) / std::sqrt(m0) : 0.0;
  for (WaveComponent& c : out) c.amplitude *= scale;
  return out;
}

}  // namespace vn::sim
