// The navigator's contract on synthetic inputs: options from YAML, the
// chi-square gate, alignment heading from motion, modes of the INS status
// word, and robustness to bad, duplicated and out-of-order input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "vn/nav/alignment.h"
#include "vn/nav/gnss_update.h"
#include "vn/nav/gravity.h"
#include "vn/nav/navigator.h"
#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"

namespace vn::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kLat = 45.0 * kDeg, kLon = 7.5 * kDeg, kH = 300.0;

// A perfect IMU at rest, level, heading north (increments as in the mechanisation test).
ImuSample restingImu(double time, double dt = 1.0 / 800.0) {
  const Eigen::Vector3d w_ie = earthRateNed(kLat);
  const Eigen::Vector3d f_n = -gravityNed(kLat, kH);
  ImuSample s;
  s.time = time;
  s.dt = dt;
  s.delta_theta = w_ie * dt;
  s.delta_v = f_n * dt + w_ie.cross(f_n) * dt * dt / 2.0;
  return s;
}

GnssSample fixAt(double time, const Eigen::Vector3d& ned_offset = Eigen::Vector3d::Zero()) {
  GnssSample g;
  g.time = time;
  g.fix = 3;
  g.num_sats = 10;
  g.latitude = kLat + ned_offset.x() / (meridianRadius(kLat) + kH);
  g.longitude = kLon + ned_offset.y() / ((primeVerticalRadius(kLat) + kH) * std::cos(kLat));
  g.height = kH - ned_offset.z();
  g.position_sigma = Eigen::Vector3d(1.0, 1.0, 2.0);
  g.has_velocity = true;
  g.velocity_sigma = 0.05;
  return g;
}

NavigatorOptions initialised() {
  NavigatorOptions o;
  o.has_initial_state = true;
  o.initial_lla = Eigen::Vector3d(45.0, 7.5, kH);
  o.initial_ypr = Eigen::Vector3d(0.0, 0.0, 0.0);
  o.initial_attitude_sigma = Eigen::Vector3d(0.5, 0.5, 0.5);
  return o;
}

std::unique_ptr<Navigator> make(const NavigatorOptions& o) {
  auto n = Navigator::create(o, nullptr);
  EXPECT_TRUE(n.ok()) << n.message();
  return std::move(n).value();
}

// Runs t0..t1 at 800 Hz with a GNSS fix every 0.2 s.
void run(Navigator& nav, double t0, double t1, bool gnss = true) {
  const double dt = 1.0 / 800.0;
  int k = 0;
  for (double t = t0 + dt; t <= t1 + 1e-9; t += dt, ++k) {
    nav.addImu(restingImu(t));
    if (gnss && k % 160 == 159) nav.addGnss(fixAt(t - 0.05));
  }
}

TEST(NavigatorOptions, YamlReadsEveryKeyAndNamesAnUnknownOne) {
  auto o = navigatorOptionsFromYaml(YAML::Load(
      "{antenna_offset: [1.0, 0.2, -0.5], gnss_loss_timeout: 30, gyro_noise_density: 0.005, use_mag: false,"
      " gnss_max_rejections: 7, initial_ypr: [10, 1, 2]}"));
  ASSERT_TRUE(o.ok()) << o.message();
  EXPECT_EQ(o->antenna_offset, Eigen::Vector3d(1.0, 0.2, -0.5));
  EXPECT_EQ(o->gnss_loss_timeout, 30.0);
  EXPECT_EQ(o->gyro_noise_density, 0.005);
  EXPECT_FALSE(o->use_mag);
  EXPECT_EQ(o->gnss_max_rejections, 7);
  EXPECT_EQ(o->initial_ypr, Eigen::Vector3d(10, 1, 2));
  // Documented defaults: the VN-200 datasheet and the manual's 45 s.
  const NavigatorOptions d;
  EXPECT_EQ(d.gnss_loss_timeout, 45.0);
  EXPECT_EQ(d.gyro_noise_density, 0.0035);
  EXPECT_EQ(d.gyro_bias_instability, 10.0);
  EXPECT_EQ(d.accel_noise_density, 0.14);
  EXPECT_EQ(d.accel_bias_instability, 0.04);
  EXPECT_EQ(d.tracking_attitude_sigma, 2.0);

  auto bad = navigatorOptionsFromYaml(YAML::Load("{gyro_noise: 1}"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("gyro_noise"), std::string::npos) << bad.message();
  EXPECT_NE(bad.message().find("gyro_noise_density"), std::string::npos) << "lists the known keys";
  auto neg = navigatorOptionsFromYaml(YAML::Load("{gnss_gate: -1}"));
  ASSERT_FALSE(neg.ok());
  EXPECT_NE(neg.message().find("gnss_gate"), std::string::npos);
  auto vec = navigatorOptionsFromYaml(YAML::Load("{antenna_offset: [1, 2]}"));
  ASSERT_FALSE(vec.ok());
  EXPECT_NE(vec.message().find("3 numbers"), std::string::npos);
}

TEST(NavigatorOptions, AccelMisalignmentSigmaDefaultAndRefusalOfNegativeOrNonFinite) {
  EXPECT_EQ(NavigatorOptions{}.accel_misalignment_sigma, 0.03) << "0.6 x vn-sim's typ. 0.05 (navigator.h)";
  auto o = navigatorOptionsFromYaml(YAML::Load("{accel_misalignment_sigma: 0}"));
  ASSERT_TRUE(o.ok()) << o.message();
  EXPECT_EQ(o->accel_misalignment_sigma, 0.0);
  for (const char* bad : {"{accel_misalignment_sigma: -0.01}", "{accel_misalignment_sigma: .nan}",
                          "{accel_misalignment_sigma: .inf}"}) {
    auto r = navigatorOptionsFromYaml(YAML::Load(bad));
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.message().find("accel_misalignment_sigma"), std::string::npos) << r.message();
  }
  for (double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    NavigatorOptions n;
    n.accel_misalignment_sigma = bad;
    auto r = Navigator::create(n, nullptr);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.message().find("accel_misalignment_sigma"), std::string::npos) << r.message();
  }
}

