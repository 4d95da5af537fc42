// The covariance algebra: Joseph-form updates keep P symmetric positive
// definite, agree with the textbook form when the gain is optimal, and the
// Mahalanobis distance is the chi-square statistic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>

#include "vn/nav/ins_error_model.h"
#include "vn/nav/kalman_filter.h"

namespace vn::nav {
namespace {

using Filter = KalmanFilter<16>;

Filter::Matrix randomCovariance(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Filter::Matrix A;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j) A(i, j) = n(rng);
  return A * A.transpose() + Filter::Matrix::Identity() * 0.1;
}

TEST(KalmanFilter, JosephUpdateMatchesTheStandardFormAndStaysSymmetricPositiveDefinite) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  Filter kf;
  kf.covariance() = randomCovariance(rng);
  for (int k = 0; k < 2000; ++k) {
    Eigen::Matrix<double, 3, 16> H;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 16; ++j) H(i, j) = n(rng);
    const Eigen::Vector3d dz(n(rng), n(rng), n(rng));
    // Tiny measurement noise: the standard form P - K H P loses symmetry and
    // definiteness here over many updates; Joseph's must not.
    const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * 1e-6;
    const Filter::Matrix P0 = kf.covariance();
    Filter::Vector dx;
    ASSERT_TRUE(kf.update(H, dz, R, dx));
    if (k == 0) {
      const Eigen::Matrix3d S = H * P0 * H.transpose() + R;
      const Eigen::Matrix<double, 16, 3> K = P0 * H.transpose() * S.inverse();
      const Filter::Matrix P_std = P0 - K * H * P0;
      EXPECT_LT((kf.covariance() - P_std).norm(), 1e-6 * P0.norm());
      EXPECT_LT((dx - K * dz).norm(), 1e-9 * (K * dz).norm() + 1e-12);
    }
    // Keep the filter excited: add process noise.
    Filter::Matrix Q = Filter::Matrix::Identity() * 0.01;
    kf.predict(Filter::Matrix::Identity(), Q);
    const Filter::Matrix& P = kf.covariance();
    ASSERT_EQ((P - P.transpose()).norm(), 0.0) << "after update " << k;
    Eigen::SelfAdjointEigenSolver<Filter::Matrix> es(P);
    ASSERT_GT(es.eigenvalues().minCoeff(), 0.0) << "after update " << k;
  }
}

// The navigator's filter: 25 states, a random covariance and real error
// dynamics (errorDynamics, discretizeBlocks).
using NavFilter = KalmanFilter<ekf::kStates>;

NavFilter::Matrix randomNavCovariance(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  NavFilter::Matrix A;
  for (int i = 0; i < ekf::kStates; ++i)
    for (int j = 0; j < ekf::kStates; ++j) A(i, j) = n(rng) * std::pow(10.0, (i % 5) - 3);
  return A * A.transpose() + NavFilter::Matrix::Identity() * 1e-6;
}

ErrorMatrix realErrorDynamics() {
  const Eigen::Matrix3d C = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return errorDynamics(0.6, 320.0, Eigen::Vector3d(14.0, -9.0, 0.4), C, Eigen::Vector3d(1.2, -0.8, -9.9), 9.80,
                       Eigen::Vector3d(0.3, -0.1, 0.5));
}

// The navigator's structured covariance step (the 10 leading rows of Phi,
// Qd's 16 x 16 noisy block) equals the dense Phi P Phi^T + Qd.
TEST(KalmanFilter, StructuredPredictionEqualsTheDenseOne) {
  std::mt19937_64 rng(5);
  ErrorVector qc = ErrorVector::Zero();
  qc.head<kNoisyStates>().setConstant(1e-4);
  const ErrorMatrix F = realErrorDynamics();
  DynamicRows Phi_rows;
  NoiseBlock Qd_block;
  discretizeBlocks(F, qc, 0.04, Phi_rows, Qd_block);
  ErrorMatrix Phi = ErrorMatrix::Identity();
  Phi.topRows<ekf::kDynamic>() = Phi_rows;
  ErrorMatrix Qd = ErrorMatrix::Zero();
  Qd.topLeftCorner<kNoisyStates, kNoisyStates>() = Qd_block;
  constexpr int kA = ekf::kDynamic + 1;
  for (int trial = 0; trial < 50; ++trial) {
    NavFilter dense, structured;
    dense.covariance() = structured.covariance() = randomNavCovariance(rng);
    dense.predict(Phi, Qd);
    structured.predictConstantTail<kA>(Phi.topLeftCorner<kA, kA>().eval(),
                                       Phi.topRightCorner<kA, ekf::kStates - kA>().eval(), Qd_block);
    const double scale = dense.covariance().cwiseAbs().maxCoeff();
    EXPECT_LE((structured.covariance() - dense.covariance()).cwiseAbs().maxCoeff(), 1e-12 * scale) << trial;
    EXPECT_EQ((structured.covariance() - structured.covariance().transpose()).cwiseAbs().maxCoeff(), 0.0);
  }
}

