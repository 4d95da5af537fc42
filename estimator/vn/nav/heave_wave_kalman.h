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
// z'' = w0 xi_4.  A fifth state is the accelerometer bias (a random walk);
// the measurement is y = z'' + b + n (white noise of the sensor's density).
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
  double damping = 0.1;            // zeta of each resonator
  double heave_variance = 0.01;    // m^2, the model's steady-state heave variance (sets u's intensity)
  double noise_density = 1.37e-3;  // m/s^2/sqrt(Hz), white accelerometer noise
  double bias_walk = 1e-5;         // m/s^2/sqrt(s), random walk of the bias
};

class WaveKalman {
 public:
  static constexpr int kStates = 5;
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

  double heave() const { return model_.omega * x_(1); }
  double heaveRate() const { return model_.omega * x_(2); }
  double waveAcceleration() const { return model_.omega * x_(3); }
  double bias() const { return x_(4); }
  double heaveSigma() const;
  const WaveModel& model() const { return model_; }

 private:
  void discretise(double dt);

  WaveModel model_;
  double a_[4] = {0.0, 0.0, 0.0, 0.0};  // D(s) = s^4 + a3 s^3 + a2 s^2 + a1 s + a0
  double q_ = 0.0;                      // intensity of u
  Vector x_ = Vector::Zero();
  Matrix p_ = Matrix::Zero();
  Matrix phi_ = Matrix::Identity();
  Matrix qd_ = Matrix::Zero();
  double r_ = 0.0;        // per-sample measurement variance
  double phi_dt_ = -1.0;  // dt the discretisation is for; < 0: stale
};

// The steady-state covariance of the wave part of `model` (4 x 4, of the
// canonical states) for unit intensity of u: the solution of
// F P + P F^T + e4 e4^T = 0.  Exposed for the tests.
Eigen::Matrix4d waveModelCovariance(const WaveModel& model);

}  // namespace vn::nav
