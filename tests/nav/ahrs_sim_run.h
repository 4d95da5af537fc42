// Runs vn-sim's physics in-process and feeds an AhrsFilter the way a navigator
// would: every IMU increment propagates; every `update_divisor`-th sample the
// mean specific force of the block and the compensated magnetometer update.
// Scores the attitude against the simulator's truth.  For tests only.
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "vn/nav/ahrs_filter.h"
#include "vn/nav/rotations.h"
#include "vn/sim/physics.h"

namespace vn::nav::test {

inline constexpr double kDeg = 0.017453292519943295;
inline constexpr double kEarthRate = 7.292115e-5;  // rad/s, WGS-84

// What the harness hands to hooks before the filter sees a block of inputs.
struct AhrsInputs {
  double time = 0.0;
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();      // m/s^2, mean over the block
  Eigen::Vector3d mag_b = Eigen::Vector3d::Zero();    // Gauss, compensated
  Eigen::Vector3d mag_ref = Eigen::Vector3d::Zero();  // Gauss, truth WMM field, NED
  double gravity = 9.80665;
};

struct AhrsErrors {
  double time = 0.0;
  Eigen::Vector3d phi = Eigen::Vector3d::Zero();  // rad, q_true = exp(phi) q_est; heading error = phi_D
  // Estimated minus true direction of down in body axes: the tilt error
  // (rad, small angle) independent of any heading error.
  Eigen::Vector3d tilt_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_error = Eigen::Vector3d::Zero();  // rad/s, estimate - truth (b + G f_b)
};

struct AhrsRunOptions {
  int update_divisor = 8;            // 100 Hz aiding from the 800 Hz IMU
  bool initialize_from_sensors = true;
  Eigen::Quaterniond initial_q = Eigen::Quaterniond::Identity();  // when not from sensors
  Eigen::Matrix3d initial_cov = Eigen::Matrix3d::Identity() * 0.1;
  bool earth_rate = true;            // tell the filter the earth rate at the truth latitude
  bool check_covariance = false;     // assert P symmetric PD after every step
  std::function<void(AhrsInputs&, AhrsFilter&)> before_update;  // disturbances, KMD/KAD
};

struct AhrsRunResult {
  std::vector<AhrsErrors> errors;  // one per aiding block
  Eigen::Vector3d effective_gyro_bias = Eigen::Vector3d::Zero();  // truth at the end: b + G f_b
  Eigen::Quaterniond final_truth = Eigen::Quaterniond::Identity();
  bool covariance_ok = true;
};

inline bool symmetricPositiveDefinite(const Eigen::Matrix<double, 6, 6>& P) {
  if (!P.allFinite()) return false;
  if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-15 * (1.0 + P.cwiseAbs().maxCoeff())) return false;
  Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(P);
  return llt.info() == Eigen::Success;
}

// What a gyro bias estimate converges to: the additive bias plus the
// g-sensitivity times the specific force (constant at rest).
inline Eigen::Vector3d effectiveGyroBias(const vn::sim::SimTruthRecord& record) {
  const Eigen::Matrix3d G = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(record.gyro_g_sensitivity.data());
  const Eigen::Vector3d f(record.specific_force_body[0], record.specific_force_body[1], record.specific_force_body[2]);
  return Eigen::Vector3d(record.gyro_bias[0], record.gyro_bias[1], record.gyro_bias[2]) + G * f;
}

