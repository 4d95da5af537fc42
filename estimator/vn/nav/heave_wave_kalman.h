// The real-time heave as the state of a stationary wave model, estimated by a
// Kalman filter from the vertical linear acceleration (an oscillator filter).
//
// Model: the heave is narrow-band noise,
//   z = w0 s / D(s) u,   D(s) = (s^2 + 2 zeta w1 s + w1^2)(s^2 + 2 zeta w2 s + w2^2),
// two resonators at w1 = w0 / (1 + spread) and w2 = w0 (1 + spread) (one
// double resonator at w0 for spread 0), u white with an intensity that gives
// z the sea's variance.  The zero at s = 0 gives the model no heave at zero
// frequency (its power falls as w^2 below the wave band), and the relative
// degree 3 makes the acceleration z'' a state: in the controllable canonical
// form xi_1^(4) = -sum a_k xi_1^(k) + u, z = w0 xi_2, z' = w0 xi_3,
// z'' = w0 xi_4.  With zeros = 2 (HeaveFilter's default) the model is
// z = w0^2 s^2 / (D(s) (s + w0)) u, five canonical states, z = w0^2 xi_3: its
// power falls as w^4 below the band, so the filter stops trusting the
// acceleration higher up (less double-integrated noise).  zeros = 3:
// z = w0^3 s^3 / (D(s) (s + w0)^2) u, six states, w^6 below the band.
//
// A second, independent section of the same form (its own frequency, damping
// and variance; `second_variance` > 0) makes the heave the sum of two: a sea
// whose spectrum is not one resonator (JONSWAP: a sharp peak and a w^-5 tail
// above it) is a peak section and a tail section (heave_spectrum_fit.h fits
// them to the delayed heave).  The last state is the accelerometer bias (a
// random walk); the measurement is the mean of z'' + b + n over the
// interval since the last one (n white noise of the sensor's density), taken
// as what it exactly is, the change of z' over the interval divided by it,
// plus b: the previous z' (a clone of it) is part of the measurement, so the
// filter is the same at 800 Hz and on 10 ms means (HeaveFilter's steps).
//
// Where the wave model has no power the filter does not trust the
// acceleration, so the double-integrated accelerometer noise below the wave
// band that a fixed high-pass lets through is rejected; in the wave band the
// gain follows the signal-to-noise ratio instead of a cut-off.
//
// For kTimeVaryingTime after reset() one section runs the time-varying
// filter on its states and the bias, so a start converges as fast as its
// initial covariance allows.  After that, and with two sections, the
// filter runs on the steady-state gain of the time-invariant model (the
// discrete Riccati equation solved by doubling when the model or dt
// changes): a state step and a gain per update, no covariance step.  States: the first section, the
// bias, the second section; a section's states are its canonical ones
// scaled to metres (state k is w^(2 zeros - k) xi_k: z, z' / w, z'' / w^2
// are states).  Fixed-size, allocation-free.
#pragma once

#include <Eigen/Core>

namespace vn::nav {

struct WaveModel {
  double omega = 1.0;              // rad/s, w0, the model's centre frequency
  double spread = 0.0;             // the two resonators at w0 / (1 + spread) and w0 (1 + spread)
  // Zeros at s = 0: 1 as above; 2: z = w0^2 s^2 / (D(s) (s + w0)) u, power
  // falling as w^4 below the band (five wave states); 3: w^6, six states.
  int zeros = 1;
  double damping = 0.1;            // zeta of each resonator
  double heave_variance = 0.01;    // m^2, the model's steady-state heave variance (sets u's intensity)
  // The second section (same zeros, spread 0): a double resonator at
  // second_omega with second_damping and heave variance second_variance;
  // 0 variance: none.
  double second_omega = 1.0, second_damping = 0.1, second_variance = 0.0;
  double noise_density = 1.37e-3;  // m/s^2/sqrt(Hz), white accelerometer noise
  double bias_walk = 1e-5;         // m/s^2/sqrt(s), random walk of the bias
};

class WaveKalman {
 public:
  static constexpr int kSectionStates = 6;  // at most: zeros + 3 (zeros 1 to 3)
  static constexpr int kBias = kSectionStates;  // the first section, the bias, the second section
  static constexpr int kStates = 2 * kSectionStates + 1;
  using Vector = Eigen::Matrix<double, kStates, 1>;
  using Matrix = Eigen::Matrix<double, kStates, kStates>;

