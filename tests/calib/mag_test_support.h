// Synthetic magnetometer data for the calibration tests: attitudes drawn at
// random, the earth's field from WMM2025, and the installation distortion
// M = S m_b + B + n that mag_model.h describes (independent of the solver).
#pragma once
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "vn/nav/wmm.h"

namespace vn::calib::testing {

constexpr double kDeg = 0.017453292519943295;

struct Attitude {
  double yaw = 0, pitch = 0, roll = 0;  // rad, 3-2-1
};

// C_bn (NED -> body) for a 3-2-1 yaw, pitch, roll.
inline Eigen::Matrix3d nedToBody(const Attitude& a) {
  return (Eigen::AngleAxisd(a.yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a.pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a.roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix()
      .transpose();
}

// Magnetic heading from a body-frame field, levelled with the true roll and
// pitch, plus the declination: the textbook tilt-compensated compass.
inline double compassHeading(const Eigen::Vector3d& m, const Attitude& a, double declination) {
  const double sp = std::sin(a.pitch), cp = std::cos(a.pitch), sr = std::sin(a.roll), cr = std::cos(a.roll);
  const double xh = m.x() * cp + m.y() * sr * sp + m.z() * cr * sp;
  const double yh = m.y() * cr - m.z() * sr;
  return std::atan2(-yh, xh) + declination;
}

inline double angleDiff(double a, double b) { return std::remainder(a - b, 2.0 * std::numbers::pi); }

struct Distortion {
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  Eigen::Vector3d B = Eigen::Vector3d::Zero();
  double noise = 0.0015;  // Gauss per axis
};

// The brief's worst case: hard iron up to 0.5 G, scale +-30 %, cross-coupling 0.2 (symmetric).
inline Distortion strongSymmetricDistortion() {
  Distortion d;
  d.S << 1.30, 0.20, -0.12,
         0.20, 0.70, 0.15,
        -0.12, 0.15, 1.10;
  d.B << 0.50, -0.35, 0.25;
  return d;
}

struct Dataset {
  std::vector<Eigen::Vector3d> raw, truth_body, specific_force;
  std::vector<Attitude> attitude;
  double field = 0.0, declination = 0.0;
};

// n samples; attitudes uniform in yaw and roll, pitch uniform in sin (so the
// field directions cover the whole sphere), or restricted to level turns.
inline Dataset makeDataset(int n, const Distortion& d, unsigned seed, bool level_only = false) {
  auto model = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  const auto f = model->field(45.0 * kDeg, 7.5 * kDeg, 300.0, 2026.0);
  const Eigen::Vector3d ned = f.ned_nT * 1e-5;  // nT -> Gauss
  Dataset out;
  out.field = ned.norm();
  out.declination = f.declination;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, d.noise);
  for (int i = 0; i < n; ++i) {
    Attitude a;
    a.yaw = std::numbers::pi * u(rng);
    if (!level_only) {
      a.pitch = std::asin(0.98 * u(rng));
      a.roll = std::numbers::pi * u(rng);
    }
    const Eigen::Matrix3d Cbn = nedToBody(a);
    const Eigen::Vector3d mb = Cbn * ned;
    out.truth_body.push_back(mb);
    out.raw.push_back(d.S * mb + d.B + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    out.specific_force.push_back(Cbn * Eigen::Vector3d(0, 0, -9.80665));
    out.attitude.push_back(a);
  }
  return out;
}

// The symmetric polar factor P of C = R P (P = sqrt(C^T C)): the part of C
// the field norm observes.
inline Eigen::Matrix3d symmetricPolarFactor(const Eigen::Matrix3d& C) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C.transpose() * C);
  return eig.eigenvectors() * eig.eigenvalues().cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace vn::calib::testing
