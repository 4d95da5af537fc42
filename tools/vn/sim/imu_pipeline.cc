#include "vn/sim/imu_pipeline.h"

#include <algorithm>

namespace vn::sim {

Compensation compensationFromRegister(const protocol::RegisterValue& value) {
  Compensation c;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.C(r, k) = value.real(static_cast<std::size_t>(3 * r + k));
  for (int i = 0; i < 3; ++i) c.B(i) = value.real(static_cast<std::size_t>(9 + i));
  return c;
}

void setCompensationRegister(const Compensation& c, protocol::RegisterValue& value) {
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) value.setReal(static_cast<std::size_t>(3 * r + k), c.C(r, k));
  for (int i = 0; i < 3; ++i) value.setReal(static_cast<std::size_t>(9 + i), c.B(i));
}

Eigen::Matrix3d rotationFromRegister(const protocol::RegisterValue& value) {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) R(r, k) = value.real(static_cast<std::size_t>(3 * r + k));
  return R;
}

ImuFilterConfig imuFilterConfigFromRegister(const protocol::RegisterValue& v) {
  auto setting = [&](std::size_t window_field, std::size_t mode_field) {
    FilterSetting s;
    s.window = static_cast<int>(v.integer(window_field));
    const std::int64_t mode = v.integer(mode_field);
    s.mode = mode >= 0 && mode <= 3 ? static_cast<FilterMode>(mode) : FilterMode::kNone;
    return s;
  };
  // Field order of register 85: five window sizes, then five modes.
  return {setting(0, 5), setting(1, 6), setting(2, 7), setting(3, 8), setting(4, 9)};
}

void ImuPipeline::reset(const protocol::RegisterValue& reference_frame_rotation) {
  rotation_ = rotationFromRegister(reference_frame_rotation);
  configured_ = false;
}

void ImuPipeline::configure(const ImuFilterConfig& f) {
  uncomp_mag_.configure(f.mag.window);
  mag_.configure(f.mag.window);
  uncomp_accel_.configure(f.accel.window);
  accel_.configure(f.accel.window);
  uncomp_gyro_.configure(f.gyro.window);
  gyro_.configure(f.gyro.window);
  temperature_.configure(f.temperature.window);
  pressure_.configure(f.pressure.window);
  config_ = f;
  configured_ = true;
}

namespace {
bool sameWindows(const ImuFilterConfig& a, const ImuFilterConfig& b) {
  return a.mag.window == b.mag.window && a.accel.window == b.accel.window && a.gyro.window == b.gyro.window &&
         a.temperature.window == b.temperature.window && a.pressure.window == b.pressure.window;
}
}  // namespace

void ImuPipeline::step(const ImuSample& in, const Compensation& mag_comp, const Compensation& accel_comp,
                       const Compensation& gyro_comp, const ImuFilterConfig& filtering,
                       const DynamicCalibration& dynamic, ImuPipelineOutput& out) {
  if (!configured_ || !sameWindows(filtering, config_)) configure(filtering);
  config_ = filtering;  // modes apply at once; windows restart only when they change
  const Eigen::Matrix3d& R = rotation_;

  // Static calibration only (UncompAccel / UncompGyro), rotated into the user body frame.
  const Eigen::Vector3d raw_accel = R * in.imu.accel;
  const Eigen::Vector3d raw_gyro = R * in.imu.gyro;
  // User compensation, then the rotation: what the onboard filters see.
  out.nav_mag = R * mag_comp.apply(in.mag);
  out.nav_accel = R * accel_comp.apply(in.imu.accel);
  out.nav_gyro = R * gyro_comp.apply(in.imu.gyro);
  // Increments: the bias of a rate integrates to B dt over the step.
  out.dt = in.imu.dt;
  out.delta_theta = R * (gyro_comp.C * (in.imu.delta_theta - gyro_comp.B * in.imu.dt));
  out.delta_v = R * (accel_comp.C * (in.imu.delta_v - accel_comp.B * in.imu.dt));

  const Eigen::Vector3d mag = dynamic.apply_hsi ? dynamic.hsi.apply(out.nav_mag) : out.nav_mag;
  const Eigen::Vector3d accel = out.nav_accel - dynamic.accel_bias;
  const Eigen::Vector3d gyro = out.nav_gyro - dynamic.gyro_bias;

  // Every filter sees every sample so switching a mode on gives a full window at once.
  const Eigen::Vector3d f_uncomp_mag = uncomp_mag_.add(out.nav_mag);
  const Eigen::Vector3d f_uncomp_accel = uncomp_accel_.add(raw_accel);
  const Eigen::Vector3d f_uncomp_gyro = uncomp_gyro_.add(raw_gyro);
  const Eigen::Vector3d f_mag = mag_.add(mag);
  const Eigen::Vector3d f_accel = accel_.add(accel);
  const Eigen::Vector3d f_gyro = gyro_.add(gyro);
  const double f_temperature = temperature_.add(Eigen::Matrix<double, 1, 1>(in.temperature))(0);
  const double f_pressure = pressure_.add(Eigen::Matrix<double, 1, 1>(in.pressure))(0);

  const ImuFilterConfig& f = filtering;
  out.uncomp_mag = f.mag.filtersUncompensated() ? f_uncomp_mag : out.nav_mag;
  out.uncomp_accel = f.accel.filtersUncompensated() ? f_uncomp_accel : raw_accel;
  out.uncomp_gyro = f.gyro.filtersUncompensated() ? f_uncomp_gyro : raw_gyro;
  out.mag = f.mag.filtersCompensated() ? f_mag : mag;
  out.accel = f.accel.filtersCompensated() ? f_accel : accel;
  out.gyro = f.gyro.filtersCompensated() ? f_gyro : gyro;
  // Temperature and pressure have a single output: any mode but 0 filters it.
  out.temperature = f.temperature.mode != FilterMode::kNone ? f_temperature : in.temperature;
  out.pressure = f.pressure.mode != FilterMode::kNone ? f_pressure : in.pressure;
}

}  // namespace vn::sim
