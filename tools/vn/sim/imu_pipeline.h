// The VN-200's IMU subsystem chain (manual 3.1) on each 800 Hz sample:
//
//   M  factory-calibrated ("uncompensated") measurement, from the physics
//   -> user compensation     X = C (M - B)          registers 23 mag, 25 accel, 84 gyro
//   -> reference frame rotation  X_u = R X           register 26, the value cached at
//                                                    start-up / reset only (3.1.7, 6.2.4)
//   -> onboard hard/soft iron    X = C_hsi (X_u - B_hsi)   mag only, when register 44
//                                                    HsiOutput = 3 (USE_ONBOARD)
//   -> onboard filter bias       X = X_u - b             accel and gyro
//   -> output boxcar filter      register 85 (windows of N samples, modes 0-3)
//
// Which stage each output shows, from each field's own description (4.6.2-4.6.11):
// UncompMag is user-compensated but not HSI-corrected; UncompAccel/UncompGyro
// carry the static (factory) calibration only; Mag/Accel/AngularRate carry
// everything.  All are "in the body frame", which register 26 redefines, so
// every output is rotated (docs/manual-errata.md, section vn-sim IMU).
// The per-tick increments are compensated and rotated like the rates, before
// any filtering (the filters only feed outputs, 3.1.8).
//
// Allocation-free per sample; the boxcar buffers are sized only when register
// 85 changes a window size.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vn/nav/boxcar.h"
#include "vn/protocol/register_value.h"
#include "vn/sim/imu_error_model.h"

namespace vn::sim {

// X = C (M - B), the model of registers 23, 25, 84 and 47.
struct Compensation {
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  Eigen::Vector3d B = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& M) const { return C * (M - B); }
};
// Reads a 12-field compensation register (23, 25, 84, 47): C row-major, then B.
Compensation compensationFromRegister(const protocol::RegisterValue& value);
// Writes one (for register 47).
void setCompensationRegister(const Compensation& c, protocol::RegisterValue& value);
// The 3x3 of register 26, row-major.
Eigen::Matrix3d rotationFromRegister(const protocol::RegisterValue& value);

// Register 85's FilterMode values.
enum class FilterMode : std::uint8_t { kNone = 0, kUncompensated = 1, kCompensated = 2, kBoth = 3 };
struct FilterSetting {
  int window = 0;  // samples; 0 and 1 both mean no averaging
  FilterMode mode = FilterMode::kNone;
  bool filtersUncompensated() const { return mode == FilterMode::kUncompensated || mode == FilterMode::kBoth; }
  bool filtersCompensated() const { return mode == FilterMode::kCompensated || mode == FilterMode::kBoth; }
};
struct ImuFilterConfig {
  FilterSetting mag, accel, gyro, temperature, pressure;
};
ImuFilterConfig imuFilterConfigFromRegister(const protocol::RegisterValue& value);

using vn::nav::Boxcar;  // the filter windows of register 85

// The raw inputs of one sample.
struct ImuSample {
  ImuMeasurement imu;                          // uncompensated gyro/accel and increments
  Eigen::Vector3d mag = Eigen::Vector3d::Zero();  // Gauss, uncompensated
  double temperature = 25.0;                   // degC
  double pressure = 101.325;                   // kPa
};

// What the dynamic calibration contributes (from the onboard filters).
struct DynamicCalibration {
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();   // rad/s, user frame
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  // m/s^2, user frame
  Compensation hsi;                                      // register 47's model
  bool apply_hsi = false;                                // register 44 HsiOutput = 3
};

struct ImuPipelineOutput {
  // As the outputs carry them (filtered per register 85).
  Eigen::Vector3d uncomp_mag = Eigen::Vector3d::Zero();
  Eigen::Vector3d uncomp_accel = Eigen::Vector3d::Zero();
  Eigen::Vector3d uncomp_gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d mag = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  double temperature = 0.0, pressure = 0.0;
  // What the onboard filters use: user-compensated and rotated, unfiltered,
  // without the dynamic calibration (3.1.8).
  Eigen::Vector3d nav_mag = Eigen::Vector3d::Zero();
  Eigen::Vector3d nav_accel = Eigen::Vector3d::Zero();
  Eigen::Vector3d nav_gyro = Eigen::Vector3d::Zero();
  // This tick's increments, user-compensated and rotated (rad, m/s, s).
  Eigen::Vector3d delta_theta = Eigen::Vector3d::Zero();
  Eigen::Vector3d delta_v = Eigen::Vector3d::Zero();
  double dt = 0.0;
};

class ImuPipeline {
 public:
  // Caches register 26 (start-up or reset) and clears the filters.
  void reset(const protocol::RegisterValue& reference_frame_rotation);
  const Eigen::Matrix3d& referenceFrameRotation() const { return rotation_; }

  // One sample.  `mag_comp`, `accel_comp`, `gyro_comp` are registers 23, 25,
  // 84 as they are now (they apply immediately); `filtering` is register 85.
  void step(const ImuSample& in, const Compensation& mag_comp, const Compensation& accel_comp,
            const Compensation& gyro_comp, const ImuFilterConfig& filtering, const DynamicCalibration& dynamic,
            ImuPipelineOutput& out);

 private:
  void configure(const ImuFilterConfig& filtering);

  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  ImuFilterConfig config_;
  bool configured_ = false;
  Boxcar<3> uncomp_mag_, uncomp_accel_, uncomp_gyro_, mag_, accel_, gyro_;
  Boxcar<1> temperature_, pressure_;
};

}  // namespace vn::sim
