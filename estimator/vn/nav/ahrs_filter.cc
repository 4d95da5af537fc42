#include "vn/nav/ahrs_filter.h"

#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "vn/nav/option_yaml.h"
#include "vn/nav/rotations.h"

namespace vn::nav {
namespace {

// Allan deviation peak of a unit Gauss-Markov process: max over x = tau / T of
// sqrt((2x - 3 + 4 e^-x - e^-2x) / x^2), at x = 1.8926.
constexpr double kGaussMarkovAllanPeak = 0.617364;

constexpr double kPi = 3.141592653589793;
// Gauss; the earth's field is below 0.7 G everywhere.
constexpr double kMaxReferenceField = 10.0;

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

Status validate(const AdaptiveNoiseOptions& o, const std::string& path) {
  if (!(o.base_sigma > 0.0) || !std::isfinite(o.base_sigma))
    return Status::Error(path + ".base_sigma must be a finite number > 0");
  if (!(o.adaptive_gain >= 0.0) || !std::isfinite(o.adaptive_gain))
    return Status::Error(path + ".adaptive_gain must be >= 0 (0 keeps the noise fixed)");
  if (!(o.threshold >= 0.0) || !std::isfinite(o.threshold))
    return Status::Error(path + ".threshold must be >= 0");
  if (!(o.attack_time >= 0.0) || !(o.time_constant >= 0.0))
    return Status::Error(path + ".attack_time and .time_constant must be >= 0 s");
  if (!(o.max_scale >= 1.0) || !std::isfinite(o.max_scale))
    return Status::Error(path + ".max_scale must be a finite number >= 1");
  if (!(o.rejection_scale >= 1.0) || !std::isfinite(o.rejection_scale))
    return Status::Error(path + ".rejection_scale must be a finite number >= 1");
  if (!(o.max_rejection_time >= 0.0) || !std::isfinite(o.max_rejection_time))
    return Status::Error(path + ".max_rejection_time must be >= 0 s (0: never)");
  return Status::Ok();
}

Status readAdaptive(const YAML::Node& node, const std::string& path, AdaptiveNoiseOptions& o) {
  return readNumberMap(node, path,
                       {{"base_sigma", &o.base_sigma, 1e-12, 1e6},
                        {"adaptive_gain", &o.adaptive_gain, 0.0, 1e6},
                        {"threshold", &o.threshold, 0.0, 1e6},
                        {"attack_time", &o.attack_time, 0.0, 1e4},
                        {"time_constant", &o.time_constant, 0.0, 1e4},
                        {"max_scale", &o.max_scale, 1.0, 1e12},
                        {"rejection_scale", &o.rejection_scale, 1.0, 1e12},
                        {"max_rejection_time", &o.max_rejection_time, 0.0, 1e6}});
}

// Positive definite and finite (a covariance a caller hands over).
bool isCovariance(const Eigen::Matrix3d& c) {
  if (!c.allFinite()) return false;
  if ((c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + c.cwiseAbs().maxCoeff())) return false;
  Eigen::LLT<Eigen::Matrix3d> llt(c);
  return llt.info() == Eigen::Success;
}

}  // namespace

Result<AhrsOptions> ahrsOptionsFromYaml(const YAML::Node& node) {
  AhrsOptions o;
  const std::string path = "ahrs";
  if (Status s = readNumberMap(node, path,
                               {{"gyro_noise_density", &o.gyro_noise_density, 0.0, 1.0},
                                {"gyro_bias_instability", &o.gyro_bias_instability, 0.0, 1.0},
                                {"gyro_bias_correlation_time", &o.gyro_bias_correlation_time, 1e-3, 1e9},
                                {"initial_gyro_bias_sigma", &o.initial_gyro_bias_sigma, 1e-9, 1.0},
                                {"initial_tilt_sigma", &o.initial_tilt_sigma, 1e-6, 3.2},
                                {"initial_heading_sigma", &o.initial_heading_sigma, 1e-6, 3.2},
                                {"min_horizontal_field", &o.min_horizontal_field, 0.0, 10.0},
                                {"max_accel_norm_error", &o.max_accel_norm_error, 0.0, 10.0}},
                               {"accel", "mag"});
      !s.ok())
    return s;
  if (Status s = readAdaptive(childNode(node, "accel"), path + ".accel", o.accel); !s.ok()) return s;
  if (Status s = readAdaptive(childNode(node, "mag"), path + ".mag", o.mag); !s.ok()) return s;
  if (Status s = validate(o); !s.ok()) return s;
  return o;
}

Status validate(const AhrsOptions& o) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto nonNegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!nonNegative(o.gyro_noise_density)) return Status::Error("ahrs.gyro_noise_density must be >= 0 rad/s/sqrt(Hz)");
  if (!nonNegative(o.gyro_bias_instability)) return Status::Error("ahrs.gyro_bias_instability must be >= 0 rad/s");
  if (!positive(o.gyro_bias_correlation_time)) return Status::Error("ahrs.gyro_bias_correlation_time must be > 0 s");
  if (!positive(o.initial_gyro_bias_sigma)) return Status::Error("ahrs.initial_gyro_bias_sigma must be > 0 rad/s");
  if (!positive(o.initial_tilt_sigma)) return Status::Error("ahrs.initial_tilt_sigma must be > 0 rad");
  if (!positive(o.initial_heading_sigma)) return Status::Error("ahrs.initial_heading_sigma must be > 0 rad");
  if (!nonNegative(o.min_horizontal_field)) return Status::Error("ahrs.min_horizontal_field must be >= 0 Gauss");
  if (!nonNegative(o.max_accel_norm_error)) return Status::Error("ahrs.max_accel_norm_error must be >= 0 (a fraction of g)");
  if (Status s = validate(o.accel, "ahrs.accel"); !s.ok()) return s;
  return validate(o.mag, "ahrs.mag");
}