// The accelerometer-misalignment consider term is reported only: the same
// inputs give the same estimate bit for bit with it off and on, and the
// reported covariance differs by a body-fixed tilt about body x and y of
// sigma each (in NED: s^2 (I - z z^T), z the body's z axis), nothing else.
TEST(Navigator, AccelMisalignmentConsiderTermOnlyWidensTheReportedTilt) {
  NavigatorOptions off = initialised(), on = initialised();
  off.accel_misalignment_sigma = 0.0;
  on.accel_misalignment_sigma = 0.2;
  // Tilted, so that I - z z^T is not the horizontal identity.
  off.initial_ypr = on.initial_ypr = Eigen::Vector3d(30.0, 10.0, -20.0);
  auto a = make(off), b = make(on);
  // At rest in that attitude: the level increments resolved in the body.
  const Eigen::Quaterniond q_bn = quaternionFromYpr(on.initial_ypr * kDeg).conjugate();
  const double dt = 1.0 / 800.0;
  int k = 0;
  for (double t = dt; t <= 20.0 + 1e-9; t += dt, ++k) {
    ImuSample imu = restingImu(t);
    imu.delta_theta = q_bn * imu.delta_theta;
    imu.delta_v = q_bn * imu.delta_v;
    for (Navigator* n : {a.get(), b.get()}) {
      n->addImu(imu);
      if (k % 160 == 159) n->addGnss(fixAt(t - 0.05));
    }
  }
  const NavSolution& sa = a->solution();
  const NavSolution& sb = b->solution();
  ASSERT_TRUE(sa.valid && sb.valid);
  EXPECT_EQ(sa.q_nb.coeffs(), sb.q_nb.coeffs());
  EXPECT_EQ(sa.latitude, sb.latitude);
  EXPECT_EQ(sa.height, sb.height);
  EXPECT_EQ(sa.velocity_ned, sb.velocity_ned);
  EXPECT_EQ(sa.gyro_bias, sb.gyro_bias);
  EXPECT_EQ(sa.position_sigma, sb.position_sigma);
  EXPECT_EQ(sa.attitude_sigma.x(), sb.attitude_sigma.x()) << "yaw: level approximation, no term";

  const double var = std::pow(0.2 * kDeg, 2);
  const Eigen::MatrixXd Pa = a->covariance(), Pb = b->covariance();
  ASSERT_EQ(Pa.rows(), 25);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(25, 25);
  const Eigen::Vector3d z = sb.q_nb * Eigen::Vector3d::UnitZ();
  ASSERT_LT(z.z(), 0.99) << "tilted: z is not down";
  expected.block<3, 3>(6, 6) = var * (Eigen::Matrix3d::Identity() - z * z.transpose());
  EXPECT_LT((Pb - Pa - expected).cwiseAbs().maxCoeff(), 1e-6 * var);
  // In the body frame: +s^2 about x and y, none about z.
  const Eigen::Matrix3d C_nb = sb.q_nb.toRotationMatrix();
  const Eigen::Matrix3d body = C_nb.transpose() * (Pb - Pa).block<3, 3>(6, 6) * C_nb;
  EXPECT_NEAR(body(0, 0), var, 1e-6 * var);
  EXPECT_NEAR(body(1, 1), var, 1e-6 * var);
  EXPECT_NEAR(body(2, 2), 0.0, 1e-6 * var);
  // The solution's pitch and roll sigma carry it (level approximation: + s^2 each).
  EXPECT_NEAR(std::pow(sb.attitude_sigma.y(), 2) - std::pow(sa.attitude_sigma.y(), 2), var, 1e-9 * var + 1e-18);
  EXPECT_NEAR(std::pow(sb.attitude_sigma.z(), 2) - std::pow(sa.attitude_sigma.z(), 2), var, 1e-9 * var + 1e-18);
}

