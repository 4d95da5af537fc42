// `vn-estimator --log IN --out OUT --smooth` in-process (processLogSmoothed)
// on a vn-sim drive with a 30 s GNSS outage, as LCM messages the driver would
// publish: every INS_STATE of the forward run is there, with the same time
// stamps, and the smoothed ones are closer to the truth than the forward ones.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <sstream>
#include <unistd.h>

#include "../support/estimator_inputs.h"
#include "vn/lcm_log_io.h"
#include "vn/estimator/log_processing.h"
#include "vn/nav/gnss_update.h"

namespace {

using namespace vn::estimator;
using namespace vn::lcmlog;

struct Truth {
  double lat = 0, lon = 0, h = 0, yaw = 0;
  bool in_outage = false;
};

struct Drive {
  std::string log_path;
  std::map<std::int64_t, Truth> truth;  // by TimeStartup [ns]
};

Drive makeDrive() {
  Drive d;
  auto config = vn::estimator::testing::issueConfig("drive", 150.0, 7);
  config.gnss.outages.push_back(*vn::sim::parseTimeWindow("80:30"));
  auto sim = vn::sim::PhysicsSimulation::create(config, VN_DATA_DIR);
  EXPECT_TRUE(sim.ok()) << sim.message();
  d.log_path = "/tmp/vn_log_smoothing_" + std::to_string(::getpid()) + ".lcm";
  auto log = LcmLogWriter::create(d.log_path);
  EXPECT_TRUE(log.ok());
  std::vector<std::uint8_t> buf(8192);
  auto write = [&](const char* channel, const auto& msg) {
    const int n = msg.getEncodedSize();
    msg.encode(buf.data(), 0, n);
    (*log)->write(channel, msg.utime, buf.data(), n);
  };
  while (!sim->done()) {
    const auto& s = sim->step();
    if (s.gnss) {
      vn::gnss_t g;
      vn::estimator::testing::toGnssMessage(s, *s.gnss, g);
      write("VN200_GNSS", g);
    }
    if (s.imu.dt <= 0.0) continue;
    vn::imu_t m;
    vn::estimator::testing::toImuMessage(s, m);
    write("VN200_IMU", m);
    const auto& t = s.truth.truth;
    Truth tr{t.latitude, t.longitude, t.height, vn::nav::yprFromQuaternion(t.q_nb).x(), t.time >= 80.0 && t.time < 110.0};
    d.truth[m.time.time_startup_ns] = tr;
  }
  EXPECT_TRUE((*log)->close());
  return d;
}

std::vector<vn::ins_state_t> insStates(const std::string& path) {
  std::vector<vn::ins_state_t> out;
  auto r = LcmLogReader::open(path);
  EXPECT_TRUE(r.ok());
  while (const LcmLogEvent* e = (*r)->next()) {
    if (e->channel != "INS_STATE") continue;
    vn::ins_state_t m;
    if (m.decode(e->data, 0, e->datalen) >= 0) out.push_back(m);
  }
  return out;
}

struct Score {
  double h_rms = 0, yaw_rms = 0, worst_outage = 0;
};
Score score(const std::vector<vn::ins_state_t>& states, const Drive& d) {
  Score s;
  double h2 = 0, y2 = 0;
  int n = 0;
  for (const auto& m : states) {
    const auto it = d.truth.find(m.time_startup_ns);
    if (it == d.truth.end() || m.time_startup_ns < vn::estimator::testing::startupNs(60.0)) continue;
    const Truth& t = it->second;
    const double kDeg = std::numbers::pi / 180.0;
    const Eigen::Vector3d e = vn::nav::nedDifference(Eigen::Vector3d(t.lat, t.lon, t.h),
                                                     Eigen::Vector3d(m.lat_deg * kDeg, m.lon_deg * kDeg, m.alt_m));
    const double h = e.head<2>().norm();
    const double yaw = vn::nav::wrapPi(m.ypr_deg[0] * kDeg - t.yaw);
    h2 += h * h;
    y2 += yaw * yaw;
    ++n;
    if (t.in_outage) s.worst_outage = std::max(s.worst_outage, h);
  }
  s.h_rms = std::sqrt(h2 / std::max(n, 1));
  s.yaw_rms = std::sqrt(y2 / std::max(n, 1)) * 180.0 / std::numbers::pi;
  return s;
}

TEST(LogSmoothing, SmoothedLogKeepsEveryOutputAndIsCloserToTheTruth) {
  const Drive d = makeDrive();
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm.ok());
  auto config = estimatorConfigFromYamlText("{}");
  ASSERT_TRUE(config.ok()) << config.message();
  const auto channels = channelNames("VN200", "");
  const std::string fwd_path = d.log_path + ".forward.lcm", smooth_path = d.log_path + ".smoothed.lcm";
  {
    auto pipeline = EstimatorPipeline::create(*config, &*wmm);
    ASSERT_TRUE(pipeline.ok());
    auto stats = processLog(d.log_path, fwd_path, channels, **pipeline);
    ASSERT_TRUE(stats.ok()) << stats.message();
  }
  SmoothingStats smoothing;
  auto stats = processLogSmoothed(d.log_path, smooth_path, channels, *config, &*wmm, &smoothing);
  ASSERT_TRUE(stats.ok()) << stats.message();
  const auto fwd = insStates(fwd_path), smo = insStates(smooth_path);
  ASSERT_EQ(fwd.size(), smo.size());
  ASSERT_GT(fwd.size(), 100000u);
  for (std::size_t i = 0; i < fwd.size(); ++i) {
    ASSERT_EQ(fwd[i].time_startup_ns, smo[i].time_startup_ns) << i;
    ASSERT_EQ(fwd[i].ins_status, smo[i].ins_status) << i;
  }
  EXPECT_GT(smoothing.corrected, fwd.size() * 9 / 10);
  const Score f = score(fwd, d), s = score(smo, d);
  std::printf("--log: %zu INS_STATE, %llu smoothed, %zu epochs (%.1f MB)\n", fwd.size(),
              static_cast<unsigned long long>(smoothing.corrected), smoothing.epochs,
              static_cast<double>(smoothing.recorded_bytes) / 1e6);
  std::printf("forward  horizontal %.3f m RMS, yaw %.4f deg RMS, worst in the outage %.2f m\n", f.h_rms, f.yaw_rms,
              f.worst_outage);
  std::printf("smoothed horizontal %.3f m RMS, yaw %.4f deg RMS, worst in the outage %.2f m\n", s.h_rms, s.yaw_rms,
              s.worst_outage);
  EXPECT_LT(s.h_rms, f.h_rms);
  EXPECT_LT(s.yaw_rms, f.yaw_rms);
  EXPECT_LT(s.worst_outage, f.worst_outage);
  for (const auto& p : {d.log_path, fwd_path, smooth_path}) std::remove(p.c_str());
}

