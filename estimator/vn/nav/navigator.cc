// The navigator: alignment, the 25-state error-state EKF around the strapdown
// mechanisation, GNSS/baro/magnetometer aiding and the manual's INS mode logic.
#include "vn/nav/navigator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <string>

#include "vn/nav/alignment.h"
#include "vn/nav/baro_update.h"
#include "vn/nav/gnss_update.h"
#include "vn/nav/gravity.h"
#include "vn/nav/ins_error_model.h"
#include "vn/nav/ins_mechanization.h"
#include "vn/nav/ins_state.h"
#include "vn/nav/kalman_filter.h"
#include "vn/nav/mag_heading_update.h"
#include "vn/nav/rotations.h"
#include "vn/nav/vehicle_constraint_update.h"
#include "vn/nav/wgs84.h"
#include "vn/nav/zero_velocity_update.h"

namespace vn::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMg = 9.80665e-3;              // m/s^2 per mg
constexpr double kGaussMarkovAllanPeak = 0.617364;  // Allan peak of a unit Gauss-Markov process
constexpr double kGpsEpochDecimalYear = 1980.0 + 5.0 / 366.0;  // 1980-01-06 00:00
constexpr double kSecondsPerYear = 365.2425 * 86400.0;
// The 99.9 % points of chi-square with 1, 2 and 3 degrees of freedom: the
// innovation gate of the magnetometer, baro, land-vehicle and zero-velocity
// updates (GNSS has its own option, gnss_gate, with the same default).
constexpr double kChiSquare999[] = {0.0, 10.83, 13.82, 16.27};
constexpr double kAhrsSettleTime = 5.0;  // s after its start before the AHRS tilt is the accelerometer's levelling

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// ------------------------------------------------------------------ YAML
Status readNumber(const YAML::Node& n, const std::string& key, double& out) {
  try {
    out = n.as<double>();
  } catch (const YAML::Exception&) {
    return Status::Error("navigator." + key + ": expected a number, got '" + YAML::Dump(n) + "'");
  }
  if (!std::isfinite(out)) return Status::Error("navigator." + key + ": must be finite");
  return Status::Ok();
}

Status readPositive(const YAML::Node& n, const std::string& key, double& out) {
  if (Status s = readNumber(n, key, out); !s) return s;
  if (!(out > 0.0)) return Status::Error("navigator." + key + ": must be > 0, got " + std::to_string(out));
  return Status::Ok();
}

Status readNonNegative(const YAML::Node& n, const std::string& key, double& out) {
  if (Status s = readNumber(n, key, out); !s) return s;
  if (out < 0.0) return Status::Error("navigator." + key + ": must be >= 0, got " + std::to_string(out));
  return Status::Ok();
}

Status readBool(const YAML::Node& n, const std::string& key, bool& out) {
  try {
    out = n.as<bool>();
  } catch (const YAML::Exception&) {
    return Status::Error("navigator." + key + ": expected true or false, got '" + YAML::Dump(n) + "'");
  }
  return Status::Ok();
}

Status readVector3(const YAML::Node& n, const std::string& key, Eigen::Vector3d& out) {
  if (!n.IsSequence() || n.size() != 3) {
    return Status::Error("navigator." + key + ": expected a list of 3 numbers, got '" + YAML::Dump(n) + "'");
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (Status s = readNumber(n[i], key, out[static_cast<Eigen::Index>(i)]); !s) return s;
  }
  return Status::Ok();
}

Status readInt(const YAML::Node& n, const std::string& key, int& out) {
  try {
    out = n.as<int>();
  } catch (const YAML::Exception&) {
    return Status::Error("navigator." + key + ": expected an integer, got '" + YAML::Dump(n) + "'");
  }
  if (out < 1) return Status::Error("navigator." + key + ": must be >= 1");
  return Status::Ok();
}

// ------------------------------------------------------------------ the navigator
class InsNavigator final : public Navigator {
 public:
  InsNavigator(const NavigatorOptions& o, const MagneticModel* wmm)
      : o_(o),
        tilt_consider_variance_(std::pow(o.accel_misalignment_sigma * kDeg, 2)),
        wmm_(wmm),
        align_(AlignmentOptions{o.alignment_level_time, 0.02, 0.2, o.alignment_min_speed,
                                o.alignment_position_fit_time}),
        ahrs_(o.ahrs),
        mag_variance_(std::pow(o.mag_heading_sigma * kDeg, 2), 50.0),
        still_(o.gyro_noise_density * kDeg, o.accel_noise_density * kMg, o.zero_velocity_window,
               o.zero_velocity_threshold) {
    const double gyro_bias_sigma = o.gyro_bias_instability * kDeg / 3600.0 / kGaussMarkovAllanPeak;
    const double accel_bias_sigma = o.accel_bias_instability * kMg / kGaussMarkovAllanPeak;
    noise_.angle_random_walk = o.gyro_noise_density * kDeg;
    noise_.velocity_random_walk = o.accel_noise_density * kMg;
    noise_.gyro_bias_drive = gyro_bias_sigma * std::sqrt(2.0 / o.bias_correlation_time);
    noise_.accel_bias_drive = accel_bias_sigma * std::sqrt(2.0 / o.bias_correlation_time);
    noise_.baro_bias_drive = o.baro_bias_drift;
    qc_ = processNoiseDiagonal(noise_);
    ErrorVector floor, ceiling;
    floor << Eigen::Vector3d::Constant(1e-6), Eigen::Vector3d::Constant(1e-8), Eigen::Vector3d::Constant(1e-12),
        Eigen::Vector3d::Constant(1e-16), Eigen::Vector3d::Constant(1e-12), 1e-6, Eigen::Matrix<double, 9, 1>::Constant(1e-14);
    ceiling << Eigen::Vector3d::Constant(1e12), Eigen::Vector3d::Constant(1e6), Eigen::Vector3d::Constant(1.0),
        Eigen::Vector3d::Constant(std::pow(5.0 * kDeg, 2)), Eigen::Vector3d::Constant(std::pow(0.5, 2)), 1e6,
        Eigen::Matrix<double, 9, 1>::Constant(1e-4);
    kf_.setBounds(floor, ceiling);
    reset();
  }

  void reset() override {
    x_ = InsState{};
    ahrs_ = AhrsFilter(o_.ahrs);
    gyro_compensation_.setIdentity();
    running_ = false;
    have_imu_ = false;
    last_imu_time_ = 0.0;
    prev_raw_ = InertialIncrement{};
    align_.reset();
    have_position_ = false;
    origin_lla_.setZero();
    last_gnss_time_ = -1e300;
    last_fix_time_ = -1e300;
    last_fix_imu_time_ = -1e300;
    ever_fix_ = false;
    rejections_pos_ = rejections_vel_ = 0;
    clearHistory();
    resetAccumulators();
    mag_sum_.setZero();
    mag_n_ = 0;
    mag_t_ = 0.0;
    mag_variance_.reset();
    baro_sum_ = 0.0;
    baro_n_ = 0;
    baro_t_ = 0.0;
    vehicle_t_ = 0.0;
    vehicle_vx_valid_ = false;
    still_.reset();
    was_still_ = false;
    baro_initialized_ = false;
    ref_valid_ = false;
    ref_time_ = -1e300;
    imu_error_ = mag_error_ = gnss_error_ = false;
    mode_ = InsMode::kNotTracking;
    sol_ = NavSolution{};
    sol_dirty_ = true;
    ecef_.reset();
    w_ib_.setZero();
    f_b_.setZero();
    gravity_ = gravityNed(0.0, 0.0);
    if (observer_ != nullptr) observer_->onRestart();
    blend_q_.setIdentity();
    blend_until_ = -1e300;
    ahrs_start_time_ = 1e300;
  }
  void setFilterObserver(FilterObserver* observer) override { observer_ = observer; }

