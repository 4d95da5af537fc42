#include "vn/sim/physics.h"

#include <cmath>

#include "vn/sim/environment.h"

namespace vn::sim {

Result<PhysicsSimulation> PhysicsSimulation::create(const SimConfig& c, const std::string& data_dir) {
  PhysicsSimulation sim;
  if (c.scenario == "replay") {
    auto imu = readReplayImuFile(c.replay_imu_path);
    if (!imu) return imu.status();
    sim.replay_ = true;
    sim.replay_t0_ = imu->front().time;
    sim.replay_imu_ = std::make_shared<const std::vector<ReplayImuRecord>>(std::move(*imu));
    std::vector<ReplayGnssRecord> gnss;
    if (!c.replay_gnss_path.empty()) {
      auto g = readReplayGnssFile(c.replay_gnss_path);
      if (!g) return g.status();
      gnss = std::move(*g);
    }
    sim.replay_gnss_ = std::make_shared<const std::vector<ReplayGnssRecord>>(std::move(gnss));
    sim.sample_.truth.truth = replayTruth(0.0);
    sim.sample_.has_mag_baro = false;
    return sim;
  }
  auto env = loadEnvironment(data_dir, c.scenario_options.decimal_year);
  if (!env) return env.status();
  auto motion = makeMotion(c);
  if (!motion) return motion.status();
  auto gen = TruthGenerator::create(*motion, c.scenario_options, *env);
  if (!gen) return gen.status();
  const std::uint64_t seed = c.scenario_options.seed;
  auto imu = ImuErrorModel::create(c.imu, seed);
  if (!imu) return imu.status();
  auto mag = MagModel::create(c.mag, seed);
  if (!mag) return mag.status();
  auto baro = BaroModel::create(c.baro, seed);
  if (!baro) return baro.status();
  auto gnss = GnssModel::create(c.gnss, seed);
  if (!gnss) return gnss.status();
  if (std::abs(c.imu.rate - c.scenario_options.imu_rate) > 1e-9) {
    return Status::Error("imu.rate (" + std::to_string(c.imu.rate) +
                         " Hz) must equal the scenario's IMU rate (" +
                         std::to_string(c.scenario_options.imu_rate) + " Hz)");
  }
  sim.generator_.emplace(std::move(*gen));
  sim.imu_.emplace(std::move(*imu));
  sim.mag_.emplace(std::move(*mag));
  sim.baro_.emplace(std::move(*baro));
  sim.gnss_.emplace(std::move(*gnss));
  sim.sample_.truth = sim.generator_->current();
  return sim;
}

bool PhysicsSimulation::done() const {
  if (replay_) return replay_imu_next_ >= replay_imu_->size();
  return generator_->done();
}

const PhysicsSample& PhysicsSimulation::stepReplay() {
  const ReplayImuRecord& r = (*replay_imu_)[replay_imu_next_++];
  sample_.truth.truth = replayTruth(r.time - replay_t0_);
  sample_.truth.increment = ImuIncrement{};
  sample_.imu = replayMeasurement(r);
  sample_.gnss.reset();
  // Fixes are delivered with the first IMU record at or after their time.
  if (replay_gnss_next_ < replay_gnss_->size() && (*replay_gnss_)[replay_gnss_next_].time <= r.time) {
    GnssFix f = replayFix((*replay_gnss_)[replay_gnss_next_++]);
    f.time -= replay_t0_;
    f.delivery_time = sample_.truth.truth.time;
    sample_.gnss = f;
    last_fix_ = f;
  }
  return sample_;
}

const PhysicsSample& PhysicsSimulation::step() {
  if (replay_) return stepReplay();
  const TruthSample& s = generator_->step();
  sample_.truth = s;
  const ImuTruthSample it{s.truth.w_ib_b, s.truth.f_b, s.increment.delta_theta, s.increment.delta_v,
                          s.increment.dt, s.truth.temperature};
  sample_.imu = imu_->apply(it);
  sample_.mag = mag_->measure(s.truth.mag_body);
  sample_.baro = baro_->measure(s.truth.pressure, s.truth.temperature);
  sample_.gnss = gnss_->update(s.truth);
  if (sample_.gnss) last_fix_ = sample_.gnss;
  return sample_;
}

void PhysicsSimulation::fillTruth(SimTruthRecord& out) const {
  fillSimTruth(sample_.truth.truth, imu_ ? &*imu_ : nullptr, mag_ ? &*mag_ : nullptr,
               baro_ ? &*baro_ : nullptr, gnss_ ? &*gnss_ : nullptr, last_fix_ ? &*last_fix_ : nullptr, out);
}

}  // namespace vn::sim
