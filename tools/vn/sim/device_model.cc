#include "vn/sim/device_model.h"

#include <algorithm>
#include <cmath>

#include "vn/nav/wgs84.h"

namespace vn::sim {
namespace {

constexpr double kDeg = 0.017453292519943295;

Eigen::Vector3d vec(const protocol::RegisterValue& v, std::size_t first) {
  return {v.real(first), v.real(first + 1), v.real(first + 2)};
}

template <typename V>
void setVec(protocol::RegisterValue& r, std::size_t first, const V& v) {
  for (int i = 0; i < 3; ++i) r.setReal(first + static_cast<std::size_t>(i), static_cast<double>(v(i)));
}

}  // namespace

DeviceModelOptions DeviceModelOptions::fromConfig(const SimConfig& config) {
  DeviceModelOptions o;
  o.start_decimal_year = config.scenario_options.decimal_year;
  o.soft_iron = config.mag.soft_iron;
  o.hard_iron = config.mag.hard_iron;
  o.nav.seed = config.scenario_options.seed;
  o.nav.use_navigator = config.onboard_navigator;
  o.nav.navigator.antenna_offset = config.gnss.antenna_offset;  // the device knows it from register 57
  o.nav.navigator.decimal_year = config.scenario_options.decimal_year;  // the WMM's date
  // The manual's INS status word has no AHRS mode: before the first fix the
  // INS is Not tracking (awaiting initialisation), then Aligning, then
  // Tracking.  The host navigator's AHRS fallback would hand its settled
  // attitude over at the first fix and skip Aligning (docs/manual-errata.md).
  o.nav.navigator.use_ahrs = false;
  return o;
}

Result<DeviceModelOptions> DeviceModelOptions::fromConfig(const SimConfig& config, const std::string& data_dir) {
  DeviceModelOptions o = fromConfig(config);
  if (!o.nav.use_navigator) return o;
  auto wmm = nav::MagneticModel::load(data_dir + "/wmm/WMM2025.COF");
  if (!wmm) return Status::Error("onboard navigator: " + wmm.message());
  o.nav.magnetic_model = std::make_shared<const nav::MagneticModel>(std::move(*wmm));
  return o;
}

DeviceModel::DeviceModel(const DeviceModelOptions& options, const RegisterFile& registers)
    : options_(options),
      start_unix_(unixTimeFromDecimalYear(options.start_decimal_year)),
      nav_(options.nav),
      time_(options.start_decimal_year) {
  reset(registers);
}

void DeviceModel::reset(const RegisterFile& registers) {
  pipeline_.reset(registers.get(26));
  const auto& sfb = registers.get(74);
  nav_.reset(vec(sfb, 0), vec(sfb, 3));
  time_.reset();
  last_fix_.reset();
  tick_ = -1;
  kmd_ = kad_ = false;
}

void DeviceModel::step(const PhysicsSample& sample, const RegisterFile& registers, DeviceSnapshot& snap) {
  ++tick_;
  const TruthState& truth = sample.truth.truth;
  // The geoid varies over kilometres, so the truth's value at the true
  // position serves for the estimated one (replay has none: 0).
  snap.geoid_undulation = truth.valid ? truth.height - truth.msl_height : 0.0;

  // --- IMU subsystem ---
  const Compensation mag_comp = compensationFromRegister(registers.get(23));
  const Compensation accel_comp = compensationFromRegister(registers.get(25));
  const Compensation gyro_comp = compensationFromRegister(registers.get(84));
  const ImuFilterConfig filtering = imuFilterConfigFromRegister(registers.get(85));
  const auto& hsi_reg = registers.get(44);
  HsiControl hsi{static_cast<int>(hsi_reg.integer(std::size_t{0})), static_cast<int>(hsi_reg.integer(std::size_t{1})),
                 static_cast<int>(hsi_reg.integer(std::size_t{2}))};
  DynamicCalibration dynamic{nav_.gyroBias(), nav_.accelBias(), nav_.hsiEstimate(), hsi.output == 3};
  ImuSample in{sample.imu, sample.mag, sample.baro.temperature, sample.baro.pressure};
  if (!sample.has_mag_baro) {
    in.temperature = truth.temperature;
    in.pressure = truth.pressure;
  }
  pipeline_.step(in, mag_comp, accel_comp, gyro_comp, filtering, dynamic, imu_out_);

  // The true distortion as the register 47 model sees it after the user
  // compensation and rotation: M_r = R C_u (S m + B_h - B_u) must map to R m.
  const Eigen::Matrix3d& R = pipeline_.referenceFrameRotation();
  const double det = mag_comp.C.determinant();
  if (std::abs(det) > 1e-12 && std::abs(options_.soft_iron.determinant()) > 1e-12) {
    hsi_target_.C = R * options_.soft_iron.inverse() * mag_comp.C.inverse() * R.transpose();
    hsi_target_.B = R * mag_comp.C * (options_.hard_iron - mag_comp.B);
  }

  // --- GNSS ---
  const GnssFix* delivered = sample.gnss ? &*sample.gnss : nullptr;
  if (delivered) last_fix_ = *delivered;

  // --- navigation ---
  NavInput nin;
  nin.truth = &truth;
  nin.gnss = delivered;
  nin.imu = &imu_out_;
  nin.rotation = R;
  nin.has_mag = sample.has_mag_baro;
  nin.known_mag_disturbance = kmd_;
  nin.known_accel_disturbance = kad_;
  nin.heave_enabled = registers.get(116).real(std::size_t{0}) != 0.0;
  nin.hsi = hsi;
  nin.hsi_target = hsi_target_;
  const double dt = sample.imu.dt > 0.0 ? sample.imu.dt : 1.0 / 800.0;
  nav_.step(nin, dt, snap.out);

  // --- time ---
  const auto& sync_status = registers.get(33);
  const bool fix_time = delivered && delivered->fix != GnssFixType::kNoFix;
  const bool fix_3d = last_fix_ && (last_fix_->fix == GnssFixType::k3D || last_fix_->fix == GnssFixType::kSbas) &&
                      truth.time - last_fix_->delivery_time < 1.0;
  time_.step(truth.time, fix_time, fix_3d, registers.get(32),
             static_cast<std::uint32_t>(sync_status.integer(std::size_t{0})),
             static_cast<std::uint32_t>(sync_status.integer(std::size_t{2})));
  time_.fill(snap.out.time);

  // --- the snapshot ---
  snap.tick = tick_;
  auto& imu = snap.out.imu;
  imu.status.raw = 0;
  imu.uncomp_mag = imu_out_.uncomp_mag.cast<float>();
  imu.uncomp_accel = imu_out_.uncomp_accel.cast<float>();
  imu.uncomp_gyro = imu_out_.uncomp_gyro.cast<float>();
  imu.mag = imu_out_.mag.cast<float>();
  imu.accel = imu_out_.accel.cast<float>();
  imu.angular_rate = imu_out_.gyro.cast<float>();
  imu.temperature = static_cast<float>(imu_out_.temperature);
  imu.pressure = static_cast<float>(imu_out_.pressure);
  // This tick's increments; the output side integrates them per output interval.
  imu.delta_time = static_cast<float>(imu_out_.dt);
  imu.delta_theta = (imu_out_.delta_theta / kDeg).cast<float>();
  imu.delta_vel = imu_out_.delta_v.cast<float>();

  fillGnssOutputs(last_fix_ ? &*last_fix_ : nullptr, start_unix_, snap.out.gnss);

  snap.tick_delta_theta = imu_out_.delta_theta;
  snap.tick_delta_v = imu_out_.delta_v;
  snap.tick_dt = imu_out_.dt;
  snap.gyro_bias = nav_.gyroBias();
  snap.accel_bias = nav_.accelBias();
  snap.q_nb = nav_.attitude();
  snap.latitude = nav_.latitude();
  snap.longitude = nav_.longitude();
  snap.vpe_status = nav_.vpeStatus();
  snap.ins_status = nav_.insStatus();
  snap.sync_in_count = time_.syncInCount();
  snap.sync_in_time_us = static_cast<std::uint32_t>(time_.syncInNs() / 1000u);
  snap.sync_out_count = time_.syncOutCount();
  snap.gps_pps_time_us = static_cast<std::uint32_t>(time_.ppsNs() / 1000u);
  snap.gnss_updated = delivered != nullptr;
}

void DeviceModel::updateRegisters(const DeviceSnapshot& s, RegisterFile& regs) const {
  const auto& o = s.out;
  auto edit = [&](int id, auto&& fill) {
    protocol::RegisterValue v = regs.get(id);
    fill(v);
    regs.set(v);
  };
  const Eigen::Vector3f& ypr = o.attitude.ypr;
  const Eigen::Vector4f q(o.attitude.quaternion.x(), o.attitude.quaternion.y(), o.attitude.quaternion.z(),
                          o.attitude.quaternion.w());
  const double tow = static_cast<double>(o.time.gps_tow_ns) * 1e-9;

  edit(33, [&](auto& v) {
    v.setInteger(std::size_t{0}, s.sync_in_count);
    v.setInteger(std::size_t{1}, s.sync_in_time_us);
    v.setInteger(std::size_t{2}, s.sync_out_count);
  });
  edit(46, [&](auto& v) { setVec(v, 3, o.imu.uncomp_mag); });
  edit(47, [&](auto& v) { setCompensationRegister(nav_.hsiEstimate(), v); });
  edit(54, [&](auto& v) {
    setVec(v, 0, o.imu.uncomp_mag);
    setVec(v, 3, o.imu.uncomp_accel);
    setVec(v, 6, o.imu.uncomp_gyro);
    v.setReal(std::size_t{9}, o.imu.temperature);
    v.setReal(std::size_t{10}, o.imu.pressure);
  });
  edit(8, [&](auto& v) { setVec(v, 0, ypr); });
  edit(9, [&](auto& v) {
    for (int i = 0; i < 4; ++i) v.setReal(static_cast<std::size_t>(i), q(i));
  });
  edit(15, [&](auto& v) {
    for (int i = 0; i < 4; ++i) v.setReal(static_cast<std::size_t>(i), q(i));
    setVec(v, 4, o.imu.mag);
    setVec(v, 7, o.imu.accel);
    setVec(v, 10, o.imu.angular_rate);
  });
  edit(17, [&](auto& v) { setVec(v, 0, o.imu.mag); });
  edit(18, [&](auto& v) { setVec(v, 0, o.imu.accel); });
  edit(19, [&](auto& v) { setVec(v, 0, o.imu.angular_rate); });
  edit(20, [&](auto& v) {
    setVec(v, 0, o.imu.mag);
    setVec(v, 3, o.imu.accel);
    setVec(v, 6, o.imu.angular_rate);
  });
  edit(27, [&](auto& v) {
    setVec(v, 0, ypr);
    setVec(v, 3, o.imu.mag);
    setVec(v, 6, o.imu.accel);
    setVec(v, 9, o.imu.angular_rate);
  });
  const auto& g = o.gnss;
  const double gnss_tow = static_cast<double>(g.tow_ns) * 1e-9;
  edit(58, [&](auto& v) {
    v.setReal(std::size_t{0}, gnss_tow);
    v.setInteger(std::size_t{1}, g.week);
    v.setInteger(std::size_t{2}, static_cast<std::int64_t>(g.fix));
    v.setInteger(std::size_t{3}, g.num_sats);
    setVec(v, 4, g.pos_lla);
    setVec(v, 7, g.vel_ned);
    setVec(v, 10, g.pos_u);
    v.setReal(std::size_t{13}, g.vel_u);
    v.setReal(std::size_t{14}, g.time_u);
  });
  edit(59, [&](auto& v) {
    v.setReal(std::size_t{0}, gnss_tow);
    v.setInteger(std::size_t{1}, g.week);
    v.setInteger(std::size_t{2}, static_cast<std::int64_t>(g.fix));
    v.setInteger(std::size_t{3}, g.num_sats);
    setVec(v, 4, g.pos_ecef);
    setVec(v, 7, g.vel_ecef);
    // Per-axis ECEF sigma of an NED-diagonal covariance.
    const Eigen::Matrix3d C_ne =
        nav::rotationNedToEcef(g.pos_lla(0) * kDeg, g.pos_lla(1) * kDeg);
    const Eigen::Vector3d var = C_ne.cwiseAbs2() * g.pos_u.cast<double>().cwiseAbs2();
    setVec(v, 10, var.cwiseSqrt());
    v.setReal(std::size_t{13}, g.vel_u);
    v.setReal(std::size_t{14}, g.time_u);
  });
  const auto& ins = o.ins;
  const float att_u = o.attitude.ypr_u.maxCoeff();
  auto insSolution = [&](auto& v, const auto& pos, const auto& vel) {
    v.setReal(std::size_t{0}, tow);
    v.setInteger(std::size_t{1}, o.time.gps_week);
    v.setInteger(std::size_t{2}, ins.status.raw);
    setVec(v, 3, ypr);
    setVec(v, 6, pos);
    setVec(v, 9, vel);
    v.setReal(std::size_t{12}, att_u);
    v.setReal(std::size_t{13}, ins.pos_u);
    v.setReal(std::size_t{14}, ins.vel_u);
  };
  edit(63, [&](auto& v) { insSolution(v, ins.pos_lla, ins.vel_ned); });
  edit(64, [&](auto& v) { insSolution(v, ins.pos_ecef, ins.vel_ecef); });
  auto insState = [&](auto& v, const auto& pos, const auto& vel) {
    setVec(v, 0, ypr);
    setVec(v, 3, o.imu.angular_rate);
    setVec(v, 6, pos);
    setVec(v, 9, vel);
    setVec(v, 12, o.imu.accel);
  };
  edit(72, [&](auto& v) { insState(v, ins.pos_lla, ins.vel_ned); });
  edit(73, [&](auto& v) { insState(v, ins.pos_ecef, ins.vel_ecef); });
  edit(115, [&](auto& v) {
    v.setReal(std::size_t{0}, o.attitude.heave.heave);
    v.setReal(std::size_t{1}, o.attitude.heave.heave_rate);
    v.setReal(std::size_t{2}, o.attitude.heave.delayed_heave);
  });
  edit(239, [&](auto& v) {
    setVec(v, 0, ypr);
    setVec(v, 3, o.attitude.linear_accel_body);
    setVec(v, 6, o.imu.angular_rate);
  });
  edit(240, [&](auto& v) {
    setVec(v, 0, ypr);
    setVec(v, 3, o.attitude.linear_accel_ned);
    setVec(v, 6, o.imu.angular_rate);
  });
}

}  // namespace vn::sim
