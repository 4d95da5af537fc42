// A simulated multi-position recording with known compensation: an initial
// rest, then static positions joined by smooth turns about random axes.  The
// attitude of every sample is exact (a turn about one body axis is a rotation
// by the integrated angle), and the raw readings are made by inverting the
// true compensation: raw = C^-1 X + B + noise, so a solver that recovers C and
// B is checked against values it never saw.
#pragma once
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "vn/calib/text_samples.h"

namespace vn::calib::testing {

struct SimTruth {
  Eigen::Matrix3d accel_C, gyro_C;
  Eigen::Vector3d accel_B, gyro_B;
};

struct SimOptions {
  double rate_hz = 100.0;
  double initial_rest_s = 30.0;
  int positions = 40;
  double static_s = 4.0;
  double turn_s = 2.0;
  double gravity = 9.80665;
  double accel_noise = 0.003;   // m/s^2 per sample, 1 sigma
  double gyro_noise = 0.002;    // rad/s per sample, 1 sigma
  // Raw output in counts: raw = phys / k + offset (k = 1, offset = 0: physical units).
  double accel_k = 1.0, accel_offset = 0.0, gyro_k = 1.0, gyro_offset = 0.0;
  unsigned seed = 7;
};

// Tedaldi's form: C = T K with the given scale factors and small misalignment
// angles [rad]; `upper` keeps only the upper triangle (the accelerometer model).
inline Eigen::Matrix3d tedaldiC(const Eigen::Vector3d& scale, double yz, double zy, double zx, double xz, double xy,
                                double yx) {
  Eigen::Matrix3d t;
  t << 1.0, -yz, zy, xz, 1.0, -zx, -xy, yx, 1.0;
  return t * scale.asDiagonal();
}

inline SimTruth defaultTruth() {
  SimTruth t;
  t.accel_C = tedaldiC({1.02, 0.97, 1.013}, 0.012, -0.008, 0.015, 0.0, 0.0, 0.0);
  t.accel_B = {0.31, -0.22, 0.47};
  t.gyro_C = tedaldiC({0.985, 1.03, 1.012}, 0.01, -0.015, 0.02, 0.012, -0.009, 0.017);
  t.gyro_B = {0.011, -0.023, 0.0065};
  return t;
}

struct SimRecording {
  Vector3Series accel, gyro;
  // The truth in the units of the raw output: X = C (raw - B).
  Eigen::Matrix3d accel_C, gyro_C;
  Eigen::Vector3d accel_B, gyro_B;
};

inline SimRecording simulateMultiPosition(const SimTruth& truth, const SimOptions& o) {
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const Eigen::Matrix3d accel_inv = truth.accel_C.inverse(), gyro_inv = truth.gyro_C.inverse();
  const Eigen::Vector3d f_nav(0.0, 0.0, -o.gravity);  // specific force at rest, NED
  SimRecording rec;
  const double h = 1.0 / o.rate_hz;
  double t = 0.0;
  Eigen::Matrix3d attitude = Eigen::Matrix3d::Identity();  // body to nav
  auto emit = [&](const Eigen::Matrix3d& r_nb, const Eigen::Vector3d& rate_body) {
    const Eigen::Vector3d f_body = r_nb.transpose() * f_nav;
    Eigen::Vector3d a = accel_inv * f_body + truth.accel_B;
    Eigen::Vector3d g = gyro_inv * rate_body + truth.gyro_B;
    for (int i = 0; i < 3; ++i) {
      a(i) += o.accel_noise * normal(rng);
      g(i) += o.gyro_noise * normal(rng);
    }
    rec.accel.push_back(t, a / o.accel_k + Eigen::Vector3d::Constant(o.accel_offset));
    rec.gyro.push_back(t, g / o.gyro_k + Eigen::Vector3d::Constant(o.gyro_offset));
    t += h;
  };
  auto rest = [&](double duration) {
    const int n = static_cast<int>(std::lround(duration * o.rate_hz));
    for (int k = 0; k < n; ++k) emit(attitude, Eigen::Vector3d::Zero());
  };
  rest(o.initial_rest_s);
  for (int p = 0; p < o.positions; ++p) {
    // A random axis and a turn of 60 to 150 degrees with a smooth (1 - cos) profile.
    Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
    axis.normalize();
    const double angle = (60.0 + 90.0 * uniform(rng)) * std::numbers::pi / 180.0 * (uniform(rng) < 0.5 ? -1.0 : 1.0);
    const int n = static_cast<int>(std::lround(o.turn_s * o.rate_hz));
    const Eigen::Matrix3d start = attitude;
    for (int k = 0; k < n; ++k) {
      const double s = k * h;
      const double theta = angle * 0.5 * (1.0 - std::cos(std::numbers::pi * s / o.turn_s));
      const double rate = angle * 0.5 * std::numbers::pi / o.turn_s * std::sin(std::numbers::pi * s / o.turn_s);
      emit(start * Eigen::AngleAxisd(theta, axis).toRotationMatrix(), axis * rate);
    }
    attitude = start * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    rest(o.static_s);
  }
  // X = C (phys - B) and phys = k (raw - offset): C' = k C, B' = offset + B / k.
  rec.accel_C = truth.accel_C * o.accel_k;
  rec.accel_B = Eigen::Vector3d::Constant(o.accel_offset) + truth.accel_B / o.accel_k;
  rec.gyro_C = truth.gyro_C * o.gyro_k;
  rec.gyro_B = Eigen::Vector3d::Constant(o.gyro_offset) + truth.gyro_B / o.gyro_k;
  return rec;
}

}  // namespace vn::calib::testing
