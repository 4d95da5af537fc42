// The delta theta / delta velocity integrals of one consumer (manual 3.1.10,
// 6.1.2, register 82): the 800 Hz increments summed with their coning and
// sculling terms (IncrementAccumulator, exact composition of the steps)
// since the consumer last output them.  Each consumer - each binary output
// register, the DTV async output of each serial port, polls of register 80 -
// owns one, so its outputs sum to its own intervals (docs/manual-errata.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "vn/protocol/register_value.h"
#include "vn/sim/device_snapshot.h"
#include "vn/sim/increment_accumulator.h"

namespace vn::sim {

// Register 82's fields.
struct DeltaConfig {
  enum class Frame : std::uint8_t { kBody = 0, kNed = 1, kEcef = 2 };
  Frame frame = Frame::kBody;  // factory default: body
  bool gyro_bias = false;      // subtract the filter's gyro bias before integrating (default off)
  bool accel_bias = false;     // subtract the filter's accel bias before integrating (default off)

  // From a register 82 value (IntegrationFrame, GyroCompensation,
  // AccelCompensation); the register file only holds validated values.
  static DeltaConfig fromRegister(const protocol::RegisterValue& reg82);
};

// What the device outputs: degrees, m/s, seconds (4.4.12, 4.6.7, 6.1.2).
struct DeltaOutput {
  float delta_time = 0;                                        // s
  Eigen::Vector3f delta_theta = Eigen::Vector3f::Zero();       // deg, principal rotation vector
  Eigen::Vector3f delta_velocity = Eigen::Vector3f::Zero();    // m/s
};

class DeltaIntegrator {
 public:
  // Adds the snapshot's tick increments, bias-compensated as `config` says.
  void add(const DeviceSnapshot& snapshot, const DeltaConfig& config);

  // The integrals since the last reset, resolved in `config.frame`:
  //  - body: the body frame at the start of the interval;
  //  - NED: the same vectors rotated by the attitude at the start of the
  //    interval (C_nb0), so delta velocity is the specific force integrated
  //    in the start-of-interval local level frame;
  //  - ECEF: the NED values rotated by C_en at the start-of-interval position.
  // The NED/ECEF frames are held fixed over the interval (their own rotation,
  // at most 7.3e-5 rad/s x interval, is below the output's float precision
  // for intervals under a second).
  DeltaOutput value(const DeltaConfig& config) const;
  // value(), then reset(): what an output does.
  DeltaOutput take(const DeltaConfig& config) {
    DeltaOutput out = value(config);
    reset();
    return out;
  }
  void reset();
  int count() const { return body_.count(); }

 private:
  IncrementAccumulator body_;
  Eigen::Quaterniond q_nb_start_ = Eigen::Quaterniond::Identity();
  double latitude_start_ = 0.0, longitude_start_ = 0.0;  // rad
};

}  // namespace vn::sim
