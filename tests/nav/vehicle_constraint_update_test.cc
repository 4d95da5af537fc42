// The land-vehicle constraint's measurement model against a direct
// computation: the body velocity of a perturbed "true" state.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <yaml-cpp/yaml.h>

#include "vn/nav/navigator.h"
#include "vn/nav/rotations.h"
#include "vn/nav/vehicle_constraint_update.h"

namespace vn::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

InsState drivingState() {
  InsState s;
  s.latitude = 45.0 * kDeg;
  s.longitude = 7.5 * kDeg;
  s.height = 300.0;
  s.q_nb = quaternionFromYpr(Eigen::Vector3d(30.0 * kDeg, 2.0 * kDeg, -1.0 * kDeg));
  s.v_n = Eigen::Vector3d(12.0, 7.0, -0.4);
  return s;
}

TEST(LandVehicleConstraint, InnovationIsTheLateralAndVerticalBodyVelocity) {
  const InsState s = drivingState();
  const Measurement<2> m = landVehicleMeasurement(s, 0.1, 0.3);
  const Eigen::Vector3d v_b = s.q_nb.conjugate() * s.v_n;
  EXPECT_NEAR(m.dz(0), v_b.y(), 1e-12);
  EXPECT_NEAR(m.dz(1), v_b.z(), 1e-12);
  EXPECT_DOUBLE_EQ(m.R(0, 0), 0.01);
  EXPECT_DOUBLE_EQ(m.R(1, 1), 0.09);
  EXPECT_DOUBLE_EQ(m.R(0, 1), 0.0);
}

TEST(LandVehicleConstraint, JacobianPredictsTheBodyVelocityOfAPerturbedState) {
  const InsState est = drivingState();
  const Measurement<2> m = landVehicleMeasurement(est, 0.1, 0.3);
  const Eigen::Vector3d v_b_est = est.q_nb.conjugate() * est.v_n;
  // Errors in the conventions of ins_state.h: dv = computed - true,
  // C_nb,true = (I + [phi x]) C_nb,computed.  The linear model leaves the
  // second-order terms, at most |phi| |dv| + |phi|^2 |v| / 2 (+ margin for
  // the rotation vector's own higher terms: bound x 1.5).
  for (double k : {1.0, 0.1}) {
    const Eigen::Vector3d dv = k * Eigen::Vector3d(0.05, -0.03, 0.02);
    const Eigen::Vector3d phi = k * Eigen::Vector3d(0.3 * kDeg, -0.2 * kDeg, 0.5 * kDeg);
    InsState truth = est;
    truth.v_n = est.v_n - dv;
    truth.q_nb = (quaternionFromRotationVector(phi) * est.q_nb).normalized();
    const Eigen::Vector3d v_b_true = truth.q_nb.conjugate() * truth.v_n;
    ErrorVector dx = ErrorVector::Zero();
    dx.segment<3>(ekf::kVel) = dv;
    dx.segment<3>(ekf::kAtt) = phi;
    const Eigen::Vector2d predicted = m.H * dx;
    const Eigen::Vector2d direct = (v_b_est - v_b_true).tail<2>();
    const double second_order = 1.5 * (phi.norm() * dv.norm() + 0.5 * phi.squaredNorm() * est.v_n.norm());
    EXPECT_LE((predicted - direct).norm(), second_order) << "scale " << k;
    EXPECT_GT(direct.norm(), 20.0 * second_order) << "the first-order part dominates at scale " << k;
  }
}

TEST(LandVehicleConstraint, OffByDefaultAndReadFromYaml) {
  const NavigatorOptions d;
  EXPECT_FALSE(d.land_vehicle) << "a generic INS must not assume a car";
  auto o = navigatorOptionsFromYaml(YAML::Load(
      "{land_vehicle: true, land_vehicle_lateral_sigma: 0.05, land_vehicle_vertical_sigma: 0.2, "
      "land_vehicle_interval: 0.2, land_vehicle_without_gnss: false, land_vehicle_after_fix_gap: 1.5, "
      "land_vehicle_pitch_per_accel: 0.5}"));
  ASSERT_TRUE(o.ok()) << o.message();
  EXPECT_TRUE(o->land_vehicle);
  EXPECT_EQ(o->land_vehicle_lateral_sigma, 0.05);
  EXPECT_EQ(o->land_vehicle_vertical_sigma, 0.2);
  EXPECT_EQ(o->land_vehicle_interval, 0.2);
  EXPECT_FALSE(o->land_vehicle_without_gnss);
  EXPECT_EQ(o->land_vehicle_after_fix_gap, 1.5);
  EXPECT_EQ(o->land_vehicle_pitch_per_accel, 0.5);
  auto zero = navigatorOptionsFromYaml(YAML::Load("{land_vehicle_pitch_per_accel: 0}"));
  ASSERT_TRUE(zero.ok()) << "0: a constant vertical sigma";
  auto bad = navigatorOptionsFromYaml(YAML::Load("{land_vehicle_lateral_sigma: 0}"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("land_vehicle_lateral_sigma"), std::string::npos) << bad.message();
}

}  // namespace
}  // namespace vn::nav