// The expanded Joseph update equals the Joseph form evaluated as written,
// (I - K H) P (I - K H)^T + K R K^T, with a GNSS-like H (position and
// attitude columns) and a dense random one.
TEST(KalmanFilter, ExpandedJosephUpdateEqualsTheJosephFormAsWritten) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    NavFilter kf;
    kf.covariance() = randomNavCovariance(rng);
    const NavFilter::Matrix P0 = kf.covariance();
    Eigen::Matrix<double, 3, ekf::kStates> H = Eigen::Matrix<double, 3, ekf::kStates>::Zero();
    if (trial % 2 == 0) {
      H.block<3, 3>(0, ekf::kPos).setIdentity();
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) H(i, ekf::kAtt + j) = 0.5 * n(rng);
    } else {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < ekf::kStates; ++j) H(i, j) = n(rng);
    }
    const Eigen::Vector3d dz(n(rng), n(rng), n(rng));
    const Eigen::Matrix3d R = Eigen::Vector3d(0.3, 0.4, 0.9).asDiagonal();
    NavFilter::Vector dx;
    ASSERT_TRUE(kf.update(H, dz, R, dx));
    const Eigen::Matrix3d S = H * P0 * H.transpose() + R;
    const Eigen::Matrix<double, ekf::kStates, 3> K = P0 * H.transpose() * S.inverse();
    const NavFilter::Matrix IKH = NavFilter::Matrix::Identity() - K * H;
    const NavFilter::Matrix joseph = IKH * P0 * IKH.transpose() + K * R * K.transpose();
    const NavFilter::Matrix sym = 0.5 * (joseph + joseph.transpose());
    const double scale = P0.cwiseAbs().maxCoeff();
    EXPECT_LE((kf.covariance() - sym).cwiseAbs().maxCoeff(), 1e-12 * scale) << trial;
    EXPECT_LE((dx - K * dz).cwiseAbs().maxCoeff(), 1e-12 * (K * dz).cwiseAbs().maxCoeff()) << trial;
  }
}

TEST(KalmanFilter, MahalanobisDistanceIsTheChiSquareStatistic) {
  Filter kf;
  kf.covariance() = Filter::Matrix::Identity() * 4.0;
  Eigen::Matrix<double, 1, 16> H = Eigen::Matrix<double, 1, 16>::Zero();
  H(0, 0) = 1.0;
  Eigen::Matrix<double, 1, 1> dz, R;
  dz << 3.0;
  R << 5.0;
  // S = 4 + 5 = 9, d2 = 9 / 9 = 1.
  EXPECT_NEAR(kf.mahalanobis2(H, dz, R), 1.0, 1e-12);
}

// The gated update (the navigator's one call per measurement) against the
// gate and update() it replaces: a GNSS-like H (position and attitude
// columns) or a dense random one, M = 3 and M = 1.
template <int M>
Eigen::Matrix<double, M, ekf::kStates> randomMeasurementMatrix(std::mt19937_64& rng, bool gnss_like) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, M, ekf::kStates> H = Eigen::Matrix<double, M, ekf::kStates>::Zero();
  for (int i = 0; i < M; ++i) {
    if (gnss_like) {
      H(i, ekf::kPos + i) = 1.0;
      for (int j = 0; j < 3; ++j) H(i, ekf::kAtt + j) = 0.5 * n(rng);
    } else {
      for (int j = 0; j < ekf::kStates; ++j) H(i, j) = n(rng);
    }
  }
  return H;
}