  void setKnownMagneticDisturbance(bool present) override { kmd_ = present; }
  void setKnownAccelerationDisturbance(bool present) override { kad_ = present; }
  // The solution is assembled on demand: offline users that decimate the
  // output do not pay for the conversions of every sample.
  const NavSolution& solution() const override {
    if (sol_dirty_) {
      fillSolution();
      sol_dirty_ = false;
    }
    return sol_;
  }
  // The lines of fillSolution that give linear_accel_ned, in the same order
  // (the same bits).
  bool linearAccelerationDown(double& down) const override {
    if (!sol_dirty_) return Navigator::linearAccelerationDown(down);
    if (!running_ && !ahrs_.initialized()) return false;
    const Eigen::Quaterniond q_nb = (blend_q_ * (running_ ? x_.q_nb : ahrs_.attitude())).normalized();
    const Eigen::Vector3d accel_ned = q_nb * f_b_;
    down = (accel_ned + gravity_).z();
    return true;
  }
  // The INS branch of fillSolution (the AHRS branch keeps fields of earlier
  // solutions: not decided here) is finite when its inputs are finite and
  // below 1e150 (no product of two of them, no unit conversion, overflows;
  // a normalised quaternion of finite coefficients is finite, and so is every
  // trigonometric function of a finite angle), the variances it takes square
  // roots of are >= 0, and the tilt block [a x; x b] is far enough from
  // indefinite that the rounding of its two quadratic forms (below 9 eps
  // (a + b)) cannot take one below zero: a b - x^2 >= 1e-12 (a + b)^2 keeps
  // its smaller eigenvalue above 1e-12 (a + b).  a, b >= 1e-100 keeps those
  // products from underflowing (the filter's floor is 1e-12).
  bool solutionCertainlyFinite() const override {
    if (!running_) return false;
    constexpr double kBig = 1e150;
    // One sum of magnitudes: NaN and infinity carry through it, and each
    // term is at most the sum (no branch per value: this runs at 800 Hz).
    double sum = 0.0;
    auto add = [&sum](const auto& v) { sum += v.cwiseAbs().sum(); };
    add(x_.q_nb.coeffs());
    add(blend_q_.coeffs());
    add(Eigen::Vector4d(x_.latitude, x_.longitude, x_.height, x_.baro_bias));
    add(x_.v_n);
    add(f_b_);
    add(w_ib_);
    add(gravity_);
    add(x_.gyro_bias);
    add(x_.accel_bias);
    const ErrorMatrix& P = kf_.covariance();
    const auto variances = P.diagonal().head<ekf::kGyroBias>();
    add(variances);
    // v - |v| is 0 exactly when v >= 0 (NaN: already in the sum).
    if (!(sum <= kBig) || (variances - variances.cwiseAbs()).sum() != 0.0) return false;
    const double a = P(ekf::kAtt, ekf::kAtt), b = P(ekf::kAtt + 1, ekf::kAtt + 1);
    const double x = std::max(std::abs(P(ekf::kAtt, ekf::kAtt + 1)), std::abs(P(ekf::kAtt + 1, ekf::kAtt)));
    return a >= 1e-100 && b >= 1e-100 && x <= kBig && a * b - x * x >= 1e-12 * (a + b) * (a + b);
  }
  Eigen::MatrixXd covariance() const override {
    if (!running_) return Eigen::MatrixXd();
    Eigen::MatrixXd P = kf_.covariance();
    if (tilt_consider_variance_ > 0.0) {
      // A body-fixed tilt about body x and y, sigma each, as the NED attitude
      // error of the reported attitude (phi = C_nb delta_body):
      // C_nb diag(s^2, s^2, 0) C_bn = s^2 (I - z z^T), z the body's z axis in NED.
      const Eigen::Vector3d z = (blend_q_ * x_.q_nb).normalized() * Eigen::Vector3d::UnitZ();
      P.block<3, 3>(ekf::kAtt, ekf::kAtt) += tilt_consider_variance_ * (Eigen::Matrix3d::Identity() - z * z.transpose());
    }
    return P;
  }

  bool addImu(const ImuSample& imu) override {
    if (!std::isfinite(imu.time) || !(imu.dt > 0.0) || !(imu.dt <= 1.0) || !finite(imu.delta_theta) ||
        !finite(imu.delta_v)) {
      imu_error_ = true;
      sol_dirty_ = true;
      return false;
    }
    // A gyro beyond 2000 deg/s or an accelerometer beyond 16 g cannot be a VN-200 reading.
    if (imu.delta_theta.norm() > 40.0 * imu.dt || imu.delta_v.norm() > 200.0 * imu.dt) {
      imu_error_ = true;
      sol_dirty_ = true;
      return false;
    }
    imu_error_ = false;
    double elapsed = imu.dt;
    if (have_imu_) {
      if (imu.time <= last_imu_time_) {
        if (last_imu_time_ - imu.time > 1.0) {
          reset();  // the device restarted or the log wrapped: start over
        } else {
          return false;  // duplicate or out of order
        }
      } else if (imu.time - last_imu_time_ > 5.0) {
        reset();  // a gap the increments do not cover
      } else {
        elapsed = std::max(imu.dt, imu.time - last_imu_time_);
      }
    }
    const bool first = !have_imu_;
    have_imu_ = true;
    last_imu_time_ = imu.time;
    decayBlend(imu.dt);

    InertialIncrement raw{imu.delta_theta, imu.delta_v, imu.dt};
    InertialIncrement inc = raw;
    if (!o_.increments_coning_corrected && !first) inc = twoSampleCorrected(prev_raw_, raw);
    prev_raw_ = raw;
    inc.delta_theta = gyro_compensation_ * (inc.delta_theta - x_.gyro_bias * inc.dt);
    inc.delta_v -= x_.accel_bias * inc.dt;
    w_ib_ = inc.delta_theta / inc.dt;
    f_b_ = inc.delta_v / inc.dt;

    if (imu.has_mag) {
      if (finite(imu.mag)) {
        mag_sum_ += imu.mag;
        ++mag_n_;
        mag_error_ = false;
      } else {
        mag_error_ = true;
      }
    }
    if (imu.has_pressure) {
      if (std::isfinite(imu.pressure) && imu.pressure > 1.0 && imu.pressure < 120.0) {
        baro_sum_ += imu.pressure;
        ++baro_n_;
      } else {
        mag_error_ = true;
      }
    }

    if (!running_) {
      if (first && o_.has_initial_state) {
        startFromInitialState(imu.time);
      } else {
        align_.addImu(inc.delta_theta, inc.delta_v, inc.dt, gravity_.norm());
        tryStartFromMagnetometer(imu.time);
      }
      if (!running_) {
        x_.time = imu.time;
        mag_t_ += imu.dt;
        bool new_mag = false;
        if (mag_t_ >= o_.mag_interval) {
          mag_last_ = mag_n_ > 0 ? Eigen::Vector3d(mag_sum_ / mag_n_) : Eigen::Vector3d::Zero();
          mag_last_valid_ = mag_n_ > 0;
          new_mag = mag_last_valid_;
          mag_sum_.setZero();
          mag_n_ = 0;
          mag_t_ = 0.0;
        }
        runAhrs(inc, new_mag);
        baro_sum_ = 0.0;
        baro_n_ = 0;
        sol_dirty_ = true;
        return true;
      }
    }

    // Strapdown, then the covariance bookkeeping of this step.
    MechanizationOutput mech;
    mechanize(inc, gravity_, x_, mech);
    x_.time = imu.time;
    acc_T_ += elapsed;
    acc_C_ += x_.q_nb.toRotationMatrix() * elapsed;
    acc_fn_ += mech.f_n * elapsed;
    acc_w_ += w_ib_ * elapsed;
    pushHistory();
    if (acc_T_ >= o_.covariance_interval) propagateCovariance();

    mag_t_ += imu.dt;
    if (mag_t_ >= o_.mag_interval) magUpdate();
    baro_t_ += imu.dt;
    if (baro_t_ >= o_.baro_interval) baroUpdate();
    vehicle_t_ += imu.dt;
    if (vehicle_t_ >= o_.land_vehicle_interval) landVehicleUpdate();
    if (o_.zero_velocity && still_.add(w_ib_, f_b_, imu.dt)) zeroVelocityUpdate();

    updateMode();
    sol_dirty_ = true;
    return true;
  }

