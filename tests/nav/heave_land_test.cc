// The heave filter on land: vn-sim's `drive` (a car on roads with hills), in
// process, input as in heave_ship_test (measured specific force rotated by
// the true attitude, gravity removed).  There is no sea, so the truth heave
// is 0: what the real-time filter reports is error.  Without sea detection
// the filter follows the terrain (metres); with it (HeaveOptions::sea_detection,
// the default) the delayed heave's variance beyond twice max_wave_period
// declares no sea and the heave is held at 0, not valid.  And back: a ship
// sea after the drive is a sea again.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "vn/nav/heave_filter.h"
#include "vn/sim/physics.h"

namespace vn::nav {
namespace {

struct LandScore {
  double rms = 0.0, max = 0.0;   // m, reported real-time heave from `score_from`
  double first_no_sea = -1.0;    // s, first sample judged no sea
  double sea_again = -1.0;       // s, first sample judged a sea after that
  int samples = 0, no_sea_samples = 0;
};

// Feeds `filter` one vn-sim scenario from device time `offset`; heave error
// against `truth_heave` (the ship's, or 0 on land) scored from `score_from`.
template <class Each>
bool feed(const std::string& yaml, double offset, HeaveFilter& filter, Each each) {
  auto config = vn::sim::simConfigFromYamlText(yaml);
  EXPECT_TRUE(config.ok()) << config.message();
  if (!config.ok()) return false;
  auto sim = vn::sim::PhysicsSimulation::create(*config, VN_DATA_DIR);
  EXPECT_TRUE(sim.ok()) << sim.message();
  if (!sim.ok()) return false;
  while (!sim->done()) {
    const vn::sim::PhysicsSample& s = sim->step();
    const vn::sim::TruthState& t = s.truth.truth;
    if (s.imu.dt <= 0.0) continue;
    filter.update(offset + t.time, s.imu.dt, (t.q_nb * s.imu.accel).z() + t.gravity_ned.z());
    each(offset + t.time, t, filter.output());
  }
  return true;
}

LandScore runDrive(const HeaveOptions& options, int seed, double duration, double score_from) {
  LandScore sc;
  HeaveFilter filter(options);
  double se = 0.0;
  const std::string yaml =
      "seed: " + std::to_string(seed) + "\nscenario: {name: drive, duration: " + std::to_string(duration) + "}\n";
  feed(yaml, 0.0, filter, [&](double time, const vn::sim::TruthState&, const HeaveOutput& o) {
    if (!o.sea && sc.first_no_sea < 0.0) sc.first_no_sea = time;
    if (o.sea && sc.first_no_sea >= 0.0 && sc.sea_again < 0.0) sc.sea_again = time;
    if (time < score_from) return;
    // What a consumer sees: the heave when valid, nothing (0) otherwise.
    const double reported = o.valid ? o.heave : 0.0;
    se += reported * reported;
    sc.max = std::max(sc.max, std::abs(reported));
    ++sc.samples;
    if (!o.sea) ++sc.no_sea_samples;
  });
  sc.rms = std::sqrt(se / std::max(sc.samples, 1));
  return sc;
}

// Drive seed 5, 600 s (scored 100-600 s), measured (session 7):
// without detection (sea_detection: 0) RMS 4.82 m, max 16.7 m (session 6's
// one-section model, wave_model_shape: 0 as well: 6.26 m, max 20.4 m); with
// it no sea from 217.8 s (the delayed heave is 50 s old, the shares need
// 100 s of it, then the terrain's share must pass 0.25) to the end: RMS over
// 100-600 s 3.85 m (session 8, the filter stepped on 10 ms means: 3.83 m),
// all of it before 217.8 s; 0 from there on.
TEST(HeaveLand, DriveIsNoSeaAndTheHeaveIsHeldAtZero) {
  const LandScore off = runDrive([] {
    HeaveOptions o;
    o.sea_detection = 0.0;
    return o;
  }(), 5, 600.0, 100.0);
  const LandScore on = runDrive(HeaveOptions{}, 5, 600.0, 100.0);
  std::printf("[ HEAVE ] drive seed 5, 100-600 s: without sea detection RMS %.3f m (max %.3f); with it RMS %.3f m "
              "(max %.3f), no sea from %.1f s, a sea again at %.1f s (-1: never), %d of %d samples no sea\n",
              off.rms, off.max, on.rms, on.max, on.first_no_sea, on.sea_again, on.no_sea_samples, on.samples);
  EXPECT_LT(off.first_no_sea, 0.0);
  ASSERT_GE(on.first_no_sea, 0.0);
  EXPECT_LE(on.first_no_sea, 250.0);
  EXPECT_LT(on.sea_again, 0.0);
  // From the detection on, the reported heave is 0; before it, the terrain.
  const LandScore late = runDrive(HeaveOptions{}, 5, 600.0, 250.0);
  EXPECT_EQ(late.no_sea_samples, late.samples);
  EXPECT_EQ(late.max, 0.0);
  EXPECT_LT(on.rms, off.rms);
}

// 300 s of drive, then the 3 m / 14 s ship sea (heave_ship_test's seed 16)
// for 500 s: the sea is seen again, and once it has been for 200 s the
// real-time heave meets the bound (6 cm) as on the ship alone.
// Measured: a sea again 150.5 s after the ship began (the terrain leaves the
// 100 s share window of the 50 s old delayed heave); then 5.45 cm RMS.
TEST(HeaveLand, ASeaAfterTheDriveIsASeaAgain) {
  HeaveFilter filter(HeaveOptions{});
  bool no_sea_on_land = false;
  feed("seed: 5\nscenario: {name: drive, duration: 300}\n", 0.0, filter,
       [&](double, const vn::sim::TruthState&, const HeaveOutput& o) { no_sea_on_land |= !o.sea; });
  EXPECT_TRUE(no_sea_on_land);
  const double start = 300.0;
  double sea_again = -1.0, se = 0.0;
  int n = 0, lost = 0;
  feed("seed: 16\nscenario: {name: ship, duration: 500, ship: {significant_wave_height: 3, peak_period: 14}}\n",
       start, filter, [&](double time, const vn::sim::TruthState& t, const HeaveOutput& o) {
         if (o.sea && sea_again < 0.0) sea_again = time;
         if (sea_again < 0.0 || time < sea_again + 200.0) return;
         if (!o.sea || !o.valid) ++lost;
         se += (o.heave - t.heave) * (o.heave - t.heave);
         ++n;
       });
  const double rms = std::sqrt(se / std::max(n, 1));
  std::printf("[ HEAVE ] drive 300 s then ship Hs 3 m Tp 14 s: a sea again %.1f s after the ship began; real-time "
              "RMS %.4f m over the %d samples from 200 s after that (%d not a sea or not valid)\n",
              sea_again - start, rms, n, lost);
  ASSERT_GE(sea_again, start);
  EXPECT_GT(n, 800 * 60);
  EXPECT_EQ(lost, 0);
  EXPECT_LE(rms, 0.06);
}

}  // namespace
}  // namespace vn::nav
