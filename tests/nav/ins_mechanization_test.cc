// Strapdown mechanisation against closed-form motions, and the error model F
// against numerical differentiation of the mechanisation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vn/nav/gnss_update.h"
#include "vn/nav/gravity.h"
#include "vn/nav/ins_error_model.h"
#include "vn/nav/ins_mechanization.h"
#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"

namespace vn::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

InsState stateAt(double lat_deg, double h, const Eigen::Vector3d& ypr_deg) {
  InsState s;
  s.latitude = lat_deg * kDeg;
  s.longitude = 7.5 * kDeg;
  s.height = h;
  s.q_nb = quaternionFromYpr(ypr_deg * kDeg);
  return s;
}

// At rest on the rotating earth a perfect IMU senses the earth rate and the
// reaction to gravity: w_ib_b = C_bn w_ie_n, f_b = -C_bn g_n.  The INS must stay put.
TEST(InsMechanization, StaticOnTheRotatingEarthStaysAtRestForSixtySeconds) {
  InsState s = stateAt(45.0, 300.0, Eigen::Vector3d(30.0, 2.0, -1.0));
  const InsState start = s;
  const Eigen::Matrix3d C_bn = s.q_nb.toRotationMatrix().transpose();
  const double dt = 1.0 / 800.0;
  const Eigen::Vector3d g_n = gravityNed(s.latitude, s.height);
  // Over a step the earth turns the NED frame by w_ie dt: the exact increments of a
  // body fixed to the earth (rotation, and the force resolved at the step start).
  const Eigen::Vector3d w_ie = earthRateNed(s.latitude);
  const Eigen::Vector3d f_n = -g_n;
  InertialIncrement inc;
  inc.dt = dt;
  inc.delta_theta = C_bn * w_ie * dt;
  inc.delta_v = C_bn * (f_n * dt + w_ie.cross(f_n) * dt * dt / 2.0);
  MechanizationOutput out;
  for (int k = 0; k < 60 * 800; ++k) mechanize(inc, g_n, s, out);
  EXPECT_LT(s.v_n.norm(), 1e-4) << s.v_n.transpose();
  EXPECT_LT(nedDifference(Eigen::Vector3d(start.latitude, start.longitude, start.height),
                          Eigen::Vector3d(s.latitude, s.longitude, s.height)).norm(), 2e-3);
  EXPECT_LT(rotationVectorFromQuaternion(s.q_nb * start.q_nb.conjugate()).norm(), 1e-7);
  EXPECT_NEAR((out.f_n - f_n).norm(), 0.0, 1e-6);
}

// Turning about the local vertical at 10 deg/s for 36 s is one full turn: yaw
// comes back to where it started, with no velocity.  The increments are the
// exact inertial rotations (earth rate included), formed independently here.
TEST(InsMechanization, ConstantRateTurnAboutTheVerticalCompletesOneRevolution) {
  InsState s = stateAt(45.0, 300.0, Eigen::Vector3d(10.0, 0.0, 0.0));
  const double dt = 1.0 / 800.0, rate = 10.0 * kDeg;
  const Eigen::Vector3d w_ie = earthRateNed(s.latitude);
  const Eigen::Vector3d g_n = gravityNed(s.latitude, s.height);
  const Eigen::Quaterniond q_earth = quaternionFromRotationVector(w_ie * dt);
  MechanizationOutput out;
  const int steps = 36 * 800;
  for (int k = 0; k < steps; ++k) {
    const Eigen::Quaterniond q0 = quaternionFromYpr(Eigen::Vector3d(10.0 * kDeg + rate * k * dt, 0, 0));
    const Eigen::Quaterniond q1 = quaternionFromYpr(Eigen::Vector3d(10.0 * kDeg + rate * (k + 1) * dt, 0, 0));
    InertialIncrement inc;
    inc.dt = dt;
    inc.delta_theta = rotationVectorFromQuaternion(q0.conjugate() * q_earth * q1);
    // Level body turning about down: the force -g stays along body z.
    inc.delta_v = q0.conjugate() * (-g_n * dt + w_ie.cross(-g_n) * dt * dt / 2.0);
    mechanize(inc, g_n, s, out);
  }
  const Eigen::Vector3d ypr = yprFromQuaternion(s.q_nb);
  EXPECT_NEAR(wrapPi(ypr.x() - 10.0 * kDeg), 0.0, 1e-6);
  EXPECT_NEAR(ypr.y(), 0.0, 1e-6);
  EXPECT_NEAR(ypr.z(), 0.0, 1e-6);
  EXPECT_LT(s.v_n.norm(), 1e-3);
}