  bool addGnss(const GnssSample& g) override {
    if (!std::isfinite(g.time) || !std::isfinite(g.latitude) || !std::isfinite(g.longitude) ||
        !std::isfinite(g.height) || !finite(g.position_sigma) || std::abs(g.latitude) > std::numbers::pi / 2 ||
        std::abs(g.longitude) > 2.0 * std::numbers::pi || std::abs(g.height) > 1e6 ||
        (g.has_velocity && (!finite(g.velocity_ned) || !std::isfinite(g.velocity_sigma)))) {
      gnss_error_ = true;
      sol_dirty_ = true;
      return false;
    }
    gnss_error_ = false;
    if (g.time <= last_gnss_time_) {
      // A restarted receiver or driver: far in the past starts the GNSS history over.
      if (last_gnss_time_ - g.time <= 1.0) return false;
    }
    last_gnss_time_ = g.time;
    if (g.fix < 2) return true;  // no position: only the loss-of-GNSS clock runs
    if (g.gps_time >= 0.0 && o_.decimal_year <= 0.0) {
      decimal_year_ = kGpsEpochDecimalYear + g.gps_time / kSecondsPerYear;
    }
    last_fix_time_ = g.time;
    last_fix_imu_time_ = have_imu_ ? last_imu_time_ : g.time;
    ever_fix_ = true;
    const Eigen::Vector3d lla(g.latitude, g.longitude, g.height);
    const Eigen::Vector3d sigma_p = g.position_sigma.cwiseMax(o_.gnss_position_sigma_floor);
    const double sigma_v = std::max(g.velocity_sigma, o_.gnss_velocity_sigma_floor);

    if (!running_) {
      if (!have_position_) {
        origin_lla_ = lla;
        have_position_ = true;
        gravity_ = gravityNed(lla.x(), lla.z());
      }
      last_lla_ = lla;
      last_sigma_p_ = sigma_p;
      const Eigen::Vector3d ned = nedDifference(origin_lla_, lla);
      align_.addPosition(g.time, ned, sigma_p.head<2>().maxCoeff());
      if (g.has_velocity) align_.addVelocity(g.time, g.velocity_ned, sigma_v);
      tryStartFromCourse(g, sigma_p);
      if (!running_) tryStartFromMagnetometer(have_imu_ ? last_imu_time_ : g.time);
      updateMode();
      sol_dirty_ = true;
      return true;
    }

    // The fix is for an epoch shortly before the newest IMU sample (receiver
    // latency): compare it with the state of that epoch from the history.
    InsState at_epoch = x_;
    if (!stateAt(g.time, at_epoch)) return false;
    propagateCovariance();

    bool used = false;
    {
      if (gatedUpdate(gnssPositionMeasurement(at_epoch, o_.antenna_offset, lla, sigma_p), o_.gnss_gate)) {
        rejections_pos_ = 0;
        used = true;
      } else if (++rejections_pos_ >= o_.gnss_max_rejections) {
        reinitialiseFromGnss(lla, sigma_p, g);
        return true;
      }
    }
    if (g.has_velocity) {
      stateAt(g.time, at_epoch);
      if (gatedUpdate(gnssVelocityMeasurement(at_epoch, o_.antenna_offset, w_ib_, g.velocity_ned, sigma_v),
                      o_.gnss_gate)) {
        rejections_vel_ = 0;
        used = true;
      } else {
        ++rejections_vel_;
      }
    }
    updateMode();
    sol_dirty_ = true;
    return used;
  }

 private:
  // ---------------------------------------------------------------- start-up
  void initCovariance(const Eigen::Vector3d& pos_sigma, const Eigen::Vector3d& vel_sigma,
                      const Eigen::Vector3d& att_sigma) {
    using namespace ekf;
    ErrorVector d;
    const double sf = o_.initial_gyro_scale_sigma * 1e-6, mis = o_.initial_gyro_misalignment_sigma * kDeg;
    d << pos_sigma, vel_sigma, att_sigma, Eigen::Vector3d::Constant(o_.initial_gyro_bias_sigma * kDeg),
        Eigen::Vector3d::Constant(o_.initial_accel_bias_sigma * kMg), 10.0, sf, mis, mis, mis, sf, mis, mis, mis, sf;
    kf_.covariance() = d.cwiseProduct(d).asDiagonal();
    resetAccumulators();
    clearHistory();
    running_ = true;
    baro_initialized_ = false;
    baro_sum_ = 0.0;
    baro_n_ = 0;
    baro_t_ = 0.0;
    mode_ = InsMode::kAligning;
    if (observer_ != nullptr) observer_->onRestart();
  }

  void startFromInitialState(double time) {
    x_.time = time;
    x_.latitude = o_.initial_lla.x() * kDeg;
    x_.longitude = o_.initial_lla.y() * kDeg;
    x_.height = o_.initial_lla.z();
    x_.v_n = o_.initial_velocity;
    x_.q_nb = quaternionFromYpr(o_.initial_ypr * kDeg);
    gravity_ = gravityNed(x_.latitude, x_.height);
    have_position_ = true;
    origin_lla_ = Eigen::Vector3d(x_.latitude, x_.longitude, x_.height);
    initCovariance(o_.initial_position_sigma, o_.initial_velocity_sigma, o_.initial_attitude_sigma * kDeg);
  }

  // ---------------------------------------------------------------- AHRS fallback
  bool ahrsReference(Eigen::Vector3d& ref) {
    if (!o_.use_ahrs || wmm_ == nullptr || !mag_last_valid_) return false;
    if (o_.decimal_year <= 0.0 && decimal_year_ <= 0.0) return false;
    Eigen::Vector3d lla;
    if (have_position_) {
      lla = running_ ? Eigen::Vector3d(x_.latitude, x_.longitude, x_.height) : last_lla_;
    } else if (o_.has_ahrs_position) {
      lla = Eigen::Vector3d(o_.ahrs_position.x() * kDeg, o_.ahrs_position.y() * kDeg, o_.ahrs_position.z());
    } else {
      return false;
    }
    ref = referenceField(lla);
    ahrs_.setNavigationFrameRate(earthRateNed(lla.x()));
    return true;
  }

  void runAhrs(const InertialIncrement& inc, bool new_mag) {
    Eigen::Vector3d ref;
    if (!ahrsReference(ref)) return;
    ahrs_.setKnownMagneticDisturbance(kmd_);
    ahrs_.setKnownAccelerationDisturbance(kad_);
    if (!ahrs_.initialized()) {
      if (new_mag && ahrs_.initialize(f_b_, mag_last_, ref)) ahrs_start_time_ = last_imu_time_;
      return;
    }
    ahrs_.propagate(inc.delta_theta, inc.dt);
    const Eigen::Quaterniond before = ahrs_.attitude();
    ahrs_.updateAccel(f_b_, gravity_.norm());
    if (new_mag) ahrs_.updateMag(mag_last_, ref);
    if (blending()) absorbCorrection(ahrs_.attitude() * before.conjugate());
  }

  // ---------------------------------------------------------------- hand-over blending
  // The attitude output is blend_q_ * (the running filter's attitude); during
  // the blend window every attitude correction of the filter goes into
  // blend_q_ instead of the output, and blend_q_ decays to the identity.
  bool blending() const { return last_imu_time_ <= blend_until_; }
  void startBlend() {
    if (o_.handover_blend_time > 0.0) blend_until_ = last_imu_time_ + o_.handover_blend_time;
  }
  void absorbCorrection(const Eigen::Quaterniond& correction) {
    blend_q_ = (blend_q_ * correction.conjugate()).normalized();
  }
  void decayBlend(double dt) {
    if (blend_q_.w() >= 1.0 - 1e-15 || !(o_.handover_blend_time > 0.0)) return;
    const double k = std::exp(-3.0 * dt / o_.handover_blend_time);
    blend_q_ = quaternionFromRotationVector(rotationVectorFromQuaternion(blend_q_) * k);
  }

