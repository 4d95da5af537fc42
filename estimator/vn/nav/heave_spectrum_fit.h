// The real-time heave filter's wave model fitted to the sea actually seen:
// the two-section model of heave_wave_kalman.h (a peak section and a tail
// section, each of the filter's form with its zeros at s = 0, e.g. for two
// z_i = wi^2 s^2 / ((s^2 + 2 zeta_i wi s + wi^2)^2 (s + wi)) u_i)
// fitted to the spectrum of a heave record (HeaveFilter: the delayed heave).
//
// A short record (100 s of a 16 s sea is six periods) smears a periodogram
// over +-30 % of the peak, so the spectrum is estimated by an autoregressive
// model instead (Burg, order kArOrder, on the record averaged down to about
// ten samples per zero-crossing period; Burg's model is stable by
// construction and resolves a peak from a few periods).  The two sections'
// frequencies, dampings and intensities are then fitted to that spectrum in
// the log (Levenberg-Marquardt, numeric Jacobian) on kFrequencies
// log-spaced frequencies over 0.35-3 times the zero-crossing frequency, with
// a floor at 1e-3 of the peak so the empty band below the sea does not steer
// the fit; the two heave variances are finally scaled to sum to the record's
// own mean square (the log fit's level is biased, its shape is not).
#pragma once

#include <cstddef>
#include <vector>

namespace vn::nav {

struct HeaveSpectrumFit {
  double omega[2] = {1.0, 1.0};     // rad/s, of each section
  double damping[2] = {0.1, 0.1};   // zeta of each section's double resonator
  double variance[2] = {0.0, 0.0};  // m^2, heave variance of each section
  double intensity[2] = {0.0, 0.0};  // of each section's white input (the fit's own scale)
  double log_rms = 0.0;             // RMS of the fit's log residual
  int zeros = 2;                    // of the sections (1 to 3), as the filter's
};

class HeaveSpectrumFitter {
 public:
  static constexpr int kArOrder = 8;
  static constexpr int kFrequencies = 48;
  // Work space for records of up to `max_samples`.
  explicit HeaveSpectrumFitter(std::size_t max_samples);
  // `record`: n samples at step dt, oldest first (overwritten: the fitter
  // works in place); omega_z: its zero-crossing frequency [rad/s], where the
  // frequency grid is centred; min_omega/max_omega bound the sections'
  // frequencies; min_damping/max_damping their dampings; `start`: a previous
  // fit to start from, or nullptr; `out.zeros` says the sections' zeros.
  // False (`out` untouched) when the record is too short or the fit fails.
  // Allocation-free.
  bool fit(double* record, std::size_t n, double dt, double omega_z, double min_omega, double max_omega,
           double min_damping, double max_damping, const HeaveSpectrumFit* start, HeaveSpectrumFit& out);

 private:
  std::vector<double> forward_, backward_;
};

// The two-sided power spectral density (var = (1 / pi) int_0^inf S dw) of
// one section of unit input intensity at frequency w.  Exposed for the tests.
double waveSectionSpectrum(double w, double omega, double damping, int zeros);

}  // namespace vn::nav
