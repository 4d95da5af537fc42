// Lost IMU messages (a full LCM receive queue, a datagram the kernel dropped,
// bytes lost on the serial line): the device's delta theta / delta velocity
// cover only the interval since its previous output, so each lost message
// takes its share of the motion - and of gravity - with it.  The pipeline
// bridges such gaps; these tests lose a tenth of the samples in 100 ms runs
// and check the solution against what the motion itself says: a constant
// yaw rate gives yaw = rate * time, a constant velocity covers speed * time.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vn/estimator/estimator_pipeline.h"
#include "vn/nav/wgs84.h"

namespace vn::estimator {
namespace {

constexpr double kDt = 0.0025;             // 400 Hz, the demo's IMU output
constexpr std::int64_t kStepNs = 2'500'000;
constexpr double kYawRateDeg = 10.0;       // deg/s about body Z (down)
constexpr double kG = 9.80619920;          // normal gravity at 45 deg, 0 m (WGS-84 Somigliana)

vn::imu_t sampleAt(std::int64_t startup_ns, double yaw_rate_deg) {
  vn::imu_t m{};
  m.time.has_time_startup = 1;
  m.time.time_startup_ns = startup_ns;
  m.has_delta_time = m.has_delta_theta = m.has_delta_vel = 1;
  m.delta_frame = vn::imu_t::DELTA_FRAME_BODY;
  m.delta_time_s = static_cast<float>(kDt);
  m.delta_theta_deg[2] = static_cast<float>(yaw_rate_deg * kDt);
  m.delta_vel_mps[2] = static_cast<float>(-kG * kDt);  // at rest: the specific force is gravity's reaction
  return m;
}

std::unique_ptr<EstimatorPipeline> startedPipeline(const Eigen::Vector3d& velocity_ned = Eigen::Vector3d::Zero()) {
  EstimatorConfig c;
  c.heave_enabled = false;
  c.navigator.has_initial_state = true;
  c.navigator.initial_lla = {45.0, 7.5, 0.0};
  c.navigator.initial_velocity = velocity_ned;
  c.navigator.initial_attitude_sigma = {0.1, 0.1, 0.1};
  auto p = EstimatorPipeline::create(c, nullptr);
  EXPECT_TRUE(p) << p.message();
  return std::move(*p);
}

// Feeds `seconds` of samples; with `lose`, the samples of the first 100 ms of
// every second are never delivered (10 % lost in runs of 40).
void feed(EstimatorPipeline& p, double seconds, double yaw_rate_deg, bool lose) {
  const auto n = static_cast<std::int64_t>(std::llround(seconds / kDt));
  for (std::int64_t k = 1; k <= n; ++k) {
    if (lose && k % 400 < 40 && k > 400) continue;
    p.addImu(sampleAt(10'000'000'000 + k * kStepNs, yaw_rate_deg), 0);
  }
}

TEST(ImuGapBridging, YawRateIntegratesAcrossLostSamples) {
  auto p = startedPipeline();
  feed(*p, 10.0, kYawRateDeg, true);
  ASSERT_TRUE(p->solution().valid);
  EXPECT_GE(p->stats().imu_gaps_bridged, 9u);
  EXPECT_NEAR(p->stats().imu_bridged_s, 0.9, 0.01) << "9 runs of 40 samples at 2.5 ms, less the 9 samples' own dt";
  // 10 s at 10 deg/s from yaw 0; the Earth's rate adds < 0.03 deg in 10 s.
  // Without bridging, the 0.9 s lost would take 9 deg of it.
  const double yaw_deg = p->solution().ypr.x() * 180.0 / std::numbers::pi;
  EXPECT_NEAR(std::remainder(yaw_deg - kYawRateDeg * 10.0, 360.0), 0.0, 0.1);
}

TEST(ImuGapBridging, DistanceAtConstantVelocityIsCoveredAcrossLostSamples) {
  auto lossy = startedPipeline({20.0, 0.0, 0.0});
  auto whole = startedPipeline({20.0, 0.0, 0.0});
  feed(*lossy, 10.0, 0.0, true);
  feed(*whole, 10.0, 0.0, false);
  ASSERT_TRUE(lossy->solution().valid);
  ASSERT_TRUE(whole->solution().valid);
  // 20 m/s north for 10 s: 200 m (Coriolis moves it < 0.1 m sideways).  Without
  // bridging, the 0.9 s lost would be 18 m short.
  const double lat0 = 45.0 * std::numbers::pi / 180.0;
  const double north = (lossy->solution().latitude - lat0) * (nav::meridianRadius(lat0) + 0.0);
  EXPECT_NEAR(north, 200.0, 0.5);
  const double north_whole = (whole->solution().latitude - lat0) * nav::meridianRadius(lat0);
  EXPECT_NEAR(north, north_whole, 0.05) << "the lossy run against the same run without losses [m]";
  EXPECT_NEAR(lossy->solution().velocity_ned.x(), 20.0, 0.05);
}

TEST(ImuGapBridging, SingleLostSampleAndLongGapsAreHandledAsBefore) {
  auto p = startedPipeline();
  p->addImu(sampleAt(10'000'000'000, 0.0), 0);
  p->addImu(sampleAt(10'000'000'000 + kStepNs, 0.0), 0);
  p->addImu(sampleAt(10'000'000'000 + 3 * kStepNs, 0.0), 0);  // one sample lost: bridged
  EXPECT_EQ(p->stats().imu_gaps_bridged, 1u);
  EXPECT_NEAR(p->stats().imu_bridged_s, kDt, 1e-9);
  // A 2 s gap is beyond what the increments can bridge: left alone (the navigator takes intervals up to 1 s).
  p->addImu(sampleAt(10'000'000'000 + 3 * kStepNs + 2'000'000'000, 0.0), 0);
  EXPECT_EQ(p->stats().imu_gaps_bridged, 1u);
  EXPECT_EQ(p->stats().navigator_resets, 0u);
}

}  // namespace
}  // namespace vn::estimator
