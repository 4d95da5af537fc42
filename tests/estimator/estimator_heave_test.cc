// HEAVE through the whole pipeline: vn-sim's ship as driver messages, the
// heave filter fed with the navigator's NED-down linear acceleration, against
// the true heave at each message's device time.  The issue's system targets
// on `ship`: real-time heave error <= 4 cm or 4 % of the heave amplitude
// (whichever is greater), delayed <= 1.5 cm or 1.5 %.  Amplitude here: the
// significant amplitude Hs / 2.  Errors are RMS after the first 150 s
// (alignment, filter start-up and the delay line).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support/estimator_inputs.h"
#include "vn/estimator/estimator_pipeline.h"

namespace vn::estimator {
namespace {

struct PipelineHeaveScore {
  double realtime = NAN, delayed = NAN, amplitude = 0.0;
};

// RMS of the delayed heave against the truth, split at a delayed time, to
// tell the first delayed outputs after start-up from the rest.
struct DelayedRms {
  double split = 0.0;
  double sum[2] = {0.0, 0.0};
  std::size_t n[2] = {0, 0};
  void add(double delayed_time, double error) {
    const int i = delayed_time < split ? 0 : 1;
    sum[i] += error * error;
    ++n[i];
  }
  double rms(int i) const { return n[i] ? std::sqrt(sum[i] / static_cast<double>(n[i])) : NAN; }
  double all() const {
    const std::size_t total = n[0] + n[1];
    return total ? std::sqrt((sum[0] + sum[1]) / static_cast<double>(total)) : NAN;
  }
};

// Runs the ship through the pipeline and scores HEAVE; every assertion that
// holds whichever target is met is made here.
void runShipThroughThePipeline(PipelineHeaveScore& score) {
  auto wmm = nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm);
  auto created = EstimatorPipeline::create({}, &*wmm);
  ASSERT_TRUE(created) << created.message();
  EstimatorPipeline& p = **created;
  auto config = testing::issueConfig("ship", 300.0, 4);
  config.ship.significant_wave_height = 2.0;
  config.ship.peak_period = 8.0;
  auto sim = vn::sim::PhysicsSimulation::create(config, VN_DATA_DIR);
  ASSERT_TRUE(sim) << sim.message();

