// Strapdown mechanisation in the local NED frame on the WGS-84 ellipsoid,
// driven by inertial increments (Savage's two-speed form as in Shin's thesis
// and KF-GINS): attitude corrected for earth rate and transport rate,
// velocity with Coriolis and normal gravity, position by the trapezoid rule.
#pragma once
#include <Eigen/Core>

#include "vn/nav/ins_state.h"

namespace vn::nav {

// One IMU interval's bias-compensated increments.  delta_v is resolved in the
// body frame at the START of the interval, coning/sculling corrected (what the
// VN-200 reports as delta theta / delta velocity, and vn-sim's truth).
struct InertialIncrement {
  Eigen::Vector3d delta_theta = Eigen::Vector3d::Zero();  // rad
  Eigen::Vector3d delta_v = Eigen::Vector3d::Zero();      // m/s
  double dt = 0.0;                                        // s
};

// For increments formed as rate * dt (not coning/sculling corrected): the
// two-sample corrections from the previous interval (Savage; KF-GINS),
//   dtheta += prev x cur / 12,
//   dv     += cur_theta x cur_dv / 2 + (prev_theta x cur_dv + prev_dv x cur_theta) / 12,
// which also re-resolves delta_v into the start-of-interval body frame.
InertialIncrement twoSampleCorrected(const InertialIncrement& previous, const InertialIncrement& current);

// By-products of one step that the error model and outputs need.
struct MechanizationOutput {
  Eigen::Vector3d f_n = Eigen::Vector3d::Zero();  // m/s^2, specific force in NED over the step
  Eigen::Vector3d g_n = Eigen::Vector3d::Zero();  // m/s^2, gravity used
};

// Advances `state` (position, velocity, attitude) by one increment.  `g_n`
// is the gravity vector at the current position (it changes slowly; the
// caller refreshes it).  Allocation-free.
void mechanize(const InertialIncrement& inc, const Eigen::Vector3d& g_n, InsState& state,
               MechanizationOutput& out);

}  // namespace vn::nav
