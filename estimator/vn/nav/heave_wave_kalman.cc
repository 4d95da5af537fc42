#include "vn/nav/heave_wave_kalman.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace vn::nav {
namespace {

using Matrix = WaveKalman::Matrix;

// D(s) = (s^2 + 2 zeta w1 s + w1^2)(s^2 + 2 zeta w2 s + w2^2).
void denominator(const WaveModel& m, double a[4]) {
  const double w1 = m.omega / (1.0 + m.spread), w2 = m.omega * (1.0 + m.spread);
  const double p1 = 2.0 * m.damping * w1, q1 = w1 * w1, p2 = 2.0 * m.damping * w2, q2 = w2 * w2;
  a[3] = p1 + p2;
  a[2] = q1 + q2 + p1 * p2;
  a[1] = p1 * q2 + p2 * q1;
  a[0] = q1 * q2;
}

Eigen::Matrix4d companion(const double a[4]) {
  Eigen::Matrix4d f = Eigen::Matrix4d::Zero();
  f(0, 1) = f(1, 2) = f(2, 3) = 1.0;
  for (int k = 0; k < 4; ++k) f(3, k) = -a[k];
  return f;
}

Matrix dynamics(const double a[4]) {
  Matrix f = Matrix::Zero();
  f.topLeftCorner<4, 4>() = companion(a);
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

Eigen::Matrix4d waveModelCovariance(const WaveModel& model) {
  double a[4];
  denominator(model, a);
  const Eigen::Matrix4d f = companion(a);
  // (I (x) F + F (x) I) vec(P) = -vec(e4 e4^T), column-major vec.
  Eigen::Matrix<double, 16, 16> k = Eigen::Matrix<double, 16, 16>::Zero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int l = 0; l < 4; ++l) {
        // P(i, j) index j * 4 + i; (F P)(i, j) = F(i, l) P(l, j); (P F^T)(i, j) = P(i, l) F(j, l).
        k(j * 4 + i, j * 4 + l) += f(i, l);
        k(j * 4 + i, l * 4 + i) += f(j, l);
      }
  Eigen::Matrix<double, 16, 1> rhs = Eigen::Matrix<double, 16, 1>::Zero();
  rhs(15) = -1.0;
  const Eigen::Matrix<double, 16, 1> p = k.partialPivLu().solve(rhs);
  Eigen::Matrix4d out;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) out(i, j) = p(j * 4 + i);
  return 0.5 * (out + out.transpose());
}

void WaveKalman::reset(const WaveModel& model, double bias, double bias_sigma) {
  model_ = WaveModel{};
  setModel(model);
  x_.setZero();
  x_(4) = bias;
  p_.setZero();
  p_.topLeftCorner<4, 4>() = q_ * waveModelCovariance(model_);
  p_(4, 4) = bias_sigma * bias_sigma;
}

void WaveKalman::setModel(const WaveModel& model) {
  const double old_omega = model_.omega;
  model_ = model;
  model_.omega = std::max(model_.omega, 1e-3);
  model_.spread = std::max(model_.spread, 0.0);
  model_.damping = std::max(model_.damping, 1e-3);
  model_.heave_variance = std::max(model_.heave_variance, 1e-8);
  denominator(model_, a_);
  // Unit intensity gives z = w0 xi_2 the variance w0^2 P22.
  const double unit = model_.omega * model_.omega * waveModelCovariance(model_)(1, 1);
  q_ = model_.heave_variance / unit;
  // The outputs are w0 times the states: keep them when w0 moves.
  const double s = old_omega / model_.omega;
  if (s != 1.0) {
    x_.head<4>() *= s;
    p_.topLeftCorner<4, 4>() *= s * s;
    p_.block<4, 1>(0, 4) *= s;
    p_.block<1, 4>(4, 0) *= s;
  }
  phi_dt_ = -1.0;
}

void WaveKalman::discretise(double dt) {
  const Matrix f = dynamics(a_);
  phi_ = expm(f * dt);
  Matrix qc = Matrix::Zero();
  qc(3, 3) = q_;
  qc(4, 4) = model_.bias_walk * model_.bias_walk;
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
  // y = w0 xi_4 + b.
  const double w0 = model_.omega;
  const Vector ph = w0 * p_.col(3) + p_.col(4);
  const double s = w0 * ph(3) + ph(4) + r_;
  const Vector k = ph / s;
  x_ += k * (y - (w0 * x_(3) + x_(4)));
  p_ -= k * ph.transpose();
  p_ = 0.5 * (p_ + p_.transpose());
}

double WaveKalman::heaveSigma() const { return model_.omega * std::sqrt(std::max(p_(1, 1), 0.0)); }

}  // namespace vn::nav
