#include "vn/nav/ins_error_model.h"

#include <cmath>

#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"

namespace vn::nav {

ErrorMatrix errorDynamics(double lat, double h, const Eigen::Vector3d& v, const Eigen::Matrix3d& C_nb,
                          const Eigen::Vector3d& f_n, double g, const Eigen::Vector3d& w_ib_b) {
  using namespace ekf;
  const double rm = meridianRadius(lat), rn = primeVerticalRadius(lat);
  const double rmh = rm + h, rnh = rn + h;
  const double sl = std::sin(lat), cl = std::cos(lat), tl = sl / cl;
  const double w = wgs84::kOmegaIe;
  const double vn = v.x(), ve = v.y(), vd = v.z();
  ErrorMatrix F = ErrorMatrix::Zero();

  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 0) = -vd / rmh;
  m(0, 2) = vn / rmh;
  m(1, 0) = ve * tl / rnh;
  m(1, 1) = -(vd + vn * tl) / rnh;
  m(1, 2) = ve / rnh;
  F.block<3, 3>(kPos, kPos) = m;
  F.block<3, 3>(kPos, kVel).setIdentity();

  m.setZero();
  m(0, 0) = -2.0 * ve * w * cl / rmh - ve * ve / (rmh * rnh * cl * cl);
  m(0, 2) = vn * vd / (rmh * rmh) - ve * ve * tl / (rnh * rnh);
  m(1, 0) = 2.0 * w * (vn * cl - vd * sl) / rmh + vn * ve / (rmh * rnh * cl * cl);
  m(1, 2) = (ve * vd + vn * ve * tl) / (rnh * rnh);
  m(2, 0) = 2.0 * w * ve * sl / rmh;
  m(2, 2) = -ve * ve / (rnh * rnh) - vn * vn / (rmh * rmh) + 2.0 * g / (std::sqrt(rm * rn) + h);
  F.block<3, 3>(kVel, kPos) = m;
  m.setZero();
  m(0, 0) = vd / rmh;
  m(0, 1) = -2.0 * (w * sl + ve * tl / rnh);
  m(0, 2) = vn / rmh;
  m(1, 0) = 2.0 * w * sl + ve * tl / rnh;
  m(1, 1) = (vd + vn * tl) / rnh;
  m(1, 2) = 2.0 * w * cl + ve / rnh;
  m(2, 0) = -2.0 * vn / rmh;
  m(2, 1) = -2.0 * (w * cl + ve / rnh);
  F.block<3, 3>(kVel, kVel) = m;
  F.block<3, 3>(kVel, kAtt) = skew(f_n);
  F.block<3, 3>(kVel, kAccelBias) = C_nb;

  m.setZero();
  m(0, 0) = -w * sl / rmh;
  m(0, 2) = ve / (rnh * rnh);
  m(1, 2) = -vn / (rmh * rmh);
  m(2, 0) = -w * cl / rmh - ve / (rmh * rnh * cl * cl);
  m(2, 2) = -ve * tl / (rnh * rnh);
  F.block<3, 3>(kAtt, kPos) = m;
  m.setZero();
  m(0, 1) = 1.0 / rnh;
  m(1, 0) = -1.0 / rmh;
  m(2, 1) = -tl / rnh;
  F.block<3, 3>(kAtt, kVel) = m;
  const Eigen::Vector3d w_in = earthRateNed(lat) + transportRateNed(lat, h, v);
  F.block<3, 3>(kAtt, kAtt) = -skew(w_in);
  F.block<3, 3>(kAtt, kGyroBias) = -C_nb;
  // The compensated rate errs by d_S w: element (i, j) moves axis i by w_j.
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) F.block<3, 1>(kAtt, kGyroScale + 3 * i + j) = -C_nb.col(i) * w_ib_b(j);
  }
  // Biases are random walks: no deterministic dynamics.
  return F;
}