TEST(Navigator, ChiSquareGateRejectsAFiftyMetreJumpAndAcceptsAConsistentFix) {
  auto nav = make(initialised());
  run(*nav, 0.0, 20.0);
  const NavSolution before = nav->solution();
  ASSERT_TRUE(before.valid);
  const double t = before.time;
  GnssSample jump = fixAt(t - 0.01, Eigen::Vector3d(50.0, 0.0, 0.0));
  jump.has_velocity = false;  // addGnss is true when any part of the fix was used
  EXPECT_FALSE(nav->addGnss(jump));
  const NavSolution after = nav->solution();
  const double moved = nedDifference(Eigen::Vector3d(before.latitude, before.longitude, before.height),
                                     Eigen::Vector3d(after.latitude, after.longitude, after.height)).norm();
  EXPECT_LT(moved, 0.01);
  EXPECT_TRUE(nav->addGnss(fixAt(t - 0.005, Eigen::Vector3d(0.5, 0.0, 0.0))));
}

TEST(Navigator, PersistentJumpIsTakenAfterTheRejectionLimit) {
  NavigatorOptions o = initialised();
  o.gnss_max_rejections = 5;
  auto nav = make(o);
  run(*nav, 0.0, 10.0);
  const double dt = 1.0 / 800.0;
  double t = nav->solution().time;
  for (int i = 0; i < 8 * 160; ++i) {
    t += dt;
    nav->addImu(restingImu(t));
    if (i % 160 == 159) nav->addGnss(fixAt(t - 0.05, Eigen::Vector3d(50.0, 0.0, 0.0)));
  }
  const NavSolution& s = nav->solution();
  const Eigen::Vector3d d = nedDifference(Eigen::Vector3d(kLat, kLon, kH), Eigen::Vector3d(s.latitude, s.longitude, s.height));
  EXPECT_NEAR(d.x(), 50.0, 2.0);
}

TEST(Navigator, ModesFollowTheStatusWordTrackingThenLossOfGnssThenBack) {
  NavigatorOptions o = initialised();
  auto nav = make(o);
  EXPECT_EQ(nav->solution().mode, InsMode::kNotTracking);
  EXPECT_FALSE(nav->solution().valid);
  run(*nav, 0.0, 5.0);
  EXPECT_EQ(nav->solution().mode, InsMode::kTracking);  // initial attitude sigma 0.5 deg < 2 deg
  EXPECT_TRUE(nav->solution().ins_status & kInsStatusGnssFix);
  EXPECT_EQ(nav->solution().ins_status & 0x3, 2);
  run(*nav, 5.0, 49.0, false);  // 44 s without fixes: still tracking
  EXPECT_EQ(nav->solution().mode, InsMode::kTracking);
  EXPECT_FALSE(nav->solution().ins_status & kInsStatusGnssFix);
  run(*nav, 49.0, 51.0, false);  // beyond 45 s
  EXPECT_EQ(nav->solution().mode, InsMode::kLossOfGnss);
  EXPECT_EQ(nav->solution().ins_status & 0x3, 3);
  run(*nav, 51.0, 53.0, true);
  EXPECT_EQ(nav->solution().mode, InsMode::kTracking);
}

