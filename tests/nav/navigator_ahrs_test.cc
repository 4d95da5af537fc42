// The AHRS fallback inside the navigator: without any GNSS the attitude comes
// from the accelerometer and magnetometer; when fixes arrive the INS takes
// over from the AHRS attitude without a jump in the output.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "nav_sim_harness.h"
#include "vn/sim/gnss_sample.h"

namespace vn::nav::testing {
namespace {

// One simulator step into the navigator: the IMU increments with the
// magnetometer corrected by the simulated hard/soft iron, and the GNSS fix
// when the receiver delivers one.  Returns the IMU sample fed.
ImuSample feedStep(Navigator& nav, const vn::sim::PhysicsSample& s, const Eigen::Matrix3d& mag_C,
                   const Eigen::Vector3d& hard_iron) {
  ImuSample imu;
  imu.time = s.truth.truth.time;
  imu.dt = s.imu.dt;
  imu.delta_theta = s.imu.delta_theta;
  imu.delta_v = s.imu.delta_v;
  imu.has_mag = true;
  imu.mag = mag_C * (s.mag - hard_iron);
  nav.addImu(imu);
  if (s.gnss) {
    nav.addGnss(vn::sim::gnssSampleFromFix(*s.gnss, 0.05));
  }
  return imu;
}

// Measured: largest output step 0.043 deg (it was 0.07 deg before the INS
// took the AHRS tilt as correlated with the accelerometer bias and blended
// its first corrections in).
TEST(NavigatorAhrs, NoGnssGivesAnAhrsAttitudeAndTheInsTakesOverWithoutAJump) {
  auto c = vn::sim::simConfigFromYamlText(
      "seed: 5\nscenario: {name: static, duration: 45, static: {heading: 70, pitch: 2, roll: -3}}\n"
      "gnss: {horizontal_sigma: 1.5, vertical_sigma: 3.0, position_correlation_time: 0.001, outages: [\"0:30\"]}\n");
  ASSERT_TRUE(c.ok()) << c.message();
  auto sim = vn::sim::PhysicsSimulation::create(*c, VN_DATA_DIR);
  ASSERT_TRUE(sim.ok()) << sim.message();
  auto wmm = MagneticModel::load(std::string(VN_DATA_DIR) + "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm.ok());
  NavigatorOptions o;
  o.decimal_year = c->scenario_options.decimal_year;
  o.has_ahrs_position = true;
  o.ahrs_position = Eigen::Vector3d(c->scenario_options.latitude_deg, c->scenario_options.longitude_deg,
                                    c->scenario_options.height);
  auto nav = Navigator::create(o, &*wmm);
  ASSERT_TRUE(nav.ok()) << nav.message();
  const Eigen::Matrix3d mag_C = c->mag.soft_iron.inverse();
  bool prev_valid = false;
  Eigen::Quaterniond prev_q = Eigen::Quaterniond::Identity();
  double max_step = 0.0, max_ahrs_tilt_err = 0.0, max_ahrs_yaw_err = 0.0;
  bool saw_ahrs = false, saw_ins = false;
  double handover_time = -1.0, max_step_time = -1.0;
  int ahrs_outputs = 0, ahrs_sigma_claimed = 0;
  while (!sim->done()) {
    const vn::sim::PhysicsSample& s = sim->step();
    const ImuSample imu = feedStep(**nav, s, mag_C, c->mag.hard_iron);
    const NavSolution& sol = (*nav)->solution();
    const double t = imu.time;
    if (sol.valid && sol.ahrs) {
      // No fix yet and no velocity estimate: neither sigma may claim one.
      ++ahrs_outputs;
      if (!(sol.velocity_sigma.array() == kNotEstimated).all() || !(sol.position_sigma.array() == kNotEstimated).all())
        ++ahrs_sigma_claimed;
    }
    if (sol.valid && sol.ahrs && t > 10.0) {
      saw_ahrs = true;
      EXPECT_LT(t, 30.5) << "AHRS only while there is no GNSS";
      const Eigen::Vector3d e = sol.ypr - yprFromQuaternion(s.truth.truth.q_nb);
      max_ahrs_tilt_err = std::max({max_ahrs_tilt_err, std::abs(e.y()), std::abs(wrapPi(e.z()))});
      max_ahrs_yaw_err = std::max(max_ahrs_yaw_err, std::abs(wrapPi(e.x())));
    }
    if (sol.valid && !sol.ahrs) {
      if (!saw_ins) handover_time = t;
      saw_ins = true;
    }
    // At rest the attitude does not change: once the AHRS has settled (15 s),
    // every change between outputs is a jump.
    if (sol.valid && prev_valid && t > 15.0) {
      const double step = rotationVectorFromQuaternion(sol.q_nb * prev_q.conjugate()).norm();
      if (step > max_step) {
        max_step = step;
        max_step_time = t;
      }
    }
    prev_valid = sol.valid;
    prev_q = sol.q_nb;
  }
  EXPECT_TRUE(saw_ahrs);
  EXPECT_TRUE(saw_ins);
  EXPECT_GT(handover_time, 30.0);
  EXPECT_GT(ahrs_outputs, 0);
  EXPECT_EQ(ahrs_sigma_claimed, 0) << "AHRS outputs with a position/velocity sigma the AHRS does not estimate";
  std::printf("AHRS: max tilt error %.3f deg, max yaw error %.3f deg; largest output step %.4f deg at %.3f s (hand-over at %.2f s)\n",
              max_ahrs_tilt_err / kDeg, max_ahrs_yaw_err / kDeg, max_step / kDeg, max_step_time, handover_time);
  EXPECT_LT(max_ahrs_tilt_err, 0.5 * kDeg);
  EXPECT_LT(max_ahrs_yaw_err, 3.0 * kDeg);
  EXPECT_LT(max_step, 0.05 * kDeg) << "no jump in the attitude output, hand-over included";
}

struct HandOverRun {
  double max_step_after_handover = 0.0;  // rad, largest output step in the 2 s after the hand-over
  double handover_time = -1.0;
  Eigen::Quaterniond final_q = Eigen::Quaterniond::Identity();
};

HandOverRun runHandOver(double blend_time) {
  HandOverRun out;
  auto c = vn::sim::simConfigFromYamlText(
      "seed: 6\nscenario: {name: static, duration: 40, static: {heading: 200, pitch: -1, roll: 4}}\n"
      "gnss: {horizontal_sigma: 1.5, vertical_sigma: 3.0, position_correlation_time: 0.001, outages: [\"0:30\"]}\n");
  EXPECT_TRUE(c.ok());
  if (!c.ok()) return out;
  auto sim = vn::sim::PhysicsSimulation::create(*c, VN_DATA_DIR);
  auto wmm = MagneticModel::load(std::string(VN_DATA_DIR) + "/wmm/WMM2025.COF");
  EXPECT_TRUE(sim.ok() && wmm.ok());
  if (!sim.ok() || !wmm.ok()) return out;
  NavigatorOptions o;
  o.decimal_year = c->scenario_options.decimal_year;
  o.has_ahrs_position = true;
  o.ahrs_position = Eigen::Vector3d(c->scenario_options.latitude_deg, c->scenario_options.longitude_deg,
                                    c->scenario_options.height);
  o.handover_blend_time = blend_time;
  auto nav = Navigator::create(o, &*wmm);
  EXPECT_TRUE(nav.ok());
  if (!nav.ok()) return out;
  const Eigen::Matrix3d mag_C = c->mag.soft_iron.inverse();
  Eigen::Quaterniond prev_q = Eigen::Quaterniond::Identity();
  bool prev_valid = false;
  while (!sim->done()) {
    const ImuSample imu = feedStep(**nav, sim->step(), mag_C, c->mag.hard_iron);
    const NavSolution& sol = (*nav)->solution();
    if (sol.valid && !sol.ahrs && out.handover_time < 0.0) out.handover_time = imu.time;
    if (sol.valid && prev_valid && out.handover_time > 0.0 && imu.time <= out.handover_time + 2.0) {
      out.max_step_after_handover =
          std::max(out.max_step_after_handover, rotationVectorFromQuaternion(sol.q_nb * prev_q.conjugate()).norm());
    }
    prev_valid = sol.valid;
    prev_q = sol.q_nb;
  }
  out.final_q = prev_q;
  return out;
}

// handover_blend_time: the INS's first corrections reach the output smoothed
// (no larger steps than without the blend), and the blend dies out: 8 s
// later the output is the filter's own attitude.
TEST(NavigatorAhrs, HandOverBlendSmoothsTheFirstCorrectionsAndDiesOut) {
  const HandOverRun blended = runHandOver(2.0);
  const HandOverRun plain = runHandOver(0.0);
  std::printf("largest step in the 2 s after the hand-over: %.4f deg blended, %.4f deg without\n",
              blended.max_step_after_handover / kDeg, plain.max_step_after_handover / kDeg);
  EXPECT_GT(blended.handover_time, 30.0);
  EXPECT_NEAR(blended.handover_time, plain.handover_time, 1e-9);
  EXPECT_LE(blended.max_step_after_handover, plain.max_step_after_handover);
  EXPECT_LT(rotationVectorFromQuaternion(blended.final_q * plain.final_q.conjugate()).norm(), 0.001 * kDeg);
}

}  // namespace
}  // namespace vn::nav::testing