AhrsFilter::AhrsFilter(const AhrsOptions& options)
    : options_(options), accel_noise_(options.accel), mag_noise_(options.mag) {}

Status AhrsFilter::initialize(const Eigen::Vector3d& f_b, const Eigen::Vector3d& mag_b,
                              const Eigen::Vector3d& mag_ref_n) {
  if (!finite(f_b) || f_b.norm() < 1e-3)
    return Status::Error("AHRS initialisation: the specific force must be finite and non-zero (about g at rest)");
  if (!finite(mag_b) || mag_b.norm() <= 0.0)
    return Status::Error("AHRS initialisation: the magnetometer vector must be finite and non-zero");
  if (!finite(mag_ref_n) || mag_ref_n.head<2>().norm() <= 1e-6 * mag_ref_n.norm() ||
      mag_ref_n.head<2>().norm() <= 0.0)
    return Status::Error("AHRS initialisation: the reference field must be finite with a horizontal component");
  const double roll = std::atan2(-f_b.y(), -f_b.z());
  const double pitch = std::atan2(f_b.x(), std::hypot(f_b.y(), f_b.z()));
  // The measured field levelled with roll and pitch: its horizontal direction
  // differs from the reference's by the heading.
  const Eigen::Vector3d levelled = quaternionFromYpr(Eigen::Vector3d(0.0, pitch, roll)) * mag_b;
  if (levelled.head<2>().norm() <= 1e-6 * levelled.norm())
    return Status::Error("AHRS initialisation: the magnetometer is parallel to gravity, so it gives no heading");
  const double yaw = wrapPi(std::atan2(mag_ref_n.y(), mag_ref_n.x()) - std::atan2(levelled.y(), levelled.x()));
  q_nb_ = quaternionFromYpr(Eigen::Vector3d(yaw, pitch, roll));
  gyro_bias_.setZero();
  P_.setZero();
  const double t2 = options_.initial_tilt_sigma * options_.initial_tilt_sigma;
  P_.diagonal() << t2, t2, options_.initial_heading_sigma * options_.initial_heading_sigma,
      Eigen::Vector3d::Constant(options_.initial_gyro_bias_sigma * options_.initial_gyro_bias_sigma);
  accel_noise_.reset();
  mag_noise_.reset();
  time_since_accel_ = time_since_mag_ = 0.0;
  initialized_ = true;
  return Status::Ok();
}

void AhrsFilter::initialize(const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& gyro_bias,
                            const Eigen::Matrix3d& attitude_cov) {
  const double n = q_nb.norm();
  q_nb_ = (q_nb.coeffs().allFinite() && n > 1e-9) ? Eigen::Quaterniond(q_nb.coeffs() / n)
                                                   : Eigen::Quaterniond::Identity();
  gyro_bias_ = finite(gyro_bias) ? gyro_bias : Eigen::Vector3d::Zero();
  P_.setZero();
  if (isCovariance(attitude_cov)) {
    P_.topLeftCorner<3, 3>() = 0.5 * (attitude_cov + attitude_cov.transpose());
  } else {
    const double t2 = options_.initial_tilt_sigma * options_.initial_tilt_sigma;
    P_.topLeftCorner<3, 3>().diagonal() << t2, t2, options_.initial_heading_sigma * options_.initial_heading_sigma;
  }
  P_.bottomRightCorner<3, 3>().diagonal().setConstant(options_.initial_gyro_bias_sigma *
                                                      options_.initial_gyro_bias_sigma);
  accel_noise_.reset();
  mag_noise_.reset();
  time_since_accel_ = time_since_mag_ = 0.0;
  initialized_ = true;
}

