// The host navigation filter as one object: the INS error-state EKF, the AHRS
// fallback and the mode logic of the manual's INS status word.  Feed it IMU
// samples and GNSS fixes in device-time order (out-of-order, duplicated and
// late inputs are dropped, never fatal); read the solution after each IMU
// sample.  The same object runs live (vn-estimator), offline (LCM logs, the
// i2Nav text formats) and inside vn-sim.
//
//   auto nav = Navigator::create(options, &wmm);
//   nav->addImu(imu);  nav->addGnss(fix);
//   if (nav->solution().valid) publish(nav->solution());
#pragma once
#include <memory>
#include <yaml-cpp/yaml.h>
#include "vn/nav/ahrs_filter.h"
#include "vn/nav/filter_observer.h"
#include "vn/nav/nav_types.h"
#include "vn/nav/status.h"
#include "vn/nav/wmm.h"

namespace vn::nav {

// Options of the whole navigator with documented defaults (VN-200-class IMU).
// Fields are added by the implementation; every one has a YAML key of the same
// name under `navigator:` (see navigatorOptionsFromYaml).
struct NavigatorOptions {
  Eigen::Vector3d antenna_offset = Eigen::Vector3d::Zero();  // m, body (register 57)
  double gnss_loss_timeout = 45.0;                           // s without fixes -> Loss of GNSS (manual)
  double decimal_year = 0.0;   // date for the WMM reference field; 0: from GnssSample::gps_time

  // Inertial sensor specification (datasheet units; defaults: VN-200, the
  // figures vn-sim's imu_error_model.h uses).
  double gyro_noise_density = 0.0035;       // deg/s/sqrt(Hz), angle random walk
  double gyro_bias_instability = 10.0;      // deg/h, Allan deviation floor
  double accel_noise_density = 0.14;        // mg/sqrt(Hz), velocity random walk
  double accel_bias_instability = 0.04;     // mg
  double bias_correlation_time = 100.0;     // s: the bias drives are 2 sigma^2 / T with sigma = instability / 0.617
  double initial_gyro_bias_sigma = 0.03;    // deg/s, turn-on bias uncertainty (1 sigma)
  double initial_accel_bias_sigma = 1.5;    // mg
  double initial_gyro_scale_sigma = 1000.0; // ppm, gyro scale-factor uncertainty (1 sigma)
  double initial_gyro_misalignment_sigma = 0.1;  // deg, per cross-axis term (1 sigma)
  // The tilt an accelerometer misalignment leaves (1 sigma about body x and
  // y): reported only, not estimated.  The z row's S_a(2,0), S_a(2,1) read
  // on a level drive as a body-fixed pitch / roll error (docs/ins-accuracy.md),
  // which no state can separate, so the filter's own P does not carry it.
  // covariance() and the solution's attitude_sigma add it as a consider
  // term; the filter's P, gains and estimate do not change.  0: off.
  // Default 0.03 deg, not the datasheet's 0.05 per element: the turns show
  // part of it (drive seed 1's roll offset is 0.56 x -S_a(2,1)), and with
  // 0.05 seed 2's attitude NEES is below its 95 % interval 13 % of the run;
  // picked on drive seeds 1-3 (inside 0.93 / 0.94 / 0.99), held out 4-6:
  // 0.92 / 0.87 / 0.89 (0.90 with the 0.04 s covariance step; with 0.05:
  // 0.93 / 0.99 / 0.98, 0.04 s step; ins_accuracy_test,
  // DISABLED_DriveConsiderSigmaSweep, DISABLED_DriveConsistencyBySeed...).
  double accel_misalignment_sigma = 0.03;   // deg
  bool increments_coning_corrected = true;  // false: form the two-sample coning/sculling corrections
  // s: the longest covariance propagation step.  P is always propagated
  // before an update (GNSS, baro, mag, land-vehicle, zero velocity), so with
  // the baro at 10 Hz and GNSS at 5 Hz this only bounds the step where no
  // aiding comes.  0.2 s (was 0.04 s): 1942 -> 903 steps on the offline
  // bench's drive (65 s log), 370.1 -> 327.8 M instructions under callgrind;
  // every issue-5 accuracy figure within 0.03 %, NEES fractions within
  // 0.004 (docs/ins-accuracy.md, "The covariance step's rate").
  double covariance_interval = 0.2;