// Two-sample correction: for a constant rate about a fixed axis there is no
// coning (the correction adds nothing to delta theta), and a constant body
// force re-resolved into the start frame gains the rotation term dtheta x dv / 2.
TEST(InsMechanization, TwoSampleCorrectionVanishesWithoutConingAndAddsTheRotationTerm) {
  InertialIncrement a{Eigen::Vector3d(0, 0, 0.01), Eigen::Vector3d(0.01, 0, 0), 0.005};
  const InertialIncrement c = twoSampleCorrected(a, a);
  EXPECT_NEAR((c.delta_theta - a.delta_theta).norm(), 0.0, 1e-15);
  // dv' = dv + dth x dv / 2 + (dth x dv + dv x dth) / 12 = dv + dth x dv / 2.
  const Eigen::Vector3d expected = a.delta_v + 0.5 * a.delta_theta.cross(a.delta_v);
  EXPECT_NEAR((c.delta_v - expected).norm(), 0.0, 1e-15);
  // Coning: two rotations about perpendicular axes.
  InertialIncrement b{Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d::Zero(), 0.005};
  InertialIncrement d{Eigen::Vector3d(0, 0.01, 0), Eigen::Vector3d::Zero(), 0.005};
  EXPECT_NEAR(twoSampleCorrected(b, d).delta_theta.z(), 0.01 * 0.01 / 12.0, 1e-18);
}

// ---------------------------------------------------------------------------
// F against the mechanisation: perturb the truth by one error state, run the
// computed and the true trajectory with the same sensor readings for 1 s, and
// compare the error that results with the product of (I + F dt).

ErrorVector errorBetween(const InsState& est, const InsState& truth, const Eigen::Vector3d& dbg,
                         const Eigen::Vector3d& dba) {
  ErrorVector e = ErrorVector::Zero();
  e.segment<3>(ekf::kPos) = nedDifference(Eigen::Vector3d(truth.latitude, truth.longitude, truth.height),
                                          Eigen::Vector3d(est.latitude, est.longitude, est.height));
  e.segment<3>(ekf::kVel) = est.v_n - truth.v_n;
  e.segment<3>(ekf::kAtt) = rotationVectorFromQuaternion(truth.q_nb * est.q_nb.conjugate());
  e.segment<3>(ekf::kGyroBias) = dbg;
  e.segment<3>(ekf::kAccelBias) = dba;
  return e;
}

TEST(InsErrorModel, FMatchesNumericalDifferentiationOfTheMechanization) {
  InsState est = stateAt(45.0, 300.0, Eigen::Vector3d(40.0, 3.0, -2.0));
  est.v_n = Eigen::Vector3d(15.0, -8.0, 0.5);
  const double dt = 1.0 / 800.0;
  const Eigen::Vector3d w_b(0.02, -0.03, 0.1);   // rad/s, compensated reading
  const Eigen::Vector3d f_b(1.0, 0.5, -9.7);     // m/s^2
  const int steps = 800;

  ErrorVector eps = ErrorVector::Constant(1e-3);
  eps.segment<3>(ekf::kPos).setConstant(1.0);
  eps.segment<3>(ekf::kVel).setConstant(0.05);
  eps.segment<3>(ekf::kGyroBias).setConstant(1e-4);
  eps(ekf::kBaroBias) = 0.0;

  // Linear propagation along the computed trajectory.
  ErrorMatrix Phi = ErrorMatrix::Identity();
  {
    InsState s = est;
    MechanizationOutput out;
    for (int k = 0; k < steps; ++k) {
      InertialIncrement inc{w_b * dt, f_b * dt, dt};
      const Eigen::Matrix3d C0 = s.q_nb.toRotationMatrix();
      const InsState before = s;
      mechanize(inc, gravityNed(s.latitude, s.height), s, out);
      const ErrorMatrix F = errorDynamics(before.latitude, before.height, before.v_n, C0, out.f_n,
                                          normalGravity(before.latitude, before.height), w_b);
      Phi = ((ErrorMatrix::Identity() + F * dt) * Phi).eval();
    }
  }
  InsState computed = est;
  {
    MechanizationOutput out;
    for (int k = 0; k < steps; ++k) {
      mechanize(InertialIncrement{w_b * dt, f_b * dt, dt}, gravityNed(computed.latitude, computed.height), computed,
                out);
    }
  }
  for (int j = 0; j < ekf::kStates; ++j) {
    if (j == ekf::kBaroBias) continue;
    ErrorVector dx0 = ErrorVector::Zero();
    dx0(j) = eps(j);
    // The truth that this error describes.
    InsState truth = est;
    const Eigen::Vector3d dr = dx0.segment<3>(ekf::kPos);
    truth.latitude -= dr.x() / (meridianRadius(est.latitude) + est.height);
    truth.longitude -= dr.y() / ((primeVerticalRadius(est.latitude) + est.height) * std::cos(est.latitude));
    truth.height += dr.z();
    truth.v_n -= dx0.segment<3>(ekf::kVel);
    truth.q_nb = quaternionFromRotationVector(dx0.segment<3>(ekf::kAtt)) * est.q_nb;
    const Eigen::Vector3d dbg = dx0.segment<3>(ekf::kGyroBias), dba = dx0.segment<3>(ekf::kAccelBias);
    Eigen::Matrix3d dS;
    for (int i = 0; i < 3; ++i) dS.row(i) = dx0.segment<3>(ekf::kGyroScale + 3 * i).transpose();
    MechanizationOutput out;
    for (int k = 0; k < steps; ++k) {
      // The compensated reading is off by +d_b: the truth felt reading - d_b.
      mechanize(InertialIncrement{(w_b - dbg - dS * w_b) * dt, (f_b - dba) * dt, dt},
                gravityNed(truth.latitude, truth.height), truth, out);
    }
    ErrorVector numeric = errorBetween(computed, truth, dbg, dba);
    numeric.segment<9>(ekf::kGyroScale) = dx0.segment<9>(ekf::kGyroScale);
    const ErrorVector linear = Phi.col(j) * eps(j);
    // Second-order terms are of order eps^2; the tolerance is 1 % of the response.
    const double tol = 0.01 * linear.norm() + 1e-9;
    EXPECT_LT((numeric - linear).norm(), tol) << "error state " << j << "\nnumeric " << numeric.transpose()
                                              << "\nlinear  " << linear.transpose();
  }
}