bool sameBits(const NavFilter::Matrix& a, const NavFilter::Matrix& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}
bool sameBits(const NavFilter::Vector& a, const NavFilter::Vector& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

template <int M>
void expectAcceptedEqualsUpdate(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    NavFilter gated, plain;
    gated.covariance() = plain.covariance() = randomNavCovariance(rng);
    const auto H = randomMeasurementMatrix<M>(rng, trial % 2 == 0);
    Eigen::Matrix<double, M, 1> dz;
    for (int i = 0; i < M; ++i) dz(i) = n(rng);
    const Eigen::Matrix<double, M, M> R = Eigen::Matrix<double, M, M>::Identity() * (0.1 + trial * 0.02);
    const double d2 = plain.mahalanobis2(H, dz, R);
    ASSERT_GE(d2, 0.0) << trial;
    NavFilter::Vector dx_gated = NavFilter::Vector::Zero(), dx_plain = NavFilter::Vector::Zero();
    // The gate just above the distance: accepted, with every bit of update().
    ASSERT_TRUE(gated.gatedUpdate(H, dz, R, std::nextafter(d2, 1e300), dx_gated)) << trial;
    ASSERT_TRUE(plain.update(H, dz, R, dx_plain)) << trial;
    EXPECT_TRUE(sameBits(gated.covariance(), plain.covariance())) << "M " << M << " trial " << trial;
    EXPECT_TRUE(sameBits(dx_gated, dx_plain)) << "M " << M << " trial " << trial;
  }
}

TEST(KalmanFilter, AcceptedGatedUpdateEqualsUpdateToTheBit) {
  expectAcceptedEqualsUpdate<3>(11);
  expectAcceptedEqualsUpdate<1>(12);
}

template <int M>
void expectRefusalLeavesTheFilterUntouched(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    NavFilter kf;
    kf.covariance() = randomNavCovariance(rng);
    const NavFilter::Matrix P0 = kf.covariance();
    const auto H = randomMeasurementMatrix<M>(rng, trial % 2 == 0);
    Eigen::Matrix<double, M, 1> dz;
    for (int i = 0; i < M; ++i) dz(i) = n(rng);
    const Eigen::Matrix<double, M, M> R = Eigen::Matrix<double, M, M>::Identity() * 0.3;
    const NavFilter::Vector sentinel = NavFilter::Vector::Constant(-7.0);
    NavFilter::Vector dx = sentinel;
    // The gate at the distance itself: refused (the distance must be below it).
    const double d2 = kf.mahalanobis2(H, dz, R);
    ASSERT_GT(d2, 0.0) << trial;
    EXPECT_FALSE(kf.gatedUpdate(H, dz, R, d2, dx)) << trial;
    EXPECT_TRUE(sameBits(kf.covariance(), P0)) << "M " << M << " trial " << trial;
    EXPECT_TRUE(sameBits(dx, sentinel)) << "M " << M << " trial " << trial;
    // An innovation covariance that is not positive definite: refused whatever the gate.
    const Eigen::Matrix<double, M, M> R_bad = -Eigen::Matrix<double, M, M>::Identity() * (1e3 * P0.cwiseAbs().maxCoeff() + 1.0);
    ASSERT_LT(kf.mahalanobis2(H, dz, R_bad), 0.0) << trial;
    EXPECT_FALSE(kf.gatedUpdate(H, dz, R_bad, 1e300, dx)) << trial;
    EXPECT_TRUE(sameBits(kf.covariance(), P0)) << "M " << M << " trial " << trial;
    EXPECT_TRUE(sameBits(dx, sentinel)) << "M " << M << " trial " << trial;
    // A non-finite innovation (its distance NaN): refused whatever the gate,
    // P not reduced for a correction that could not be applied.
    Eigen::Matrix<double, M, 1> dz_nan = dz;
    dz_nan(trial % M) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(kf.gatedUpdate(H, dz_nan, R, 1e300, dx)) << trial;
    EXPECT_TRUE(sameBits(kf.covariance(), P0)) << "M " << M << " trial " << trial;
    EXPECT_TRUE(sameBits(dx, sentinel)) << "M " << M << " trial " << trial;
  }
}

TEST(KalmanFilter, RefusedGatedUpdateLeavesPAndTheEstimateUntouched) {
  expectRefusalLeavesTheFilterUntouched<3>(13);
  expectRefusalLeavesTheFilterUntouched<1>(14);
}

TEST(KalmanFilter, ConditioningFloorsTheDiagonalAndRemovesNaN) {
  Filter kf;
  Filter::Vector floor = Filter::Vector::Constant(1e-6), ceiling = Filter::Vector::Constant(100.0);
  kf.setBounds(floor, ceiling);
  kf.covariance().setIdentity();
  kf.covariance()(3, 3) = -1.0;
  kf.covariance()(4, 4) = std::numeric_limits<double>::quiet_NaN();
  kf.covariance()(5, 5) = 1e4;
  kf.condition();
  EXPECT_EQ(kf.covariance()(3, 3), 1e-6);
  EXPECT_EQ(kf.covariance()(4, 4), 1e-6);
  EXPECT_NEAR(kf.covariance()(5, 5), 100.0, 1e-9);
}

}  // namespace
}  // namespace vn::nav
