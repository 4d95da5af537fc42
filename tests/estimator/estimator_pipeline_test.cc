// The pipeline between messages and filters: ordering on device time,
// duplicates, a restarted device, gaps, the output divisor, KMD/KAD requests,
// and no NaN out whatever comes in.  The expected counts come from the
// sequences the tests build, not from the pipeline.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../support/allocation_counter.h"
#include "../support/estimator_inputs.h"
#include "vn/estimator/estimator_pipeline.h"

namespace vn::estimator {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

vn::imu_t imuAt(std::int64_t startup_ns) {
  vn::imu_t m{};
  m.time.has_time_startup = 1;
  m.time.time_startup_ns = startup_ns;
  m.has_delta_time = m.has_delta_theta = m.has_delta_vel = 1;
  m.delta_frame = vn::imu_t::DELTA_FRAME_BODY;
  m.delta_time_s = 0.00125f;
  m.delta_vel_mps[2] = -9.8f * 0.00125f;
  return m;
}

std::unique_ptr<EstimatorPipeline> makePipeline(EstimatorConfig config = {}) {
  auto p = EstimatorPipeline::create(config, nullptr);
  EXPECT_TRUE(p) << p.message();
  return std::move(*p);
}

constexpr std::int64_t kStep = 1'250'000;  // 800 Hz in ns

TEST(EstimatorPipeline, DuplicatedSampleIsDroppedAndPublishedOnce) {
  auto p = makePipeline();
  const auto a = imuAt(10'000'000'000);
  EXPECT_TRUE(p->addImu(a, 1).ins_state);
  EXPECT_EQ(p->insState().time_startup_ns, 10'000'000'000);
  EXPECT_FALSE(p->addImu(a, 2).ins_state);
  EXPECT_EQ(p->stats().imu_duplicates, 1u);
  EXPECT_EQ(p->stats().imu_accepted, 1u);
  EXPECT_EQ(p->stats().ins_state_outputs, 1u);
}

TEST(EstimatorPipeline, OlderSampleIsDroppedAsOutOfOrder) {
  auto p = makePipeline();
  p->addImu(imuAt(10'000'000'000), 0);
  p->addImu(imuAt(10'000'000'000 + 2 * kStep), 0);
  EXPECT_FALSE(p->addImu(imuAt(10'000'000'000 + kStep), 0).ins_state);
  p->addImu(imuAt(10'000'000'000 + 3 * kStep), 0);
  EXPECT_EQ(p->stats().imu_out_of_order, 1u);
  EXPECT_EQ(p->stats().imu_accepted, 3u);
  EXPECT_EQ(p->stats().device_restarts, 0u);
  EXPECT_EQ(p->insState().time_startup_ns, 10'000'000'000 + 3 * kStep);
}

TEST(EstimatorPipeline, TimeStartupGoingBackIsARestartedDevice) {
  auto p = makePipeline();
  for (int i = 0; i < 10; ++i) p->addImu(imuAt(100'000'000'000 + i * kStep), 0);
  vn::reg_request_t kmd{};
  kmd.op = vn::reg_request_t::OP_KNOWN_MAG_DISTURBANCE;
  kmd.n_values = 1;
  kmd.values = {"1"};
  p->addRegRequest(kmd);
  ASSERT_TRUE(p->knownMagneticDisturbance());
  // The device restarted: TimeStartup is back near zero.
  EXPECT_TRUE(p->addImu(imuAt(200'000'000), 0).ins_state);
  EXPECT_EQ(p->stats().device_restarts, 1u);
  EXPECT_EQ(p->stats().imu_accepted, 11u);
  EXPECT_EQ(p->insState().time_startup_ns, 200'000'000);
  EXPECT_EQ(p->insState().ins_status & vn::ins_state_t::INS_MODE_MASK, vn::ins_state_t::INS_MODE_NOT_TRACKING);
  // The device forgets KMD on a restart; so does its mirror.
  EXPECT_FALSE(p->knownMagneticDisturbance());
  // And the new time base continues normally.
  EXPECT_TRUE(p->addImu(imuAt(200'000'000 + kStep), 0).ins_state);
  EXPECT_EQ(p->stats().imu_out_of_order, 0u);
}

TEST(EstimatorPipeline, LongGapRestartsTheNavigator) {
  EstimatorConfig c;
  c.navigator_reset_gap_s = 5.0;
  auto p = makePipeline(c);
  p->addImu(imuAt(10'000'000'000), 0);
  p->addImu(imuAt(14'000'000'000), 0);  // 4 s: bridged
  EXPECT_EQ(p->stats().navigator_resets, 0u);
  p->addImu(imuAt(20'000'000'000), 0);  // 6 s
  EXPECT_EQ(p->stats().navigator_resets, 1u);
  EXPECT_EQ(p->stats().imu_accepted, 3u);
}

TEST(EstimatorPipeline, OutputDivisorPublishesEveryNthAcceptedSample) {
  EstimatorConfig c;
  c.output_divisor = 4;
  auto p = makePipeline(c);
  std::vector<std::int64_t> published;
  for (int i = 0; i < 12; ++i) {
    const auto t = 10'000'000'000 + i * kStep;
    if (p->addImu(imuAt(t), 0).ins_state) published.push_back(p->insState().time_startup_ns);
    if (i == 5) p->addImu(imuAt(t), 0);  // a duplicate does not count
  }
  ASSERT_EQ(published.size(), 3u);
  EXPECT_EQ(published[0], 10'000'000'000 + 3 * kStep);
  EXPECT_EQ(published[1], 10'000'000'000 + 7 * kStep);
  EXPECT_EQ(published[2], 10'000'000'000 + 11 * kStep);
}

TEST(EstimatorPipeline, NothingPublishedBeforeASolutionWhenAskedSo) {
  EstimatorConfig c;
  c.publish_invalid = false;
  auto p = makePipeline(c);
  // Without GNSS a navigator has no full solution within 10 samples.
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(p->addImu(imuAt(10'000'000'000 + i * kStep), 0).ins_state);
  EXPECT_EQ(p->stats().imu_accepted, 10u);
}

TEST(EstimatorPipeline, GpsTimeOfOutputsFromTheOffsetLearntFromImuPackets) {
  auto p = makePipeline();
  vn::imu_t a = imuAt(10'000'000'000);
  EXPECT_TRUE(p->addImu(a, 0).ins_state);
  EXPECT_EQ(p->insState().has_time_gps, 0);
  a = imuAt(10'000'000'000 + kStep);
  a.time.has_time_gps = 1;
  a.time.time_gps_ns = 1'450'000'000'000'000'000;
  p->addImu(a, 0);
  EXPECT_EQ(p->insState().time_gps_ns, 1'450'000'000'000'000'000);
  p->addImu(imuAt(10'000'000'000 + 2 * kStep), 0);  // no TimeGps: the offset carries it
  EXPECT_EQ(p->insState().has_time_gps, 1);
  EXPECT_EQ(p->insState().time_gps_ns, 1'450'000'000'000'000'000 + kStep);
}

TEST(EstimatorPipeline, GnssOrderingAndTimeBase) {
  auto p = makePipeline();
  p->addImu(imuAt(10'000'000'000), 0);
  vn::gnss_t g{};
  g.time.has_time_startup = 1;
  g.time.time_startup_ns = 10'000'000'000;
  g.has_fix = 1;
  g.fix = 3;
  g.has_pos_lla = 1;
  g.lat_deg = 45;
  g.lon_deg = 7.5;
  g.alt_m = 300;
  p->addGnss(g);
  p->addGnss(g);  // duplicate
  vn::gnss_t older = g;
  older.time.time_startup_ns -= 200'000'000;
  p->addGnss(older);
  vn::gnss_t far = g;
  far.time.time_startup_ns += 100'000'000'000;  // another time base
  p->addGnss(far);
  vn::gnss_t nan = g;
  nan.time.time_startup_ns += 200'000'000;
  nan.alt_m = std::numeric_limits<double>::quiet_NaN();
  p->addGnss(nan);
  EXPECT_EQ(p->stats().gnss_accepted, 1u);
  EXPECT_EQ(p->stats().gnss_duplicates, 1u);
  EXPECT_EQ(p->stats().gnss_out_of_order, 1u);
  EXPECT_EQ(p->stats().gnss_other_time_base, 1u);
  EXPECT_EQ(p->stats().gnss_rejected, 1u);
  EXPECT_NE(p->stats().last_error.find("alt_m"), std::string::npos) << p->stats().last_error;
}

TEST(EstimatorPipeline, KnownDisturbanceRequestsAsTheDriverWouldSendThem) {
  auto p = makePipeline();
  vn::reg_request_t r{};
  r.n_values = 1;
  r.op = vn::reg_request_t::OP_KNOWN_ACCEL_DISTURBANCE;
  r.values = {"1"};
  p->addRegRequest(r);
  EXPECT_TRUE(p->knownAccelerationDisturbance());
  EXPECT_FALSE(p->knownMagneticDisturbance());
  r.op = vn::reg_request_t::OP_KNOWN_MAG_DISTURBANCE;
  p->addRegRequest(r);
  EXPECT_TRUE(p->knownMagneticDisturbance());
  r.values = {"2"};  // the driver refuses it (0-1), so the device never acts on it
  p->addRegRequest(r);
  EXPECT_TRUE(p->knownMagneticDisturbance());
  r.values = {"0"};
  p->addRegRequest(r);
  EXPECT_FALSE(p->knownMagneticDisturbance());
  r.op = vn::reg_request_t::OP_WRITE;  // other requests change nothing here
  r.values = {"1"};
  p->addRegRequest(r);
  EXPECT_FALSE(p->knownMagneticDisturbance());
  EXPECT_TRUE(p->knownAccelerationDisturbance());
  EXPECT_EQ(p->stats().disturbance_requests, 3u);
}

TEST(EstimatorPipeline, NaNFieldsAreRejectedAndNamed) {
  auto p = makePipeline();
  vn::imu_t m = imuAt(10'000'000'000);
  m.delta_vel_mps[1] = kNaN;
  EXPECT_FALSE(p->addImu(m, 0).ins_state);
  EXPECT_EQ(p->stats().imu_rejected, 1u);
  EXPECT_NE(p->stats().last_error.find("delta_vel_mps"), std::string::npos);
  // The next good sample is taken, and its interval is not shortened by the bad one.
  EXPECT_TRUE(p->addImu(imuAt(10'000'000'000 + kStep), 0).ins_state);
}

// An output with angular rate and acceleration only (no delta time): the
// first sample starts the clock, each later one integrates over the interval
// since the previous -- also after a restart.
TEST(EstimatorPipeline, RateOnlyOutputIntegratesOverTheIntervalSinceThePreviousSample) {
  auto p = makePipeline();
  vn::imu_t m{};
  m.time.has_time_startup = 1;
  m.has_angular_rate = m.has_accel = 1;
  m.accel_mps2[2] = -9.8f;
  for (int i = 0; i < 5; ++i) {
    m.time.time_startup_ns = 50'000'000'000 + i * 2'500'000;
    p->addImu(m, 0);
  }
  EXPECT_EQ(p->stats().imu_accepted, 4u);
  EXPECT_EQ(p->stats().imu_rejected, 0u);
  m.time.time_startup_ns = 100'000'000;  // restarted device
  p->addImu(m, 0);
  m.time.time_startup_ns += 2'500'000;
  EXPECT_TRUE(p->addImu(m, 0).ins_state);
  EXPECT_EQ(p->stats().device_restarts, 1u);
  EXPECT_EQ(p->stats().imu_accepted, 5u);
  EXPECT_EQ(p->stats().imu_rejected, 0u);
}

bool finiteMessage(const vn::ins_state_t& m) {
  const double* first = &m.quat_xyzw[0];
  const double* last = &m.vel_sigma_ned_mps[2];
  // ins_state_t's doubles from quat_xyzw to vel_sigma_ned_mps are contiguous (all double members).
  for (const double* v = first; v <= last; ++v)
    if (!std::isfinite(*v)) return false;
  return true;
}

// vn-sim's drive through the pipeline as driver messages, with disorder and
// garbage mixed in: duplicates, swapped pairs, NaN fields, a device restart.
TEST(EstimatorPipeline, DisorderedDriveNeverGivesANonFiniteOutput) {
  auto wmm = nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm) << wmm.message();
  auto created = EstimatorPipeline::create({}, &*wmm);
  ASSERT_TRUE(created);
  EstimatorPipeline& p = **created;
  auto sim = vn::sim::PhysicsSimulation::create(testing::issueConfig("drive", 120.0, 3), VN_DATA_DIR);
  ASSERT_TRUE(sim) << sim.message();
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, 999);
  vn::imu_t msg, held;
  vn::gnss_t gnss;
  bool holding = false;
  std::uint64_t duplicates = 0, swaps = 0, garbage = 0, outputs = 0, non_finite = 0;
  std::int64_t restart_shift = 0;
  while (!sim->done()) {
    const auto& s = sim->step();
    if (s.imu.dt <= 0.0) continue;
    testing::toImuMessage(s, msg);
    if (s.truth.truth.time > 60.0 && restart_shift == 0) restart_shift = -msg.time.time_startup_ns + 1'000'000'000;
    msg.time.time_startup_ns += restart_shift;  // the device "restarted" at 60 s: TimeStartup 1 s again
    if (restart_shift != 0) msg.time.has_time_gps = 0;
    if (s.gnss) {
      testing::toGnssMessage(s, *s.gnss, gnss);
      gnss.time.time_startup_ns += restart_shift;
      p.addGnss(gnss);
    }
    const int r = pick(rng);
    auto feed = [&](const vn::imu_t& m) {
      if (p.addImu(m, 0).ins_state) {
        ++outputs;
        if (!finiteMessage(p.insState())) ++non_finite;
      }
    };
    if (holding) {  // the held sample arrives after its successor: dropped as out of order
      feed(msg);
      feed(held);
      holding = false;
      continue;
    }
    if (r < 5) {
      vn::imu_t bad = msg;
      bad.delta_theta_deg[r % 3] = kNaN;
      bad.angular_rate_radps[r % 3] = kNaN;
      feed(bad);
      ++garbage;
      continue;
    }
    if (r < 10) {
      held = msg;
      holding = true;
      ++swaps;
      continue;
    }
    feed(msg);
    if (r < 20) {
      feed(msg);
      ++duplicates;
    }
  }
  const PipelineStats& st = p.stats();
  EXPECT_EQ(non_finite, 0u);
  EXPECT_EQ(st.non_finite_outputs, 0u);
  EXPECT_EQ(st.device_restarts, 1u);
  EXPECT_EQ(st.imu_duplicates, duplicates);
  EXPECT_EQ(st.imu_out_of_order, swaps);
  EXPECT_EQ(st.imu_rejected, garbage);
  EXPECT_EQ(outputs, st.imu_accepted);  // divisor 1, publish_invalid
  EXPECT_GT(st.gnss_accepted, 5u * 100u);
  // 60 s of the drive after the restart: the navigator has a solution again.
  // (Needs the real Navigator: the placeholder never has one.)
  EXPECT_TRUE(p.solution().valid);
}

TEST(EstimatorPipeline, AMessageAllocatesNothingOnceRunning) {
  auto p = makePipeline();
  std::int64_t t = 10'000'000'000;
  vn::gnss_t g{};
  g.time.has_time_startup = 1;
  g.has_fix = 1;
  g.fix = 3;
  g.has_pos_lla = 1;
  g.lat_deg = 45;
  g.lon_deg = 7.5;
  for (int i = 0; i < 100; ++i) p->addImu(imuAt(t += kStep), 0);
  const long before = vn::test::allocations();
  for (int i = 0; i < 2000; ++i) {
    p->addImu(imuAt(t += kStep), 0);
    if (i % 160 == 0) {
      g.time.time_startup_ns = t;
      p->addGnss(g);
    }
  }
  EXPECT_EQ(vn::test::allocations() - before, 0);
  EXPECT_EQ(p->stats().imu_accepted, 2100u);
}

}  // namespace
}  // namespace vn::estimator
