#include "vn/sim/i2nav_export.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <numbers>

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

namespace {

// The simulation loop of both exports: each record to `sink` as it is made
// (sink.imu, sink.gnss, sink.truth), in the files' order.
template <typename Sink>
nav::Status simulate(const SimConfig& config, const std::string& data_dir, const I2navExportOptions& options,
                     Sink& sink, const std::atomic<bool>* stop) {
  if (options.imu_divisor < 1)
    return nav::Status::Error("i2Nav export: the IMU divisor must be 1 or more (800 Hz / divisor), not " +
                              std::to_string(options.imu_divisor));
  auto sim = PhysicsSimulation::create(config, data_dir);
  if (!sim) return sim.status();
  IncrementAccumulator increments;  // the device's own combination of 800 Hz steps
  double t = 0.0;
  while (!sim->done()) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed))
      return nav::Status::Error("i2Nav export stopped at scenario time " + std::to_string(t) + " s: nothing written");
    const PhysicsSample& s = sim->step();
    t = s.truth.truth.time;
    if (s.gnss && s.gnss->fix != GnssFixType::kNoFix && s.gnss->fix != GnssFixType::kTimeOnly)
      sink.gnss(gnssSampleFromFix(*s.gnss, std::nullopt, options.tow_at_start));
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
    sink.imu(imu);
    sink.truth(truthRecord(s.truth.truth, options.gps_week, imu.time));
  }
  return nav::Status::Ok();
}

struct MemorySink {
  I2navExport& out;
  void imu(const nav::ImuSample& s) { out.imu.push_back(s); }
  void gnss(const nav::GnssSample& g) { out.gnss.push_back(g); }
  void truth(const estimator::I2navNavRecord& r) { out.truth.push_back(r); }
};

}  // namespace

nav::Result<I2navExport> exportI2nav(const SimConfig& config, const std::string& data_dir,
                                     const I2navExportOptions& options) {
  I2navExport out;
  MemorySink sink{out};
  if (auto done = simulate(config, data_dir, options, sink, nullptr); !done) return done;
  return out;
}

I2navFileWriter::I2navFileWriter(const std::string& folder)
    : imu_file_(folder + "/imu.txt"), gnss_file_(folder + "/gnss.pos"), truth_file_(folder + "/truth.nav") {}

nav::Status I2navFileWriter::open() {
  for (auto [file, out] : {std::pair{&imu_file_, &imu_}, {&gnss_file_, &gnss_}, {&truth_file_, &truth_}}) {
    if (auto folder = file->checkFolder(); !folder) return folder;
    out->open(file->partialPath(), std::ios::trunc | std::ios::binary);
    if (!*out) return nav::Status::Error("cannot write " + file->partialPath() + ": " + std::strerror(errno));
  }
  return nav::Status::Ok();
}

void I2navFileWriter::imu(const nav::ImuSample& sample) {
  estimator::writeI2navImu(imu_, sample);
  ++imu_count_;
}

void I2navFileWriter::gnss(const nav::GnssSample& sample) {
  estimator::writeI2navGnss(gnss_, sample);
  ++gnss_count_;
}

void I2navFileWriter::truth(const estimator::I2navNavRecord& record) {
  estimator::writeI2navNav(truth_, record);
  ++truth_count_;
}

nav::Status I2navFileWriter::commit() {
  // All three complete before any takes its name: a failure in the last one
  // must not leave the first two renamed over a previous export.
  for (auto [file, out] : {std::pair{&imu_file_, &imu_}, {&gnss_file_, &gnss_}, {&truth_file_, &truth_}}) {
    out->close();
    if (!*out) return nav::Status::Error("writing " + file->partialPath() + " failed (disk full?)");
  }
  // (Three renames in one folder: only a rename that fails between them -
  // not a full disk, which the check above catches - could mix two exports.)
  for (auto* file : {&imu_file_, &gnss_file_, &truth_file_})
    if (auto renamed = file->commit(); !renamed) return renamed;
  return nav::Status::Ok();
}

nav::Result<I2navFileCounts> exportI2navFiles(const SimConfig& config, const std::string& data_dir,
                                              const I2navExportOptions& options, const std::string& folder,
                                              const std::atomic<bool>* stop) {
  I2navFileWriter writer(folder);
  if (auto opened = writer.open(); !opened) return opened;
  if (auto done = simulate(config, data_dir, options, writer, stop); !done) return done;
  if (auto committed = writer.commit(); !committed) return committed;
  return I2navFileCounts{writer.imuCount(), writer.gnssCount(), writer.truthCount()};
}

nav::Status writeI2navExport(const I2navExport& data, const std::string& folder) {
  I2navFileWriter writer(folder);
  if (auto opened = writer.open(); !opened) return opened;
  for (const auto& s : data.imu) writer.imu(s);
  for (const auto& g : data.gnss) writer.gnss(g);
  for (const auto& r : data.truth) writer.truth(r);
  return writer.commit();
}

}  // namespace vn::sim