  // GNSS is back (or there for the first time) while the AHRS holds the
  // attitude: the INS starts from the AHRS attitude, bias and covariance.
  void tryStartFromAhrs(const GnssSample& g, const Eigen::Vector3d& sigma_p) {
    if (!ahrs_.initialized() || !have_imu_) return;
    const bool have_velocity = g.has_velocity || align_.hasCourse();
    if (!have_velocity) return;
    x_.q_nb = ahrs_.attitude();
    // Moving, the AHRS's tilt holds the vehicle's own acceleration (2 m/s^2
    // is 11 deg, and an INS started with it diverges): level with the GNSS
    // acceleration taken out, at the course, as the course start does; with
    // GNSS velocities, wait the second they need for that acceleration.
    bool levelled_in_motion = false;
    if (align_.hasCourse()) {
      if (align_.levelWithAcceleration(align_.course(), gravity_.norm())) {
        x_.q_nb = align_.attitude();
        levelled_in_motion = true;
      } else if (align_.hasVelocityInput()) {
        return;
      }
    }
    x_.gyro_bias = ahrs_.gyroBias();
    x_.v_n = g.has_velocity ? g.velocity_ned : align_.velocity();
    const Eigen::Vector3d l_n = x_.q_nb * o_.antenna_offset;
    const double lag = std::max(0.0, last_imu_time_ - g.time);
    const double dn = x_.v_n.x() * lag - l_n.x(), de = x_.v_n.y() * lag - l_n.y();
    x_.latitude = g.latitude + dn / (meridianRadius(g.latitude) + g.height);
    x_.longitude = g.longitude + de / ((primeVerticalRadius(g.latitude) + g.height) * std::cos(g.latitude));
    x_.height = g.height - x_.v_n.z() * lag + l_n.z();
    x_.time = last_imu_time_;
    gravity_ = gravityNed(x_.latitude, x_.height);
    const double vs = g.has_velocity ? std::max(g.velocity_sigma, 0.05) : std::max(align_.velocitySigma(), 0.2);
    initCovariance(sigma_p + Eigen::Vector3d::Constant(vs * lag), Eigen::Vector3d::Constant(vs),
                   Eigen::Vector3d::Constant(1.0));
    ErrorMatrix& P = kf_.covariance();
    const Eigen::Matrix3d Pa = ahrs_.attitudeCovariance();
    if (levelled_in_motion) {
      const double tilt = std::max(align_.tiltSigma(), 0.3 * kDeg);
      const double yaw = std::max(align_.courseSigma() * 2.0, 1.0 * kDeg);
      P.block<3, 3>(ekf::kAtt, ekf::kAtt) = Eigen::Vector3d(tilt * tilt, tilt * tilt, yaw * yaw).asDiagonal();
    } else if (Pa.allFinite() && Pa.trace() > 0.0) {
      P.block<3, 3>(ekf::kAtt, ekf::kAtt) = 0.5 * (Pa + Pa.transpose());
    }
    // Only a settled AHRS at rest has the accelerometer's levelling as its
    // tilt (moving, its error is mostly the motion's acceleration; in its
    // first seconds, its start-up transient).
    if (x_.v_n.norm() < o_.mag_low_speed && last_imu_time_ - ahrs_start_time_ > kAhrsSettleTime) {
      correlateTiltWithAccelBias();
    }
    kf_.condition();
    startBlend();
  }

  // Roll and pitch levelled from the accelerometer (the AHRS, the coarse
  // alignment) carry its bias: the tilt is exactly the one that makes the
  // biased specific force look like gravity, f_n x phi + C_nb d_ba = 0 for the
  // horizontal axes.  Telling the filter so (tilt = A d_ba + its own noise,
  // with the cross-covariance A P_bb) keeps GNSS updates at rest from trading
  // tilt against bias in steps, and lets turns separate them later.
  void correlateTiltWithAccelBias() {
    using namespace ekf;
    ErrorMatrix& P = kf_.covariance();
    const double g = gravity_.norm();
    const Eigen::Matrix3d C = x_.q_nb.toRotationMatrix();
    Eigen::Matrix<double, 2, 3> A;
    A.row(0) = C.row(1) / g;   // phi_N =  (C d_ba)_E / g
    A.row(1) = -C.row(0) / g;  // phi_E = -(C d_ba)_N / g
    const Eigen::Matrix3d Pbb = P.block<3, 3>(kAccelBias, kAccelBias);
    const Eigen::Matrix<double, 2, 3> Ptb = A * Pbb;
    P.block<2, 2>(kAtt, kAtt) += Ptb * A.transpose();
    P.block<2, 3>(kAtt, kAccelBias) = Ptb;
    P.block<3, 2>(kAccelBias, kAtt) = Ptb.transpose();
  }

  // A loss of GNSS long past the INS's usefulness: the AHRS takes over the attitude.
  void handOverToAhrs() {
    const Eigen::Matrix3d Pa = kf_.covariance().block<3, 3>(ekf::kAtt, ekf::kAtt);
    ahrs_.initialize(x_.q_nb, x_.gyro_bias, Pa);
    ahrs_start_time_ = last_imu_time_;
    running_ = false;
    align_.reset();
    last_lla_ = Eigen::Vector3d(x_.latitude, x_.longitude, x_.height);
    mode_ = InsMode::kNotTracking;
    if (observer_ != nullptr) observer_->onRestart();
    startBlend();
  }

  void tryStartFromCourse(const GnssSample& g, const Eigen::Vector3d& sigma_p) {
    if (running_) return;
    if (ahrs_.initialized()) {
      tryStartFromAhrs(g, sigma_p);
      return;
    }
    if (!align_.levelled() || !align_.hasCourse() || !have_imu_) return;
    // The antenna's course is the body's heading for a vehicle without sideslip;
    // tilt from the specific force with the GNSS acceleration taken out.
    // Levelled while moving, the specific force holds the vehicle's own
    // acceleration (2 m/s^2 is 11 deg of tilt, and a start with it diverges):
    // with GNSS velocities, wait for the acceleration they give (a second of
    // them) and take it out; with positions only there is none to wait for.
    if (!align_.levelWithAcceleration(align_.course(), gravity_.norm())) {
      if (align_.hasVelocityInput()) return;
      align_.setHeading(align_.course());
    }
    x_.q_nb = align_.attitude();
    x_.latitude = g.latitude;
    x_.longitude = g.longitude;
    x_.height = g.height;
    x_.v_n = align_.velocity();
    // Lever arm: the IMU is at the antenna minus C_nb l_b.
    const Eigen::Vector3d l_n = x_.q_nb * o_.antenna_offset;
    x_.latitude -= l_n.x() / (meridianRadius(x_.latitude) + x_.height);
    x_.longitude -= l_n.y() / ((primeVerticalRadius(x_.latitude) + x_.height) * std::cos(x_.latitude));
    x_.height += l_n.z();
    x_.time = last_imu_time_;
    // The fix is older than the newest IMU sample by the latency: move it on.
    const double lag = std::max(0.0, last_imu_time_ - g.time);
    x_.latitude += x_.v_n.x() * lag / (meridianRadius(x_.latitude) + x_.height);
    x_.longitude += x_.v_n.y() * lag / ((primeVerticalRadius(x_.latitude) + x_.height) * std::cos(x_.latitude));
    x_.height -= x_.v_n.z() * lag;
    gravity_ = gravityNed(x_.latitude, x_.height);
    const double tilt = std::max(align_.tiltSigma(), 0.3 * kDeg);
    const double yaw = std::max(align_.courseSigma() * 2.0, 1.0 * kDeg);
    const double vs = std::max(align_.velocitySigma(), 0.1);
    initCovariance(sigma_p + Eigen::Vector3d::Constant(vs * lag), Eigen::Vector3d::Constant(vs),
                   Eigen::Vector3d(tilt, tilt, yaw));
  }

  void tryStartFromMagnetometer(double time) {
    if (running_ || ahrs_.initialized() || !o_.use_mag || kmd_ || wmm_ == nullptr || !have_position_ || !align_.levelled() ||
        !mag_last_valid_) {
      return;
    }
    // This start assumes the vehicle at rest (zero velocity, tilt levelled from
    // gravity alone): moving, the course start levels with the acceleration.
    if (align_.hasCourse()) return;
    if (o_.decimal_year <= 0.0 && decimal_year_ <= 0.0) return;  // no date for the reference field
    const Eigen::Vector3d ref = referenceField(last_lla_);
    InsState probe;
    probe.q_nb = align_.attitude();
    Measurement<1> m;
    if (!magHeadingMeasurement(probe, mag_last_, ref, 1.0, m)) return;
    const double yaw = yprFromQuaternion(probe.q_nb).x() - m.dz(0);
    align_.setHeading(wrapPi(yaw));
    x_.q_nb = align_.attitude();
    x_.latitude = last_lla_.x();
    x_.longitude = last_lla_.y();
    x_.height = last_lla_.z();
    x_.v_n.setZero();
    x_.time = time;
    gravity_ = gravityNed(x_.latitude, x_.height);
    const double tilt = std::max(align_.tiltSigma(), 0.5 * kDeg);
    initCovariance(last_sigma_p_ + Eigen::Vector3d::Constant(1.0), Eigen::Vector3d::Constant(1.0),
                   Eigen::Vector3d(tilt, tilt, 3.0 * kDeg));
  }

