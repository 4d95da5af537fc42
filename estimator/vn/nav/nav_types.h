// The navigation core's inputs and outputs, independent of LCM: what one IMU
// sample, one GNSS fix and one navigation solution are.  The process
// (vn-estimator), the offline readers (LCM log, i2Nav text) and vn-sim's
// onboard filter all convert to and from these.
//
// Frames and units are the manual's: body X forward / Y right / Z down, NED,
// SI units, radians inside the core (degrees only at the I/O edges),
// quaternions as Eigen::Quaterniond q_nb (body -> NED, v_n = q_nb * v_b).
// All times are device time in seconds (TimeStartup), never wall time.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace vn::nav {

// One IMU sample: the increments over [time - dt, time].  When the device's
// delta theta / delta velocity (coning and sculling corrected, body frame) are
// available they are used as given; otherwise the reader forms them from the
// compensated rate and acceleration as rate * dt.
struct ImuSample {
  double time = 0.0;                                      // s, device time at the end of the interval
  double dt = 0.0;                                        // s, > 0
  Eigen::Vector3d delta_theta = Eigen::Vector3d::Zero();  // rad, body
  Eigen::Vector3d delta_v = Eigen::Vector3d::Zero();      // m/s, body (specific force * dt, with gravity)
  bool has_mag = false;
  Eigen::Vector3d mag = Eigen::Vector3d::Zero();          // Gauss, body, compensated (hard/soft iron applied)
  bool has_pressure = false;
  double pressure = 0.0;                                  // kPa, absolute
};

// One GNSS PVT solution of the antenna (not the IMU: the lever arm of
// register 57 is the navigator's option).
struct GnssSample {
  double time = 0.0;               // s, device time of the measurement epoch
  int fix = 0;                     // the manual's GNSS fix type: 0 none, 1 time only, 2 2D, 3 3D, 4 SBAS
  int num_sats = 0;
  double latitude = 0.0;           // rad, WGS-84
  double longitude = 0.0;          // rad
  double height = 0.0;             // m above the ellipsoid
  Eigen::Vector3d position_sigma = Eigen::Vector3d::Constant(5.0);  // m, 1 sigma N, E, D
  bool has_velocity = false;
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();           // m/s
  double velocity_sigma = 0.1;     // m/s, 1 sigma per axis
  // GPS time of the epoch (s since 1980-01-06), for the magnetic model's date;
  // negative when unknown.
  double gps_time = -1.0;
};

// The manual's INS status word (register 63, INS Solution - LLA): mode in
// bits 0-1, GNSS fix in bit 2, error bits 4-6.
enum class InsMode : std::uint8_t { kNotTracking = 0, kAligning = 1, kTracking = 2, kLossOfGnss = 3 };
inline constexpr std::uint16_t kInsStatusGnssFix = 0x0004;
inline constexpr std::uint16_t kInsStatusImuError = 0x0010;
inline constexpr std::uint16_t kInsStatusMagPresError = 0x0020;
inline constexpr std::uint16_t kInsStatusGnssError = 0x0040;

// A 1-sigma field of a quantity the solution does not estimate (the AHRS
// solution's velocity, its position before any fix), as ROS's -1 covariance.
inline constexpr double kNotEstimated = -1.0;

// Every NavState quantity of the manual, for the IMU position (not the antenna).
struct NavSolution {
  bool valid = false;              // false until the first attitude exists
  double time = 0.0;               // s, device time of the newest IMU sample
  InsMode mode = InsMode::kNotTracking;
  std::uint16_t ins_status = 0;    // the status word: mode | flags above
  bool ahrs = false;               // attitude comes from the AHRS fallback (no GNSS)

  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  // body -> NED
  Eigen::Vector3d ypr = Eigen::Vector3d::Zero();             // rad, 3-2-1 yaw, pitch, roll
  Eigen::Matrix3d C_bn = Eigen::Matrix3d::Identity();        // NED -> body (the manual's DCM)

  double latitude = 0.0, longitude = 0.0, height = 0.0;      // rad, rad, m (ellipsoid)
  Eigen::Vector3d position_ecef = Eigen::Vector3d::Zero();   // m

  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();    // m/s
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();   // m/s
  Eigen::Vector3d velocity_ecef = Eigen::Vector3d::Zero();   // m/s

  Eigen::Vector3d accel_body = Eigen::Vector3d::Zero();         // m/s^2, specific force (with gravity), bias-corrected
  Eigen::Vector3d accel_ned = Eigen::Vector3d::Zero();          // m/s^2, the same in NED
  Eigen::Vector3d linear_accel_body = Eigen::Vector3d::Zero();  // m/s^2, gravity removed
  Eigen::Vector3d linear_accel_ned = Eigen::Vector3d::Zero();   // m/s^2, gravity removed
  Eigen::Vector3d angular_rate = Eigen::Vector3d::Zero();       // rad/s, w_ib_b bias-corrected

  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();   // rad/s, body
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  // m/s^2, body
  double baro_bias = 0.0;                                // m, barometric height minus true height

  Eigen::Vector3d attitude_sigma = Eigen::Vector3d::Zero();  // rad, 1 sigma yaw, pitch, roll
  // AHRS solution: the last fix's own sigma (kNotEstimated before any fix);
  // velocity kNotEstimated (reported zero, not estimated).
  Eigen::Vector3d position_sigma = Eigen::Vector3d::Zero();  // m, 1 sigma N, E, D
  Eigen::Vector3d velocity_sigma = Eigen::Vector3d::Zero();  // m/s, 1 sigma N, E, D
};

}  // namespace vn::nav
