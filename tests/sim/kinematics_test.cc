// The truth generator's increments must be the ones a real strapdown system
// would integrate back into the truth trajectory.  The mechanisation here is
// written independently of the generator (textbook NED mechanisation with a
// midpoint update of the earth/transport rates, Savage-style nav-frame
// rotation correction), using only the increments and the initial state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "vn/nav/gravity.h"
#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"
#include "vn/sim/calibration_scenario.h"
#include "vn/sim/drive_scenario.h"
#include "vn/sim/flight_scenario.h"
#include "vn/sim/increment_accumulator.h"
#include "vn/sim/scenario.h"
#include "vn/sim/ship_scenario.h"
#include "vn/sim/static_scenario.h"

namespace vn::sim {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

struct NavState {
  double lat, lon, h;
  Vector3d v;
  Quaterniond q;  // body -> NED
};

void strapdown(NavState& s, const ImuIncrement& inc) {
  const double dt = inc.dt;
  // Predict the mid-step position and velocity with the old rates.
  const Vector3d w_ie0 = nav::earthRateNed(s.lat);
  const Vector3d w_en0 = nav::transportRateNed(s.lat, s.h, s.v);
  const Vector3d dv_sf0 = s.q * inc.delta_v;
  const Vector3d v1_pred = s.v + dv_sf0 + (nav::gravityNed(s.lat, s.h) - (2 * w_ie0 + w_en0).cross(s.v)) * dt;
  const Vector3d v_mid = 0.5 * (s.v + v1_pred);
  const double rm0 = nav::meridianRadius(s.lat) + s.h;
  const double lat_mid = s.lat + 0.5 * dt * v_mid.x() / rm0;
  const double h_mid = s.h - 0.5 * dt * v_mid.z();
  // Velocity: specific-force increment rotated to the mid-step NED frame,
  // gravity and Coriolis at mid-step.
  const Vector3d w_ie = nav::earthRateNed(lat_mid);
  const Vector3d w_en = nav::transportRateNed(lat_mid, h_mid, v_mid);
  const Vector3d w_in = w_ie + w_en;
  const Vector3d dv_sf = (Matrix3d::Identity() - 0.5 * nav::skew(w_in * dt)) * (s.q * inc.delta_v);
  const Vector3d v1 = s.v + dv_sf + (nav::gravityNed(lat_mid, h_mid) - (2 * w_ie + w_en).cross(v_mid)) * dt;
  // Position: trapezoid with the radii at mid-step.
  const Vector3d v_avg = 0.5 * (s.v + v1);
  const double rm = nav::meridianRadius(lat_mid) + h_mid;
  const double rn = nav::primeVerticalRadius(lat_mid) + h_mid;
  s.lat += v_avg.x() / rm * dt;
  s.lon += v_avg.y() / (rn * std::cos(lat_mid)) * dt;
  s.h -= v_avg.z() * dt;
  s.v = v1;
  // Attitude: body rotation wrt inertial, then the NED frame's rotation.
  s.q = (nav::quaternionFromRotationVector(-w_in * dt) * s.q * nav::quaternionFromRotationVector(inc.delta_theta)).normalized();
}

struct Errors {
  double position = 0, velocity = 0, attitude = 0;
};

Errors run(std::shared_ptr<const Motion> motion, const ScenarioOptions& o) {
  auto gen = TruthGenerator::create(motion, o);
  EXPECT_TRUE(gen.ok()) << gen.message();
  const TruthState& t0 = gen->current().truth;
  NavState s{t0.latitude, t0.longitude, t0.height, t0.velocity_ned, t0.q_nb};
  Errors e;
  while (!gen->done()) {
    const TruthSample& sample = gen->step();
    strapdown(s, sample.increment);
    const TruthState& t = sample.truth;
    const double rm = nav::meridianRadius(t.latitude) + t.height;
    const double rn = nav::primeVerticalRadius(t.latitude) + t.height;
    const Vector3d dp((s.lat - t.latitude) * rm, (s.lon - t.longitude) * rn * std::cos(t.latitude), t.height - s.h);
    e.position = std::max(e.position, dp.norm());
    e.velocity = std::max(e.velocity, (s.v - t.velocity_ned).norm());
    e.attitude = std::max(e.attitude, nav::rotationVectorFromQuaternion(t.q_nb.conjugate() * s.q).norm());
  }
  std::printf("max errors: position %.3g m, velocity %.3g m/s, attitude %.3g rad\n", e.position,
              e.velocity, e.attitude);
  return e;
}

ScenarioOptions options(double duration) {
  ScenarioOptions o;
  o.duration = duration;
  o.seed = 7;
  return o;
}

// Bounds: a correct set of increments leaves only the two integrators' own
// truncation (O(dt^3) per step, sub-micrometre over minutes) and rounding; a
// missing earth rate in delta_theta would give 7e-5 rad/s, a missing
// rotation or sculling term in delta_v mm/s or more, far above these.
constexpr double kPositionBound = 1e-4;   // m
constexpr double kVelocityBound = 1e-6;   // m/s
constexpr double kAttitudeBound = 1e-9;   // rad

TEST(Kinematics, StaticStrapdownReproducesTruth) {
  const ScenarioOptions o = options(60.0);
  const Errors e = run(makeStaticMotion(o, {30.0, 0.0, 0.0}), o);
  EXPECT_LT(e.position, kPositionBound);
  EXPECT_LT(e.velocity, kVelocityBound);
  EXPECT_LT(e.attitude, kAttitudeBound);
}

TEST(Kinematics, DriveStrapdownReproducesTruth) {
  const ScenarioOptions o = options(120.0);
  const Errors e = run(makeDriveMotion(o), o);
  EXPECT_LT(e.position, kPositionBound);
  EXPECT_LT(e.velocity, kVelocityBound);
  EXPECT_LT(e.attitude, kAttitudeBound);
}

TEST(Kinematics, FlightStrapdownReproducesTruth) {
  const ScenarioOptions o = options(120.0);
  const Errors e = run(makeFlightMotion(o), o);
  EXPECT_LT(e.position, kPositionBound);
  EXPECT_LT(e.velocity, kVelocityBound);
  EXPECT_LT(e.attitude, kAttitudeBound);
}

TEST(Kinematics, ShipStrapdownReproducesTruth) {
  const ScenarioOptions o = options(60.0);
  const Errors e = run(makeShipMotion(o), o);
  EXPECT_LT(e.position, kPositionBound);
  EXPECT_LT(e.velocity, kVelocityBound);
  EXPECT_LT(e.attitude, kAttitudeBound);
}

TEST(Kinematics, CalibrationStrapdownReproducesTruth) {
  const ScenarioOptions o = options(120.0);
  const Errors e = run(makeCalibrationMotion(o), o);
  EXPECT_LT(e.position, kPositionBound);
  EXPECT_LT(e.velocity, kVelocityBound);
  EXPECT_LT(e.attitude, kAttitudeBound);
}

// At rest the accelerometer feels minus gravity and the gyro the earth rate.
TEST(Kinematics, StaticTruthIsGravityAndEarthRate) {
  ScenarioOptions o = options(1.0);
  o.latitude_deg = 30.0;
  auto gen = TruthGenerator::create(makeStaticMotion(o, {0.0, 0.0, 0.0}), o);
  ASSERT_TRUE(gen.ok());
  const TruthState& t = gen->step().truth;
  const double lat = 30.0 * 0.017453292519943295;
  // Level and facing north: f_b = -g_n, including the plumb line's small
  // northward tilt above the ellipsoid.
  EXPECT_NEAR(t.f_b.norm(), nav::normalGravity(lat, o.height), 1e-9);
  EXPECT_NEAR((t.f_b + nav::gravityNed(lat, o.height)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(t.w_ib_b.x(), 7.292115e-5 * std::cos(lat), 1e-15);
  EXPECT_NEAR(t.w_ib_b.y(), 0.0, 1e-15);
  EXPECT_NEAR(t.w_ib_b.z(), -7.292115e-5 * std::sin(lat), 1e-15);
  // Level at rest for one step: the increments are rate x dt.
  EXPECT_NEAR(gen->current().increment.delta_theta.x(), 7.292115e-5 * std::cos(lat) / 800.0, 1e-15);
  EXPECT_NEAR(gen->current().increment.delta_v.z(), -nav::normalGravity(lat, o.height) / 800.0, 1e-12);
}

// The increments agree with the instantaneous truth to second order: the
// trapezoid of the rates and specific forces at the step ends.
TEST(Kinematics, IncrementsMatchInstantaneousRates) {
  const ScenarioOptions o = options(30.0);
  auto gen = TruthGenerator::create(makeDriveMotion(o), o);
  ASSERT_TRUE(gen.ok());
  TruthState prev = gen->current().truth;
  double worst_rate = 0.0, worst_force = 0.0;
  while (!gen->done()) {
    const TruthSample& s = gen->step();
    const Vector3d rate_avg = 0.5 * (prev.w_ib_b + s.truth.w_ib_b);
    const Vector3d force_avg = 0.5 * (prev.f_b + s.truth.f_b);
    worst_rate = std::max(worst_rate, (s.increment.delta_theta / s.increment.dt - rate_avg).norm());
    worst_force = std::max(worst_force, (s.increment.delta_v / s.increment.dt - force_avg).norm());
    prev = s.truth;
  }
  // Vibration at 11-17 Hz: the trapezoid errs by ~dt^2 w^2 / 12 of the amplitude.
  EXPECT_LT(worst_rate, 1e-4);
  EXPECT_LT(worst_force, 0.05);
}

// The manual's promise for delta theta/velocity (4.4.12): integrating them
// at a low rate keeps the precision of 800 Hz.  Accumulated to 10 Hz, the
// same strapdown still reproduces a vibrating, turning drive closely; the
// accumulated rotation equals the true attitude change wrt inertial space.
TEST(Kinematics, AccumulatedTenHertzIncrementsKeepThePrecision) {
  const ScenarioOptions o = options(120.0);
  auto gen = TruthGenerator::create(makeDriveMotion(o), o);
  ASSERT_TRUE(gen.ok());
  const TruthState& t0 = gen->current().truth;
  NavState s{t0.latitude, t0.longitude, t0.height, t0.velocity_ned, t0.q_nb};
  IncrementAccumulator acc;
  TruthState start = t0;
  double worst_rotation = 0, worst_position = 0, worst_velocity = 0;
  while (!gen->done()) {
    const TruthSample& sample = gen->step();
    acc.add(sample.increment);
    if (acc.count() < 80) continue;
    const ImuIncrement total = acc.total();
    acc.reset();
    const TruthState& t = sample.truth;
    // C_b0b1 = C_b0n0 C_n0e C_e0e1 C_ne1 C_nb1, from the truth alone.
    auto q_ne = [](const TruthState& x) {
      return nav::quaternionFromDcm(nav::rotationNedToEcef(x.latitude, x.longitude).transpose());
    };
    const Quaterniond earth = nav::quaternionFromRotationVector(Vector3d(0, 0, nav::wgs84::kOmegaIe * total.dt));
    const Quaterniond q_b0b1 = start.q_nb.conjugate() * q_ne(start).conjugate() * earth * q_ne(t) * t.q_nb;
    worst_rotation = std::max(worst_rotation, (nav::rotationVectorFromQuaternion(q_b0b1) - total.delta_theta).norm());
    strapdown(s, total);
    const double rm = nav::meridianRadius(t.latitude) + t.height;
    const double rn = nav::primeVerticalRadius(t.latitude) + t.height;
    const Vector3d dp((s.lat - t.latitude) * rm, (s.lon - t.longitude) * rn * std::cos(t.latitude), t.height - s.h);
    worst_position = std::max(worst_position, dp.norm());
    worst_velocity = std::max(worst_velocity, (s.v - t.velocity_ned).norm());
    start = t;
  }
  std::printf("10 Hz: rotation %.3g rad, position %.3g m, velocity %.3g m/s\n", worst_rotation, worst_position,
              worst_velocity);
  EXPECT_LT(worst_rotation, 1e-12);
  // At 10 Hz the strapdown's own first-order nav-frame and midpoint terms
  // cost more than at 800 Hz, still centimetres over two minutes of driving.
  EXPECT_LT(worst_position, 0.05);
  EXPECT_LT(worst_velocity, 2e-3);
}

}  // namespace
}  // namespace vn::sim