  void reinitialiseFromGnss(const Eigen::Vector3d& lla, const Eigen::Vector3d& sigma_p, const GnssSample& g) {
    const double lag = std::max(0.0, last_imu_time_ - g.time);
    const Eigen::Vector3d v = g.has_velocity ? g.velocity_ned : x_.v_n;
    const Eigen::Vector3d l_n = x_.q_nb * o_.antenna_offset;
    const double shift_n = v.x() * lag - l_n.x(), shift_e = v.y() * lag - l_n.y();
    x_.latitude = lla.x() + shift_n / (meridianRadius(lla.x()) + lla.z());
    x_.longitude = lla.y() + shift_e / ((primeVerticalRadius(lla.x()) + lla.z()) * std::cos(lla.x()));
    x_.height = lla.z() - v.z() * lag + l_n.z();
    x_.v_n = v;
    using namespace ekf;
    ErrorMatrix& P = kf_.covariance();
    P.block<6, ekf::kStates>(kPos, 0).setZero();
    P.block<ekf::kStates, 6>(0, kPos).setZero();
    P.block<3, 3>(kPos, kPos) = (sigma_p.array() + 1.0).square().matrix().asDiagonal();
    P.block<3, 3>(kVel, kVel) = Eigen::Matrix3d::Identity() * (g.has_velocity ? 0.25 : 4.0);
    clearHistory();
    rejections_pos_ = rejections_vel_ = 0;
    if (observer_ != nullptr) observer_->onRestart();
  }

  // ---------------------------------------------------------------- covariance
  void resetAccumulators() {
    acc_T_ = 0.0;
    acc_C_.setZero();
    acc_fn_.setZero();
    acc_w_.setZero();
  }

  void propagateCovariance() {
    if (!(acc_T_ > 0.0)) return;
    const Eigen::Matrix3d C = acc_C_ / acc_T_;
    const Eigen::Vector3d f_n = acc_fn_ / acc_T_;
    const Eigen::Vector3d w_b = acc_w_ / acc_T_;
    gravity_ = gravityNed(x_.latitude, x_.height);
    const ErrorMatrix F = errorDynamics(x_.latitude, x_.height, x_.v_n, C, f_n, gravity_.norm(), w_b);
    DynamicRows Phi_d;
    NoiseBlock Qd;
    discretizeBlocks(F, qc_, acc_T_, Phi_d, Qd);
    // The states after the attitude are random walks and constants: their
    // rows of Phi are the identity.  The block taken as "dynamic" is one row
    // wider than ekf::kDynamic (the first gyro-bias row, an identity row:
    // the same result): 10 rows fill SSE2's two-double packets, 9 leave a
    // scalar row in every product.
    constexpr int kA = ekf::kDynamic + 1;
    constexpr int kB = ekf::kStates - kA;
    Eigen::Matrix<double, kA, kA> Phi_aa;
    Phi_aa.topRows<ekf::kDynamic>() = Phi_d.leftCols<kA>();
    Phi_aa.row(ekf::kDynamic) = Eigen::Matrix<double, 1, kA>::Unit(ekf::kDynamic);
    Eigen::Matrix<double, kA, kB> Phi_as;
    Phi_as.topRows<ekf::kDynamic>() = Phi_d.rightCols<kB>();
    Phi_as.row(ekf::kDynamic).setZero();
    kf_.predictConstantTail<kA>(Phi_aa, Phi_as, Qd);
    if (observer_ != nullptr) {
      ErrorMatrix Phi = ErrorMatrix::Identity();
      Phi.topRows<ekf::kDynamic>() = Phi_d;
      observer_->onPredict(x_.time, Phi, kf_.covariance());
    }
    resetAccumulators();
  }

  // The chi-square gate every measurement passes before it is applied: its
  // innovation's squared Mahalanobis distance must be below `gate` (an
  // innovation covariance that is not positive definite is refused too).
  // One call of the filter gates and updates (P H^T, S and its factor formed
  // once).  True when the update was applied.
  template <int M>
  bool gatedUpdate(const Measurement<M>& m, double gate) {
    ErrorVector dx;
    if (!kf_.gatedUpdate(m.H, m.dz, m.R, gate, dx)) return false;
    if (!dx.allFinite()) {
      if (observer_ != nullptr) observer_->onRestart();  // P changed without a correction
      return true;
    }
    feedback(dx);
    if (observer_ != nullptr) observer_->onUpdate(x_.time, dx, kf_.covariance());
    return true;
  }

  // Closes the loop: the error estimate moves into the nominal state.
  void feedback(const ErrorVector& dx) {
    using namespace ekf;
    const double rm = meridianRadius(x_.latitude) + x_.height;
    const double rn = (primeVerticalRadius(x_.latitude) + x_.height) * std::cos(x_.latitude);
    const double dlat = -dx(kPos) / rm, dlon = -dx(kPos + 1) / rn, dh = dx(kPos + 2);
    const Eigen::Vector3d dv = -dx.segment<3>(kVel);
    x_.latitude += dlat;
    x_.longitude += dlon;
    x_.height += dh;
    x_.v_n += dv;
    const Eigen::Quaterniond attitude_correction = quaternionFromRotationVector(dx.segment<3>(kAtt));
    x_.q_nb = (attitude_correction * x_.q_nb).normalized();
    if (blending()) absorbCorrection(attitude_correction);
    x_.gyro_bias += dx.segment<3>(kGyroBias);
    x_.accel_bias += dx.segment<3>(kAccelBias);
    x_.baro_bias += dx(kBaroBias);
    for (int i = 0; i < 3; ++i) x_.gyro_scale.row(i) += dx.segment<3>(kGyroScale + 3 * i).transpose();
    gyro_compensation_ = (Eigen::Matrix3d::Identity() + x_.gyro_scale).inverse();
    // The history stays consistent with the corrected state: its entries are
    // kept relative to the sum of the corrections (one addition here instead
    // of one per entry, 1024 of them).
    hist_corr_.lat += dlat;
    hist_corr_.lon += dlon;
    hist_corr_.h += dh;
    hist_corr_.v += dv;
  }

  // ---------------------------------------------------------------- history for latency
  struct History {
    double time = 0.0, lat = 0.0, lon = 0.0, h = 0.0;
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
  };
  // Entries are stored minus hist_corr_ (the feedback corrections since the
  // history was cleared) and read plus it.
  void clearHistory() {
    hist_count_ = hist_head_ = 0;
    hist_corr_ = History{};
  }
  void pushHistory() {
    hist_[hist_head_] = History{x_.time, x_.latitude - hist_corr_.lat, x_.longitude - hist_corr_.lon,
                                x_.height - hist_corr_.h, x_.v_n - hist_corr_.v};
    hist_head_ = (hist_head_ + 1) % hist_.size();
    hist_count_ = std::min(hist_count_ + 1, hist_.size());
  }
  History historyBack(std::size_t k) const {  // k = 0: newest
    const History& e = hist_[(hist_head_ + hist_.size() - 1 - k) % hist_.size()];
    return History{e.time, e.lat + hist_corr_.lat, e.lon + hist_corr_.lon, e.h + hist_corr_.h, e.v + hist_corr_.v};
  }
  // The state at time t (<= now): position and velocity interpolated from the
  // history, attitude and biases the current ones.  False when t is older than
  // the history (the fix is too late to use).
  bool stateAt(double t, InsState& out) const {
    out = x_;
    if (t >= x_.time || hist_count_ == 0) {
      const double dt = t - x_.time;  // a fix from the future (clock skew): extrapolate
      if (dt > 0.5) return false;
      out.latitude += x_.v_n.x() * dt / (meridianRadius(x_.latitude) + x_.height);
      out.longitude += x_.v_n.y() * dt / ((primeVerticalRadius(x_.latitude) + x_.height) * std::cos(x_.latitude));
      out.height -= x_.v_n.z() * dt;
      return true;
    }
    for (std::size_t k = 0; k + 1 < hist_count_; ++k) {
      const History b = historyBack(k);
      const History a = historyBack(k + 1);
      if (a.time <= t && t <= b.time) {
        const double u = b.time > a.time ? (t - a.time) / (b.time - a.time) : 1.0;
        out.latitude = a.lat + u * (b.lat - a.lat);
        out.longitude = a.lon + u * (b.lon - a.lon);
        out.height = a.h + u * (b.h - a.h);
        out.v_n = a.v + u * (b.v - a.v);
        return true;
      }
    }
    return false;
  }