inline AhrsRunResult runAhrs(const std::string& sim_yaml, AhrsFilter& ahrs, const AhrsRunOptions& o) {
  AhrsRunResult out;
  auto config = vn::sim::simConfigFromYamlText(sim_yaml);
  EXPECT_TRUE(config.ok()) << config.message();
  if (!config.ok()) return out;
  auto sim = vn::sim::PhysicsSimulation::create(*config, VN_DATA_DIR);
  EXPECT_TRUE(sim.ok()) << sim.message();
  if (!sim.ok()) return out;
  vn::sim::SimTruthRecord record;
  sim->fillTruth(record);
  const Eigen::Matrix3d C_mag = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(record.mag_compensation.data());
  const Eigen::Vector3d B_mag(record.mag_hard_iron[0], record.mag_hard_iron[1], record.mag_hard_iron[2]);

  Eigen::Vector3d dv_sum = Eigen::Vector3d::Zero();
  double dt_sum = 0.0;
  int count = 0;
  while (!sim->done()) {
    const vn::sim::PhysicsSample& s = sim->step();
    const vn::sim::TruthState& truth = s.truth.truth;
    if (s.imu.dt <= 0.0) continue;
    const Eigen::Vector3d mag_b = C_mag * (s.mag - B_mag);
    if (!ahrs.initialized()) {
      if (o.initialize_from_sensors) {
        Status st = ahrs.initialize(s.imu.accel, mag_b, truth.mag_ned);
        EXPECT_TRUE(st.ok()) << st.message();
      } else {
        ahrs.initialize(o.initial_q, Eigen::Vector3d::Zero(), o.initial_cov);
      }
    }
    if (o.earth_rate) {
      ahrs.setNavigationFrameRate(
          Eigen::Vector3d(kEarthRate * std::cos(truth.latitude), 0.0, -kEarthRate * std::sin(truth.latitude)));
    }
    ahrs.propagate(s.imu.delta_theta, s.imu.dt);
    dv_sum += s.imu.delta_v;
    dt_sum += s.imu.dt;
    if (++count % o.update_divisor == 0) {
      AhrsInputs in;
      in.time = truth.time;
      in.f_b = dv_sum / dt_sum;
      in.mag_b = mag_b;
      in.mag_ref = truth.mag_ned;
      in.gravity = truth.gravity_ned.norm();
      if (o.before_update) o.before_update(in, ahrs);
      ahrs.updateAccel(in.f_b, in.gravity);
      ahrs.updateMag(in.mag_b, in.mag_ref);
      dv_sum.setZero();
      dt_sum = 0.0;
      AhrsErrors e;
      e.time = truth.time;
      e.phi = rotationVectorFromQuaternion(truth.q_nb * ahrs.attitude().conjugate());
      e.tilt_b = ahrs.attitude().conjugate() * Eigen::Vector3d::UnitZ() - truth.q_nb.conjugate() * Eigen::Vector3d::UnitZ();
      sim->fillTruth(record);
      e.bias_error = ahrs.gyroBias() - effectiveGyroBias(record);
      out.errors.push_back(e);
    }
    if (o.check_covariance && !symmetricPositiveDefinite(ahrs.covariance())) out.covariance_ok = false;
    out.final_truth = truth.q_nb;
  }
  sim->fillTruth(record);
  out.effective_gyro_bias = effectiveGyroBias(record);
  return out;
}

// RMS over the errors with time in [from, to]: tilt = |tilt_b|, heading = |phi_D|, rad.
struct AhrsRms {
  double tilt = 0.0, heading = 0.0, max_tilt = 0.0, max_heading = 0.0;
};
inline AhrsRms rmsAfter(const std::vector<AhrsErrors>& errors, double from, double to = 1e300) {
  AhrsRms r;
  int n = 0;
  for (const AhrsErrors& e : errors) {
    if (e.time < from || e.time > to) continue;
    const double tilt = e.tilt_b.norm(), heading = std::abs(e.phi.z());
    r.tilt += tilt * tilt;
    r.heading += heading * heading;
    r.max_tilt = std::max(r.max_tilt, tilt);
    r.max_heading = std::max(r.max_heading, heading);
    ++n;
  }
  if (n > 0) {
    r.tilt = std::sqrt(r.tilt / n);
    r.heading = std::sqrt(r.heading / n);
  }
  return r;
}

}  // namespace vn::nav::test
