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
// acceleration higher up (less double-integrated noise).  The last state is
// the accelerometer bias (a random walk); the measurement is
// y = z'' + b + n (white noise of the sensor's density).
//
// Where the wave model has no power the filter does not trust the
// acceleration, so the double-integrated accelerometer noise below the wave
// band that a fixed high-pass lets through is rejected; in the wave band the
// gain follows the signal-to-noise ratio instead of a cut-off.
//
// Phi = exp(F dt) (scaling and squaring) and Q_d are recomputed only when the
// model or dt changes; fixed-size, allocation-free.
#pragma once

#include <Eigen/Core>

namespace vn::nav {

struct WaveModel {
  double omega = 1.0;              // rad/s, w0, the model's centre frequency
  double spread = 0.0;             // the two resonators at w0 / (1 + spread) and w0 (1 + spread)
  // Zeros at s = 0: 1 as above; 2: z = w0^2 s^2 / (D(s) (s + w0)) u, power
  // falling as w^4 below the band (five wave states).
  int zeros = 1;
  double damping = 0.1;            // zeta of each resonator
  double heave_variance = 0.01;    // m^2, the model's steady-state heave variance (sets u's intensity)
  double noise_density = 1.37e-3;  // m/s^2/sqrt(Hz), white accelerometer noise
  double bias_walk = 1e-5;         // m/s^2/sqrt(s), random walk of the bias
};

class WaveKalman {
 public:
  static constexpr int kWaveStates = 5;  // at most; 4 used for zeros = 1
  static constexpr int kStates = kWaveStates + 1;  // and the bias, last
  using Vector = Eigen::Matrix<double, kStates, 1>;
  using Matrix = Eigen::Matrix<double, kStates, kStates>;

  // Starts at rest with the model's steady-state covariance for the wave
  // part and a bias of `bias` with 1-sigma `bias_sigma`.
  void reset(const WaveModel& model, double bias, double bias_sigma);
  // The model may change between samples (tracked period, sea state); the
  // wave states are rescaled so that z and z' keep their values.
  void setModel(const WaveModel& model);
  // One sample of down acceleration `y` [m/s^2], `dt` [s] since the last.
  void update(double dt, double y);

  double heave() const { return scale_ * x_(model_.zeros); }
  double heaveRate() const { return scale_ * x_(model_.zeros + 1); }
  double waveAcceleration() const { return scale_ * x_(model_.zeros + 2); }
  double bias() const { return x_(kStates - 1); }
  double heaveSigma() const;
  const WaveModel& model() const { return model_; }

 private:
  void discretise(double dt);

  WaveModel model_;
  int order_ = 4;                       // wave states in use: zeros + 3
  double a_[5] = {0.0, 0.0, 0.0, 0.0, 0.0};  // denominator s^n + a_{n-1} s^(n-1) + ... + a0
  double scale_ = 1.0;                  // w0^zeros: the outputs are scale_ times the states
  double q_ = 0.0;                      // intensity of u
  Vector x_ = Vector::Zero();
  Matrix p_ = Matrix::Zero();
  Matrix phi_ = Matrix::Identity();
  Matrix qd_ = Matrix::Zero();
  double r_ = 0.0;        // per-sample measurement variance
  double phi_dt_ = -1.0;  // dt the discretisation is for; < 0: stale
};

// The steady-state covariance of the wave part of `model` (of the canonical
// states; zeros + 3 of them, the rest zero) for unit intensity of u: the
// solution of F P + P F^T + e_n e_n^T = 0.  Exposed for the tests.
Eigen::Matrix<double, 5, 5> waveModelCovariance(const WaveModel& model);

}  // namespace vn::nav
