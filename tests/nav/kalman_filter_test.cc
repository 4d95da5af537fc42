// The covariance algebra: Joseph-form updates keep P symmetric positive
// definite, agree with the textbook form when the gain is optimal, and the
// Mahalanobis distance is the chi-square statistic.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Eigenvalues>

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
