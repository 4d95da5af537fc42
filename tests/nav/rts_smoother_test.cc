// The RTS smoother against vn-sim's truth: the drive of the issue (GNSS white
// noise 1.5 m / 3 m / 0.05 m/s) with two 30 s GNSS outages, forward filter
// vs. smoothed solution at every IMU sample, scored after 60 s.  The
// smoothed solution must be more accurate in position and attitude, and
// inside the outages above all (the forward filter drifts there, the
// smoother has the fixes on both sides).
#include <gtest/gtest.h>

#include <cstdio>

#include "nav_sim_harness.h"
#include "vn/nav/rts_smoother.h"
#include "vn/sim/gnss_sample.h"

namespace vn::nav::testing {
namespace {

struct Inputs {
  struct Step {
    ImuSample imu;
    vn::sim::TruthState truth;
    bool has_gnss = false;
    GnssSample gnss;  // delivered after the IMU sample
    bool in_outage = false;
  };
  std::vector<Step> steps;
  NavigatorOptions options;
};

Inputs makeInputs(const std::string& yaml) {
  Inputs in;
  auto config = vn::sim::simConfigFromYamlText(yaml);
  EXPECT_TRUE(config.ok()) << config.message();
  if (!config.ok()) return in;
  const vn::sim::SimConfig& c = *config;
  in.options.decimal_year = c.scenario_options.decimal_year;
  in.options.antenna_offset = c.gnss.antenna_offset;
  auto sim = vn::sim::PhysicsSimulation::create(c, VN_DATA_DIR);
  EXPECT_TRUE(sim.ok()) << sim.message();
  if (!sim.ok()) return in;
  const Eigen::Matrix3d mag_C = c.mag.soft_iron.inverse();
  while (!sim->done()) {
    const vn::sim::PhysicsSample& s = sim->step();
    if (s.imu.dt <= 0.0) continue;
    Inputs::Step st;
    st.truth = s.truth.truth;
    st.imu.time = st.truth.time;
    st.imu.dt = s.imu.dt;
    st.imu.delta_theta = s.imu.delta_theta;
    st.imu.delta_v = s.imu.delta_v;
    st.imu.has_mag = true;
    st.imu.mag = mag_C * (s.mag - c.mag.hard_iron);
    st.imu.has_pressure = true;
    st.imu.pressure = s.baro.pressure;
    for (const auto& o : c.gnss.outages) {
      if (st.truth.time >= o.start && st.truth.time < o.start + o.duration) st.in_outage = true;
    }
    if (s.gnss) {
      const vn::sim::GnssFix& f = *s.gnss;
      st.has_gnss = true;
      st.gnss = vn::sim::gnssSampleFromFix(f, f.speed_sigma / std::sqrt(3.0));  // 3-D speed sigma per axis
    }
    in.steps.push_back(st);
  }
  return in;
}

struct Errors {
  std::vector<double> horizontal, vertical, roll, pitch, heading;
  double worst_outage = 0.0;
  int samples = 0;
};

void score(const NavSolution& sol, const Inputs::Step& st, Errors& e) {
  if (st.truth.time < 60.0 || !sol.valid) return;
  const vn::sim::TruthState& t = st.truth;
  const Eigen::Vector3d d = nedDifference(Eigen::Vector3d(t.latitude, t.longitude, t.height),
                                          Eigen::Vector3d(sol.latitude, sol.longitude, sol.height));
  const Eigen::Vector3d ypr_t = yprFromQuaternion(t.q_nb);
  e.horizontal.push_back(d.head<2>().norm());
  e.vertical.push_back(d.z());
  e.heading.push_back(wrapPi(sol.ypr.x() - ypr_t.x()));
  e.pitch.push_back(sol.ypr.y() - ypr_t.y());
  e.roll.push_back(wrapPi(sol.ypr.z() - ypr_t.z()));
  if (st.in_outage) e.worst_outage = std::max(e.worst_outage, d.head<2>().norm());
  ++e.samples;
}

// One forward run over the inputs; `each` sees the solution after every IMU sample.
template <typename Each>
void run(const Inputs& in, const MagneticModel* wmm, RtsSmoother& smoother, Each each) {
  auto nav = Navigator::create(in.options, wmm);
  ASSERT_TRUE(nav.ok()) << nav.message();
  (*nav)->setFilterObserver(&smoother);
  for (const Inputs::Step& st : in.steps) {
    (*nav)->addImu(st.imu);
    each((*nav)->solution(), st);
    if (st.has_gnss) (*nav)->addGnss(st.gnss);
  }
  (*nav)->setFilterObserver(nullptr);
}

double attitudeRms(const Errors& e) {
  return std::sqrt(rms(e.roll) * rms(e.roll) + rms(e.pitch) * rms(e.pitch) + rms(e.heading) * rms(e.heading));
}

void print(const char* name, const Errors& e) {
  std::printf("%-9s horizontal %.3f m, vertical %.3f m, roll %.4f, pitch %.4f, heading %.4f deg RMS; worst in "
              "outages %.2f m (%d samples)\n",
              name, rms(e.horizontal), rms(e.vertical), rms(e.roll) / kDeg, rms(e.pitch) / kDeg,
              rms(e.heading) / kDeg, e.worst_outage, e.samples);
}

TEST(RtsSmoother, DriveWithOutagesIsMoreAccurateThanTheForwardFilter) {
  const Inputs in = makeInputs(driveYaml(260.0, 3, ", outages: [\"90:30\", \"170:30\"]"));
  ASSERT_GT(in.steps.size(), 100000u);
  auto wmm = MagneticModel::load(std::string(VN_DATA_DIR) + "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm.ok()) << wmm.message();

  RtsSmoother smoother;
  Errors forward, smoothed;
  run(in, &*wmm, smoother, [&](const NavSolution& sol, const Inputs::Step& st) { score(sol, st, forward); });
  ASSERT_GT(smoother.epochs(), 1000u);
  const Status s = smoother.smooth();
  ASSERT_TRUE(s.ok()) << s.message();
  int corrected = 0;
  run(in, &*wmm, smoother, [&](const NavSolution& sol, const Inputs::Step& st) {
    NavSolution c = sol;
    if (smoother.correct(c)) ++corrected;
    score(c, st, smoothed);
  });
  EXPECT_FALSE(smoother.diverged()) << "the repeated forward run must meet the recorded epochs";
  std::printf("%zu epochs, %.1f MB recorded at most, %d of %zu samples corrected\n", smoother.epochs(),
              static_cast<double>(smoother.recordedBytes()) / 1e6, corrected, in.steps.size());
  print("forward", forward);
  print("smoothed", smoothed);
  ASSERT_EQ(forward.samples, smoothed.samples);
  EXPECT_GT(corrected, static_cast<int>(in.steps.size()) * 9 / 10);
  EXPECT_LT(rms(smoothed.horizontal), rms(forward.horizontal));
  EXPECT_LT(std::abs(rms(smoothed.vertical)), std::abs(rms(forward.vertical)));
  EXPECT_LT(attitudeRms(smoothed), attitudeRms(forward));
  EXPECT_LT(smoothed.worst_outage, forward.worst_outage);
  // The smoother has fixes on both sides of an outage: its worst error there
  // is bounded by half the forward drift at least.
  EXPECT_LT(smoothed.worst_outage, 0.5 * forward.worst_outage);
}

TEST(RtsSmoother, RepeatedRunOnOtherInputsIsDetectedAsDiverged) {
  const Inputs a = makeInputs(driveYaml(30.0, 5));
  const Inputs b = makeInputs(driveYaml(30.0, 6));
  ASSERT_FALSE(a.steps.empty());
  auto wmm = MagneticModel::load(std::string(VN_DATA_DIR) + "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm.ok());
  RtsSmoother smoother;
  run(a, &*wmm, smoother, [](const NavSolution&, const Inputs::Step&) {});
  ASSERT_TRUE(smoother.smooth().ok());
  EXPECT_FALSE(smoother.smooth().ok()) << "a second smooth() must be refused";
  bool any_corrected_after_divergence = false;
  run(b, &*wmm, smoother, [&](const NavSolution& sol, const Inputs::Step&) {
    NavSolution c = sol;
    if (smoother.correct(c) && smoother.diverged()) any_corrected_after_divergence = true;
  });
  EXPECT_TRUE(smoother.diverged());
  EXPECT_FALSE(any_corrected_after_divergence);
}

}  // namespace
}  // namespace vn::nav::testing
