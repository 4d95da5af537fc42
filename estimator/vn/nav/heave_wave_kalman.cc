#include "vn/nav/heave_wave_kalman.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace vn::nav {
namespace {

using Matrix = WaveKalman::Matrix;

using Wave = Eigen::Matrix<double, WaveKalman::kWaveStates, WaveKalman::kWaveStates>;

// D(s) = (s^2 + 2 zeta w1 s + w1^2)(s^2 + 2 zeta w2 s + w2^2), times (s + w0)
// for two zeros; returns the order.
int denominator(const WaveModel& m, double a[5]) {
  const double w1 = m.omega / (1.0 + m.spread), w2 = m.omega * (1.0 + m.spread);
  const double p1 = 2.0 * m.damping * w1, q1 = w1 * w1, p2 = 2.0 * m.damping * w2, q2 = w2 * w2;
  double d[5] = {q1 * q2, p1 * q2 + p2 * q1, q1 + q2 + p1 * p2, p1 + p2, 1.0};  // low order first
  if (m.zeros < 2) {
    for (int k = 0; k < 4; ++k) a[k] = d[k];
    a[4] = 0.0;
    return 4;
  }
  const double b = m.omega;  // (s + b) D4(s)
  a[0] = b * d[0];
  for (int k = 1; k < 5; ++k) a[k] = d[k - 1] + b * d[k];
  return 5;
}

Wave companion(const double a[5], int n) {
  Wave f = Wave::Zero();
  for (int i = 0; i + 1 < n; ++i) f(i, i + 1) = 1.0;
  for (int k = 0; k < n; ++k) f(n - 1, k) = -a[k];
  return f;
}

Matrix dynamics(const double a[5], int n) {
  Matrix f = Matrix::Zero();
  f.topLeftCorner<WaveKalman::kWaveStates, WaveKalman::kWaveStates>() = companion(a, n);
  return f;  // the bias row stays zero: a random walk
}

// exp(m) by scaling and squaring with a sixth-order Taylor series.
Matrix expm(const Matrix& m) {
  const double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  double scale = 1.0;
  while (norm * scale > 0.05 && squarings < 40) {
    scale *= 0.5;
    ++squarings;
  }
  const Matrix a = m * scale;
  Matrix term = Matrix::Identity(), sum = Matrix::Identity();
  for (int k = 1; k <= 6; ++k) {
    term = term * a / static_cast<double>(k);
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

}  // namespace

Eigen::Matrix<double, 5, 5> waveModelCovariance(const WaveModel& model) {
  double a[5];
  const int n = denominator(model, a);
  const Wave f = companion(a, n);
  // (I (x) F + F (x) I) vec(P) = -vec(e_n e_n^T), column-major vec; unused
  // states (i or j >= n) are pinned to zero.
  constexpr int kN = WaveKalman::kWaveStates;
  Eigen::Matrix<double, kN * kN, kN * kN> k = Eigen::Matrix<double, kN * kN, kN * kN>::Zero();
  Eigen::Matrix<double, kN * kN, 1> rhs = Eigen::Matrix<double, kN * kN, 1>::Zero();
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) {
      if (i >= n || j >= n) {
        k(j * kN + i, j * kN + i) = 1.0;
        continue;
      }
      // P(i, j) index j kN + i; (F P)(i, j) = F(i, l) P(l, j); (P F^T)(i, j) = P(i, l) F(j, l).
      for (int l = 0; l < n; ++l) {
        k(j * kN + i, j * kN + l) += f(i, l);
        k(j * kN + i, l * kN + i) += f(j, l);
      }
    }
  rhs((n - 1) * kN + (n - 1)) = -1.0;
  const Eigen::Matrix<double, kN * kN, 1> p = k.partialPivLu().solve(rhs);
  Wave out;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) out(i, j) = p(j * kN + i);
  return 0.5 * (out + out.transpose());
}

