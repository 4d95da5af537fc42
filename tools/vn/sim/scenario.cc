#include "vn/sim/scenario.h"

#include <cmath>

#include "vn/nav/gravity.h"
#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"
#include "vn/sim/baro_model.h"

namespace vn::sim {
namespace {

constexpr double kDeg = 0.017453292519943295;

// d(lat, lon, h)/dt on the ellipsoid.
Eigen::Vector3d positionRate(const Eigen::Vector3d& lla, const Eigen::Vector3d& v_n) {
  const double r_m = vn::nav::meridianRadius(lla.x()) + lla.z();
  const double r_n = vn::nav::primeVerticalRadius(lla.x()) + lla.z();
  return {v_n.x() / r_m, v_n.y() / (r_n * std::cos(lla.x())), -v_n.z()};
}

Eigen::Quaterniond nedToEcef(const Eigen::Vector3d& lla) {
  // quaternionFromDcm(M) is the quaternion whose rotation matrix is M^T.
  return vn::nav::quaternionFromDcm(vn::nav::rotationNedToEcef(lla.x(), lla.y()).transpose());
}

// f_n = dv/dt + (2 w_ie + w_en) x v - g.
Eigen::Vector3d specificForceNed(const Eigen::Vector3d& lla, const MotionSample& m) {
  const Eigen::Vector3d w_ie = vn::nav::earthRateNed(lla.x());
  const Eigen::Vector3d w_en = vn::nav::transportRateNed(lla.x(), lla.z(), m.velocity_ned);
  return m.acceleration_ned + (2.0 * w_ie + w_en).cross(m.velocity_ned) -
         vn::nav::gravityNed(lla.x(), lla.z());
}

// C_ie(t0)^T C_ie(t0 + tau): the earth's rotation about its axis wrt
// inertial space over tau seconds.
Eigen::Quaterniond earthRotation(double tau) {
  return vn::nav::quaternionFromRotationVector(
      Eigen::Vector3d(0.0, 0.0, vn::nav::wgs84::kOmegaIe * tau));
}

}  // namespace

void attitudeFromEuler(double yaw, double pitch, double roll, double yaw_rate, double pitch_rate,
                       double roll_rate, Eigen::Quaterniond& q_nb, Eigen::Vector3d& w_nb_b) {
  q_nb = vn::nav::quaternionFromYpr(Eigen::Vector3d(yaw, pitch, roll));
  const double sr = std::sin(roll), cr = std::cos(roll);
  const double sp = std::sin(pitch), cp = std::cos(pitch);
  w_nb_b = {roll_rate - yaw_rate * sp, pitch_rate * cr + yaw_rate * sr * cp,
            -pitch_rate * sr + yaw_rate * cr * cp};
}

Status validate(const ScenarioOptions& o) {
  if (!(std::abs(o.latitude_deg) <= 89.0)) {
    return Status::Error("scenario latitude: must be within +-89 deg (NED is singular at the poles)");
  }
  if (!(std::abs(o.longitude_deg) <= 180.0)) return Status::Error("scenario longitude: must be within +-180 deg");
  if (!(o.height > -1000.0 && o.height < 30000.0)) {
    return Status::Error("scenario height: must be -1000 to 30000 m");
  }
  if (!(o.duration > 0.0)) return Status::Error("scenario duration: must be > 0 s");
  if (!(o.imu_rate > 0.0)) return Status::Error("scenario imu_rate: must be > 0 Hz (VN-200: 800)");
  if (o.substeps < 1 || o.substeps > 64) return Status::Error("scenario substeps: must be 1 to 64");
  if (!(o.field_update_interval > 0.0)) return Status::Error("scenario field_update_interval: must be > 0 s");
  if (!(o.warmup_time > 0.0)) return Status::Error("scenario warmup_time: must be > 0 s");
  return Status::Ok();
}

Result<TruthGenerator> TruthGenerator::create(std::shared_ptr<const Motion> motion,
                                              const ScenarioOptions& options, Environment environment) {
  if (!motion) return Status::Error("TruthGenerator: no motion given");
  if (Status s = validate(options); !s.ok()) return s;
  return TruthGenerator(std::move(motion), options, std::move(environment));
}

TruthGenerator::TruthGenerator(std::shared_ptr<const Motion> motion, const ScenarioOptions& options,
                               Environment environment)
    : motion_(std::move(motion)),
      options_(options),
      environment_(std::move(environment)),
      dt_(1.0 / options.imu_rate),
      lla_(options.latitude_deg * kDeg, options.longitude_deg * kDeg,
           options.height - motion_->startOffsetDown()) {
  motion_now_ = motion_->at(0.0);
  updateFields(0.0, lla_);
  fillTruth(0.0, lla_, motion_now_, current_.truth);
  current_.increment = ImuIncrement{};
}

bool TruthGenerator::done() const {
  return static_cast<double>(index_) * dt_ >= options_.duration - 0.5 * dt_;
}

void TruthGenerator::updateFields(double t, const Eigen::Vector3d& lla) {
  if (t + 1e-12 < next_field_update_) return;
  next_field_update_ = t + options_.field_update_interval;
  if (environment_.geoid_undulation) undulation_ = environment_.geoid_undulation(lla.x(), lla.y());
  if (environment_.magnetic_field_ned) {
    const double year = options_.decimal_year + t / (365.25 * 86400.0);
    mag_ned_ = environment_.magnetic_field_ned(lla.x(), lla.y(), lla.z(), year);
  }
}

void TruthGenerator::fillTruth(double t, const Eigen::Vector3d& lla, const MotionSample& m,
                               TruthState& out) {
  out.time = t;
  out.valid = true;
  out.latitude = lla.x();
  out.longitude = lla.y();
  out.height = lla.z();
  out.velocity_ned = m.velocity_ned;
  out.acceleration_ned = m.acceleration_ned;
  out.q_nb = m.q_nb;
  out.w_nb_b = m.w_nb_b;
  const Eigen::Matrix3d c_bn = m.q_nb.toRotationMatrix().transpose();
  const Eigen::Vector3d w_ie = vn::nav::earthRateNed(lla.x());
  const Eigen::Vector3d w_en = vn::nav::transportRateNed(lla.x(), lla.z(), m.velocity_ned);
  out.gravity_ned = vn::nav::gravityNed(lla.x(), lla.z());
  const Eigen::Vector3d f_n = m.acceleration_ned + (2.0 * w_ie + w_en).cross(m.velocity_ned) - out.gravity_ned;
  out.f_b = c_bn * f_n;
  out.w_ib_b = m.w_nb_b + c_bn * (w_ie + w_en);
  out.heave = m.heave;
  out.heave_rate = m.heave_rate;
  out.mag_ned = mag_ned_;
  out.mag_body = c_bn * mag_ned_;
  out.msl_height = lla.z() - undulation_;
  out.pressure = standardAtmospherePressure(out.msl_height);
  out.temperature = options_.start_temperature +
                    options_.warmup_rise * (1.0 - std::exp(-t / options_.warmup_time));
}

const TruthSample& TruthGenerator::step() {
  const double t0 = static_cast<double>(index_) * dt_;
  const double t1 = static_cast<double>(index_ + 1) * dt_;
  const int n = options_.substeps;
  const double h = (t1 - t0) / n;

  const Eigen::Quaterniond q_ne0 = nedToEcef(lla_);
  const Eigen::Quaterniond q_bn0 = motion_now_.q_nb.conjugate();
  // The integrand of delta_v: specific force at tau resolved in the body frame at t0,
  // C_b0n0 C_n0e C_e(t0)e(tau) C_ne(tau) f_n(tau); the earth's rotation between
  // t0 and tau enters through C_ie.
  auto integrand = [&](double tau, const Eigen::Vector3d& lla, const MotionSample& m) {
    const Eigen::Quaterniond q = q_bn0 * q_ne0.conjugate() * earthRotation(tau - t0) * nedToEcef(lla);
    return Eigen::Vector3d(q * specificForceNed(lla, m));
  };

  Eigen::Vector3d p_a = lla_;
  MotionSample m_a = motion_now_;
  Eigen::Vector3d g_a = integrand(t0, p_a, m_a);
  Eigen::Vector3d delta_v = Eigen::Vector3d::Zero();
  for (int j = 0; j < n; ++j) {
    const double ta = t0 + j * h;
    const double tb = (j + 1 == n) ? t1 : ta + h;
    const MotionSample m_m = motion_->at(ta + 0.5 * h);
    const MotionSample m_b = motion_->at(tb);
    // RK4 for the position: velocity is known at any time, position enters via the radii.
    const Eigen::Vector3d k1 = positionRate(p_a, m_a.velocity_ned);
    const Eigen::Vector3d k2 = positionRate(p_a + 0.5 * h * k1, m_m.velocity_ned);
    const Eigen::Vector3d k3 = positionRate(p_a + 0.5 * h * k2, m_m.velocity_ned);
    const Eigen::Vector3d k4 = positionRate(p_a + h * k3, m_b.velocity_ned);
    const Eigen::Vector3d p_b = p_a + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    // Midpoint position by cubic Hermite interpolation (only gravity and the
    // Coriolis terms depend on it, weakly).
    const Eigen::Vector3d p_m = 0.5 * (p_a + p_b) + h / 8.0 * (k1 - positionRate(p_b, m_b.velocity_ned));
    const Eigen::Vector3d g_m = integrand(ta + 0.5 * h, p_m, m_m);
    const Eigen::Vector3d g_b = integrand(tb, p_b, m_b);
    delta_v += h / 6.0 * (g_a + 4.0 * g_m + g_b);
    p_a = p_b;
    m_a = m_b;
    g_a = g_b;
  }

  // delta_theta: the exact attitude change wrt inertial space,
  // C_b0b1 = C_b0n0 C_n0e C_e0e1 C_ne1 C_nb1.
  const Eigen::Quaterniond q_b0b1 =
      q_bn0 * q_ne0.conjugate() * earthRotation(t1 - t0) * nedToEcef(p_a) * m_a.q_nb;

  ++index_;
  lla_ = p_a;
  motion_now_ = m_a;
  updateFields(t1, lla_);
  fillTruth(t1, lla_, motion_now_, current_.truth);
  current_.increment.delta_theta = vn::nav::rotationVectorFromQuaternion(q_b0b1.normalized());
  current_.increment.delta_v = delta_v;
  current_.increment.dt = t1 - t0;
  return current_;
}

}  // namespace vn::sim