// The covariance step skips the rows of F from ekf::kDynamic on (discretize,
// predictConstantTail): they must be zero for any state, and the shortcut
// must give the dense I + F T + (F T)^2 / 2.
TEST(InsErrorModel, OnlyThePositionVelocityAndAttitudeRowsOfFAreNonZero) {
  const Eigen::Matrix3d C = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const ErrorMatrix F = errorDynamics(0.6, 320.0, Eigen::Vector3d(14.0, -9.0, 0.4), C,
                                      Eigen::Vector3d(1.2, -0.8, -9.9), 9.80, Eigen::Vector3d(0.3, -0.1, 0.5));
  EXPECT_GT(F.topRows<ekf::kDynamic>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(F.bottomRows<ekf::kStates - ekf::kDynamic>().cwiseAbs().maxCoeff(), 0.0);

  ErrorVector q = ErrorVector::Constant(1e-6);
  const double T = 0.02;
  ErrorMatrix Phi, Qd;
  discretize(F, q, T, Phi, Qd);
  const ErrorMatrix FT = F * T;
  const ErrorMatrix dense = ErrorMatrix::Identity() + FT + 0.5 * FT * FT;
  EXPECT_LT((Phi - dense).cwiseAbs().maxCoeff(), 1e-15);
  constexpr int kRest = ekf::kStates - ekf::kDynamic;
  const Eigen::Matrix<double, kRest, kRest> tail = Phi.bottomRightCorner<kRest, kRest>();
  EXPECT_TRUE(tail.isIdentity(0.0));
  const Eigen::Matrix<double, kRest, ekf::kDynamic> below = Phi.bottomLeftCorner<kRest, ekf::kDynamic>();
  EXPECT_EQ(below.cwiseAbs().maxCoeff(), 0.0);
}

TEST(InsErrorModel, DiscretizationMatchesTheMatrixExponentialToSecondOrder) {
  ErrorMatrix F = ErrorMatrix::Zero();
  F.block<3, 3>(ekf::kPos, ekf::kVel).setIdentity();
  ErrorVector q = ErrorVector::Zero();
  q.segment<3>(ekf::kVel).setConstant(2.0);
  ErrorMatrix Phi, Qd;
  discretize(F, q, 0.1, Phi, Qd);
  // Double integrator: Phi = [I T; 0 I], Qd = q [T^3/3 T^2/2; T^2/2 T] (third order dropped).
  EXPECT_NEAR(Phi(0, 3), 0.1, 1e-15);
  EXPECT_NEAR(Phi(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(Qd(3, 3), 0.2, 1e-15);
  EXPECT_NEAR(Qd(0, 3), 2.0 * 0.01 / 2.0, 1e-15);
  EXPECT_NEAR(Qd(3, 0), Qd(0, 3), 0.0);
}

}  // namespace
}  // namespace vn::nav
