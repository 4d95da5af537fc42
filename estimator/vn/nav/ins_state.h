// The nominal (whole-value) state of the strapdown INS, and the layout of the
// error state the Kalman filter estimates around it.
//
// Error conventions (Shin / KF-GINS, phi-angle model): position, velocity
// errors are "computed minus true" (dr in metres N, E, D); the attitude error
// phi is the small rotation in NED with C_nb_true = (I + [phi x]) C_nb_computed;
// the sensor-bias errors are "true minus estimated", so that the error of a
// compensated gyro/accelerometer reading is +d_bg / +d_ba.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vn::nav {

struct InsState {
  double time = 0.0;       // s, device time of the newest IMU sample
  double latitude = 0.0;   // rad
  double longitude = 0.0;  // rad
  double height = 0.0;     // m above the ellipsoid
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();             // m/s, NED
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  // body -> NED
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();       // rad/s, body
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();      // m/s^2, body
  double baro_bias = 0.0;                                    // m, barometric minus ellipsoidal height
  // Gyro scale factor and misalignment S_g (the reading is (I + S_g) w + b):
  // a 0.05 deg cross-axis term turns every 90 deg of heading change into
  // 0.08 deg of tilt, more than the tilt target, so it is estimated.
  Eigen::Matrix3d gyro_scale = Eigen::Matrix3d::Zero();
};

// Error-state indices: dr, dv, phi, d_bg, d_ba (3 each), the barometer bias
// and the gyro scale/misalignment S_g (9, row-major: output axis i, input axis j).
namespace ekf {
inline constexpr int kPos = 0;
inline constexpr int kVel = 3;
inline constexpr int kAtt = 6;
inline constexpr int kGyroBias = 9;
inline constexpr int kAccelBias = 12;
inline constexpr int kBaroBias = 15;
inline constexpr int kGyroScale = 16;
inline constexpr int kStates = 25;
// The states with deterministic dynamics (position, velocity, attitude) come
// first: every later one is a random walk or a constant, so its row of F is
// zero and its row of Phi the identity, which the covariance step exploits
// (discretize, KalmanFilter::predictConstantTail).
inline constexpr int kDynamic = 9;
}  // namespace ekf

using ErrorVector = Eigen::Matrix<double, ekf::kStates, 1>;
using ErrorMatrix = Eigen::Matrix<double, ekf::kStates, ekf::kStates>;

}  // namespace vn::nav
