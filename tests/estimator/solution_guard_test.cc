// The pipeline's non-finite guard without the message (issue 5: `--log`
// without `--out` assembled the whole 800 Hz solution only to look at it):
// Navigator::solutionCertainlyFinite must never claim a solution finite that
// is not, and a pipeline that fills no INS_STATE must decide every output,
// counter and reset exactly as one that does.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "../support/estimator_inputs.h"
#include "vn/estimator/estimator_pipeline.h"
#include "vn/estimator/message_conversion.h"
#include "vn/nav/navigator.h"
#include "vn/nav/wmm.h"

namespace {

// Every double of INS_STATE (quat_xyzw .. vel_sigma_ned_mps are contiguous doubles).
bool finiteMessage(const vn::ins_state_t& m) {
  for (const double* v = &m.quat_xyzw[0]; v <= &m.vel_sigma_ned_mps[2]; ++v)
    if (!std::isfinite(*v)) return false;
  return true;
}

TEST(SolutionGuard, CertainlyFiniteOnlyWhenEveryValueIsAndOnTheInsSamples) {
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm.ok()) << wmm.message();
  auto nav = vn::nav::Navigator::create({}, &*wmm);
  ASSERT_TRUE(nav.ok()) << nav.message();
  std::size_t ins = 0, ins_certain = 0, ahrs_certain = 0, wrong = 0;
  vn::ins_state_t msg{};
  // No GNSS for the first 20 s: the AHRS solution first, then the INS.
  const auto run = vn::estimator::testing::runThroughNavigator(**nav, "drive", 90.0, 3, 20.0, VN_DATA_DIR, [&] {
    const bool certain = (*nav)->solutionCertainlyFinite();  // before the solution is assembled
    const vn::nav::NavSolution& solution = (*nav)->solution();
    vn::estimator::toMessage(solution, 0, vn::estimator::DeviceStamp{}, msg);
    if (certain && (!solution.valid || !finiteMessage(msg))) ++wrong;
    if (solution.valid && !solution.ahrs) {
      ++ins;
      ins_certain += certain;
    }
    if (solution.ahrs) ahrs_certain += certain;
  });
  ASSERT_TRUE(run.ok()) << run.message();
  std::printf("INS samples %zu, certainly finite %zu\n", ins, ins_certain);
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(ins, 40000u);
  EXPECT_EQ(ins_certain, ins) << "a healthy filter's solution must be decided without assembling it";
  EXPECT_EQ(ahrs_certain, 0u) << "the AHRS branch is not decided this way";
}

// The same messages, with a device restart, NaN garbage and no GNSS for the
// first 20 s (the AHRS phase, where the guard assembles the solution),
// through a pipeline that fills INS_STATE and one that does not.
TEST(SolutionGuard, PipelineWithoutTheMessageDecidesEveryOutputTheSame) {
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm.ok()) << wmm.message();
  auto with = vn::estimator::EstimatorPipeline::create({}, &*wmm);
  auto without = vn::estimator::EstimatorPipeline::create({}, &*wmm);
  ASSERT_TRUE(with.ok() && without.ok());
  (*without)->setInsStateWanted(false);
  auto sim = vn::sim::PhysicsSimulation::create(vn::estimator::testing::issueConfig("drive", 100.0, 3), VN_DATA_DIR);
  ASSERT_TRUE(sim.ok()) << sim.message();
  vn::imu_t msg;
  vn::gnss_t gnss;
  std::int64_t restart_shift = 0;
  std::size_t n = 0, differ = 0, heave_differ = 0, outputs = 0;
  while (!sim->done()) {
    const auto& s = sim->step();
    if (s.imu.dt <= 0.0) continue;
    vn::estimator::testing::toImuMessage(s, msg);
    if (s.truth.truth.time > 60.0 && restart_shift == 0) restart_shift = -msg.time.time_startup_ns + 1'000'000'000;
    msg.time.time_startup_ns += restart_shift;
    if (restart_shift != 0) msg.time.has_time_gps = 0;
    if (s.gnss && s.truth.truth.time > 20.0) {
      vn::estimator::testing::toGnssMessage(s, *s.gnss, gnss);
      gnss.time.time_startup_ns += restart_shift;
      (*with)->addGnss(gnss);
      (*without)->addGnss(gnss);
    }
    if (++n % 397 == 0) msg.delta_theta_deg[n % 3] = std::numeric_limits<float>::quiet_NaN();
    const auto a = (*with)->addImu(msg, 7);
    const auto b = (*without)->addImu(msg, 7);
    differ += a.ins_state != b.ins_state || a.heave != b.heave;
    outputs += a.ins_state;
    if (a.heave && b.heave) {
      heave_differ += std::memcmp(&(*with)->heave().heave_m, &(*without)->heave().heave_m, sizeof(double)) != 0;
    }
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(heave_differ, 0u);
  EXPECT_GT(outputs, 70000u);
  const auto& x = (*with)->stats();
  const auto& y = (*without)->stats();
  EXPECT_EQ(x.imu_accepted, y.imu_accepted);
  EXPECT_EQ(x.imu_rejected, y.imu_rejected);
  EXPECT_GT(x.imu_rejected, 100u);
  EXPECT_EQ(x.device_restarts, 1u);
  EXPECT_EQ(y.device_restarts, 1u);
  EXPECT_EQ(x.navigator_resets, y.navigator_resets);
  EXPECT_EQ(x.non_finite_outputs, y.non_finite_outputs);
  EXPECT_EQ(x.ins_state_outputs, y.ins_state_outputs);
  EXPECT_EQ(x.heave_outputs, y.heave_outputs);
  EXPECT_EQ(x.heave_resets, y.heave_resets);
  // The two navigators went the same way: the same state to the bit.
  const vn::nav::NavSolution& p = (*with)->solution();
  const vn::nav::NavSolution& q = (*without)->solution();
  ASSERT_TRUE(p.valid && q.valid);
  EXPECT_EQ(std::memcmp(&p.latitude, &q.latitude, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&p.longitude, &q.longitude, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&p.height, &q.height, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(p.q_nb.coeffs().data(), q.q_nb.coeffs().data(), 4 * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(p.position_sigma.data(), q.position_sigma.data(), 3 * sizeof(double)), 0);
}

}  // namespace
