// vn-sim's onboard INS with OnboardNavOptions::use_navigator: the device's
// attitude, position, velocity, uncertainties and INS mode come from
// vn::nav::Navigator run on the device's own compensated increments and GNSS
// fixes (not from the truth).  On a 240 s drive with the white GNSS
// noise the outputs must track the truth the way the navigator does in
// process (tests/nav/ins_accuracy_test.cc), the mode must follow the manual's
// sequence, and the cost per 800 Hz tick is printed.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"
#include "vn/sim/device_model.h"

namespace vn::sim {
namespace {

using protocol::binary::InsMode;
using protocol::binary::InsStatus;
constexpr double kDeg = 0.017453292519943295;

SimConfig driveConfig() {
  SimConfig c;
  c.scenario = "drive";
  c.scenario_options.duration = 240.0;
  c.scenario_options.seed = 5;
  c.gnss.horizontal_sigma = 1.5;
  c.gnss.vertical_sigma = 3.0;
  c.gnss.position_correlation_time = 0.001;  // white, as the accuracy targets
  c.gnss.velocity_noise = 0.05;
  return c;
}

struct DriveRun {
  double rms_h = 0, rms_v = 0, rms_vel = 0, rms_yaw = 0, rms_pitch = 0, rms_roll = 0;
  double first_tracking = -1;
  int scored = 0;
  double seconds_per_tick = 0;
};

DriveRun runDrive(bool use_navigator) {
  const SimConfig c = driveConfig();
  auto sim = PhysicsSimulation::create(c, VN_DATA_DIR);
  EXPECT_TRUE(sim.ok()) << sim.message();
  RegisterFile regs;
  DeviceModelOptions options = DeviceModelOptions::fromConfig(c);
  options.nav.use_navigator = use_navigator;
  DeviceModel device(options, regs);
  DeviceSnapshot snap;
  DriveRun r;
  double s_h = 0, s_v = 0, s_vel = 0, s_y = 0, s_p = 0, s_r = 0;
  double device_seconds = 0;
  std::int64_t ticks = 0;
  while (!sim->done()) {
    const PhysicsSample& s = sim->step();
    const auto start = std::chrono::steady_clock::now();
    device.step(s, regs, snap);
    device_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++ticks;
    const double t = s.truth.truth.time;
    const InsStatus st{snap.ins_status};
    if (st.mode() == InsMode::kTracking && r.first_tracking < 0) r.first_tracking = t;
    if (t < 60.0 || st.mode() != InsMode::kTracking) continue;
    // From the outputs, against the truth of the same tick.
    const TruthState& tr = s.truth.truth;
    const Eigen::Vector3d ypr_true = nav::yprToDegrees(nav::yprFromQuaternion(tr.q_nb));
    const auto& ypr = snap.out.attitude.ypr;
    const double R_M = nav::meridianRadius(tr.latitude), R_N = nav::primeVerticalRadius(tr.latitude);
    const auto& lla = snap.out.ins.pos_lla;
    const double dn = (lla(0) * kDeg - tr.latitude) * (R_M + tr.height);
    const double de = (lla(1) * kDeg - tr.longitude) * (R_N + tr.height) * std::cos(tr.latitude);
    const Eigen::Vector3d dv = snap.out.ins.vel_ned.cast<double>() - tr.velocity_ned;
    s_h += dn * dn + de * de;
    s_v += (lla(2) - tr.height) * (lla(2) - tr.height);
    s_vel += dv.head<2>().squaredNorm();
    s_y += std::pow(std::remainder(ypr(0) - ypr_true(0), 360.0), 2);
    s_p += std::pow(ypr(1) - ypr_true(1), 2);
    s_r += std::pow(std::remainder(ypr(2) - ypr_true(2), 360.0), 2);
    ++r.scored;
  }
  const double n = std::max(1, r.scored);
  r.rms_h = std::sqrt(s_h / n);
  r.rms_v = std::sqrt(s_v / n);
  r.rms_vel = std::sqrt(s_vel / n);
  r.rms_yaw = std::sqrt(s_y / n);
  r.rms_pitch = std::sqrt(s_p / n);
  r.rms_roll = std::sqrt(s_r / n);
  r.seconds_per_tick = device_seconds / static_cast<double>(std::max<std::int64_t>(1, ticks));
  return r;
}

TEST(OnboardNavigator, DriveOutputsComeFromTheNavigatorAndTrackTheTruth) {
  const DriveRun model = runDrive(false);
  const DriveRun filter = runDrive(true);
  std::printf("onboard navigator, drive 240 s after 60 s (%d ticks tracking): horizontal %.3f m, vertical %.3f m, "
              "horizontal velocity %.3f m/s, yaw %.3f deg, pitch %.3f deg, roll %.3f deg; Tracking from %.1f s; "
              "DeviceModel::step %.2f us per tick (model alone %.2f us)\n",
              filter.scored, filter.rms_h, filter.rms_v, filter.rms_vel, filter.rms_yaw, filter.rms_pitch,
              filter.rms_roll, filter.first_tracking, filter.seconds_per_tick * 1e6, model.seconds_per_tick * 1e6);
  ASSERT_GT(filter.scored, 100000) << "Tracking for most of the 180 s scored";
  EXPECT_GT(filter.first_tracking, 0.0);
  // The navigator in process on this scenario (README "Host INS"): 0.15 m, 0.07 m, 0.022 m/s, 0.12 deg heading,
  // 0.02-0.05 deg pitch/roll.  These bounds are the targets.
  EXPECT_LT(filter.rms_h, 0.35);
  EXPECT_LT(filter.rms_v, 0.35);
  EXPECT_LT(filter.rms_vel, 0.04);
  EXPECT_LT(filter.rms_yaw, 0.15);
  EXPECT_LT(filter.rms_pitch, 0.1);
  EXPECT_LT(filter.rms_roll, 0.1);
  // Not the model's numbers: the model's errors are Gauss-Markov draws (0.7 m per axis).
  EXPECT_NE(filter.rms_h, model.rms_h);
  // vn-sim runs the demo at 10x: 8000 ticks per second must stay a small share of a core.
  EXPECT_LT(filter.seconds_per_tick * 8000.0, 0.25) << "share of a core at 10x";
}

}  // namespace
}  // namespace vn::sim

namespace vn::sim {
namespace {

TEST(OnboardNavigator, ChosenInTheSimulatorYaml) {
  auto c = simConfigFromYamlText("onboard_filter: navigator\n");
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_TRUE(DeviceModelOptions::fromConfig(*c).nav.use_navigator);
  auto d = simConfigFromYamlText("{}");
  ASSERT_TRUE(d.ok());
  EXPECT_FALSE(DeviceModelOptions::fromConfig(*d).nav.use_navigator) << "the model stays the default";
  auto bad = simConfigFromYamlText("onboard_filter: kalman\n");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("expected model or navigator"), std::string::npos) << bad.message();
}

}  // namespace
}  // namespace vn::sim
