// discretizeBlocks, the covariance step's discretisation, against the dense
// discretize: the same Phi and Qd on real error dynamics (errorDynamics at
// random states), where it forms (F T)^2 block by block and keeps only
// Phi's dynamic rows and Qd's noisy block.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Geometry>

#include "vn/nav/ins_error_model.h"

namespace vn::nav {
namespace {

TEST(InsErrorModel, DiscretizeBlocksEqualsTheDenseDiscretization) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ProcessNoise noise;
  noise.velocity_random_walk = 1.4e-3;
  noise.angle_random_walk = 8.7e-5;
  noise.gyro_bias_drive = 2e-6;
  noise.accel_bias_drive = 3e-5;
  noise.baro_bias_drive = 0.05;
  const ErrorVector qc = processNoiseDiagonal(noise);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Matrix3d C =
        (Eigen::AngleAxisd(3.0 * u(rng), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(1.2 * u(rng), Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(3.0 * u(rng), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Eigen::Vector3d v(60.0 * u(rng), 60.0 * u(rng), 10.0 * u(rng));
    const Eigen::Vector3d f(5.0 * u(rng), 5.0 * u(rng), -9.8 + 3.0 * u(rng));
    const Eigen::Vector3d w(2.0 * u(rng), 2.0 * u(rng), 2.0 * u(rng));
    const ErrorMatrix F = errorDynamics(1.4 * u(rng), 3000.0 * (u(rng) + 1.0), v, C, f, 9.8, w);
    const double T = 0.04 * (1.0 + u(rng));  // up to two covariance intervals
    ErrorMatrix Phi, Qd;
    discretize(F, qc, T, Phi, Qd);
    DynamicRows Phi_rows;
    NoiseBlock Qd_block;
    discretizeBlocks(F, qc, T, Phi_rows, Qd_block);
    ErrorMatrix Phi_b = ErrorMatrix::Identity();
    Phi_b.topRows<ekf::kDynamic>() = Phi_rows;
    ErrorMatrix Qd_b = ErrorMatrix::Zero();
    Qd_b.topLeftCorner<kNoisyStates, kNoisyStates>() = Qd_block;
    // Per element, relative to the largest element: the block products sum
    // the same non-zero terms in another order.
    EXPECT_LE((Phi_b - Phi).cwiseAbs().maxCoeff(), 1e-12 * Phi.cwiseAbs().maxCoeff()) << "trial " << trial;
    EXPECT_LE((Qd_b - Qd).cwiseAbs().maxCoeff(), 1e-12 * Qd.cwiseAbs().maxCoeff()) << "trial " << trial;
    // Not vacuous: the blocks it skips are non-trivial elsewhere.
    ASSERT_GT((Phi.block<3, 3>(ekf::kVel, ekf::kGyroScale).cwiseAbs().maxCoeff()), 0.0);
    ASSERT_GT((Qd.block<3, 3>(ekf::kAtt, ekf::kGyroBias).cwiseAbs().maxCoeff()), 0.0);
  }
}

}  // namespace
}  // namespace vn::nav