void WaveKalman::reset(const WaveModel& model, double bias, double bias_sigma) {
  model_ = WaveModel{};
  model_.omega = std::max(model.omega, 1e-3);
  model_.zeros = std::clamp(model.zeros, 1, 2);
  scale_ = 1.0;
  x_.setZero();
  p_.setZero();
  setModel(model);
  x_.setZero();
  x_(kStates - 1) = bias;
  p_.setZero();
  p_.topLeftCorner<kWaveStates, kWaveStates>() = q_ * waveModelCovariance(model_);
  p_(kStates - 1, kStates - 1) = bias_sigma * bias_sigma;
}

void WaveKalman::setModel(const WaveModel& model) {
  const double old_scale = scale_;
  const int old_zeros = model_.zeros;
  model_ = model;
  model_.omega = std::max(model_.omega, 1e-3);
  model_.spread = std::max(model_.spread, 0.0);
  model_.damping = std::max(model_.damping, 1e-3);
  model_.heave_variance = std::max(model_.heave_variance, 1e-8);
  model_.zeros = old_zeros;  // the state layout is fixed at reset()
  order_ = denominator(model_, a_);
  scale_ = std::pow(model_.omega, model_.zeros);
  // Unit intensity gives z = scale xi_(zeros + 1) the variance scale^2 P.
  const double unit = scale_ * scale_ * waveModelCovariance(model_)(model_.zeros, model_.zeros);
  q_ = model_.heave_variance / unit;
  // The outputs are scale times the states: keep them when w0 moves.
  const double s = old_scale / scale_;
  if (s != 1.0) {
    x_.head<kWaveStates>() *= s;
    p_.topLeftCorner<kWaveStates, kWaveStates>() *= s * s;
    p_.block<kWaveStates, 1>(0, kStates - 1) *= s;
    p_.block<1, kWaveStates>(kStates - 1, 0) *= s;
  }
  phi_dt_ = -1.0;
}

void WaveKalman::discretise(double dt) {
  const Matrix f = dynamics(a_, order_);
  phi_ = expm(f * dt);
  Matrix qc = Matrix::Zero();
  qc(order_ - 1, order_ - 1) = q_;
  qc(kStates - 1, kStates - 1) = model_.bias_walk * model_.bias_walk;
  // int_0^dt Phi(s) Qc Phi(s)^T ds to third order in dt.
  const Matrix fq = f * qc;
  qd_ = qc * dt + 0.5 * dt * dt * (fq + fq.transpose()) +
        (dt * dt * dt / 6.0) * (f * fq + (f * fq).transpose() + 2.0 * fq * f.transpose());
  r_ = model_.noise_density * model_.noise_density / dt;
  phi_dt_ = dt;
}

void WaveKalman::update(double dt, double y) {
  if (!(dt > 0.0) || !std::isfinite(y)) return;
  // IMU intervals arrive as floats: a relative change under 1e-6 keeps Phi.
  if (phi_dt_ <= 0.0 || std::abs(dt - phi_dt_) > 1e-6 * phi_dt_) discretise(dt);
  x_ = phi_ * x_;
  p_ = phi_ * p_ * phi_.transpose() + qd_;
  // y = z'' + b = scale xi_n + b.
  const int a = order_ - 1, b = kStates - 1;
  const Vector ph = scale_ * p_.col(a) + p_.col(b);
  const double s = scale_ * ph(a) + ph(b) + r_;
  const Vector k = ph / s;
  x_ += k * (y - (scale_ * x_(a) + x_(b)));
  p_ -= k * ph.transpose();
  // Pair by pair: p_ = 0.5 (p_ + p_^T) would read elements it has already
  // overwritten (Eigen evaluates it in place: transpose aliasing).
  for (int i = 1; i < kStates; ++i)
    for (int j = 0; j < i; ++j) p_(i, j) = p_(j, i) = 0.5 * (p_(i, j) + p_(j, i));
}

double WaveKalman::heaveSigma() const {
  return scale_ * std::sqrt(std::max(p_(model_.zeros, model_.zeros), 0.0));
}

}  // namespace vn::nav