  // The true heave by 800 Hz sample index, filed under each sample's own
  // time (the first sample is at 1/800 s, not 0: indexing by push order read
  // one past the end and scored the heave against garbage).
  std::vector<double> true_heave;
  // For attribution: the same heave filter fed with the TRUE down acceleration,
  // and with the measured specific force resolved by the TRUE attitude (what
  // heave_ship_test feeds it), scored like the pipeline (output after 150 s).
  nav::HeaveFilter reference(p.config().heave), true_attitude(p.config().heave);
  DelayedRms delayed_ref{175.0}, delayed_true_attitude{175.0}, delayed_pipeline{175.0};
  double last_ref = -1.0, last_true_attitude = -1.0, first_delayed_time = NAN;
  const auto scoreInProcess = [&](const nav::HeaveFilter& f, double now, double& last, DelayedRms& rms) {
    const nav::HeaveOutput& o = f.output();
    if (now < 150.0 || !o.has_delayed || o.delayed_time == last) return;
    last = o.delayed_time;
    const auto k = static_cast<std::size_t>(std::llround(o.delayed_time * 800.0));
    if (k < true_heave.size() && std::isfinite(true_heave[k])) rms.add(o.delayed_time, o.delayed_heave - true_heave[k]);
  };
  double sum_ref = 0, accel_diff_sum = 0, accel_diff_sq = 0;
  std::size_t accel_n = 0;
  std::size_t n_ref = 0;
  vn::imu_t imu;
  vn::gnss_t gnss;
  double sum_rt = 0, sum_delayed = 0;
  std::size_t n_rt = 0, n_delayed = 0, heave_msgs = 0;
  auto indexOf = [](std::int64_t startup_ns) {
    return static_cast<long>(std::llround(static_cast<double>(startup_ns - testing::kBootOffsetNs) * 1e-9 * 800.0));
  };
  while (!sim->done()) {
    const auto& s = sim->step();
    const auto k_now = static_cast<std::size_t>(indexOf(testing::startupNs(s.truth.truth.time)));
    if (true_heave.size() <= k_now) true_heave.resize(k_now + 1, NAN);
    true_heave[k_now] = s.truth.truth.heave;
    if (s.gnss) {
      testing::toGnssMessage(s, *s.gnss, gnss);
      p.addGnss(gnss);
    }
    if (s.imu.dt <= 0.0) continue;
    reference.update(s.truth.truth.time, s.imu.dt, s.truth.truth.acceleration_ned.z());
    true_attitude.update(s.truth.truth.time, s.imu.dt,
                         (s.truth.truth.q_nb * s.imu.accel).z() + s.truth.truth.gravity_ned.z());
    scoreInProcess(reference, s.truth.truth.time, last_ref, delayed_ref);
    scoreInProcess(true_attitude, s.truth.truth.time, last_true_attitude, delayed_true_attitude);
    if (s.truth.truth.time >= 150.0 && reference.output().valid) {
      const double e = reference.output().heave - s.truth.truth.heave;
      sum_ref += e * e;
      ++n_ref;
    }
    testing::toImuMessage(s, imu);
    const bool published = p.addImu(imu, 0).heave;
    if (p.solution().valid && s.truth.truth.time >= 150.0) {
      const double d = p.solution().linear_accel_ned.z() - s.truth.truth.acceleration_ned.z();
      accel_diff_sum += d;
      accel_diff_sq += d * d;
      ++accel_n;
    }
    if (!published) continue;
    const vn::heave_t& h = p.heave();
    ++heave_msgs;
    ASSERT_TRUE(std::isfinite(h.heave_m) && std::isfinite(h.delayed_heave_m));
    if (s.truth.truth.time < 150.0 || !h.valid) continue;
    const long k_rt = indexOf(h.time_startup_ns);
    ASSERT_TRUE(k_rt >= 0 && static_cast<std::size_t>(k_rt) < true_heave.size());
    const double e = h.heave_m - true_heave[static_cast<std::size_t>(k_rt)];
    ASSERT_TRUE(std::isfinite(e)) << "no truth at the HEAVE time stamp";
    sum_rt += e * e;
    ++n_rt;
    if (h.has_delayed) {
      const long k = indexOf(h.delayed_time_startup_ns);
      ASSERT_TRUE(k >= 0 && static_cast<std::size_t>(k) < true_heave.size());
      const double d = h.delayed_heave_m - true_heave[static_cast<std::size_t>(k)];
      ASSERT_TRUE(std::isfinite(d)) << "no truth at the delayed time stamp";
      sum_delayed += d * d;
      ++n_delayed;
      const double delayed_time = static_cast<double>(h.delayed_time_startup_ns - testing::kBootOffsetNs) * 1e-9;
      if (!std::isfinite(first_delayed_time)) first_delayed_time = delayed_time;
      delayed_pipeline.add(delayed_time, d);
    }
  }
  const double amplitude = config.ship.significant_wave_height / 2.0;
  const double rt = n_rt ? std::sqrt(sum_rt / static_cast<double>(n_rt)) : NAN;
  const double delayed = n_delayed ? std::sqrt(sum_delayed / static_cast<double>(n_delayed)) : NAN;
  std::printf("ship Hs 2 m Tp 8 s: %zu HEAVE, %zu valid after 150 s; RMS real-time error %.4f m, delayed %.4f m "
              "(%zu); the heave filter on the true acceleration: real-time %.4f m; navigator's down linear "
              "acceleration - true: mean %.4f, RMS %.4f m/s^2\n",
              heave_msgs, n_rt, rt, delayed, n_delayed, n_ref ? std::sqrt(sum_ref / static_cast<double>(n_ref)) : NAN,
              accel_n ? accel_diff_sum / static_cast<double>(accel_n) : NAN,
              accel_n ? std::sqrt(accel_diff_sq / static_cast<double>(accel_n)) : NAN);
  std::printf("delayed heave RMS (delayed times before / from 175 s, all; scored from output time 150 s): "
              "pipeline %.4f / %.4f, %.4f m (first delayed time %.1f s); true attitude, measured IMU "
              "%.4f / %.4f, %.4f m; true acceleration %.4f / %.4f, %.4f m\n",
              delayed_pipeline.rms(0), delayed_pipeline.rms(1), delayed_pipeline.all(), first_delayed_time,
              delayed_true_attitude.rms(0), delayed_true_attitude.rms(1), delayed_true_attitude.all(),
              delayed_ref.rms(0), delayed_ref.rms(1), delayed_ref.all());
  EXPECT_GT(heave_msgs, 200000u) << "HEAVE with every INS_STATE";
  ASSERT_GT(n_rt, 100000u) << "a valid heave after 150 s (needs the real HeaveFilter and Navigator)";
  ASSERT_GT(n_delayed, 50000u) << "delayed heave after 150 s";
  score.realtime = rt;
  score.delayed = delayed;
  score.amplitude = amplitude;
}

// Hs 2 m, Tp 8 s, seed 4, RMS 150-300 s, measured: real-time 0.0361 m
// (limit 0.04); the same filter on the noise-free true acceleration 0.0245 m.
// The 0.106 m of last session (0.057 m with the third-order filter) was the
// heave filter, not its input: on the true acceleration it gave 0.088 m too —
// its adaptive cut-off, retuned at every zero crossing, kept the slow chain
// ringing (now it follows the tracked period with a 60 s lag, on a
// fifth-order chain).  Input, bias removal and time stamps were not the cause
// (the navigator's down acceleration: mean 0.0002, RMS 0.039 m/s^2, the
// accelerometer's white noise).
TEST(EstimatorHeave, ShipRealTimeHeaveFromTheEstimatedAttitudeMeetsTheIssueTarget) {
  PipelineHeaveScore score;
  runShipThroughThePipeline(score);
  if (HasFatalFailure()) return;
  EXPECT_LE(score.realtime, std::max(0.04, 0.04 * score.amplitude)) << "real-time heave RMS error [m]";
}

// Measured (Hs 2 m Tp 8 s, seed 4, RMS 150-300 s): delayed 0.0033 m with the
// Wiener smoother (session 6; limit 0.015).  The quadratic detrend of
// sessions 3-5 gave 0.0186 m, and the test's own attribution (printed) says
// why, with that design: split at delayed time 175 s, the pipeline
// 0.0244 / 0.0096 m, the same filter on the measured IMU resolved by the
// TRUE attitude 0.0192 / 0.0072 m, on the true acceleration 0.0067 /
// 0.0025 m.  So most of it was the first delayed outputs after start-up
// (delayed times 100-175 s, 0.0067 m even on the true acceleration: the
// detrend's own start-up, consistent with the young running mean it sees
// as bias rippling at the wave frequency, 1 / (w tau) of the wave), the rest the
// accelerometer noise the detrend passes (heave_ship_test's own 2 m / 8 s
// sea, seed 14, scored 200-450 s: 1.14 cm) and the estimated attitude
// (0.0186 against 0.0145 m with the true one).  With the Wiener smoother:
// pipeline 0.0042 / 0.0021 m, true attitude 0.0023 / 0.0018 m, true
// acceleration 0.0004 / 0.0003 m.
TEST(EstimatorHeave, ShipDelayedHeaveFromTheEstimatedAttitudeMeetsTheIssueTarget) {
  PipelineHeaveScore score;
  runShipThroughThePipeline(score);
  if (HasFatalFailure()) return;
  EXPECT_LE(score.delayed, std::max(0.015, 0.015 * score.amplitude)) << "delayed heave RMS error [m]";
}

}  // namespace
}  // namespace vn::estimator