  // GNSS.
  double gnss_position_sigma_floor = 0.1;   // m: the receiver's claimed sigma is never taken below this
  double gnss_velocity_sigma_floor = 0.01;  // m/s
  double gnss_gate = 16.27;                 // chi-square (3 dof, 99.9 %) on each position / velocity innovation
  int gnss_max_rejections = 25;             // consecutive rejected fixes -> position/velocity re-initialised from GNSS
  double gnss_fix_timeout = 1.0;            // s: the status word's GNSS fix bit clears after this without fixes

  // Alignment and modes.
  double alignment_level_time = 1.0;        // s of averaged specific force for levelling
  double alignment_min_speed = 3.0;         // m/s: course over ground used for heading above this
  double alignment_position_fit_time = 4.0; // s of positions fitted when the GNSS has no velocity
  double tracking_attitude_sigma = 2.0;     // deg: Aligning -> Tracking when every attitude 1 sigma is below

  // Barometer (used when samples carry pressure).
  bool use_baro = true;
  double baro_sigma = 0.5;                  // m, per averaged sample
  double baro_interval = 0.1;               // s of pressure averaged per update
  double baro_bias_drift = 0.02;            // m/sqrt(s), random walk of weather and sensor offset

  // Land-vehicle motion constraint (vehicle_constraint_update.h): zero lateral
  // and vertical body velocity as a pseudo-measurement every interval.  Off by
  // default: valid only with the body axes along the vehicle's (a car, not a
  // boat or aircraft).  Bounds the cross-track drift in GNSS outages.
  bool land_vehicle = false;
  double land_vehicle_lateral_sigma = 0.1;   // m/s, side slip and the axle lever arm in turns
  // Vertical: the suspension's motion at steady speed (vn-sim's drive: 0.01
  // m/s RMS), tight enough that a pitch error shows against the baro-held
  // vertical velocity (speed x pitch: 0.02 m/s for 0.1 deg at 12 m/s).  The
  // body also pitches with the forward acceleration (squat, dive: a car
  // about 0.3 deg per m/s^2), which gives the body velocity a vertical part
  // of speed x that pitch; the sigma grows by speed x |forward accel| x
  // land_vehicle_pitch_per_accel.  That error is one sign for a whole
  // manoeuvre, not independent per update, so the figure is a bound above a
  // car's (3x), not its value.
  double land_vehicle_vertical_sigma = 0.03;   // m/s
  double land_vehicle_pitch_per_accel = 1.0;   // deg per m/s^2 of forward acceleration
  double land_vehicle_interval = 0.1;        // s between constraint updates
  bool land_vehicle_without_gnss = true;     // only while GNSS is out (no fix for land_vehicle_after_fix_gap)
  double land_vehicle_after_fix_gap = 0.5;   // s

  // A vehicle at rest (zero_velocity_update.h): when the IMU reads only its
  // white noise for two windows in a row (the SHOE statistic under
  // zero_velocity_threshold x its at-rest value) and the INS speed is below
  // zero_velocity_max_speed, zero velocity is measured at the end of every
  // still window.  Off by default: an IMU that an idling engine shakes never
  // reads as still at the datasheet noise (then raise the threshold), and a
  // smooth creep below ~0.3 m/s reads as rest (the IMU cannot tell).
  bool zero_velocity = false;
  double zero_velocity_window = 0.5;         // s per detector window
  double zero_velocity_threshold = 1.3;      // x the statistic's at-rest value (6)
  double zero_velocity_sigma = 0.01;         // m/s per axis
  double zero_velocity_max_speed = 0.5;      // m/s

  // Magnetometer heading (when samples carry mag and the WMM is given).
  bool use_mag = true;
  double mag_heading_sigma = 2.0;           // deg, nominal; adapts upwards to the innovation statistics
  double mag_interval = 0.1;                // s of field averaged per update
  double mag_yaw_sigma_threshold = 1.0;     // deg: heading aiding once yaw 1 sigma exceeds this (weakly observable)
  double mag_low_speed = 0.5;               // m/s: ...or below this speed when yaw 1 sigma exceeds half the threshold
  double mag_field_tolerance = 0.15;        // relative |m| departure from the WMM magnitude taken as a disturbance

