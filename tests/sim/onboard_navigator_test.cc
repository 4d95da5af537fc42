// vn-sim's onboard INS with OnboardNavOptions::use_navigator: the device's
// attitude, position, velocity, uncertainties and INS mode come from
// vn::nav::Navigator run on the device's own compensated increments and GNSS
// fixes (not from the truth).  On a 240 s drive with the white GNSS
// noise the outputs must track the truth the way the navigator does in
// process (tests/nav/ins_accuracy_test.cc), the mode must follow the manual's
// sequence, and the cost per 800 Hz tick is printed.
#include <gtest/gtest.h>

#include <time.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"
#include "vn/sim/device_model.h"

namespace vn::sim {
namespace {

using protocol::binary::InsMode;
using protocol::binary::InsStatus;
constexpr double kDeg = 0.017453292519943295;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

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
  SimConfig with = c;
  with.onboard_navigator = use_navigator;
  auto options = DeviceModelOptions::fromConfig(with, VN_DATA_DIR);  // with the device's WMM
  EXPECT_TRUE(options.ok()) << options.message();
  DeviceModel device(*options, regs);
  DeviceSnapshot snap;
  DriveRun r;
  double s_h = 0, s_v = 0, s_vel = 0, s_y = 0, s_p = 0, s_r = 0;
  double device_seconds = 0;
  std::int64_t ticks = 0;
  while (!sim->done()) {
    const PhysicsSample& s = sim->step();
    // CPU time of this thread, not wall time: the machine is shared and wall time counts the others.
    const double start = threadCpuSeconds();
    device.step(s, regs, snap);
    device_seconds += threadCpuSeconds() - start;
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
              "DeviceModel::step %.2f us CPU per tick (model alone %.2f us)\n",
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
  auto c = simConfigFromYamlText("onboard_filter: model\n");
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_FALSE(DeviceModelOptions::fromConfig(*c).nav.use_navigator);
  auto d = simConfigFromYamlText("{}");
  ASSERT_TRUE(d.ok());
  EXPECT_TRUE(DeviceModelOptions::fromConfig(*d).nav.use_navigator) << "the navigator is the default";
  auto e = simConfigFromYamlText("onboard_filter: navigator\n");
  ASSERT_TRUE(e.ok()) << e.message();
  EXPECT_TRUE(DeviceModelOptions::fromConfig(*e).nav.use_navigator);
  auto bad = simConfigFromYamlText("onboard_filter: kalman\n");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("expected model or navigator"), std::string::npos) << bad.message();
}

}  // namespace
}  // namespace vn::sim

