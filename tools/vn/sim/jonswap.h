// The JONSWAP wave spectrum and its discretisation into sinusoids, for the
// ship scenario's heave (Hasselmann et al. 1973; DNV-RP-C205 3.5.5).
//
//   S(w) = alpha g^2 w^-5 exp(-5/4 (wp/w)^4) gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2))
//
// sigma = 0.07 below the peak, 0.09 above.  alpha is not taken from a
// formula: the discrete components are scaled so that 4 sqrt(m0) equals the
// requested significant wave height exactly.
#pragma once

#include <cstdint>
#include <vector>

namespace vn::sim {

// The spectral shape with alpha = 1 (m^2 s), at angular frequency w (rad/s).
double jonswapShape(double omega, double peak_omega, double gamma);

struct WaveComponent {
  double amplitude;  // m
  double omega;      // rad/s
  double phase;      // rad
};

// `count` components with frequencies in [0.5, 3.5] x the peak, one per
// equal-width band at a seeded random place inside it (so the sum does not
// repeat), random phases, amplitudes sqrt(2 S dw) with sum a^2 / 2 = (Hs/4)^2.
std::vector<WaveComponent> jonswapComponents(double significant_height, double peak_period,
                                             double gamma, int count, std::uint64_t seed);

}  // namespace vn::sim