  // AHRS fallback (accelerometer + magnetometer attitude) while the INS has no
  // GNSS: before the first fix and after a loss longer than
  // gnss_loss_timeout + ahrs_after_gnss_loss.  The hand-over both ways passes
  // the attitude, gyro bias and attitude covariance, so the output does not jump.
  bool use_ahrs = true;
  double ahrs_after_gnss_loss = 60.0;       // s in Loss of GNSS before the AHRS takes the attitude over
  bool has_ahrs_position = false;           // a position for the WMM reference when no fix was ever seen
  Eigen::Vector3d ahrs_position = Eigen::Vector3d::Zero();  // deg, deg, m
  AhrsOptions ahrs;                         // YAML: `ahrs:` mapping (ahrs_filter.h)
  // After a hand-over (AHRS -> INS or back) the new filter's first
  // corrections are not passed to the attitude output at once but blended in
  // over about this time (an exponential with a third of it as time
  // constant), so the output turns smoothly instead of stepping.
  double handover_blend_time = 2.0;         // s; 0: no blending

  // Optional initial state (skips the self-alignment); sigmas are 1 sigma.
  bool has_initial_state = false;
  double initial_time = 0.0;                // s, ignored (the first IMU sample starts it)
  Eigen::Vector3d initial_lla = Eigen::Vector3d::Zero();       // deg, deg, m
  Eigen::Vector3d initial_velocity = Eigen::Vector3d::Zero();  // m/s NED
  Eigen::Vector3d initial_ypr = Eigen::Vector3d::Zero();       // deg
  Eigen::Vector3d initial_position_sigma = Eigen::Vector3d::Constant(1.0);  // m NED
  Eigen::Vector3d initial_velocity_sigma = Eigen::Vector3d::Constant(0.1);  // m/s
  Eigen::Vector3d initial_attitude_sigma = Eigen::Vector3d::Constant(1.0);  // deg, roll pitch yaw about N E D
};

// Reads the `navigator` mapping (unknown keys are an error naming the key).
Result<NavigatorOptions> navigatorOptionsFromYaml(const YAML::Node& node);

class Navigator {
 public:
  // `wmm` may be null (no magnetometer aiding); it must outlive the navigator.
  static Result<std::unique_ptr<Navigator>> create(const NavigatorOptions& options,
                                                   const MagneticModel* wmm);
  virtual ~Navigator() = default;

  // Returns true when the sample was used (false: out of order, duplicate, bad dt).
  virtual bool addImu(const ImuSample& imu) = 0;
  virtual bool addGnss(const GnssSample& gnss) = 0;
  // The manual's known magnetic / acceleration disturbance commands (KMD, KAD):
  // while set, the magnetometer / accelerometer-as-gravity is not trusted.
  virtual void setKnownMagneticDisturbance(bool present) = 0;
  virtual void setKnownAccelerationDisturbance(bool present) = 0;
  // Back to Not tracking (a restarted driver, a time jump backwards).
  virtual void reset() = 0;

  virtual const NavSolution& solution() const = 0;
  // solution().linear_accel_ned.z() bit for bit when solution().valid (else
  // false), without assembling the rest of the solution: the heave filter's
  // input at the IMU rate while the output is decimated.
  virtual bool linearAccelerationDown(double& down) const {
    if (!solution().valid) return false;
    down = solution().linear_accel_ned.z();
    return true;
  }

  // True only when every value of solution() is certain to be finite (and
  // far from overflowing a unit conversion), decided from what it is
  // assembled from without assembling it; false when that cannot be told
  // this way (then assemble it and look).  The pipeline's non-finite guard
  // uses it where nobody reads the message (`vn-estimator --log` without
  // `--out`): the same decision, without the solution's trigonometry.
  virtual bool solutionCertainlyFinite() const { return false; }

  // The full error covariance (25 x 25, order of ins_state.h), for
  // consistency checks.  Empty before the filter runs.  Its attitude block
  // is the filter's plus the accelerometer-misalignment consider term
  // (options accel_misalignment_sigma): what the attitude is uncertain by,
  // not only what the filter estimates it to be.
  virtual Eigen::MatrixXd covariance() const = 0;

  // Offline smoothing (rts_smoother.h): the observer sees every prediction,
  // update and restart of the error filter from now on; null stops it.  It
  // must outlive the navigator or be unset first.
  virtual void setFilterObserver(FilterObserver* observer) { (void)observer; }
};

}  // namespace vn::nav