  // ---------------------------------------------------------------- aiding
  Eigen::Vector3d referenceField(const Eigen::Vector3d& lla) {
    const double year = o_.decimal_year > 0.0 ? o_.decimal_year : decimal_year_;
    // The field changes by nT over kilometres and months: refresh every 10 s.
    if (!ref_valid_ || std::abs(last_imu_time_ - ref_time_) > 10.0) {
      ref_field_ = wmm_->field(lla.x(), lla.y(), lla.z(), year).ned_nT * 1e-5;  // Gauss
      ref_valid_ = true;
      ref_time_ = last_imu_time_;
    }
    return ref_field_;
  }

  void magUpdate() {
    const bool have = mag_n_ > 0;
    const Eigen::Vector3d m_b = have ? Eigen::Vector3d(mag_sum_ / mag_n_) : Eigen::Vector3d::Zero();
    mag_sum_.setZero();
    mag_n_ = 0;
    mag_t_ = 0.0;
    mag_last_ = m_b;
    mag_last_valid_ = have;
    if (!have || !o_.use_mag || kmd_ || wmm_ == nullptr) return;
    if (o_.decimal_year <= 0.0 && decimal_year_ <= 0.0) return;
    const ErrorMatrix& P = kf_.covariance();
    const double yaw_sigma = std::sqrt(P(ekf::kAtt + 2, ekf::kAtt + 2));
    const double threshold = o_.mag_yaw_sigma_threshold * kDeg;
    const bool weak = mode_ == InsMode::kAligning || yaw_sigma > threshold ||
                      (x_.v_n.head<2>().norm() < o_.mag_low_speed && yaw_sigma > 0.5 * threshold);
    if (!weak) return;
    const Eigen::Vector3d ref = referenceField(Eigen::Vector3d(x_.latitude, x_.longitude, x_.height));
    // A field whose strength departs from the model's is disturbed: no heading from it.
    if (std::abs(m_b.norm() / ref.norm() - 1.0) > o_.mag_field_tolerance) return;
    propagateCovariance();
    Measurement<1> m;
    if (!magHeadingMeasurement(x_, m_b, ref, o_.mag_heading_sigma * kDeg, m)) return;
    const double hph = (m.H * kf_.covariance() * m.H.transpose())(0, 0);
    mag_variance_.add(m.dz(0), hph);
    m.R(0, 0) = mag_variance_.variance();
    gatedUpdate(m, kChiSquare999[1]);
  }

  void baroUpdate() {
    const bool have = baro_n_ > 0;
    const double p = have ? baro_sum_ / baro_n_ : 0.0;
    baro_sum_ = 0.0;
    baro_n_ = 0;
    baro_t_ = 0.0;
    if (!have || !o_.use_baro) return;
    const double h_baro = pressureAltitude(p);
    if (!std::isfinite(h_baro)) return;
    propagateCovariance();
    using namespace ekf;
    if (!baro_initialized_) {
      // b = h_baro - h: its error is minus the height error plus the sensor noise.
      x_.baro_bias = h_baro - x_.height;
      ErrorMatrix& P = kf_.covariance();
      const double sigma2 = o_.baro_sigma * o_.baro_sigma;
      P.row(kBaroBias) = -P.row(kPos + 2);
      P.col(kBaroBias) = -P.col(kPos + 2);
      P(kBaroBias, kBaroBias) = P(kPos + 2, kPos + 2) + sigma2;
      baro_initialized_ = true;
      if (observer_ != nullptr) observer_->onRestart();
      return;
    }
    gatedUpdate(baroMeasurement(x_, h_baro, o_.baro_sigma), kChiSquare999[1]);
  }

  // The land-vehicle constraint (vehicle_constraint_update.h), once the
  // filter tracks; with land_vehicle_without_gnss only while no fix came for
  // land_vehicle_after_fix_gap s.
  void landVehicleUpdate() {
    const double interval = vehicle_t_;
    vehicle_t_ = 0.0;
    if (!o_.land_vehicle || mode_ == InsMode::kAligning || mode_ == InsMode::kNotTracking) {
      vehicle_vx_valid_ = false;
      return;
    }
    // The forward acceleration over the last interval: the body pitches with
    // it (squat and dive), which gives the body velocity a vertical part of
    // speed x pitch that the constraint's vertical sigma must cover.
    const double v_x = (x_.q_nb.conjugate() * x_.v_n).x();
    const bool have_accel = vehicle_vx_valid_ && interval > 0.0;
    const double a_x = have_accel ? (v_x - vehicle_vx_) / interval : 0.0;
    vehicle_vx_ = v_x;
    vehicle_vx_valid_ = true;
    if (!have_accel) return;
    if (o_.land_vehicle_without_gnss && ever_fix_ && last_imu_time_ - last_fix_imu_time_ < o_.land_vehicle_after_fix_gap) return;
    propagateCovariance();
    const double squat = o_.land_vehicle_pitch_per_accel * kDeg * std::abs(v_x * a_x);
    gatedUpdate(landVehicleMeasurement(x_, o_.land_vehicle_lateral_sigma, std::hypot(o_.land_vehicle_vertical_sigma, squat)),
                kChiSquare999[2]);
  }

  // At rest (zero_velocity_update.h): two still detector windows in a row
  // and a slow INS; once tracking.  Zero velocity only: the zero-rate update
  // (the gyro biases measured at rest) was tried and dropped -- the last
  // windows of a stop that the detector takes for rest still carry the pitch
  // rate of the suspension settling (0.3 deg per m/s^2 times the jerk, up to
  // 0.1 deg/s), which the rate update, with the white-noise sigma of a mean
  // of 400 samples (0.005 deg/s), wrote into the biases: seeds 1-3 worst
  // outage 6.16, 11.01, 1.76 m against 0.57, 1.19, 1.41 without it.
  void zeroVelocityUpdate() {
    const bool still = still_.still() && was_still_;
    was_still_ = still_.still();
    if (!still || mode_ == InsMode::kAligning || mode_ == InsMode::kNotTracking) return;
    if (x_.v_n.norm() > o_.zero_velocity_max_speed) return;
    propagateCovariance();
    gatedUpdate(zeroVelocityMeasurement(x_, o_.zero_velocity_sigma), kChiSquare999[3]);
  }

  // ---------------------------------------------------------------- modes and outputs
  void updateMode() {
    if (!running_) {
      mode_ = InsMode::kNotTracking;
      return;
    }
    const ErrorMatrix& P = kf_.covariance();
    const double att_sigma = std::sqrt(P.diagonal().segment<3>(ekf::kAtt).maxCoeff());
    const double now = have_imu_ ? last_imu_time_ : x_.time;
    const bool gnss_lost = !ever_fix_ || now - last_fix_imu_time_ > o_.gnss_loss_timeout;
    if (mode_ == InsMode::kAligning) {
      if (att_sigma < o_.tracking_attitude_sigma * kDeg && ever_fix_) mode_ = InsMode::kTracking;
    }
    if (mode_ == InsMode::kTracking && gnss_lost) mode_ = InsMode::kLossOfGnss;
    if (mode_ == InsMode::kLossOfGnss && !gnss_lost) mode_ = InsMode::kTracking;
    if (mode_ == InsMode::kLossOfGnss && o_.use_ahrs && wmm_ != nullptr && mag_last_valid_ &&
        now - last_fix_imu_time_ > o_.gnss_loss_timeout + o_.ahrs_after_gnss_loss) {
      handOverToAhrs();
    }
  }

  void fillStatus() const {
    NavSolution& s = sol_;
    const double now = have_imu_ ? last_imu_time_ : x_.time;
    std::uint16_t status = static_cast<std::uint16_t>(mode_);
    if (ever_fix_ && now - last_fix_imu_time_ <= o_.gnss_fix_timeout) status |= kInsStatusGnssFix;
    if (imu_error_) status |= kInsStatusImuError;
    if (mag_error_) status |= kInsStatusMagPresError;
    if (gnss_error_) status |= kInsStatusGnssError;
    s.ins_status = status;
  }

