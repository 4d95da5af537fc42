#include "vn/sim/sim_truth.h"

#include "vn/nav/rotations.h"

namespace vn::sim {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

template <std::size_t N, typename V>
void copy(const V& v, std::array<double, N>& out) {
  for (std::size_t i = 0; i < N; ++i) out[i] = v(static_cast<Eigen::Index>(i));
}

void copyMatrix(const Eigen::Matrix3d& m, std::array<double, 9>& out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[static_cast<std::size_t>(3 * r + c)] = m(r, c);
  }
}

}  // namespace

void fillSimTruth(const TruthState& t, const ImuErrorModel* imu, const MagModel* mag,
                  const BaroModel* baro, const GnssModel* gnss, const GnssFix* last_fix,
                  SimTruthRecord& out) {
  out = SimTruthRecord{};
  out.time = t.time;
  out.valid = t.valid;
  if (t.valid) {
    out.latitude_deg = t.latitude * kRadToDeg;
    out.longitude_deg = t.longitude * kRadToDeg;
    out.height = t.height;
    out.msl_height = t.msl_height;
    copy(vn::nav::xyzwFromQuaternion(t.q_nb), out.quaternion);
    copy(vn::nav::yprToDegrees(vn::nav::yprFromQuaternion(t.q_nb)), out.ypr_deg);
    copyMatrix(vn::nav::dcmFromQuaternion(t.q_nb), out.dcm);
    copy(t.velocity_ned, out.velocity_ned);
    copy(t.acceleration_ned, out.acceleration_ned);
    copy(t.w_ib_b, out.angular_rate_body);
    copy(t.w_nb_b, out.angular_rate_nb_body);
    copy(t.f_b, out.specific_force_body);
    copy(t.gravity_ned, out.gravity_ned);
    out.heave = t.heave;
    out.heave_rate = t.heave_rate;
    copy(t.mag_ned, out.mag_ned);
    copy(t.mag_body, out.mag_body);
    out.pressure = t.pressure;
    out.temperature = t.temperature;
  }
  if (imu) {
    const ImuErrorState& s = imu->state();
    copy(s.gyro_bias, out.gyro_bias);
    copy(s.accel_bias, out.accel_bias);
    copyMatrix(s.gyro_scale_misalignment, out.gyro_scale_misalignment);
    copyMatrix(s.accel_scale_misalignment, out.accel_scale_misalignment);
    copyMatrix(s.gyro_g_sensitivity, out.gyro_g_sensitivity);
  }
  if (mag) {
    copy(mag->hardIron(), out.mag_hard_iron);
    copyMatrix(mag->softIron(), out.mag_soft_iron);
    copyMatrix(mag->compensationMatrix(), out.mag_compensation);
  }
  if (baro) out.baro_bias = baro->options().bias;
  if (gnss) {
    out.gnss_outage = gnss->inOutage(t.time);
    copy(gnss->positionError(), out.gnss_position_error_ned);
  }
  if (last_fix) copy(last_fix->velocity_error_ned, out.gnss_velocity_error_ned);
}

}  // namespace vn::sim
