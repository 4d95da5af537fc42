// Disturbances against vn-sim's truth: a step magnetic disturbance with and
// without adaptive noise, the known-disturbance commands (KMD, KAD) and a
// vehicle acceleration.  Each effect is measured against the same run
// undisturbed or with the feature off, and printed.
#include <cstdio>

#include <gtest/gtest.h>

#include "ahrs_sim_run.h"

namespace vn::nav::test {
namespace {

const char* kStatic =
    "seed: 7\n"
    "scenario: {name: static, duration: 120, static: {heading: -70, pitch: 2, roll: 4}}\n";

// A ferrous object brought close: 0.08 G along body x, 0.05 G along y, 0.03 G
// along z (the horizontal field here is ~0.21 G: left alone this is a heading
// error of some 20 deg).
const Eigen::Vector3d kMagDisturbance(0.08, 0.05, 0.03);
constexpr double kOn = 60.0, kOff = 90.0;

struct Effect {
  double heading = 0.0;  // rad, largest heading change from just before the step
  double tilt = 0.0;     // rad, largest tilt change
};

Effect effectOf(const AhrsRunResult& run, double from) {
  Effect e;
  AhrsErrors before;
  for (const AhrsErrors& x : run.errors) {
    if (x.time < from) before = x;
    else {
      e.heading = std::max(e.heading, std::abs(wrapPi(x.phi.z() - before.phi.z())));
      e.tilt = std::max(e.tilt, (x.tilt_b - before.tilt_b).norm());
    }
  }
  return e;
}

AhrsRunResult runUndisturbed(const AhrsOptions& options) {
  AhrsFilter ahrs(options);
  return runAhrs(kStatic, ahrs, AhrsRunOptions{});
}

AhrsRunResult runWithMagStep(const AhrsOptions& options, bool use_kmd) {
  AhrsFilter ahrs(options);
  AhrsRunOptions o;
  o.before_update = [use_kmd](AhrsInputs& in, AhrsFilter& f) {
    const bool on = in.time >= kOn && in.time < kOff;
    if (on) in.mag_b += kMagDisturbance;
    if (use_kmd) f.setKnownMagneticDisturbance(on);
  };
  return runAhrs(kStatic, ahrs, o);
}

TEST(AhrsDisturbance, AdaptiveNoiseTunesOutAStepMagneticDisturbance) {
  AhrsOptions fixed;
  fixed.mag.adaptive_gain = 0.0;  // a statically tuned filter
  const Effect with = effectOf(runWithMagStep(AhrsOptions{}, false), kOn);
  const Effect without = effectOf(runWithMagStep(fixed, false), kOn);
  const Effect none = effectOf(runUndisturbed(AhrsOptions{}), kOn);
  std::printf("[ AHRS ] step mag disturbance %.2f G: heading change %.3f deg adaptive, %.3f deg fixed R; "
              "tilt change %.4f / %.4f deg\n",
              kMagDisturbance.norm(), with.heading / kDeg, without.heading / kDeg, with.tilt / kDeg,
              without.tilt / kDeg);
  // Fixed R follows the disturbed field (many degrees); adaptive R barely moves.
  EXPECT_GT(without.heading, 5.0 * kDeg);
  EXPECT_LT(with.heading, without.heading / 10.0);
  EXPECT_LT(with.heading, 1.0 * kDeg);
  // Heading only: neither run tilts more than the same run undisturbed (the
  // tilt wanders with the sensors' own errors; the magnetometer adds nothing).
  std::printf("[ AHRS ] tilt change undisturbed %.4f deg\n", none.tilt / kDeg);
  EXPECT_LT(with.tilt, none.tilt + 0.002 * kDeg);
  EXPECT_LT(without.tilt, none.tilt + 0.002 * kDeg);
}

TEST(AhrsDisturbance, KnownMagneticDisturbanceIgnoresTheMagnetometer) {
  const Effect kmd = effectOf(runWithMagStep(AhrsOptions{}, true), kOn);
  std::printf("[ AHRS ] step mag disturbance with KMD: heading change %.4f deg\n", kmd.heading / kDeg);
  // 30 s on the gyros alone with a bias known to ~0.002 deg/s: < 0.1 deg.
  EXPECT_LT(kmd.heading, 0.1 * kDeg);
}

TEST(AhrsDisturbance, HeadingRecoversAfterTheDisturbance) {
  const AhrsRunResult run = runWithMagStep(AhrsOptions{}, false);
  const AhrsRms before = rmsAfter(run.errors, 30.0, kOn);
  // 20 s after the disturbance went away the heading is as good as before it.
  const AhrsRms late = rmsAfter(run.errors, kOff + 20.0);
  std::printf("[ AHRS ] heading RMS before the step %.4f deg, from 20 s after it %.4f deg\n",
              before.heading / kDeg, late.heading / kDeg);
  EXPECT_LT(late.max_heading, 0.3 * kDeg);
}

// A sustained vehicle acceleration the accelerometer reads as a tilted gravity:
// 1 m/s^2 forward (a 5.8 deg tilt if believed) for 10 s.
AhrsRunResult runWithAcceleration(const AhrsOptions& options, bool use_kad) {
  AhrsFilter ahrs(options);
  AhrsRunOptions o;
  o.before_update = [use_kad](AhrsInputs& in, AhrsFilter& f) {
    const bool on = in.time >= kOn && in.time < kOn + 10.0;
    if (on) in.f_b += Eigen::Vector3d(1.0, 0.0, 0.0);
    if (use_kad) f.setKnownAccelerationDisturbance(on);
  };
  return runAhrs(kStatic, ahrs, o);
}

TEST(AhrsDisturbance, AccelerationIsTunedOutAdaptivelyOrByKad) {
  AhrsOptions fixed;
  fixed.accel.adaptive_gain = 0.0;
  const Effect adaptive = effectOf(runWithAcceleration(AhrsOptions{}, false), kOn);
  const Effect fixed_r = effectOf(runWithAcceleration(fixed, false), kOn);
  const Effect kad = effectOf(runWithAcceleration(AhrsOptions{}, true), kOn);
  std::printf("[ AHRS ] 1 m/s^2 for 10 s: tilt change %.3f deg adaptive, %.3f deg fixed R, %.4f deg KAD\n",
              adaptive.tilt / kDeg, fixed_r.tilt / kDeg, kad.tilt / kDeg);
  EXPECT_GT(fixed_r.tilt, 3.0 * kDeg);
  EXPECT_LT(adaptive.tilt, fixed_r.tilt / 10.0);
  // 10 s of gyro only, bias known to ~0.002 deg/s.
  EXPECT_LT(kad.tilt, 0.05 * kDeg);
}

}  // namespace
}  // namespace vn::nav::test