namespace vn::sim {
namespace {

// A unit at rest: heading only from the magnetometer against the device's WMM.
// The manual's status word (register 63): Not tracking (awaiting
// initialisation, no fix yet) -> Aligning -> Tracking (attitude 1 sigma under
// 2 deg), and no other mode on the way.
struct StaticRun {
  std::vector<InsMode> sequence;  // the modes in the order they appeared, repeats folded
  double first_tracking = -1;
  double max_yaw_error = 0, max_tilt_error = 0;  // deg, while Tracking
  Eigen::Vector3d gyro_bias_at_start = Eigen::Vector3d::Zero();
};

StaticRun runStatic(bool with_wmm, const Eigen::Vector3d& startup_gyro_bias = Eigen::Vector3d::Zero()) {
  SimConfig c;
  c.scenario = "static";
  c.scenario_options.duration = 90.0;
  c.scenario_options.seed = 3;
  c.static_options.heading_deg = 70.0;
  c.static_options.pitch_deg = 2.0;
  c.static_options.roll_deg = -3.0;
  c.onboard_navigator = true;
  auto sim = PhysicsSimulation::create(c, VN_DATA_DIR);
  EXPECT_TRUE(sim.ok()) << sim.message();
  auto options = DeviceModelOptions::fromConfig(c, VN_DATA_DIR);
  EXPECT_TRUE(options.ok()) << options.message();
  if (!with_wmm) options->nav.magnetic_model.reset();
  RegisterFile regs;
  auto sfb = regs.get(74);
  for (int i = 0; i < 3; ++i) sfb.setReal(static_cast<std::size_t>(i), startup_gyro_bias(i));
  regs.set(sfb);
  DeviceModel device(*options, regs);
  DeviceSnapshot snap;
  StaticRun r;
  bool first = true;
  while (!sim->done()) {
    const PhysicsSample& s = sim->step();
    device.step(s, regs, snap);
    if (first) r.gyro_bias_at_start = device.nav().gyroBias();
    first = false;
    const InsMode m = InsStatus{snap.ins_status}.mode();
    if (r.sequence.empty() || r.sequence.back() != m) r.sequence.push_back(m);
    if (m != InsMode::kTracking) continue;
    const double t = s.truth.truth.time;
    if (r.first_tracking < 0) r.first_tracking = t;
    const Eigen::Vector3d ypr_true = nav::yprToDegrees(nav::yprFromQuaternion(s.truth.truth.q_nb));
    const auto& ypr = snap.out.attitude.ypr;
    r.max_yaw_error = std::max(r.max_yaw_error, std::abs(std::remainder(ypr(0) - ypr_true(0), 360.0)));
    r.max_tilt_error = std::max({r.max_tilt_error, std::abs(ypr(1) - ypr_true(1)),
                                 std::abs(std::remainder(ypr(2) - ypr_true(2), 360.0))});
  }
  return r;
}

std::string modes(const std::vector<InsMode>& seq) {
  std::string out;
  for (InsMode m : seq) out += std::to_string(static_cast<int>(m)) + " ";
  return out;
}

TEST(OnboardNavigator, StaticUnitGoesNotTrackingAligningTrackingWithTheMagneticModel) {
  const StaticRun r = runStatic(true);
  std::printf("static, onboard navigator with WMM: modes %s; Tracking from %.2f s; while Tracking "
              "max yaw error %.3f deg, max pitch/roll error %.3f deg\n",
              modes(r.sequence).c_str(), r.first_tracking, r.max_yaw_error, r.max_tilt_error);
  const std::vector<InsMode> manual{InsMode::kNotTracking, InsMode::kAligning, InsMode::kTracking};
  EXPECT_EQ(r.sequence, manual) << "modes seen: " << modes(r.sequence);
  ASSERT_GT(r.first_tracking, 0.0);
  EXPECT_LT(r.first_tracking, 60.0);
  // Tracking means attitude 1 sigma under 2 deg (manual): the errors stay inside 3 sigma of that.
  EXPECT_LT(r.max_yaw_error, 6.0);
  EXPECT_LT(r.max_tilt_error, 0.5);
}

TEST(OnboardNavigator, StaticUnitWithoutAMagneticModelNeverTracks) {
  // Why the device needs its WMM: at rest nothing else observes heading.
  const StaticRun r = runStatic(false);
  std::printf("static, onboard navigator without WMM: modes %s\n", modes(r.sequence).c_str());
  EXPECT_LT(r.first_tracking, 0.0) << "modes seen: " << modes(r.sequence);
}

TEST(OnboardNavigator, FilterStartsFromRegister74Biases) {
  const Eigen::Vector3d b(2e-4, -1e-4, 5e-5);  // rad/s, inside the turn-on bias spread
  const StaticRun r = runStatic(true, b);
  EXPECT_LT((r.gyro_bias_at_start - b).norm(), 1e-9) << "register 74 is the filter's starting bias estimate";
  const std::vector<InsMode> manual{InsMode::kNotTracking, InsMode::kAligning, InsMode::kTracking};
  EXPECT_EQ(r.sequence, manual) << "modes seen: " << modes(r.sequence);
}

}  // namespace
}  // namespace vn::sim