TEST(Navigator, RejectsNonFiniteAndOutOfOrderInputAndResetsOnABackwardJump) {
  auto nav = make(initialised());
  run(*nav, 0.0, 3.0);
  const double t = nav->solution().time;
  ImuSample bad = restingImu(t + 0.00125);
  bad.delta_theta.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(nav->addImu(bad));
  EXPECT_TRUE(nav->solution().ins_status & kInsStatusImuError);
  ImuSample zero_dt = restingImu(t + 0.00125);
  zero_dt.dt = 0.0;
  EXPECT_FALSE(nav->addImu(zero_dt));
  EXPECT_TRUE(nav->addImu(restingImu(t + 0.00125)));
  EXPECT_FALSE(nav->addImu(restingImu(t + 0.00125))) << "duplicate";
  EXPECT_FALSE(nav->addImu(restingImu(t - 0.5))) << "late by less than 1 s";
  GnssSample g = fixAt(t);
  g.latitude = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(nav->addGnss(g));
  EXPECT_TRUE(nav->solution().ins_status & kInsStatusGnssError);
  EXPECT_TRUE(nav->solution().valid);
  // A jump back by more than a second: a restarted device.  Starts over.
  EXPECT_TRUE(nav->addImu(restingImu(0.5)));
  EXPECT_EQ(nav->solution().time, 0.5);
}

TEST(Navigator, GarbageNeverProducesNaN) {
  auto nav = make(initialised());
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double t = 0.0;
  for (int k = 0; k < 40000; ++k) {
    t += 1.0 / 800.0;
    ImuSample s = restingImu(t);
    if (u(rng) < 0.01) s.delta_v *= 1e3 * n(rng);
    if (u(rng) < 0.01) s.delta_theta += Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.01;
    if (u(rng) < 0.001) s.time = t - 2.0;
    nav->addImu(s);
    if (k % 160 == 0) {
      GnssSample g = fixAt(t - 0.05, Eigen::Vector3d(n(rng), n(rng), n(rng)) * (u(rng) < 0.1 ? 1e4 : 1.0));
      if (u(rng) < 0.05) g.position_sigma.setZero();
      if (u(rng) < 0.05) g.velocity_ned.setConstant(1e3);
      nav->addGnss(g);
    }
    const NavSolution& sol = nav->solution();
    if (sol.valid) {
      ASSERT_TRUE(sol.q_nb.coeffs().allFinite() && std::isfinite(sol.latitude) && std::isfinite(sol.height) &&
                  sol.velocity_ned.allFinite() && sol.position_sigma.allFinite() && sol.attitude_sigma.allFinite())
          << "at sample " << k;
    }
  }
}

TEST(Alignment, HeadingFromGnssVelocityIsTheCourseOverGround) {
  Alignment a;
  for (int k = 0; k < 800; ++k) {
    const ImuSample s = restingImu((k + 1) / 800.0);
    a.addImu(s.delta_theta, s.delta_v, s.dt, normalGravity(kLat, kH));
  }
  ASSERT_TRUE(a.levelled());
  const Eigen::Vector3d ypr = yprFromQuaternion(a.attitude());
  EXPECT_NEAR(ypr.y(), 0.0, 1e-4);
  EXPECT_NEAR(ypr.z(), 0.0, 1e-4);
  a.addVelocity(1.0, Eigen::Vector3d(1.0, 1.0, 0.0), 0.05);
  EXPECT_FALSE(a.hasCourse()) << "below 3 m/s";
  a.addVelocity(1.2, Eigen::Vector3d(-5.0, 5.0, 0.0), 0.05);
  ASSERT_TRUE(a.hasCourse());
  EXPECT_NEAR(a.course(), 135.0 * kDeg, 1e-12);
  a.setHeading(a.course());
  EXPECT_NEAR(yprFromQuaternion(a.attitude()).x(), 135.0 * kDeg, 1e-9);
}

TEST(Alignment, HeadingFromPositionsAloneFitsAStraightLine) {
  Alignment a;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.5);
  const double course = -60.0 * kDeg, speed = 12.0;
  for (int k = 0; k < 20; ++k) {
    const double t = 0.2 * k;
    const Eigen::Vector3d p(speed * t * std::cos(course) + n(rng), speed * t * std::sin(course) + n(rng), 0.0);
    a.addPosition(t, p, 1.5);
  }
  ASSERT_TRUE(a.hasCourse());
  // 16 fixes over 3 s with 1.5 m noise: sigma of the fitted velocity ~0.4 m/s,
  // of the course ~2 deg; allow 4 sigma.
  EXPECT_NEAR(wrapPi(a.course() - course), 0.0, 8.0 * kDeg);
  EXPECT_LT(a.courseSigma(), 4.0 * kDeg);
  EXPECT_NEAR(a.velocity().head<2>().norm(), speed, 1.5);
}

}  // namespace
}  // namespace vn::nav
