// Scenarios: deterministic true motions of the simulated VN-200, and the
// generator that turns a motion into TruthState samples and exact inertial
// increments at the IMU rate.
//
// A scenario defines its motion relative to the NED frame as smooth functions
// of time (velocity, acceleration, attitude, body rate wrt NED: `Motion`).  The
// generator integrates the position on the WGS-84 ellipsoid with R_M and R_N,
// and derives what the sensors feel from the strapdown equations
//
//   f_n    = dv_n/dt + (2 w_ie + w_en) x v_n - g_n
//   w_ib_b = w_nb_b + C_bn (w_ie + w_en)
//
// delta_theta is exact (the attitude change wrt inertial space between the
// two samples); delta_v is the integral of the specific force resolved in the
// body frame at the start of the step, by Simpson's rule on substeps.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>

#include "vn/protocol/status.h"
#include "vn/sim/truth_state.h"

namespace vn::sim {

using vn::protocol::Result;
using vn::protocol::Status;

// A scenario's kinematics at one instant, relative to the NED frame.
struct MotionSample {
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();      // m/s
  Eigen::Vector3d acceleration_ned = Eigen::Vector3d::Zero();  // m/s^2, d(v_n)/dt
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();    // body -> NED
  Eigen::Vector3d w_nb_b = Eigen::Vector3d::Zero();            // rad/s
  double heave = 0.0;       // m, positive down
  double heave_rate = 0.0;  // m/s
};

class Motion {
 public:
  virtual ~Motion() = default;
  // Pure and deterministic; defined for 0 <= t <= the scenario's duration.
  // Called several times per IMU step: must not allocate.
  virtual MotionSample at(double t) const = 0;
  // Where the motion starts below the configured start height (m): a motion
  // oscillating about the configured height (the ship's heave) starts off it.
  virtual double startOffsetDown() const { return 0.0; }
};

// Attitude and body rate from 3-2-1 Euler angles (rad) and their rates:
// w_nb_b = (roll' - yaw' sin pitch,
//           pitch' cos roll + yaw' sin roll cos pitch,
//          -pitch' sin roll + yaw' cos roll cos pitch).
// Defined everywhere, gimbal lock included (no division).
void attitudeFromEuler(double yaw, double pitch, double roll, double yaw_rate, double pitch_rate,
                       double roll_rate, Eigen::Quaterniond& q_nb, Eigen::Vector3d& w_nb_b);

// Where the earth's fields come from.  Empty functions give a zero magnetic
// field and a zero geoid (MSL = ellipsoid height).
struct Environment {
  // NED field in Gauss at (lat rad, lon rad, height m, decimal year).
  std::function<Eigen::Vector3d(double, double, double, double)> magnetic_field_ned;
  // Geoid undulation N in m at (lat rad, lon rad): h_msl = h - N.
  std::function<double(double, double)> geoid_undulation;
};

// The options every scenario takes.
struct ScenarioOptions {
  double latitude_deg = 45.0;      // start position, WGS-84
  double longitude_deg = 7.5;
  double height = 300.0;           // m above the ellipsoid
  double decimal_year = 2026.0;    // start date for the WMM (valid 2025.0-2030.0)
  double duration = 600.0;         // s
  std::uint64_t seed = 1;
  double imu_rate = 800.0;         // Hz (manual: IMU rate 800 Hz)
  int substeps = 2;                // per IMU step, for the position and delta_v integrals
  double start_temperature = 25.0; // degC; the sensor warms up by warmup_rise
  double warmup_rise = 5.0;        // degC, with time constant warmup_time
  double warmup_time = 600.0;      // s
  double field_update_interval = 0.1;  // s between WMM/geoid evaluations (fields vary slowly)
};
Status validate(const ScenarioOptions& options);

class TruthGenerator {
 public:
  static Result<TruthGenerator> create(std::shared_ptr<const Motion> motion,
                                       const ScenarioOptions& options, Environment environment = {});

  // The sample at the current time (t = 0 right after create; its increment is zero).
  const TruthSample& current() const { return current_; }
  // Advances one IMU step (1 / imu_rate) and returns the new sample.  Allocation-free.
  const TruthSample& step();
  // True once the current time has reached the duration.
  bool done() const;
  std::int64_t stepIndex() const { return index_; }
  const ScenarioOptions& options() const { return options_; }

 private:
  TruthGenerator(std::shared_ptr<const Motion> motion, const ScenarioOptions& options,
                 Environment environment);
  void fillTruth(double t, const Eigen::Vector3d& lla, const MotionSample& m, TruthState& out);
  void updateFields(double t, const Eigen::Vector3d& lla);

  std::shared_ptr<const Motion> motion_;
  ScenarioOptions options_;
  Environment environment_;
  double dt_;
  std::int64_t index_ = 0;
  Eigen::Vector3d lla_;           // lat, lon, h of the current sample
  MotionSample motion_now_;
  TruthSample current_;
  Eigen::Vector3d mag_ned_ = Eigen::Vector3d::Zero();
  double undulation_ = 0.0;
  double next_field_update_ = 0.0;
};

}  // namespace vn::sim