ErrorVector processNoiseDiagonal(const ProcessNoise& n) {
  using namespace ekf;
  ErrorVector q = ErrorVector::Zero();
  q.segment<3>(kVel).setConstant(n.velocity_random_walk * n.velocity_random_walk);
  q.segment<3>(kAtt).setConstant(n.angle_random_walk * n.angle_random_walk);
  q.segment<3>(kGyroBias).setConstant(n.gyro_bias_drive * n.gyro_bias_drive);
  q.segment<3>(kAccelBias).setConstant(n.accel_bias_drive * n.accel_bias_drive);
  q(kBaroBias) = n.baro_bias_drive * n.baro_bias_drive;
  return q;
}

void discretize(const ErrorMatrix& F, const ErrorVector& qc, double T, ErrorMatrix& Phi, ErrorMatrix& Qd) {
  using ekf::kDynamic;
  using ekf::kStates;
  // Only the first kDynamic rows of F T are non-zero, so (F T)^2 has only
  // those rows, and in them only F T's first kDynamic columns meet a non-zero
  // row: 9 x 9 x 25 products instead of 25^3 (coefficient-wise: at this size
  // the blocked GEMM costs more than the arithmetic).
  Phi = F * T;
  const Eigen::Matrix<double, kDynamic, kDynamic> FT_dd = Phi.topLeftCorner<kDynamic, kDynamic>();
  const Eigen::Matrix<double, kDynamic, kStates> FT_top = Phi.topRows<kDynamic>();
  Phi.topRows<kDynamic>().noalias() += (0.5 * FT_dd).lazyProduct(FT_top);
  Phi.diagonal().array() += 1.0;
  // F Qc scales the columns of F by qc (non-zero in F's first kDynamic rows
  // only); Qc F^T is its transpose.
  const Eigen::Matrix<double, kDynamic, kStates> FQ = F.topRows<kDynamic>() * qc.asDiagonal();
  Qd.setZero();
  Qd.topRows<kDynamic>() = FQ;
  Qd.leftCols<kDynamic>() += FQ.transpose();
  Qd *= 0.5 * T * T;
  Qd.diagonal() += qc * T;
}

void discretizeBlocks(const ErrorMatrix& F, const ErrorVector& qc, double T, DynamicRows& Phi, NoiseBlock& Qd) {
  using namespace ekf;
  const DynamicRows FT = F.topRows<kDynamic>() * T;
  const Eigen::Matrix<double, kDynamic, kDynamic> half_dd = 0.5 * FT.leftCols<kDynamic>();
  Phi = FT;
  // (F T)^2 / 2 by the column blocks of F T: the gyro-bias and gyro-scale
  // columns are non-zero in the attitude rows only, the accelerometer-bias
  // columns in the velocity rows only, the baro-bias column nowhere (its
  // block stays F T's, zero).  The products skip exact zeros only.
  Phi.leftCols<kDynamic>().noalias() += half_dd.lazyProduct(FT.leftCols<kDynamic>());
  Phi.middleCols<3>(kGyroBias).noalias() +=
      half_dd.middleCols<3>(kAtt).lazyProduct(FT.block<3, 3>(kAtt, kGyroBias));
  Phi.middleCols<3>(kAccelBias).noalias() +=
      half_dd.middleCols<3>(kVel).lazyProduct(FT.block<3, 3>(kVel, kAccelBias));
  Phi.middleCols<kStates - kGyroScale>(kGyroScale).noalias() +=
      half_dd.middleCols<3>(kAtt).lazyProduct(FT.block<3, kStates - kGyroScale>(kAtt, kGyroScale));
  Phi.leftCols<kDynamic>().diagonal().array() += 1.0;
  // Qd's block as in discretize (the same operations on the same numbers).
  const Eigen::Matrix<double, kDynamic, kNoisyStates> FQ =
      F.topLeftCorner<kDynamic, kNoisyStates>() * qc.head<kNoisyStates>().asDiagonal();
  Qd.setZero();
  Qd.topRows<kDynamic>() = FQ;
  Qd.leftCols<kDynamic>() += FQ.transpose();
  Qd *= 0.5 * T * T;
  Qd.diagonal() += qc.head<kNoisyStates>() * T;
}

}  // namespace vn::nav