  // Starts at rest with the model's steady-state covariance for the wave
  // part and a bias of `bias` with 1-sigma `bias_sigma`.
  void reset(const WaveModel& model, double bias, double bias_sigma);
  // The model may change between samples (tracked period, sea state); the
  // wave states become the new model's mean given the old heave, rate and
  // acceleration, so that z, z' and z'' keep their values.  A model equal
  // to the one in use changes nothing.
  void setModel(const WaveModel& model);
  // One measurement: `y` [m/s^2] the mean down acceleration over the `dt` [s]
  // since the last (one IMU sample's, or HeaveFilter's mean of several): the
  // change of z' over dt, plus the bias (see solveGain).
  void update(double dt, double y);

  double heave() const { return out_.row(0).dot(x_); }
  double heaveRate() const { return out_.row(1).dot(x_); }
  double waveAcceleration() const { return out_.row(2).dot(x_); }
  double bias() const { return x_(kBias); }
  // True while the filter runs on the steady-state gain: two sections, or
  // one after kTimeVaryingTime.
  bool steadyState() const { return model_.second_variance > 0.0 || time_varying_ >= kTimeVaryingTime; }
  // s after reset() the one-section filter runs time-varying (the start's
  // convergence from the initial covariance), then on its steady-state gain.
  static constexpr double kTimeVaryingTime = 30.0;
  double heaveSigma() const;
  const WaveModel& model() const { return model_; }

 private:
  void discretise(double dt);
  void solveGain(double dt);

  WaveModel model_;
  int zeros_ = 1;
  Matrix f_ = Matrix::Zero();           // continuous dynamics (block diagonal, bias row zero)
  Matrix qc_ = Matrix::Zero();          // continuous process noise
  Eigen::Matrix<double, 3, kStates> out_ = Eigen::Matrix<double, 3, kStates>::Zero();  // z, z', z'' of x
  Vector x_ = Vector::Zero();
  Matrix phi_ = Matrix::Identity();
  Matrix qd_ = Matrix::Zero();
  Vector gain_ = Vector::Zero();        // steady-state gain for dt gain_dt_
  Matrix p_post_ = Matrix::Zero();      // steady-state covariance after an update
  using Small = Eigen::Matrix<double, kSectionStates + 1, kSectionStates + 1>;
  Small p_ = Small::Zero();             // time-varying covariance of the first section and the bias
  double r_ = 0.0;         // measurement variance of a mean over phi_dt_ (density^2 / dt)
  double clone_ = 0.0;     // m/s, z' at the last update (the measurement's previous velocity)
  double time_varying_ = 0.0;  // s of samples since reset()
  double phi_dt_ = -1.0;   // dt the discretisation is for; < 0: stale
  double gain_dt_ = -1.0;  // dt the gain was solved for; < 0: stale
};

// The steady-state covariance of one section of `model` (the first: omega,
// spread, damping, zeros; of the canonical states xi, zeros + 3 of them, the
// rest zero) for unit intensity of u: the solution of
// F P + P F^T + e_n e_n^T = 0.  Exposed for the tests.
Eigen::Matrix<double, WaveKalman::kSectionStates, WaveKalman::kSectionStates> waveModelCovariance(
    const WaveModel& model);

// The stabilising solution of the filter's discrete Riccati equation
//   P = Phi (P - P h h^T P / (h^T P h + r)) Phi^T + Q
// (the covariance before an update), by the structure-preserving doubling
// algorithm.  Exposed for the tests.
WaveKalman::Matrix steadyStateCovariance(const WaveKalman::Matrix& phi, const WaveKalman::Matrix& q,
                                         const WaveKalman::Vector& h, double r);

}  // namespace vn::nav
