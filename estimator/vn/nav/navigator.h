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
};

}  // namespace vn::nav
