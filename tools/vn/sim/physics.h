// The physical side of vn-sim in one object: the scenario's truth, the
// sensor error models applied to it (or the replayed records), sample by
// sample at the IMU rate.  The device side formats what comes out (and applies
// the user compensation registers, manual 3.1.6, afterwards).
//
//   auto sim = PhysicsSimulation::create(*loadSimConfig(path), data_dir);
//   while (!sim->done()) { const PhysicsSample& s = sim->step(); ... }
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vn/protocol/status.h"
#include "vn/sim/baro_model.h"
#include "vn/sim/gnss_model.h"
#include "vn/sim/imu_error_model.h"
#include "vn/sim/mag_model.h"
#include "vn/sim/replay.h"
#include "vn/sim/scenario.h"
#include "vn/sim/sim_config.h"
#include "vn/sim/sim_truth.h"

namespace vn::sim {

struct PhysicsSample {
  TruthSample truth;              // truth.truth.valid is false when replaying
  ImuMeasurement imu;             // uncompensated (factory-calibrated) IMU output
  bool has_mag_baro = true;       // false when replaying (the formats carry none)
  Eigen::Vector3d mag = Eigen::Vector3d::Zero();  // Gauss, uncompensated
  BaroMeasurement baro;           // kPa, degC
  std::optional<GnssFix> gnss;    // the fix the receiver delivers at this sample
};

class PhysicsSimulation {
 public:
  // `data_dir` holds wmm/ and egm96/ (the project's data folder).
  static Result<PhysicsSimulation> create(const SimConfig& config, const std::string& data_dir);

  // Advances one IMU sample.  Allocation-free for the synthetic scenarios.
  const PhysicsSample& step();
  bool done() const;
  double time() const { return sample_.truth.truth.time; }
  bool replaying() const { return replay_; }

  // SIM_TRUTH content for the current sample.
  void fillTruth(SimTruthRecord& out) const;

 private:
  PhysicsSimulation() = default;
  const PhysicsSample& stepReplay();

  bool replay_ = false;
  std::optional<TruthGenerator> generator_;
  std::optional<ImuErrorModel> imu_;
  std::optional<MagModel> mag_;
  std::optional<BaroModel> baro_;
  std::optional<GnssModel> gnss_;
  std::shared_ptr<const std::vector<ReplayImuRecord>> replay_imu_;
  std::shared_ptr<const std::vector<ReplayGnssRecord>> replay_gnss_;
  std::size_t replay_imu_next_ = 0, replay_gnss_next_ = 0;
  double replay_t0_ = 0.0;
  PhysicsSample sample_;
  std::optional<GnssFix> last_fix_;
};

}  // namespace vn::sim
