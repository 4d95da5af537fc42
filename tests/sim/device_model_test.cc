// The device side end to end on the static scenario: INS mode sequence
// through a scheduled 60 s GNSS outage, status bits, nav errors against the
// truth, HSI convergence, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"
#include "vn/sim/device_model.h"

namespace vn::sim {
namespace {

using protocol::binary::InsMode;
using protocol::binary::InsStatus;
constexpr double kDeg = 0.017453292519943295;

SimConfig config(double duration) {
  SimConfig c;
  c.scenario = "static";
  c.scenario_options.duration = duration;
  c.scenario_options.seed = 7;
  c.gnss.outages = {{100.0, 60.0}};
  c.onboard_navigator = false;  // these tests check the modelled INS (onboard_nav.h)
  return c;
}

double angleDiff(double a, double b) { return std::remainder(a - b, 360.0); }

TEST(DeviceModel, InsModesThroughGnssOutageAndErrorsWithinBounds) {
  const SimConfig c = config(200.0);
  auto sim = PhysicsSimulation::create(c, VN_DATA_DIR);
  ASSERT_TRUE(sim.ok()) << sim.message();
  RegisterFile regs;
  DeviceModel device(DeviceModelOptions::fromConfig(c), regs);
  DeviceSnapshot snap;
  double first_tracking = -1, first_loss = -1, back_tracking = -1;
  int checked = 0;
  while (!sim->done()) {
    const PhysicsSample& s = sim->step();
    device.step(s, regs, snap);
    const double t = s.truth.truth.time;
    const InsStatus st{snap.ins_status};
    if (snap.tick == 0) {
      EXPECT_EQ(st.mode(), InsMode::kNotTracking);
      EXPECT_FALSE(snap.out.time.status.timeOk());
    }
    if (st.mode() == InsMode::kTracking && first_tracking < 0) first_tracking = t;
    if (st.mode() == InsMode::kLossOfGnss && first_loss < 0) first_loss = t;
    if (first_loss > 0 && back_tracking < 0 && st.mode() == InsMode::kTracking) back_tracking = t;
    if (t > 101.5 && t < 160.0) {
      EXPECT_FALSE(st.gnssFix()) << t;
    }
    if (t > 20.0 && t < 99.0) {
      EXPECT_TRUE(st.gnssFix()) << t;
    }
    EXPECT_EQ(st.error(), 0) << t;
    EXPECT_EQ(snap.ins_status, snap.out.ins.status.raw);

    // Errors against the truth, from the outputs (independently of the model's bookkeeping).
    if (st.mode() == InsMode::kTracking || (t > 100 && t < 144)) {
      const TruthState& tr = s.truth.truth;
      const Eigen::Vector3d ypr_true = nav::yprToDegrees(nav::yprFromQuaternion(tr.q_nb));
      const auto& ypr = snap.out.attitude.ypr;
      const auto& u = snap.out.attitude.ypr_u;
      EXPECT_LE(std::abs(angleDiff(ypr(0), ypr_true(0))), 4.5 * u(0) + 1e-4) << t;
      EXPECT_LE(std::abs(ypr(1) - ypr_true(1)), 4.5 * u(1) + 1e-4) << t;
      EXPECT_LE(std::abs(angleDiff(ypr(2), ypr_true(2))), 4.5 * u(2) + 1e-4) << t;
      const double R_M = nav::meridianRadius(tr.latitude), R_N = nav::primeVerticalRadius(tr.latitude);
      const auto& lla = snap.out.ins.pos_lla;
      const Eigen::Vector3d dp((lla(0) * kDeg - tr.latitude) * (R_M + tr.height),
                               (lla(1) * kDeg - tr.longitude) * (R_N + tr.height) * std::cos(tr.latitude),
                               tr.height - lla(2));
      EXPECT_LE(dp.norm(), 3.0 * snap.out.ins.pos_u) << t;
      const Eigen::Vector3d dv = snap.out.ins.vel_ned.cast<double>() - tr.velocity_ned;
      EXPECT_LE(dv.norm(), 3.0 * snap.out.ins.vel_u) << t;
      if (st.mode() == InsMode::kTracking && t > 30.0 && t < 99.0) {  // converged
        // The documented tracking figures: 0.2 deg heading, 0.03 deg pitch/roll, ~1 m, 0.05 m/s.
        EXPECT_LE(u(0), 0.25);
        EXPECT_LE(u(1), 0.05);
        EXPECT_LE(snap.out.ins.pos_u, 2.0);
        EXPECT_LE(snap.out.ins.vel_u, 0.1);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 100000);
  // Mode 1 at the first fix, tracking within a few seconds with the magnetometer.
  EXPECT_GT(first_tracking, 0.5);
  EXPECT_LT(first_tracking, 10.0);
  // The last fix before the outage is delivered just before 100 s: Loss of GNSS 45 s later.
  EXPECT_GT(first_loss, 144.5);
  EXPECT_LT(first_loss, 145.5);
  // Back to tracking with the first fix after the outage (160 s + latency).
  EXPECT_GT(back_tracking, 160.0);
  EXPECT_LT(back_tracking, 161.0);
  EXPECT_TRUE(snap.out.time.status.timeOk());
}

TEST(DeviceModel, OnboardHsiConvergesAndKmdShowsInVpeStatus) {
  const SimConfig c = config(60.0);
  auto sim = PhysicsSimulation::create(c, VN_DATA_DIR);
  ASSERT_TRUE(sim.ok()) << sim.message();
  RegisterFile regs;  // register 44 factory default 1,3,5: run, applied, fast
  DeviceModel device(DeviceModelOptions::fromConfig(c), regs);
  DeviceSnapshot snap;
  while (!sim->done()) {
    device.step(sim->step(), regs, snap);
  }
  device.updateRegisters(snap, regs);
  // Identity registers 23 and 26: the target is C = S^-1, B = hard iron (mag_model.h).
  const Eigen::Matrix3d C_true = c.mag.soft_iron.inverse();
  const Compensation est = compensationFromRegister(regs.get(47));
  EXPECT_LT((est.C - C_true).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((est.B - c.mag.hard_iron).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_EQ(snap.vpe_status & VpeStatus::kKnownMagDisturbance, 0);
  device.setKnownMagneticDisturbance(true);
  device.setKnownAccelerationDisturbance(true);
  auto sim2 = PhysicsSimulation::create(c, VN_DATA_DIR);
  device.step(sim2->step(), regs, snap);
  EXPECT_NE(snap.vpe_status & VpeStatus::kKnownMagDisturbance, 0);
  EXPECT_NE(snap.vpe_status & VpeStatus::kKnownAccelDisturbance, 0);
}

TEST(DeviceModel, IncrementsConsistentWithRatesAndRegister26AfterReset) {
  SimConfig c = config(2.0);
  auto sim = PhysicsSimulation::create(c, VN_DATA_DIR);
  ASSERT_TRUE(sim.ok());
  RegisterFile regs;
  ASSERT_TRUE(regs.write(26, "0,1,0,-1,0,0,0,0,1", SerialPort::kOne).ok());  // before start-up
  DeviceModel device(DeviceModelOptions::fromConfig(c), regs);
  DeviceSnapshot snap;
  for (int k = 0; k < 800; ++k) {
    const PhysicsSample& s = sim->step();
    device.step(s, regs, snap);
    const Eigen::Vector3d dth = snap.tick_delta_theta / snap.tick_dt;
    // Same noise sample in rate and increment: they agree to the rate change over a tick.
    EXPECT_LT((dth - device.imuOutput().nav_gyro).norm(), 1e-3);
    // Rotated: user X = body Y.
    EXPECT_NEAR(snap.tick_delta_v.x(), s.imu.delta_v.y(), 1e-12);
    EXPECT_NEAR(snap.tick_delta_v.y(), -s.imu.delta_v.x(), 1e-12);
  }
}

TEST(DeviceModel, Deterministic) {
  auto run = [] {
    const SimConfig c = config(20.0);
    auto sim = PhysicsSimulation::create(c, VN_DATA_DIR);
    RegisterFile regs;
    DeviceModel device(DeviceModelOptions::fromConfig(c), regs);
    DeviceSnapshot snap;
    std::vector<double> v;
    while (!sim->done()) {
      device.step(sim->step(), regs, snap);
      if (snap.tick % 97 == 0)
        v.insert(v.end(), {snap.out.attitude.ypr(0), snap.out.ins.pos_lla(0), snap.out.imu.accel(2),
                           static_cast<double>(snap.ins_status), snap.gyro_bias(1),
                           static_cast<double>(snap.out.time.gps_ns)});
    }
    return v;
  };
  EXPECT_EQ(run(), run());
}

}  // namespace
}  // namespace vn::sim
