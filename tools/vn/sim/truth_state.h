// The true state of the simulated VN-200 at one IMU sample.
//
// Frames and conventions are the manual's: NED local frame, body X forward /
// Y right / Z down.  The attitude is kept as an Eigen quaternion body -> NED
// (q_nb, v_n = q_nb * v_b); convert with vn/nav/rotations.h for I/O
// (scalar last, YPR 3-2-1 in degrees, DCM NED -> body).
//
// Heave: the manual gives no sign (registers 115/116, binary 4.8.9); we take
// it along NED D, positive DOWN, as every other vertical quantity of the
// device, relative to the vessel's mean height (docs/manual-errata.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vn::sim {

struct TruthState {
  double time = 0.0;                    // s since the scenario started
  bool valid = true;                    // false for replayed data: no truth exists

  // Geodetic position on WGS-84.
  double latitude = 0.0;                // rad
  double longitude = 0.0;               // rad
  double height = 0.0;                  // m above the ellipsoid

  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();      // m/s
  Eigen::Vector3d acceleration_ned = Eigen::Vector3d::Zero();  // m/s^2, d(v_n)/dt
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();    // body -> NED
  Eigen::Vector3d w_nb_b = Eigen::Vector3d::Zero();   // rad/s, body wrt NED, in body
  Eigen::Vector3d w_ib_b = Eigen::Vector3d::Zero();   // rad/s, body wrt inertial, in body (gyro truth)
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();      // m/s^2, specific force in body (accel truth)
  Eigen::Vector3d gravity_ned = Eigen::Vector3d::Zero();  // m/s^2, normal gravity (plumb-line g)

  double heave = 0.0;       // m, positive down (see above); 0 when the scenario has no waves
  double heave_rate = 0.0;  // m/s, d(heave)/dt

  Eigen::Vector3d mag_ned = Eigen::Vector3d::Zero();  // Gauss, WMM field at the position and date
  Eigen::Vector3d mag_body = Eigen::Vector3d::Zero(); // Gauss, the same field in body axes

  double msl_height = 0.0;         // m above the EGM96 geoid (what pressure altitude tracks)
  double pressure = 101.325;       // kPa, standard atmosphere at msl_height
  double temperature = 25.0;       // degC, of the sensor
};

// The exact inertial increments over the IMU step ending at `TruthState::time`:
// delta_theta is the rotation vector of the body attitude change with respect
// to inertial space (coning included), delta_v the integral of the specific
// force resolved in the body frame at the start of the step (sculling
// included).  What an ideal VN-200 reports with IntegrationFrame = body.
struct ImuIncrement {
  Eigen::Vector3d delta_theta = Eigen::Vector3d::Zero();  // rad
  Eigen::Vector3d delta_v = Eigen::Vector3d::Zero();      // m/s
  double dt = 0.0;                                        // s
};

struct TruthSample {
  TruthState truth;
  ImuIncrement increment;
};

}  // namespace vn::sim
