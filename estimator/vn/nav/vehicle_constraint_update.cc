#include "vn/nav/vehicle_constraint_update.h"

#include "vn/nav/rotations.h"

namespace vn::nav {

Measurement<2> landVehicleMeasurement(const InsState& s, double sigma_lateral, double sigma_vertical) {
  // v_b = C_bn v_n.  With C_bn,true = C_bn (I - [phi x]) and v_true = v - dv:
  // v_b - v_b,true = C_bn dv - C_bn [v x] phi.
  const Eigen::Matrix3d C_bn = s.q_nb.toRotationMatrix().transpose();
  const Eigen::Vector3d v_b = C_bn * s.v_n;
  const Eigen::Matrix3d H_att = -C_bn * skew(s.v_n);
  Measurement<2> m;
  m.dz = v_b.tail<2>();
  m.H.block<2, 3>(0, ekf::kVel) = C_bn.bottomRows<2>();
  m.H.block<2, 3>(0, ekf::kAtt) = H_att.bottomRows<2>();
  m.R.setZero();
  m.R(0, 0) = sigma_lateral * sigma_lateral;
  m.R(1, 1) = sigma_vertical * sigma_vertical;
  return m;
}

}  // namespace vn::nav
