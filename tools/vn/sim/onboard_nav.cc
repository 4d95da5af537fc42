#include "vn/sim/onboard_nav.h"

#include <algorithm>
#include <cmath>

#include "vn/nav/gravity.h"
#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"
#include "vn/sim/device_time.h"
#include "vn/sim/gnss_sample.h"

namespace vn::sim {
namespace {

using protocol::binary::InsMode;
using protocol::binary::InsStatus;
constexpr double kDeg = 0.017453292519943295;

Eigen::Vector3f f3(const Eigen::Vector3d& v) { return v.cast<float>(); }

// Convergence time of register 44's ConvergeRate, linear between the manual's
// "60-90 s" (rate 1) and "15-20 s" (rate 5) midpoints.
double hsiConvergeTime(int rate) {
  const int r = std::clamp(rate, 1, 5);
  return 75.0 - (r - 1) * (75.0 - 17.5) / 4.0;
}

std::uint16_t level(double value, double a, double b, double c) {
  return static_cast<std::uint16_t>(value > c ? 3 : value > b ? 2 : value > a ? 1 : 0);
}

}  // namespace

OnboardNav::OnboardNav(const OnboardNavOptions& options) : o_(options), rng_(options.seed ^ 0x6e61765f73696dull) {
  reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
}

void OnboardNav::reset(const Eigen::Vector3d& startup_gyro_bias, const Eigen::Vector3d& startup_accel_bias) {
  // A fresh filter at every power-up / reset (the device forgets its state).
  // Options the navigator refuses leave the model in charge.
  navigator_.reset();
  if (o_.use_navigator) {
    if (auto n = nav::Navigator::create(o_.navigator, o_.magnetic_model.get())) navigator_ = std::move(*n);
  }
  startup_gyro_bias_ = startup_gyro_bias;
  startup_accel_bias_ = startup_accel_bias;
  nav_time_ = 0.0;
  nav_position_sigma_.setZero();
  nav_velocity_sigma_ = 0.0;
  for (auto& g : att_gm_) {
    g = GaussMarkov(1.0, o_.attitude_correlation_time, dt_gm_);
    g.start(rng_);
  }
  const double pos_sigma[3] = {o_.horizontal_position_sigma, o_.horizontal_position_sigma,
                               o_.vertical_position_sigma};
  for (int i = 0; i < 3; ++i) {
    pos_gm_[i] = GaussMarkov(pos_sigma[i], o_.position_correlation_time, dt_gm_);
    pos_gm_[i].start(rng_);
    vel_gm_[i] = GaussMarkov(o_.velocity_sigma, o_.velocity_correlation_time, dt_gm_);
    vel_gm_[i].start(rng_);
  }
  heave_gm_ = GaussMarkov(o_.heave_sigma, 5.0, dt_gm_);
  heave_rate_gm_ = GaussMarkov(o_.heave_rate_sigma, 2.0, dt_gm_);
  delayed_gm_ = GaussMarkov(o_.delayed_heave_sigma, 20.0, dt_gm_);
  heave_gm_.start(rng_);
  heave_rate_gm_.start(rng_);
  delayed_gm_.start(rng_);
  mode_ = InsMode::kNotTracking;
  initialised_ = had_fix_ = in_outage_ = false;
  time_since_fix_ = 1e9;
  ypr_sigma_ = Eigen::Vector3d(o_.aligning_heading_sigma, o_.aligning_pitch_roll_sigma, o_.aligning_pitch_roll_sigma);
  drift_pos_.setZero();
  drift_vel_.setZero();
  drift_pos_sigma_ = drift_vel_sigma_ = outage_time_ = 0.0;
  gyro_bias_ = startup_gyro_bias;
  accel_bias_ = startup_accel_bias;
  hsi_ = Compensation{};
  heave_count_ = 0;
  heave_clock_ = 0.0;
  ins_status_ = vpe_status_ = 0;
}

Eigen::Vector3d OnboardNav::positionSigma() const {
  if (navigator_) return nav_position_sigma_;
  const Eigen::Vector3d base(o_.horizontal_position_sigma, o_.horizontal_position_sigma, o_.vertical_position_sigma);
  return (base.array().square() + drift_pos_sigma_ * drift_pos_sigma_).sqrt();
}

double OnboardNav::velocitySigma() const {
  if (navigator_) return nav_velocity_sigma_;
  return std::sqrt(o_.velocity_sigma * o_.velocity_sigma + drift_vel_sigma_ * drift_vel_sigma_);
}

void OnboardNav::step(const NavInput& in, double dt, protocol::binary::BinaryOutput& out) {
  const TruthState& t = *in.truth;
  const ImuPipelineOutput& imu = *in.imu;
  const bool truth = t.valid;

  // The real filter on what the device measures: this tick's compensated,
  // user-frame increments and the fix the receiver delivers now.
  const nav::NavSolution* sol = nullptr;
  if (navigator_) {
    nav_time_ = truth ? t.time : nav_time_ + dt;
    nav::ImuSample s;
    s.time = nav_time_;
    s.dt = imu.dt > 0.0 ? imu.dt : dt;
    // Register 74 is the filter's starting bias estimate: the navigator sees the
    // increments with it removed and estimates what is left.
    s.delta_theta = (imu.dt > 0.0 ? imu.delta_theta : Eigen::Vector3d(imu.nav_gyro * dt)) - startup_gyro_bias_ * s.dt;
    s.delta_v = (imu.dt > 0.0 ? imu.delta_v : Eigen::Vector3d(imu.nav_accel * dt)) - startup_accel_bias_ * s.dt;
    // The compensated field the Mag output carries (register 23, and the
    // hard/soft iron estimate where register 44 applies it).
    s.has_mag = in.has_mag;
    s.mag = in.hsi.output == 3 ? hsi_.apply(imu.nav_mag) : imu.nav_mag;
    navigator_->setKnownMagneticDisturbance(in.known_mag_disturbance);
    navigator_->setKnownAccelerationDisturbance(in.known_accel_disturbance);
    if (in.gnss != nullptr && in.gnss->fix >= GnssFixType::k2D) {
      // The receiver's 3-D speed sigma taken per axis as it is (conservative), floored at 1 cm/s.
      navigator_->addGnss(gnssSampleFromFix(*in.gnss, std::max(in.gnss->speed_sigma, 0.01)));
    }
    navigator_->addImu(s);
    sol = &navigator_->solution();
  }

  // --- GNSS availability and the mode ---
  const bool good_fix = in.gnss != nullptr && in.gnss->fix >= GnssFixType::k2D;
  if (good_fix) {
    time_since_fix_ = 0.0;
    had_fix_ = true;
  } else {
    time_since_fix_ += dt;
  }
  const bool fix_current = had_fix_ && time_since_fix_ < 1.0;  // 5 Hz fixes: a gap over 1 s is an outage
  if (!initialised_ && good_fix && truth) {
    initialised_ = true;
    mode_ = InsMode::kAligning;
  }

  // --- attitude uncertainty ---
  const double speed = truth ? t.velocity_ned.head<2>().norm() : 0.0;
  const bool mag_usable = in.has_mag && !in.known_mag_disturbance;
  const bool heading_aided = initialised_ && (mag_usable || (fix_current && speed > o_.motion_speed));
  auto relax = [&](double sigma, double floor) {
    return floor + (sigma - floor) * std::exp(-dt / o_.alignment_time_constant);
  };
  if (initialised_) {
    ypr_sigma_(0) = heading_aided ? relax(ypr_sigma_(0), o_.heading_sigma)
                                  : std::min(ypr_sigma_(0) + o_.heading_drift_rate * dt, 180.0);
    for (int i = 1; i < 3; ++i)
      ypr_sigma_(i) = in.known_accel_disturbance && !fix_current
                          ? std::min(ypr_sigma_(i) + o_.pitch_roll_drift_rate * dt, 90.0)
                          : relax(ypr_sigma_(i), o_.pitch_roll_sigma);
  }
  for (int i = 0; i < 3; ++i) ypr_error_(i) = ypr_sigma_(i) * att_gm_[i].step(rng_);

  // --- the mode sequence ---
  if (initialised_) {
    const double att_u = ypr_sigma_.maxCoeff();
    if (time_since_fix_ > o_.loss_of_gnss_timeout) {
      mode_ = InsMode::kLossOfGnss;
    } else if (att_u > 2.0) {
      mode_ = InsMode::kAligning;
    } else {
      mode_ = InsMode::kTracking;
    }
  }

  // --- position / velocity errors, with drift during outages ---
  for (int i = 0; i < 3; ++i) {
    pos_error_(i) = pos_gm_[i].step(rng_);
    vel_error_(i) = vel_gm_[i].step(rng_);
  }
  if (initialised_ && !fix_current) {
    if (!in_outage_) {
      in_outage_ = true;
      outage_time_ = 0.0;
      for (int i = 0; i < 3; ++i) outage_accel_(i) = o_.outage_accel_sigma * normal_(rng_);
    }
    outage_time_ += dt;
    drift_vel_ += outage_accel_ * dt;
    drift_pos_ += drift_vel_ * dt;
    drift_vel_sigma_ = std::max(drift_vel_sigma_, o_.outage_accel_sigma * outage_time_);
    drift_pos_sigma_ = std::max(drift_pos_sigma_, 0.5 * o_.outage_accel_sigma * outage_time_ * outage_time_);
  } else {
    in_outage_ = false;
    const double k = std::exp(-dt / o_.outage_recovery_time);
    drift_pos_ *= k;
    drift_vel_ *= k;
    drift_pos_sigma_ *= k;
    drift_vel_sigma_ *= k;
  }
  pos_error_ += drift_pos_;
  vel_error_ += drift_vel_;

  // --- filter biases: converge on (measured - true) ---
  const Eigen::Matrix3d& R = in.rotation;
  if (initialised_ && truth) {
    const double a = dt / o_.bias_time_constant;
    gyro_bias_ += a * ((imu.nav_gyro - R * t.w_ib_b) - gyro_bias_);
    if (!in.known_accel_disturbance) accel_bias_ += a * ((imu.nav_accel - R * t.f_b) - accel_bias_);
  }

  // --- hard/soft iron ---
  if (in.hsi.mode == 2) {
    hsi_ = Compensation{};
  } else if (in.hsi.mode == 1 && in.has_mag && !in.known_mag_disturbance) {
    const double a = 1.0 - std::exp(-dt * 3.0 / hsiConvergeTime(in.hsi.converge_rate));
    hsi_.C += a * (in.hsi_target.C - hsi_.C);
    hsi_.B += a * (in.hsi_target.B - hsi_.B);
  }

  if (sol != nullptr) {
    // The filter's own mode, uncertainties and biases replace the model's.
    initialised_ = sol->valid;
    mode_ = static_cast<InsMode>(static_cast<int>(sol->mode));
    ypr_sigma_ = sol->attitude_sigma / kDeg;
    gyro_bias_ = startup_gyro_bias_ + sol->gyro_bias;
    accel_bias_ = startup_accel_bias_ + sol->accel_bias;
    nav_position_sigma_ = sol->position_sigma;
    nav_velocity_sigma_ = sol->velocity_sigma.maxCoeff();
  }

  // --- the outputs ---
  auto& att = out.attitude;
  auto& ins = out.ins;
  if (sol != nullptr) {
    q_nu_ = sol->valid ? sol->q_nb : Eigen::Quaterniond::Identity();
    const Eigen::Vector3d ypr = nav::yprToDegrees(nav::yprFromQuaternion(q_nu_));
    att.ypr = f3(ypr);
    if (truth) {
      const Eigen::Quaterniond q_true = t.q_nb * Eigen::Quaterniond(R.transpose());
      const Eigen::Vector3d ypr_true = nav::yprToDegrees(nav::yprFromQuaternion(q_true));
      for (int i = 0; i < 3; ++i) ypr_error_(i) = std::remainder(ypr(i) - ypr_true(i), 360.0);
    }
  } else if (truth) {
    // Attitude of the user frame: C_nu = C_nb R^T.
    const Eigen::Quaterniond q_true = t.q_nb * Eigen::Quaterniond(R.transpose());
    Eigen::Vector3d ypr = nav::yprToDegrees(nav::yprFromQuaternion(q_true)) + ypr_error_;
    ypr(0) = nav::wrapPi(ypr(0) * kDeg) / kDeg;
    ypr(2) = nav::wrapPi(ypr(2) * kDeg) / kDeg;
    ypr(1) = std::clamp(ypr(1), -90.0, 90.0);
    q_nu_ = nav::quaternionFromYpr(nav::yprFromDegrees(ypr));
    att.ypr = f3(ypr);
  } else {
    q_nu_ = Eigen::Quaterniond::Identity();
    att.ypr.setZero();
  }
  att.quaternion = q_nu_.cast<float>();
  const Eigen::Matrix3d C_nu = q_nu_.toRotationMatrix();
  const Eigen::Matrix3d C_un = C_nu.transpose();
  att.dcm = C_un.cast<float>();
  att.ypr_u = f3(ypr_sigma_);

  // Position and velocity: held in Loss of GNSS, zero before initialisation.
  const bool update_pv = initialised_ && mode_ != InsMode::kLossOfGnss;
  if (sol != nullptr) {
    // The filter integrates through an outage itself.
    lla_ = sol->valid ? Eigen::Vector3d(sol->latitude, sol->longitude, sol->height) : Eigen::Vector3d::Zero();
    vel_ned_ = sol->valid ? sol->velocity_ned : Eigen::Vector3d::Zero();
    if (truth && sol->valid) {
      const double R_M = nav::meridianRadius(t.latitude), R_N = nav::primeVerticalRadius(t.latitude);
      pos_error_ = Eigen::Vector3d((lla_(0) - t.latitude) * (R_M + t.height),
                                   (lla_(1) - t.longitude) * (R_N + t.height) * std::cos(t.latitude),
                                   t.height - lla_(2));
      vel_error_ = vel_ned_ - t.velocity_ned;
    }
  } else if (update_pv) {
    const double R_M = nav::meridianRadius(t.latitude), R_N = nav::primeVerticalRadius(t.latitude);
    lla_ = Eigen::Vector3d(t.latitude + pos_error_(0) / (R_M + t.height),
                           t.longitude + pos_error_(1) / ((R_N + t.height) * std::cos(t.latitude)),
                           t.height - pos_error_(2));
    vel_ned_ = t.velocity_ned + vel_error_;
  } else if (!initialised_) {
    lla_.setZero();
    vel_ned_.setZero();
  }
  const Eigen::Matrix3d C_ne = nav::rotationNedToEcef(lla_(0), lla_(1));
  const Eigen::Vector3d g_n = initialised_ ? nav::gravityNed(lla_(0), lla_(2))
                                           : Eigen::Vector3d(0.0, 0.0, nav::normalGravity(0.0, 0.0));
  const Eigen::Vector3d accel_u = imu.nav_accel - accel_bias_;  // specific force, user frame
  const Eigen::Vector3d mag_u = in.hsi.output == 3 ? hsi_.apply(imu.nav_mag) : imu.nav_mag;
  const Eigen::Vector3d f_n = C_nu * accel_u;
  const Eigen::Vector3d mag_n = C_nu * mag_u;
  att.mag_ned = f3(mag_n);
  att.accel_ned = f3(f_n);
  att.linear_accel_ned = f3(f_n + g_n);
  att.linear_accel_body = f3(accel_u + C_un * g_n);

  ins.pos_lla = Eigen::Vector3d(lla_(0) / kDeg, lla_(1) / kDeg, lla_(2));
  ins.pos_ecef = initialised_ ? nav::ecefFromLla(lla_) : Eigen::Vector3d::Zero();
  ins.vel_ned = f3(vel_ned_);
  ins.vel_body = f3(C_un * vel_ned_);
  ins.vel_ecef = f3(C_ne * vel_ned_);
  ins.mag_ecef = f3(C_ne * mag_n);
  ins.accel_ecef = f3(C_ne * f_n);
  ins.linear_accel_ecef = f3(C_ne * (f_n + g_n));
  ins.pos_u = initialised_ ? static_cast<float>(positionSigma().norm()) : 0.0f;
  ins.vel_u = initialised_ ? static_cast<float>(std::sqrt(3.0) * velocitySigma()) : 0.0f;

  // Heave per register 116.
  if (truth) {
    heave_clock_ += dt;
    if (heave_clock_ >= 0.1 - 1e-9) {
      heave_clock_ -= 0.1;
      heave_history_[static_cast<std::size_t>(heave_count_ % 512)] = t.heave;
      ++heave_count_;
    }
  }
  const double h_err = heave_gm_.step(rng_), hr_err = heave_rate_gm_.step(rng_), d_err = delayed_gm_.step(rng_);
  if (in.heave_enabled && truth) {
    att.heave.heave = static_cast<float>(t.heave + h_err);
    att.heave.heave_rate = static_cast<float>(t.heave_rate + hr_err);
    const int delay = static_cast<int>(std::lround(o_.delayed_heave_delay / 0.1));
    att.heave.delayed_heave = heave_count_ > delay
        ? static_cast<float>(heave_history_[static_cast<std::size_t>((heave_count_ - 1 - delay) % 512)] + d_err)
        : 0.0f;
  } else {
    att.heave = {};
  }

  // Status words.
  ins_status_ = InsStatus::make(mode_, fix_current, false, !in.has_mag).raw;
  ins.status.raw = ins_status_;
  const double att_u = ypr_sigma_.maxCoeff();
  std::uint16_t vpe = mode_ == InsMode::kNotTracking ? 3 : att_u <= 1.0 ? 0 : att_u <= 2.0 ? 1 : 2;
  if (imu.nav_gyro.cwiseAbs().maxCoeff() >= 2000.0 * kDeg) vpe |= VpeStatus::kGyroSaturation;
  if (imu.nav_accel.cwiseAbs().maxCoeff() >= 16.0 * kStandardGravity) vpe |= VpeStatus::kAccSaturation;
  if (truth && in.has_mag && t.mag_ned.norm() > 0.0) {
    const double rel = std::abs(mag_u.norm() - t.mag_ned.norm()) / t.mag_ned.norm();
    vpe |= static_cast<std::uint16_t>(level(rel, 0.05, 0.1, 0.2) << VpeStatus::kMagDisturbanceShift);
  }
  const double acc_dist = std::abs(accel_u.norm() - g_n.norm());
  vpe |= static_cast<std::uint16_t>(level(acc_dist, 0.5, 1.0, 2.0) << VpeStatus::kAccDisturbanceShift);
  if (in.known_mag_disturbance) vpe |= VpeStatus::kKnownMagDisturbance;
  if (in.known_accel_disturbance) vpe |= VpeStatus::kKnownAccelDisturbance;
  vpe_status_ = vpe;
}

void fillGnssOutputs(const GnssFix* fix, double start_unix, protocol::binary::GnssOutputs& out) {
  using protocol::binary::GnssFix;
  using protocol::binary::SatInfoElement;
  using protocol::binary::TimeStatus;
  if (fix == nullptr) {
    const auto sat_info_keep = out.sat_info.reserved;
    out.utc = {};
    out.tow_ns = 0;
    out.week = 0;
    out.num_sats = 0;
    out.fix = GnssFix::kNoFix;
    out.pos_lla.setZero();
    out.pos_ecef.setZero();
    out.vel_ned.setZero();
    out.vel_ecef.setZero();
    out.pos_u.setZero();
    out.vel_u = out.time_u = 0;
    out.time_info = {TimeStatus::make(false, false, false), 0};
    out.dop = {};
    out.sat_info.num_sats = 0;
    out.sat_info.reserved = sat_info_keep;
    out.raw_meas.num_sats = 0;
    return;
  }
  const bool has_time = fix->fix != GnssFixType::kNoFix;
  const bool has_pos = fix->fix >= GnssFixType::k2D;
  const std::uint64_t gps_ns = gpsNsFromUnix(start_unix, fix->time);
  constexpr std::uint64_t kWeekNs = 604'800ull * 1'000'000'000ull;
  out.tow_ns = has_time ? gps_ns % kWeekNs : 0;
  out.week = has_time ? static_cast<std::uint16_t>(gps_ns / kWeekNs) : 0;
  out.utc = has_time ? utcFromUnixNs(static_cast<std::int64_t>(gps_ns) + (kGpsEpochUnix - kGpsUtcLeapSeconds) * 1'000'000'000ll) : protocol::binary::TimeUtc{};
  out.time_info = {TimeStatus::make(has_time, has_time, has_time), static_cast<std::int8_t>(kGpsUtcLeapSeconds)};
  out.fix = static_cast<GnssFix>(fix->fix);
  out.num_sats = static_cast<std::uint8_t>(std::clamp(fix->num_sats, 0, 255));
  const Eigen::Vector3d lla(fix->latitude, fix->longitude, fix->height);
  out.pos_lla = has_pos ? Eigen::Vector3d(lla(0) / kDeg, lla(1) / kDeg, lla(2)) : Eigen::Vector3d::Zero();
  out.pos_ecef = has_pos ? nav::ecefFromLla(lla) : Eigen::Vector3d::Zero();
  out.vel_ned = has_pos ? f3(fix->velocity_ned) : Eigen::Vector3f::Zero();
  out.vel_ecef = has_pos ? f3(nav::rotationNedToEcef(lla(0), lla(1)) * fix->velocity_ned) : Eigen::Vector3f::Zero();
  out.pos_u = f3(fix->position_sigma_ned);
  out.vel_u = static_cast<float>(fix->speed_sigma);
  out.time_u = static_cast<float>(fix->time_sigma);

  // DOP from the number of satellites: about HDOP 0.9, VDOP 1.4 with 12 used.
  const double n = std::max(fix->num_sats, 4);
  const double k = std::sqrt(12.0 / n);
  auto& d = out.dop;
  d.hdop = static_cast<float>(0.9 * k);
  d.vdop = static_cast<float>(1.4 * k);
  d.ndop = static_cast<float>(0.65 * k);
  d.edop = static_cast<float>(0.62 * k);
  d.tdop = static_cast<float>(0.8 * k);
  d.pdop = std::sqrt(d.hdop * d.hdop + d.vdop * d.vdop);
  d.gdop = std::sqrt(d.pdop * d.pdop + d.tdop * d.tdop);

  // Satellites spread in azimuth, slowly moving (a GPS orbit is ~12 h), C/N0 from elevation.
  const int used = has_pos ? out.num_sats : 0;
  const int listed = std::min(used + 2, static_cast<int>(protocol::binary::kMaxSatellites));
  for (int i = 0; i < listed; ++i) {
    SatInfoElement& s = out.sat_info.sats[static_cast<std::size_t>(i)];
    const bool in_use = i < used;
    const double phase = fix->time / 43082.0 * 360.0;
    const double az = std::fmod(i * 137.5 + phase + 360.0, 360.0);
    const double el = in_use ? 15.0 + std::fmod(i * 23.0 + phase * 0.25, 70.0) : 3.0 + i % 5;
    s.sys = static_cast<std::int8_t>(i % 3 == 2 ? 6 : 0);  // GPS and GLONASS
    s.sv_id = static_cast<std::uint8_t>(s.sys == 0 ? 1 + (i * 7) % 32 : 1 + (i * 5) % 24);
    s.flags = static_cast<std::uint8_t>(SatInfoElement::kHealthy | SatInfoElement::kAlmanac |
                                        SatInfoElement::kEphemeris | SatInfoElement::kAzimuthElevationValid |
                                        (in_use ? SatInfoElement::kUsedForNavigation : 0));
    s.cno = static_cast<std::uint8_t>(std::lround(30.0 + 18.0 * std::sin(el * kDeg)));
    s.qi = static_cast<std::uint8_t>(in_use ? 7 : 4);
    s.el = static_cast<std::int8_t>(std::lround(el));
    s.az = static_cast<std::int16_t>(std::lround(az));
  }
  out.sat_info.num_sats = static_cast<std::uint8_t>(listed);
  out.raw_meas.num_sats = 0;
  out.raw_meas.tow = static_cast<double>(out.tow_ns) * 1e-9;
  out.raw_meas.week = out.week;
}

}  // namespace vn::sim
