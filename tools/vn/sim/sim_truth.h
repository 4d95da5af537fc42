// Everything the SIM_TRUTH message carries, as a plain struct (the LCM type
// is defined elsewhere; the process copies field by field).  Units and I/O
// conventions are the manual's: degrees for LLA and YPR, quaternion
// [x y z w] scalar last, DCM NED -> body row-major, Gauss, kPa.
#pragma once

#include <array>
#include <cstdint>

#include "vn/sim/baro_model.h"
#include "vn/sim/gnss_model.h"
#include "vn/sim/imu_error_model.h"
#include "vn/sim/mag_model.h"
#include "vn/sim/truth_state.h"

namespace vn::sim {

struct SimTruthRecord {
  double time = 0.0;  // s since the scenario started
  bool valid = false; // false when replaying (no truth)

  // Pose and motion.
  double latitude_deg = 0.0, longitude_deg = 0.0, height = 0.0;  // WGS-84, m above ellipsoid
  double msl_height = 0.0;                   // m above the geoid
  std::array<double, 4> quaternion{};        // q_nb as [x y z w]
  std::array<double, 3> ypr_deg{};           // yaw pitch roll, 3-2-1
  std::array<double, 9> dcm{};               // C_bn (NED -> body), row-major
  std::array<double, 3> velocity_ned{};      // m/s
  std::array<double, 3> acceleration_ned{};  // m/s^2
  std::array<double, 3> angular_rate_body{};    // rad/s, w_ib_b (what a perfect gyro reads)
  std::array<double, 3> angular_rate_nb_body{}; // rad/s, w_nb_b
  std::array<double, 3> specific_force_body{};  // m/s^2 (what a perfect accelerometer reads)
  std::array<double, 3> gravity_ned{};       // m/s^2
  double heave = 0.0, heave_rate = 0.0;      // m (positive down), m/s
  std::array<double, 3> mag_ned{};           // Gauss
  std::array<double, 3> mag_body{};          // Gauss
  double pressure = 0.0;                     // kPa, true
  double temperature = 0.0;                  // degC, true

  // Sensor errors in effect (SI).
  std::array<double, 3> gyro_bias{};         // rad/s, total additive
  std::array<double, 3> accel_bias{};        // m/s^2, total additive
  std::array<double, 9> gyro_scale_misalignment{};   // I + S_g, row-major
  std::array<double, 9> accel_scale_misalignment{};  // I + S_a
  std::array<double, 9> gyro_g_sensitivity{};        // rad/s per m/s^2
  std::array<double, 3> mag_hard_iron{};             // Gauss, B
  std::array<double, 9> mag_soft_iron{};             // S
  std::array<double, 9> mag_compensation{};          // C = S^-1 (register 23 would hold C and B)
  double baro_bias = 0.0;                            // kPa
  bool gnss_outage = false;
  std::array<double, 3> gnss_position_error_ned{};   // m, of the current error process
  std::array<double, 3> gnss_velocity_error_ned{};   // m/s, of the last fix delivered
};

// Fills `out` from the truth and whichever models exist (nullptr: fields stay
// zero).  `last_fix` is the last GNSS fix delivered, if any.  Allocation-free.
void fillSimTruth(const TruthState& truth, const ImuErrorModel* imu, const MagModel* mag,
                  const BaroModel* baro, const GnssModel* gnss, const GnssFix* last_fix,
                  SimTruthRecord& out);

}  // namespace vn::sim
