// The linearised INS error dynamics dx/dt = F dx + G w of the 25-state
// phi-angle model (Shin 2001; KF-GINS): position dr (NED, m), velocity dv,
// attitude phi, gyro bias, accelerometer bias (random walks driven by the
// sensors' bias instability), the barometer bias (a slow random walk) and the
// gyro scale/misalignment (constants).
// Conventions in ins_state.h.
#pragma once
#include <Eigen/Core>

#include "vn/nav/ins_state.h"

namespace vn::nav {

// Spectral densities of the continuous process noise, SI units.
struct ProcessNoise {
  double velocity_random_walk = 0.0;  // m/s^2/sqrt(Hz): accelerometer white noise
  double angle_random_walk = 0.0;     // rad/s/sqrt(Hz): gyro white noise
  double gyro_bias_drive = 0.0;       // rad/s/sqrt(s): gyro bias random-walk drive
  double accel_bias_drive = 0.0;      // m/s^2/sqrt(s)
  double baro_bias_drive = 0.0;       // m/sqrt(s)
};

// F at the linearisation point: position/velocity, the attitude C_nb, the
// NED specific force f_n and the compensated body rate w_ib_b (averaged over
// the covariance step by the caller).
ErrorMatrix errorDynamics(double latitude, double height, const Eigen::Vector3d& v_n, const Eigen::Matrix3d& C_nb,
                          const Eigen::Vector3d& f_n, double gravity, const Eigen::Vector3d& w_ib_b);

// The diagonal of G Qc G^T.  Isotropic white sensor noise is unchanged by the
// rotation C_nb that G carries, so the matrix is diagonal.
ErrorVector processNoiseDiagonal(const ProcessNoise& noise);

// Discretisation over T (s): Phi = I + F T + (F T)^2 / 2, and
// Qd = Qc T + (F Qc + Qc F^T) T^2 / 2 (Qc diagonal).  F's rows from
// ekf::kDynamic on must be zero, as errorDynamics makes them.
void discretize(const ErrorMatrix& F, const ErrorVector& qc_diagonal, double T, ErrorMatrix& Phi, ErrorMatrix& Qd);

// The states with process noise come first: the gyro scale/misalignment
// after the barometer bias are constants (zero in processNoiseDiagonal).
inline constexpr int kNoisyStates = ekf::kBaroBias + 1;
using DynamicRows = Eigen::Matrix<double, ekf::kDynamic, ekf::kStates>;
using NoiseBlock = Eigen::Matrix<double, kNoisyStates, kNoisyStates>;

// The same as discretize, only the parts that are not known: Phi's first
// ekf::kDynamic rows (the rest are identity rows) and Qd's top-left
// kNoisyStates block (the rest is zero), for the covariance step at every
// 0.04 s.  F must have errorDynamics' zero pattern (the position rows see
// position and velocity; the velocity rows no gyro bias, baro bias or gyro
// scale; the attitude rows no accelerometer or baro bias; the rows from
// ekf::kDynamic on zero) and qc_diagonal must be zero from kNoisyStates on:
// (F T)^2 is then formed block by block, 9 x 9 x 16 products instead of
// 9 x 9 x 25.
void discretizeBlocks(const ErrorMatrix& F, const ErrorVector& qc_diagonal, double T, DynamicRows& Phi_rows,
                      NoiseBlock& Qd_block);

}  // namespace vn::nav
