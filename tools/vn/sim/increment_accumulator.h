// Sums the 800 Hz inertial increments into the increments of a longer output
// interval, as the VN-200's coning/sculling integrals do between outputs
// (manual 3.1.10: reset at each output or poll of register 80).
//
// With q_k the rotation of step k and dv_k its velocity increment in the
// step's start frame, over steps 1..n:
//   q = q_1 q_2 ... q_n,   dv = dv_1 + C_1 dv_2 + C_1 C_2 dv_3 + ...
// (body frame at the start of the interval; IntegrationFrame = body).  Exact
// when the steps are exact: no extra coning/sculling error is introduced.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vn/sim/truth_state.h"

namespace vn::sim {

class IncrementAccumulator {
 public:
  void add(const Eigen::Vector3d& delta_theta, const Eigen::Vector3d& delta_v, double dt);
  void add(const ImuIncrement& step) { add(step.delta_theta, step.delta_v, step.dt); }

  // The increments since the last reset (rotation vector, rad; m/s; s).
  ImuIncrement total() const;
  void reset();
  int count() const { return count_; }

 private:
  Eigen::Quaterniond rotation_ = Eigen::Quaterniond::Identity();  // C_b0 b_now
  Eigen::Vector3d delta_v_ = Eigen::Vector3d::Zero();
  double dt_ = 0.0;
  int count_ = 0;
};

}  // namespace vn::sim
