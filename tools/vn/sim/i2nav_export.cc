#include "vn/sim/i2nav_export.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "vn/nav/rotations.h"
#include "vn/protocol/file_replacement.h"
#include "vn/sim/device_time.h"
#include "vn/sim/gnss_sample.h"
#include "vn/sim/increment_accumulator.h"
#include "vn/sim/physics.h"

namespace vn::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr std::uint64_t kNsPerWeek = 604'800'000'000'000;

estimator::I2navNavRecord truthRecord(const TruthState& t, int week, double time) {
  estimator::I2navNavRecord r;
  r.week = week;
  r.time = time;
  r.latitude_deg = t.latitude * kRadToDeg;
  r.longitude_deg = t.longitude * kRadToDeg;
  r.height = t.height;
  r.velocity_ned = t.velocity_ned;
  const Eigen::Vector3d ypr = nav::yprFromQuaternion(t.q_nb);
  r.yaw_deg = ypr.x() * kRadToDeg;
  r.pitch_deg = ypr.y() * kRadToDeg;
  r.roll_deg = ypr.z() * kRadToDeg;
  return r;
}

}  // namespace

void scenarioGpsStart(const SimConfig& config, int& gps_week, double& tow_at_start) {
  const std::uint64_t ns = gpsNsFromUnix(unixTimeFromDecimalYear(config.scenario_options.decimal_year), 0.0);
  gps_week = static_cast<int>(ns / kNsPerWeek);
  tow_at_start = static_cast<double>(ns % kNsPerWeek) * 1e-9;
}

nav::Result<I2navExport> exportI2nav(const SimConfig& config, const std::string& data_dir,
                                     const I2navExportOptions& options) {
  if (options.imu_divisor < 1)
    return nav::Status::Error("i2Nav export: the IMU divisor must be 1 or more (800 Hz / divisor), not " +
                              std::to_string(options.imu_divisor));
  auto sim = PhysicsSimulation::create(config, data_dir);
  if (!sim) return sim.status();
  I2navExport out;
  IncrementAccumulator increments;  // the device's own combination of 800 Hz steps
  while (!sim->done()) {
    const PhysicsSample& s = sim->step();
    if (s.gnss && s.gnss->fix != GnssFixType::kNoFix && s.gnss->fix != GnssFixType::kTimeOnly)
      out.gnss.push_back(gnssSampleFromFix(*s.gnss, std::nullopt, options.tow_at_start));
    if (s.imu.dt <= 0.0) continue;  // the t = 0 sample has no increment
    increments.add(s.imu.delta_theta, s.imu.delta_v, s.imu.dt);
    if (increments.count() < options.imu_divisor) continue;
    const ImuIncrement total = increments.total();
    increments.reset();
    nav::ImuSample imu;
    imu.time = options.tow_at_start + s.truth.truth.time;
    imu.dt = total.dt;
    imu.delta_theta = total.delta_theta;
    imu.delta_v = total.delta_v;
    out.imu.push_back(imu);
    out.truth.push_back(truthRecord(s.truth.truth, options.gps_week, imu.time));
  }
  return out;
}

nav::Status writeI2navExport(const I2navExport& data, const std::string& folder) {
  std::ostringstream imu, gnss, truth;
  for (const auto& s : data.imu) estimator::writeI2navImu(imu, s);
  for (const auto& g : data.gnss) estimator::writeI2navGnss(gnss, g);
  for (const auto& r : data.truth) estimator::writeI2navNav(truth, r);
  for (const auto& [name, text] : {std::pair{"imu.txt", &imu}, {"gnss.pos", &gnss}, {"truth.nav", &truth}}) {
    if (auto written = protocol::replaceFile(folder + "/" + name, text->view()); !written) return written;
  }
  return nav::Status::Ok();
}

}  // namespace vn::sim