// --imu/--gnss --out --smooth in-process: 200 Hz increments and 5 Hz positions
// only (the i2Nav formats), with a 30 s outage.
TEST(LogSmoothing, I2navSmoothedNavIsCloserToTheTruth) {
  auto sim_config = vn::estimator::testing::issueConfig("drive", 150.0, 8);
  sim_config.gnss.outages.push_back(*vn::sim::parseTimeWindow("80:30"));
  auto data = vn::estimator::testing::exportI2nav(sim_config, VN_DATA_DIR, 4);
  ASSERT_TRUE(data.ok()) << data.message();
  auto config = estimatorConfigFromYamlText("{}");
  ASSERT_TRUE(config.ok()) << config.message();
  std::ostringstream fwd_out, smo_out;
  {
    auto pipeline = EstimatorPipeline::create(*config, nullptr);
    ASSERT_TRUE(pipeline.ok());
    ASSERT_TRUE(processI2nav(data->imu, data->gnss, **pipeline, fwd_out).ok());
  }
  SmoothingStats smoothing;
  auto stats = processI2navSmoothed(data->imu, data->gnss, *config, nullptr, smo_out, &smoothing);
  ASSERT_TRUE(stats.ok()) << stats.message();
  std::istringstream fwd_in(fwd_out.str()), smo_in(smo_out.str());
  auto fwd = readI2navNav(fwd_in, "forward"), smo = readI2navNav(smo_in, "smoothed");
  ASSERT_TRUE(fwd.ok()) << fwd.message();
  ASSERT_TRUE(smo.ok()) << smo.message();
  ASSERT_EQ(fwd->size(), smo->size());
  std::map<long long, const I2navNavRecord*> truth;
  for (const auto& t : data->truth) truth[std::llround(t.time * 1e4)] = &t;
  auto horizontal = [&](const std::vector<I2navNavRecord>& recs, double& worst_outage) {
    double s2 = 0;
    int n = 0;
    worst_outage = 0;
    const double kDeg = std::numbers::pi / 180.0;
    for (const auto& r : recs) {
      const double t_rel = r.time - vn::estimator::testing::kTowAtStart;
      const auto it = truth.find(std::llround(r.time * 1e4));
      if (t_rel < 60.0 || it == truth.end()) continue;
      const I2navNavRecord& t = *it->second;
      const Eigen::Vector3d e = vn::nav::nedDifference(
          Eigen::Vector3d(t.latitude_deg * kDeg, t.longitude_deg * kDeg, t.height),
          Eigen::Vector3d(r.latitude_deg * kDeg, r.longitude_deg * kDeg, r.height));
      const double h = e.head<2>().norm();
      s2 += h * h;
      ++n;
      if (t_rel >= 80.0 && t_rel < 110.0) worst_outage = std::max(worst_outage, h);
    }
    EXPECT_GT(n, 15000);
    return std::sqrt(s2 / std::max(n, 1));
  };
  double fwd_worst = 0, smo_worst = 0;
  const double f = horizontal(*fwd, fwd_worst), sm = horizontal(*smo, smo_worst);
  std::printf("i2Nav: %zu lines, %llu smoothed, %zu epochs; horizontal RMS forward %.3f m, smoothed %.3f m; worst "
              "in the outage %.2f m / %.2f m\n",
              fwd->size(), static_cast<unsigned long long>(smoothing.corrected), smoothing.epochs, f, sm, fwd_worst,
              smo_worst);
  EXPECT_GT(smoothing.corrected, fwd->size() * 9 / 10);
  EXPECT_LT(sm, f);
  EXPECT_LT(smo_worst, fwd_worst);
}

}  // namespace
