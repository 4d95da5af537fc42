// The virtual VN-200's device side in one object: the IMU subsystem
// (imu_pipeline.h), the onboard navigation stand-in (onboard_nav.h) and the
// time base (device_time.h), fed one PhysicsSample per 800 Hz tick and
// filling the DeviceSnapshot the output side and register reads use.
//
//   DeviceModel device(DeviceModelOptions::fromConfig(config), registers);
//   DeviceSnapshot snap;
//   while (!sim.done()) {
//     device.step(sim.step(), registers, snap);
//     device.updateRegisters(snap, registers);   // 33, 46, 47, 54, measurement registers
//   }
//
// Registers read each tick (they apply at once): 23, 25, 84 compensation, 85
// filtering, 32 sync control, 33 counts (a host write of 0 resets them), 44
// HSI control, 116 heave.  Register 26 and 74 are read only at start-up and
// reset() (manual 3.1.7, 9.1.1).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "vn/sim/device_snapshot.h"
#include "vn/sim/device_time.h"
#include "vn/sim/imu_pipeline.h"
#include "vn/sim/onboard_nav.h"
#include "vn/sim/physics.h"
#include "vn/sim/register_file.h"
#include "vn/sim/sim_config.h"

namespace vn::sim {

struct DeviceModelOptions {
  double start_decimal_year = 2026.0;  // UTC at scenario time 0
  // The installation's true magnetic distortion M = S m + B (mag_model.h),
  // toward which the onboard hard/soft iron estimate converges.
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();
  Eigen::Vector3d hard_iron = Eigen::Vector3d::Zero();
  OnboardNavOptions nav;

  // Start date, distortion and seed from the simulation's configuration.
  static DeviceModelOptions fromConfig(const SimConfig& config);
  // The same, and with the onboard navigator the device's magnetic model
  // (data_dir/wmm/WMM2025.COF, the project's data folder) for its heading.
  static Result<DeviceModelOptions> fromConfig(const SimConfig& config, const std::string& data_dir);
};

class DeviceModel {
 public:
  // Power-up with the registers as they are (their non-volatile values).
  DeviceModel(const DeviceModelOptions& options, const RegisterFile& registers);

  // Reset command / power cycle: caches register 26 and 74 again, restarts
  // TimeStartup, the sync counters, the filters and the INS.
  void reset(const RegisterFile& registers);

  // One IMU tick: fills every field of `snapshot`.  Allocation-free except
  // when register 85 enlarges a filter window.
  void step(const PhysicsSample& sample, const RegisterFile& registers, DeviceSnapshot& snapshot);

  // Writes what the device updates on its own from the last snapshot:
  // 33 sync status, 46 (last measurement), 47 calculated mag calibration,
  // 54 IMU measurements, and the measurement registers 8, 9, 15, 17-20, 27,
  // 58, 59, 63, 64, 72, 73, 115, 239, 240.  (80 belongs to the output side:
  // polling it resets the integrals.)
  void updateRegisters(const DeviceSnapshot& snapshot, RegisterFile& registers) const;

  // $VNKMD / $VNKAD (manual 8.1.1-8.1.2).
  void setKnownMagneticDisturbance(bool present) { kmd_ = present; }
  void setKnownAccelerationDisturbance(bool present) { kad_ = present; }
  // SyncIn trigger edges (the simulation has no external signal).
  void triggerSyncIn(int edges = 1) { time_.trigger(edges); }

  const OnboardNav& nav() const { return nav_; }
  const ImuPipeline& pipeline() const { return pipeline_; }
  const DeviceTime& time() const { return time_; }
  const ImuPipelineOutput& imuOutput() const { return imu_out_; }
  // The register 47 model of the true distortion, as the estimate should converge to it now.
  const Compensation& hsiTarget() const { return hsi_target_; }

 private:
  DeviceModelOptions options_;
  double start_unix_;
  ImuPipeline pipeline_;
  OnboardNav nav_;
  DeviceTime time_;
  ImuPipelineOutput imu_out_;
  Compensation hsi_target_;
  std::optional<GnssFix> last_fix_;
  std::int64_t tick_ = -1;
  bool kmd_ = false, kad_ = false;
};

}  // namespace vn::sim