void AhrsFilter::setNavigationFrameRate(const Eigen::Vector3d& w_in_n) {
  if (finite(w_in_n) && w_in_n.norm() < 1.0) w_in_n_ = w_in_n;
}

void AhrsFilter::propagate(const Eigen::Vector3d& delta_theta, double dt) {
  if (!initialized_ || !finite(delta_theta) || !std::isfinite(dt) || dt <= 0.0 || dt > 1.0) return;
  if (delta_theta.norm() > kPi) return;  // not a rotation of one IMU interval
  // Attitude: body increment minus the bias on the right, the navigation
  // frame's own rotation on the left.
  const Eigen::Vector3d dtheta = delta_theta - gyro_bias_ * dt;
  q_nb_ = quaternionFromRotationVector(-w_in_n_ * dt) * q_nb_ * quaternionFromRotationVector(dtheta);
  q_nb_.normalize();

  // Error dynamics: phi' = -w_in x phi - C_nb (db + n_g),  db' = -db / tau + w_b.
  const Eigen::Matrix3d C_nb = q_nb_.toRotationMatrix();
  Matrix6 F = Matrix6::Identity();
  F.topLeftCorner<3, 3>() -= skew(w_in_n_ * dt);
  F.topRightCorner<3, 3>() = -C_nb * dt;
  F.bottomRightCorner<3, 3>() *= std::exp(-dt / options_.gyro_bias_correlation_time);
  const double q_angle = options_.gyro_noise_density * options_.gyro_noise_density * dt;
  const double sigma_bias = options_.gyro_bias_instability / kGaussMarkovAllanPeak;
  const double q_bias = 2.0 * sigma_bias * sigma_bias / options_.gyro_bias_correlation_time * dt;
  P_ = F * P_ * F.transpose();
  P_.diagonal().head<3>().array() += q_angle;
  P_.diagonal().tail<3>().array() += q_bias;
  keepCovarianceSane();
  time_since_accel_ += dt;
  time_since_mag_ += dt;
}

void AhrsFilter::updateAccel(const Eigen::Vector3d& f_b, double gravity) {
  if (!initialized_ || known_accel_disturbance_) return;
  if (!finite(f_b) || !std::isfinite(gravity) || gravity < 1.0 || gravity > 50.0) return;
  const double dt = time_since_accel_;
  time_since_accel_ = 0.0;
  if (std::abs(f_b.norm() - gravity) > options_.max_accel_norm_error * gravity) {
    // Far from 1 g: certainly not gravity.  Count it as a disturbance so the
    // accelerometer stays tuned out for a while afterwards.
    accel_noise_.update(1e6, dt);
    return;
  }
  const Eigen::Matrix3d C_bn = q_nb_.conjugate().toRotationMatrix();
  const Eigen::Vector3d g_f(0.0, 0.0, -gravity);  // specific force of rest, NED
  const Eigen::Vector3d r = f_b - C_bn * g_f;
  // C_bn_true = C_bn (I - [phi]x), so f = C_bn g_f + C_bn [g_f]x phi.
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.leftCols<3>() = C_bn * skew(g_f);
  const double sigma2 = options_.accel.base_sigma * options_.accel.base_sigma;
  const Eigen::Matrix3d S0 = H * P_ * H.transpose() + sigma2 * Eigen::Matrix3d::Identity();
  const Eigen::LDLT<Eigen::Matrix3d> S0_ldlt(S0);
  const double e = r.dot(S0_ldlt.solve(r)) / 3.0;
  const double scale = accel_noise_.update(e, dt);
  if (accel_noise_.rejectedTooLong()) {
    reopenAttitude(0, 2, options_.initial_tilt_sigma);
    accel_noise_.reset();
    return;
  }

  const Eigen::Matrix3d R = scale * sigma2 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d S = H * P_ * H.transpose() + R;
  const Eigen::Matrix<double, 6, 3> PHt = P_ * H.transpose();
  const Eigen::Matrix<double, 6, 3> K = S.ldlt().solve(PHt.transpose()).transpose();
  if (!K.allFinite()) return;
  const Matrix6 IKH = Matrix6::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  correct(K * r);
  keepCovarianceSane();
}