  void fillSolution() const {
    NavSolution& s = sol_;
    s.time = have_imu_ ? last_imu_time_ : x_.time;
    s.mode = mode_;
    fillStatus();
    s.ahrs = false;
    s.gyro_bias = x_.gyro_bias;
    s.accel_bias = x_.accel_bias;
    s.angular_rate = w_ib_;
    s.accel_body = f_b_;
    if (!running_) {
      if (ahrs_.initialized()) {
        // The AHRS solution: attitude only; the position is the last known.
        s.valid = true;
        s.ahrs = true;
        s.q_nb = (blend_q_ * ahrs_.attitude()).normalized();
        s.C_bn = s.q_nb.toRotationMatrix().transpose();
        s.ypr = yprFromDcm(s.C_bn);
        s.gyro_bias = ahrs_.gyroBias();
        s.angular_rate = w_ib_;
        s.velocity_ned.setZero();
        s.velocity_body.setZero();
        s.velocity_ecef.setZero();
        s.accel_ned = s.q_nb * f_b_;
        s.linear_accel_ned = s.accel_ned + gravity_;
        s.linear_accel_body = s.C_bn * s.linear_accel_ned;
        const Eigen::Matrix3d Pa = ahrs_.attitudeCovariance();
        s.attitude_sigma = Eigen::Vector3d(std::sqrt(std::max(0.0, Pa(2, 2))), std::sqrt(std::max(0.0, Pa(1, 1))),
                                           std::sqrt(std::max(0.0, Pa(0, 0))));
        if (have_position_) {
          s.latitude = last_lla_.x();
          s.longitude = last_lla_.y();
          s.height = last_lla_.z();
          s.position_ecef = ecefFromLla(last_lla_);
        }
        // What the AHRS does not estimate says so (nav_types.h), rather than
        // keep the last INS solution's values: the solution is reused, so
        // those would depend on which samples were output before.
        s.position_sigma = have_position_ ? last_sigma_p_ : Eigen::Vector3d::Constant(kNotEstimated);
        s.velocity_sigma.setConstant(kNotEstimated);
        s.baro_bias = x_.baro_bias;
        return;
      }
      // Levelled but without heading there is no attitude yet.
      s.valid = false;
      return;
    }
    s.valid = true;
    s.q_nb = (blend_q_ * x_.q_nb).normalized();
    s.C_bn = s.q_nb.toRotationMatrix().transpose();
    s.ypr = yprFromDcmFast(s.C_bn);
    s.latitude = x_.latitude;
    s.longitude = x_.longitude;
    s.height = x_.height;
    Eigen::Matrix3d C_ne;
    s.position_ecef = ecef_.ecefFromLla(Eigen::Vector3d(x_.latitude, x_.longitude, x_.height), C_ne);
    s.velocity_ned = x_.v_n;
    s.velocity_body = s.C_bn * x_.v_n;
    s.velocity_ecef = C_ne * x_.v_n;
    s.accel_ned = s.q_nb * f_b_;
    s.linear_accel_ned = s.accel_ned + gravity_;
    s.linear_accel_body = s.C_bn * s.linear_accel_ned;
    s.baro_bias = x_.baro_bias;
    const ErrorMatrix& P = kf_.covariance();
    s.position_sigma = P.diagonal().segment<3>(ekf::kPos).cwiseSqrt();
    s.velocity_sigma = P.diagonal().segment<3>(ekf::kVel).cwiseSqrt();
    // Tilt about the heading axes: roll about the body's forward direction,
    // pitch about its right direction (level approximation).
    // cos/sin of the yaw from the DCM's first row (cos pitch (cos yaw, sin
    // yaw)), normalised: a square root instead of a sincos at the IMU rate,
    // within a few ulp of cos/sin of s.ypr.x(); near +-90 deg of pitch the row
    // vanishes, and the sincos is taken.
    const double row = std::sqrt(s.C_bn(0, 0) * s.C_bn(0, 0) + s.C_bn(0, 1) * s.C_bn(0, 1));
    double c, sn;
    if (row >= 0.1) {
      c = s.C_bn(0, 0) / row;
      sn = s.C_bn(0, 1) / row;
    } else {
      c = std::cos(s.ypr.x());
      sn = std::sin(s.ypr.x());
    }
    const Eigen::Matrix2d Pnh = P.block<2, 2>(ekf::kAtt, ekf::kAtt);
    const Eigen::Vector2d fwd(c, sn), right(-sn, c);
    // Pitch and roll carry the accelerometer-misalignment consider term
    // (covariance()), level approximation: s^2 about each horizontal axis.
    const double tc = tilt_consider_variance_;
    s.attitude_sigma = Eigen::Vector3d(std::sqrt(P(ekf::kAtt + 2, ekf::kAtt + 2)),
                                       std::sqrt(right.dot(Pnh * right) + tc), std::sqrt(fwd.dot(Pnh * fwd) + tc));
  }

  NavigatorOptions o_;
  // rad^2: the accelerometer-misalignment tilt reported on top of P (options
  // accel_misalignment_sigma); never fed back into the filter.
  double tilt_consider_variance_ = 0.0;
  const MagneticModel* wmm_;
  ProcessNoise noise_;
  ErrorVector qc_;
  InsState x_;
  KalmanFilter<ekf::kStates> kf_;
  Alignment align_;
  AhrsFilter ahrs_;
  bool running_ = false;
  bool have_imu_ = false;
  double last_imu_time_ = 0.0;
  InertialIncrement prev_raw_;
  Eigen::Vector3d w_ib_ = Eigen::Vector3d::Zero(), f_b_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond blend_q_ = Eigen::Quaterniond::Identity();  // output = blend_q_ * filter attitude
  double blend_until_ = -1e300;                                   // device time the blend window ends
  double ahrs_start_time_ = 1e300;                                // device time the AHRS (re)started

  double acc_T_ = 0.0;
  Eigen::Matrix3d acc_C_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d acc_fn_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_w_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d gyro_compensation_ = Eigen::Matrix3d::Identity();  // (I + S_g)^-1
  std::array<History, 1024> hist_{};
  std::size_t hist_head_ = 0, hist_count_ = 0;
  History hist_corr_;

  bool have_position_ = false;
  Eigen::Vector3d origin_lla_ = Eigen::Vector3d::Zero(), last_lla_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_sigma_p_ = Eigen::Vector3d::Constant(5.0);
  double last_gnss_time_ = -1e300, last_fix_time_ = -1e300, last_fix_imu_time_ = -1e300;
  bool ever_fix_ = false;
  int rejections_pos_ = 0, rejections_vel_ = 0;
  double decimal_year_ = 0.0;

  Eigen::Vector3d mag_sum_ = Eigen::Vector3d::Zero();
  int mag_n_ = 0;
  double mag_t_ = 0.0;
  Eigen::Vector3d mag_last_ = Eigen::Vector3d::Zero();
  bool mag_last_valid_ = false;
  AdaptiveVariance mag_variance_;
  Eigen::Vector3d ref_field_ = Eigen::Vector3d::Zero();
  bool ref_valid_ = false;
  double ref_time_ = -1e300;

  double baro_sum_ = 0.0;
  int baro_n_ = 0;
  double baro_t_ = 0.0;
  bool baro_initialized_ = false;
  double vehicle_t_ = 0.0;
  StationaryDetector still_;
  bool was_still_ = false;  // the previous detector window was still
  double vehicle_vx_ = 0.0;  // m/s, forward body velocity at the last constraint interval
  bool vehicle_vx_valid_ = false;

  bool kmd_ = false, kad_ = false;
  bool imu_error_ = false, mag_error_ = false, gnss_error_ = false;
  InsMode mode_ = InsMode::kNotTracking;
  mutable NavSolution sol_;
  mutable bool sol_dirty_ = true;
  mutable EcefTracker ecef_;  // the solution's ECEF position and C_ne, sines carried from sample to sample
  FilterObserver* observer_ = nullptr;  // offline smoothing only
};

}  // namespace

