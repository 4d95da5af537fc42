// Loosely coupled GNSS measurement models: the antenna's position and
// velocity predicted from the INS state through the lever arm l_b (GNSS
// Antenna A Offset, register 57), as dz = predicted - measured = H dx + v.
#pragma once
#include <Eigen/Core>

#include "vn/nav/ins_state.h"

namespace vn::nav {

template <int M>
struct Measurement {
  Eigen::Matrix<double, M, ekf::kStates> H = Eigen::Matrix<double, M, ekf::kStates>::Zero();
  Eigen::Matrix<double, M, 1> dz = Eigen::Matrix<double, M, 1>::Zero();
  Eigen::Matrix<double, M, M> R = Eigen::Matrix<double, M, M>::Identity();
};

// Position: `state` is the IMU's state at the fix epoch; measured geodetic
// position (rad, rad, m) and its 1-sigma NED (m).
Measurement<3> gnssPositionMeasurement(const InsState& state, const Eigen::Vector3d& lever_arm_b,
                                       const Eigen::Vector3d& lla, const Eigen::Vector3d& sigma_ned);

// Velocity: w_ib_b is the bias-compensated body rate (rad/s); sigma per axis (m/s).
Measurement<3> gnssVelocityMeasurement(const InsState& state, const Eigen::Vector3d& lever_arm_b,
                                       const Eigen::Vector3d& w_ib_b, const Eigen::Vector3d& v_ned,
                                       double sigma);

// NED offset (m) of geodetic `to` from `from` (small-distance, radii at `from`).
Eigen::Vector3d nedDifference(const Eigen::Vector3d& from_lla, const Eigen::Vector3d& to_lla);

}  // namespace vn::nav