void AhrsFilter::updateMag(const Eigen::Vector3d& mag_b, const Eigen::Vector3d& mag_ref_n) {
  if (!initialized_ || known_mag_disturbance_) return;
  if (!finite(mag_b) || !finite(mag_ref_n)) return;
  const double reference = mag_ref_n.norm();
  const double horizontal_ref = mag_ref_n.head<2>().norm();
  if (!(reference <= kMaxReferenceField) || !(horizontal_ref >= options_.min_horizontal_field) ||
      horizontal_ref <= 0.0)
    return;
  const double dt = time_since_mag_;
  time_since_mag_ = 0.0;
  const double ratio = mag_b.norm() / reference;
  if (!(ratio >= 0.1 && ratio <= 10.0)) {
    mag_noise_.update(1e6, dt);  // nothing like the earth's field: disturbed
    return;
  }

  // Statistics from the whole field vector: a disturbance changes magnitude
  // and dip, which no attitude explains.
  const Eigen::Matrix3d C_bn = q_nb_.conjugate().toRotationMatrix();
  const Eigen::Vector3d r = mag_b - C_bn * mag_ref_n;
  const Eigen::Matrix3d H_phi = C_bn * skew(mag_ref_n);
  const double sigma2 = options_.mag.base_sigma * options_.mag.base_sigma;
  const Eigen::Matrix3d S0 =
      H_phi * P_.topLeftCorner<3, 3>() * H_phi.transpose() + sigma2 * Eigen::Matrix3d::Identity();
  const double e = r.dot(S0.ldlt().solve(r)) / 3.0;
  const double scale = mag_noise_.update(e, dt);
  if (mag_noise_.rejectedTooLong()) {
    reopenAttitude(2, 1, options_.initial_heading_sigma);
    mag_noise_.reset();
    return;
  }

  // Heading only: the horizontal direction of the field in NED with the
  // estimated tilt, against the reference's.  A rotation phi about down turns
  // it by phi_z, so H = e_z.
  const Eigen::Vector3d m_n = C_bn.transpose() * mag_b;
  if (m_n.head<2>().norm() <= 1e-3 * horizontal_ref) return;
  const double y = wrapPi(std::atan2(mag_ref_n.y(), mag_ref_n.x()) - std::atan2(m_n.y(), m_n.x()));
  const double sigma_heading = options_.mag.base_sigma / horizontal_ref;
  const double R = scale * sigma_heading * sigma_heading;
  const double S = P_(2, 2) + R;
  if (!(S > 0.0) || !std::isfinite(S)) return;
  Vector6 K = P_.col(2) / S;
  // No gain on roll and pitch, and on the gyro bias only along the down axis
  // (the bias that turns the heading): the magnetometer must never tilt the
  // attitude, not even later through a corrupted bias.
  K(0) = 0.0;
  K(1) = 0.0;
  const Eigen::Vector3d down_b = C_bn.col(2);
  K.tail<3>() = down_b * down_b.dot(K.tail<3>());
  Matrix6 IKH = Matrix6::Identity();
  IKH.col(2) -= K;
  P_ = IKH * P_ * IKH.transpose() + R * K * K.transpose();
  correct(K * y);
  keepCovarianceSane();
}

void AhrsFilter::reopenAttitude(int first, int count, double sigma) {
  // The gyro bias drove the attitude away unnoticed, so it is suspect too.
  P_.middleRows(first, count).setZero();
  P_.middleCols(first, count).setZero();
  P_.bottomRows<3>().setZero();
  P_.rightCols<3>().setZero();
  for (int i = first; i < first + count; ++i) P_(i, i) = sigma * sigma;
  P_.diagonal().tail<3>().setConstant(options_.initial_gyro_bias_sigma * options_.initial_gyro_bias_sigma);
}

void AhrsFilter::correct(const Vector6& dx) {
  if (!dx.allFinite()) return;
  q_nb_ = quaternionFromRotationVector(dx.head<3>()) * q_nb_;
  q_nb_.normalize();
  gyro_bias_ += dx.tail<3>();
}

void AhrsFilter::keepCovarianceSane() {
  // Through a temporary: P_ + P_.transpose() written into P_ aliases.
  const Matrix6 symmetric = 0.5 * (P_ + P_.transpose());
  P_ = symmetric;
  if (!P_.allFinite() || (P_.diagonal().array() <= 0.0).any()) {
    // Cannot happen with finite inputs; if it does, restart the uncertainty
    // rather than propagate garbage.
    P_.setZero();
    const double t2 = options_.initial_tilt_sigma * options_.initial_tilt_sigma;
    P_.diagonal() << t2, t2, options_.initial_heading_sigma * options_.initial_heading_sigma,
        Eigen::Vector3d::Constant(options_.initial_gyro_bias_sigma * options_.initial_gyro_bias_sigma);
  }
}

}  // namespace vn::nav