Result<NavigatorOptions> navigatorOptionsFromYaml(const YAML::Node& node) {
  NavigatorOptions o;
  if (!node || node.IsNull()) return o;
  if (!node.IsMap()) return Status::Error("navigator: expected a mapping of options");
  using Reader = std::function<Status(const YAML::Node&, const std::string&)>;
  auto positive = [](double& f) { return Reader([&f](const YAML::Node& n, const std::string& k) { return readPositive(n, k, f); }); };
  auto nonneg = [](double& f) { return Reader([&f](const YAML::Node& n, const std::string& k) { return readNonNegative(n, k, f); }); };
  auto number = [](double& f) { return Reader([&f](const YAML::Node& n, const std::string& k) { return readNumber(n, k, f); }); };
  auto boolean = [](bool& f) { return Reader([&f](const YAML::Node& n, const std::string& k) { return readBool(n, k, f); }); };
  auto vec = [](Eigen::Vector3d& f) { return Reader([&f](const YAML::Node& n, const std::string& k) { return readVector3(n, k, f); }); };
  auto integer = [](int& f) { return Reader([&f](const YAML::Node& n, const std::string& k) { return readInt(n, k, f); }); };
  const std::map<std::string, Reader> readers = {
      {"antenna_offset", vec(o.antenna_offset)},
      {"gnss_loss_timeout", positive(o.gnss_loss_timeout)},
      {"decimal_year", nonneg(o.decimal_year)},
      {"gyro_noise_density", positive(o.gyro_noise_density)},
      {"gyro_bias_instability", positive(o.gyro_bias_instability)},
      {"accel_noise_density", positive(o.accel_noise_density)},
      {"accel_bias_instability", positive(o.accel_bias_instability)},
      {"bias_correlation_time", positive(o.bias_correlation_time)},
      {"initial_gyro_bias_sigma", positive(o.initial_gyro_bias_sigma)},
      {"initial_accel_bias_sigma", positive(o.initial_accel_bias_sigma)},
      {"initial_gyro_scale_sigma", positive(o.initial_gyro_scale_sigma)},
      {"initial_gyro_misalignment_sigma", positive(o.initial_gyro_misalignment_sigma)},
      {"accel_misalignment_sigma", nonneg(o.accel_misalignment_sigma)},
      {"increments_coning_corrected", boolean(o.increments_coning_corrected)},
      {"covariance_interval", positive(o.covariance_interval)},
      {"gnss_position_sigma_floor", positive(o.gnss_position_sigma_floor)},
      {"gnss_velocity_sigma_floor", positive(o.gnss_velocity_sigma_floor)},
      {"gnss_gate", positive(o.gnss_gate)},
      {"gnss_max_rejections", integer(o.gnss_max_rejections)},
      {"gnss_fix_timeout", positive(o.gnss_fix_timeout)},
      {"alignment_level_time", positive(o.alignment_level_time)},
      {"alignment_min_speed", positive(o.alignment_min_speed)},
      {"alignment_position_fit_time", positive(o.alignment_position_fit_time)},
      {"tracking_attitude_sigma", positive(o.tracking_attitude_sigma)},
      {"use_baro", boolean(o.use_baro)},
      {"baro_sigma", positive(o.baro_sigma)},
      {"baro_interval", positive(o.baro_interval)},
      {"baro_bias_drift", nonneg(o.baro_bias_drift)},
      {"land_vehicle", boolean(o.land_vehicle)},
      {"land_vehicle_lateral_sigma", positive(o.land_vehicle_lateral_sigma)},
      {"land_vehicle_vertical_sigma", positive(o.land_vehicle_vertical_sigma)},
      {"land_vehicle_pitch_per_accel", nonneg(o.land_vehicle_pitch_per_accel)},
      {"land_vehicle_interval", positive(o.land_vehicle_interval)},
      {"land_vehicle_without_gnss", boolean(o.land_vehicle_without_gnss)},
      {"land_vehicle_after_fix_gap", positive(o.land_vehicle_after_fix_gap)},
      {"zero_velocity", boolean(o.zero_velocity)},
      {"zero_velocity_window", positive(o.zero_velocity_window)},
      {"zero_velocity_threshold", positive(o.zero_velocity_threshold)},
      {"zero_velocity_sigma", positive(o.zero_velocity_sigma)},
      {"zero_velocity_max_speed", positive(o.zero_velocity_max_speed)},
      {"use_mag", boolean(o.use_mag)},
      {"mag_heading_sigma", positive(o.mag_heading_sigma)},
      {"mag_interval", positive(o.mag_interval)},
      {"mag_yaw_sigma_threshold", positive(o.mag_yaw_sigma_threshold)},
      {"mag_low_speed", nonneg(o.mag_low_speed)},
      {"mag_field_tolerance", positive(o.mag_field_tolerance)},
      {"use_ahrs", boolean(o.use_ahrs)},
      {"ahrs_after_gnss_loss", nonneg(o.ahrs_after_gnss_loss)},
      {"handover_blend_time", nonneg(o.handover_blend_time)},
      {"has_ahrs_position", boolean(o.has_ahrs_position)},
      {"ahrs_position", vec(o.ahrs_position)},
      {"ahrs", Reader([&o](const YAML::Node& n, const std::string&) -> Status {
         auto a = ahrsOptionsFromYaml(n);
         if (!a.ok()) return a.status();
         o.ahrs = *a;
         return Status::Ok();
       })},
      {"has_initial_state", boolean(o.has_initial_state)},
      {"initial_time", number(o.initial_time)},
      {"initial_lla", vec(o.initial_lla)},
      {"initial_velocity", vec(o.initial_velocity)},
      {"initial_ypr", vec(o.initial_ypr)},
      {"initial_position_sigma", vec(o.initial_position_sigma)},
      {"initial_velocity_sigma", vec(o.initial_velocity_sigma)},
      {"initial_attitude_sigma", vec(o.initial_attitude_sigma)},
  };
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const auto it = readers.find(key);
    if (it == readers.end()) {
      std::string known;
      for (const auto& r : readers) known += (known.empty() ? "" : ", ") + r.first;
      return Status::Error("navigator: unknown key '" + key + "' (known: " + known + ")");
    }
    if (Status s = it->second(kv.second, key); !s) return s;
  }
  return o;
}

Result<std::unique_ptr<Navigator>> Navigator::create(const NavigatorOptions& o, const MagneticModel* wmm) {
  if (!o.antenna_offset.allFinite() || o.antenna_offset.norm() > 100.0) {
    return Status::Error("navigator.antenna_offset: must be finite and within 100 m of the IMU");
  }
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(o.gnss_loss_timeout)) return Status::Error("navigator.gnss_loss_timeout: must be > 0 s");
  if (!positive(o.gyro_noise_density) || !positive(o.accel_noise_density) || !positive(o.gyro_bias_instability) ||
      !positive(o.accel_bias_instability) || !positive(o.bias_correlation_time)) {
    return Status::Error("navigator: sensor noise figures must all be > 0");
  }
  if (!std::isfinite(o.accel_misalignment_sigma) || o.accel_misalignment_sigma < 0.0) {
    return Status::Error("navigator.accel_misalignment_sigma: must be finite and >= 0 deg (0: off)");
  }
  if (!positive(o.covariance_interval) || o.covariance_interval > 1.0) {
    return Status::Error("navigator.covariance_interval: must be in (0, 1] s");
  }
  if (!positive(o.mag_interval) || !positive(o.baro_interval)) {
    return Status::Error("navigator.mag_interval / baro_interval: must be > 0 s");
  }
  if (o.has_initial_state &&
      (!o.initial_lla.allFinite() || std::abs(o.initial_lla.x()) > 90.0 || !o.initial_ypr.allFinite() ||
       !(o.initial_position_sigma.minCoeff() > 0.0) || !(o.initial_velocity_sigma.minCoeff() > 0.0) ||
       !(o.initial_attitude_sigma.minCoeff() > 0.0))) {
    return Status::Error("navigator.initial_*: latitude within +-90 deg, finite values, sigmas > 0");
  }
  if (!std::isfinite(o.handover_blend_time) || o.handover_blend_time < 0.0) {
    return Status::Error("navigator.handover_blend_time: must be >= 0 s (0: no blending)");
  }
  if (Status s = validate(o.ahrs); !s) return s;
  return std::unique_ptr<Navigator>(new InsNavigator(o, wmm));
}

}  // namespace vn::nav
