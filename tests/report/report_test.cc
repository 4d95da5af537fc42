// vn-report: errors against truth, the accuracy table, the log reader, the
// HTML page and the live status line.  Expected values are computed here
// from the WGS-84 definition and plain trigonometry, not by the code under test.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "../driver/sim_process.h"
#include "vn/calibration_t.hpp"
#include "vn/heave_t.hpp"
#include "vn/ins_state_t.hpp"
#include "vn/report/accuracy.h"
#include "vn/report/driver_counters.h"
#include "vn/report/html_report.h"
#include "vn/report/live_status.h"
#include "vn/report/log_data.h"
#include "vn/report/mag_check.h"
#include "vn/report/nav_error.h"
#include "vn/sim_truth_t.hpp"
#include "vn/status_t.hpp"

namespace {

using namespace vn::report;
namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// WGS-84 radii straight from a and f.
double meridianRadius(double lat) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2 - f);
  const double s = std::sin(lat);
  return a * (1 - e2) / std::pow(1 - e2 * s * s, 1.5);
}
double primeRadius(double lat) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2 - f);
  const double s = std::sin(lat);
  return a / std::sqrt(1 - e2 * s * s);
}

// Yaw-only attitude as x, y, z, w.
void yawQuat(double yaw_deg, double q[4]) {
  q[0] = 0;
  q[1] = 0;
  q[2] = std::sin(yaw_deg * kDeg / 2);
  q[3] = std::cos(yaw_deg * kDeg / 2);
}

TruthSample truthAt(int64_t t_ns, double lat, double lon, double alt, double yaw) {
  TruthSample s;
  s.time_startup_ns = t_ns;
  s.lat_deg = lat;
  s.lon_deg = lon;
  s.alt_m = alt;
  s.ypr_deg[0] = yaw;
  yawQuat(yaw, s.quat_xyzw);
  return s;
}

// A solution displaced by (dn, de, dd) metres from `truth`, to first order.
NavSample displaced(const TruthSample& t, double dn, double de, double dd, double dyaw, int mode = 2) {
  NavSample s;
  s.time_startup_ns = t.time_startup_ns;
  s.mode = mode;
  const double lat = t.lat_deg * kDeg;
  s.lat_deg = t.lat_deg + dn / (meridianRadius(lat) + t.alt_m) / kDeg;
  s.lon_deg = t.lon_deg + de / ((primeRadius(lat) + t.alt_m) * std::cos(lat)) / kDeg;
  s.alt_m = t.alt_m - dd;
  s.ypr_deg[0] = t.ypr_deg[0] + dyaw;
  yawQuat(s.ypr_deg[0], s.quat_xyzw);
  return s;
}

TEST(NavError, PositionOffsetComesOutInNed) {
  const TruthSample t = truthAt(1'000'000'000, 45.0, 7.5, 300.0, 30.0);
  const NavError e = navError(displaced(t, 10.0, -5.0, 2.0, 0.0), t);
  // First-order displacement: second-order terms are below a millimetre at 10 m.
  EXPECT_NEAR(e.pos_ned_m[0], 10.0, 1e-3);
  EXPECT_NEAR(e.pos_ned_m[1], -5.0, 1e-3);
  EXPECT_NEAR(e.pos_ned_m[2], 2.0, 1e-3);
  EXPECT_NEAR(e.att_angle_deg, 0.0, 1e-6);
}

TEST(NavError, YawErrorWrapsAcross180) {
  const TruthSample t = truthAt(0, 10.0, 20.0, 0.0, -179.0);
  NavSample s = displaced(t, 0, 0, 0, 0);
  s.ypr_deg[0] = 179.0;
  yawQuat(179.0, s.quat_xyzw);
  const NavError e = navError(s, t);
  EXPECT_NEAR(e.ypr_deg[0], -2.0, 1e-9);
  EXPECT_NEAR(e.att_angle_deg, 2.0, 1e-6);
}

TEST(InterpolateTruth, LinearBetweenSamplesNoneOutsideOrAcrossGaps) {
  std::vector<TruthSample> truth = {truthAt(0, 45.0, 7.0, 100.0, 10.0), truthAt(10'000'000, 45.001, 7.002, 110.0, 20.0),
                                    truthAt(500'000'000, 45.002, 7.004, 120.0, 30.0)};
  auto mid = interpolateTruth(truth, 5'000'000);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->lat_deg, 45.0005, 1e-12);
  EXPECT_NEAR(mid->lon_deg, 7.001, 1e-12);
  EXPECT_NEAR(mid->alt_m, 105.0, 1e-9);
  EXPECT_NEAR(mid->ypr_deg[0], 15.0, 1e-6);  // slerp of two yaw-only attitudes: halfway in yaw
  EXPECT_FALSE(interpolateTruth(truth, -1).has_value());
  EXPECT_FALSE(interpolateTruth(truth, 500'000'001).has_value());
  EXPECT_FALSE(interpolateTruth(truth, 200'000'000).has_value()) << "a 490 ms gap is longer than 100 ms";
  EXPECT_TRUE(interpolateTruth(truth, 200'000'000, 600'000'000).has_value());
}

TEST(Accuracy, RmsOverTrackingSolutionsOnly) {
  std::vector<NavError> errors(4);
  for (int i = 0; i < 4; ++i) {
    errors[i].mode = 2;
    errors[i].pos_ned_m[0] = 3.0;
    errors[i].pos_ned_m[1] = (i % 2) ? 4.0 : -4.0;
    errors[i].pos_ned_m[2] = (i < 2) ? 1.0 : -3.0;
    errors[i].vel_ned_mps[0] = 0.3;
    errors[i].vel_ned_mps[1] = (i % 2) ? 0.4 : -0.4;
    errors[i].vel_ned_mps[2] = 1.2;
    errors[i].ypr_deg[0] = (i % 2) ? 2.0 : -2.0;
    errors[i].att_angle_deg = 2.0 + i;
    errors[i].has_sigma = true;
    for (double& s : errors[i].pos_sigma_ned_m) s = 1.1;  // 3 sigma = 3.3
  }
  NavError aligning;
  aligning.mode = 1;
  aligning.pos_ned_m[0] = 1000.0;
  errors.push_back(aligning);
  const Accuracy a = accuracy("x", errors);
  EXPECT_EQ(a.samples, 4);
  EXPECT_TRUE(a.tracking_only);
  EXPECT_NEAR(a.horizontal_rms_m, 5.0, 1e-12);
  EXPECT_NEAR(a.horizontal_max_m, 5.0, 1e-12);
  EXPECT_NEAR(a.vertical_rms_m, std::sqrt((1.0 + 1.0 + 9.0 + 9.0) / 4.0), 1e-12);
  EXPECT_NEAR(a.velocity_rms_mps, 1.3, 1e-12);             // 0.3, 0.4, 1.2: 1.3 m/s in 3-D
  EXPECT_NEAR(a.horizontal_velocity_rms_mps, 0.5, 1e-12);  // north/east only
  EXPECT_NEAR(a.yaw_rms_deg, 2.0, 1e-12);
  EXPECT_NEAR(a.attitude_max_deg, 5.0, 1e-12);
  // Per sample: north 3.0 in, east 4.0 out, down 1.0 in or -3.0 in: 8 of 12 within 3.3.
  EXPECT_NEAR(a.position_within_3sigma, 8.0 / 12.0, 1e-12);
  const std::string table = formatAccuracyTable({a});
  EXPECT_NE(table.find("horiz RMS"), std::string::npos) << table;
  EXPECT_NE(table.find("hvel RMS"), std::string::npos) << table;
  EXPECT_NE(table.find("1.300     0.500"), std::string::npos) << "3-D then horizontal velocity: " << table;
  EXPECT_NE(table.find("5.000"), std::string::npos) << table;
}

TEST(Accuracy, NoTrackingComparesAligningSolutionsAndSaysSo) {
  std::vector<NavError> errors(3);
  errors[0].mode = errors[1].mode = 1;
  errors[0].pos_ned_m[0] = 1.0;
  errors[1].pos_ned_m[0] = 1.0;
  errors[2].mode = 0;  // not tracking: no solution at all
  errors[2].pos_ned_m[0] = 5e6;
  const Accuracy a = accuracy("aligning", errors);
  EXPECT_EQ(a.samples, 2);
  EXPECT_NEAR(a.horizontal_rms_m, 1.0, 1e-12);
  EXPECT_FALSE(a.tracking_only);
  EXPECT_LT(a.position_within_3sigma, 0) << "no sigma given";
  EXPECT_NE(formatAccuracyTable({a}).find("never reached TRACKING"), std::string::npos);
}

TEST(DriverCounters, NamesEveryCounterWithItsValue) {
  StatusSample s;
  s.link_state = vn::status_t::LINK_STALLED;
  s.bytes_received = 123456;
  s.crc_failures = 13;
  s.checksum_failures = 17;
  s.resyncs = 19;
  s.reconnects = 23;
  s.device_errors = 29;
  s.packets_unexpected = 3;
  s.packets_implausible = 5;
  s.packets_unframed = 7;
  s.packets_undecodable = 11;
  const std::string line = formatDriverCounters(s);
  for (const char* part : {"link STALLED", "123456 bytes", "CRC failures 13", "checksum failures 17", "resyncs 19",
                           "reconnects 23", "device errors 29", "unexpected 3", "implausible 5", "unframed 7",
                           "undecodable 11"})
    EXPECT_NE(line.find(part), std::string::npos) << part << " not in: " << line;
  s.link_state = 9;
  EXPECT_NE(formatDriverCounters(s).find("link UNKNOWN"), std::string::npos);
}

TEST(LiveStatus, NamesModeAndErrors) {
  const TruthSample t = truthAt(0, 45.0, 7.5, 300.0, 30.0);
  const std::string line = formatLiveStatus("vn-estimator", displaced(t, 3.0, 4.0, 0.0, 1.5), t);
  EXPECT_NE(line.find("TRACKING"), std::string::npos) << line;
  EXPECT_NE(line.find("pos err 5.00 m (h 5.00 v 0.00)"), std::string::npos) << line;
  EXPECT_NE(line.find("att err 1.50 deg"), std::string::npos) << line;
  EXPECT_NE(formatLiveStatus("device", std::nullopt, std::nullopt).find("no solution yet"), std::string::npos);
  EXPECT_NE(formatLiveStatus("x", displaced(t, 0, 0, 0, 0, 0), t).find("NOT_TRACKING, no solution"),
            std::string::npos);
  HeaveSample h;
  h.valid = true;
  h.heave_m = 0.42;
  TruthSample th = t;
  th.heave_m = 0.40;
  EXPECT_EQ(formatHeaveStatus(h, th), "heave +0.42 m (true +0.40, err 0.02)");
  EXPECT_STREQ(insModeName(3), "LOSS_OF_GNSS");
}

// |B| wobbling +/-5 % with orientation before a magnetometer calibration at 20 s, then steady.
LogData magLog(double after_wobble) {
  LogData d;
  CalibrationSample cal;
  cal.kind = 0;
  cal.reference_norm = 0.5;
  for (int i = 0; i < 4000; ++i) {
    const int64_t t = i * 10'000'000LL;  // 100 Hz for 40 s
    if (i == 2000) d.calibration.push_back(cal);
    MagSample s;
    s.time_startup_ns = t;
    s.utime = 1'700'000'000'000'000 + t / 1000;  // received in real time
    s.calibrations_before = static_cast<int>(d.calibration.size());
    const double wobble = i < 2000 ? 0.05 : after_wobble;
    s.norm_gauss = 0.5 * (1.0 + wobble * std::sin(i * 0.01));
    d.mag.push_back(s);
  }
  return d;
}

TEST(MagCheck, SpreadFallsAfterTheCalibration) {
  const auto ok = checkMagCalibration(magLog(0.002));
  ASSERT_TRUE(ok.has_value());
  // The sine's RMS is amplitude / sqrt(2): 5 % -> 3.5 %, 0.2 % -> 0.14 %.
  EXPECT_NEAR(ok->before.relativeSpread(), 0.05 / std::sqrt(2.0), 0.004);
  EXPECT_NEAR(ok->after.relativeSpread(), 0.002 / std::sqrt(2.0), 0.0004);
  EXPECT_EQ(ok->before.samples, 2000);
  EXPECT_EQ(ok->after.samples, 1800) << "the first 2 s (host time) after the calibration are settling time";
  EXPECT_TRUE(ok->undistorted) << ok->summary;
  EXPECT_NE(ok->summary.find("UNDISTORTED"), std::string::npos);

  const auto bad = checkMagCalibration(magLog(0.04));
  ASSERT_TRUE(bad.has_value());
  EXPECT_FALSE(bad->undistorted) << bad->summary;
  EXPECT_NE(bad->summary.find("STILL DISTORTED"), std::string::npos);

  LogData none = magLog(0.0);
  none.calibration.clear();
  EXPECT_FALSE(checkMagCalibration(none).has_value());
}

// A 10 s drive north at 10 m/s in a recorded log: truth at 100 Hz, an
// estimator 1 m north of it and 0.5 deg off in yaw at 50 Hz, heave, status, a calibration.
void writeSyntheticLog(const std::string& path) {
  lcm::LogFile log(path, "w");
  ASSERT_TRUE(log.good());
  int64_t n = 0;
  auto put = [&](const std::string& channel, auto& msg) {
    std::vector<uint8_t> buf(static_cast<size_t>(msg.getEncodedSize()));
    msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
    lcm::LogEvent ev;
    ev.eventnum = n++;
    ev.timestamp = 1'700'000'000'000'000 + n;
    ev.channel = channel;
    ev.datalen = static_cast<int32_t>(buf.size());
    ev.data = buf.data();
    log.writeEvent(&ev);
  };
  const double lat0 = 45.0, rm = meridianRadius(lat0 * kDeg) + 300.0;
  for (int i = 0; i <= 1000; ++i) {
    const int64_t t = 5'000'000'000 + i * 10'000'000LL;
    const double north = 10.0 * i * 0.01;
    vn::sim_truth_t truth{};
    truth.time_startup_ns = t;
    truth.scenario = "drive";
    truth.lat_deg = lat0 + north / rm / kDeg;
    truth.lon_deg = 7.5;
    truth.alt_m = 300.0;
    truth.vel_ned_mps[0] = 10.0;
    yawQuat(0.0, truth.quat_xyzw);
    truth.heave_m = 0.0;
    put("SIM_TRUTH", truth);
    if (i % 2 == 0) {
      vn::ins_state_t s{};
      s.time_startup_ns = t;
      s.ins_status = vn::ins_state_t::INS_MODE_TRACKING | vn::ins_state_t::INS_GNSS_FIX;
      s.lat_deg = lat0 + (north + 1.0) / rm / kDeg;
      s.lon_deg = 7.5;
      s.alt_m = 300.0;
      s.vel_ned_mps[0] = 10.0;
      s.ypr_deg[0] = 0.5;
      yawQuat(0.5, s.quat_xyzw);
      for (int k = 0; k < 3; ++k) {
        s.pos_sigma_ned_m[k] = 2.0;
        s.vel_sigma_ned_mps[k] = 0.1;
        s.att_sigma_deg[k] = 1.0;
      }
      put("INS_STATE", s);
      vn::heave_t h{};
      h.time_startup_ns = t;
      h.valid = true;
      h.heave_m = 0.1 * std::sin(i * 0.05);
      put("HEAVE", h);
    }
    if (i % 100 == 0) {
      vn::status_t st{};
      st.utime = 1'700'000'000'000'000 + i * 10'000;
      st.link_state = vn::status_t::LINK_STREAMING;
      st.n_rates = 1;
      st.rate_names = {"VN200_IMU"};
      st.rates_hz = {400.0f};
      // Cumulative counters, distinct per member so a swapped one shows.
      const int64_t k = i / 100;
      st.packets_unexpected = 2 * k;
      st.packets_implausible = 3 * k;
      st.packets_unframed = k;
      st.packets_undecodable = k >= 5 ? 1 : 0;
      st.crc_failures = 4 * k;
      put("VN200_STATUS", st);
    }
  }
  vn::calibration_t c{};
  c.kind = vn::calibration_t::KIND_MAG;
  c.register_id = 23;
  c.c[0][0] = c.c[1][1] = c.c[2][2] = 1.0;
  c.reason = "synthetic";
  put("CALIBRATION", c);
}

std::string run(const std::string& command, int* status = nullptr) {
  std::string out;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  char buf[4096];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  const int rc = p ? ::pclose(p) : -1;
  if (status) *status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

const std::string kReport = std::string(VN_BINARY_DIR) + "/tools/vn-report";

TEST(ReadLog, FindsEachMessageByItsType) {
  const fs::path dir = fs::path(::testing::TempDir()) / "vn_report_read";
  fs::create_directories(dir);
  writeSyntheticLog((dir / "a.lcm").string());
  auto data = readLog((dir / "a.lcm").string());
  ASSERT_TRUE(data.ok()) << data.message();
  EXPECT_EQ(data->truth.size(), 1001u);
  EXPECT_EQ(data->estimator.size(), 501u);
  EXPECT_EQ(data->heave.size(), 501u);
  EXPECT_EQ(data->status.size(), 11u);
  EXPECT_EQ(data->calibration.size(), 1u);
  EXPECT_FLOAT_EQ(static_cast<float>(data->status.front().imu_rate_hz), 400.0f);
  // The last of the 11 statuses (k = 10): the counters the synthetic log wrote.
  const StatusSample& last = data->status.back();
  EXPECT_EQ(last.packets_unexpected, 20);
  EXPECT_EQ(last.packets_implausible, 30);
  EXPECT_EQ(last.packets_unframed, 10);
  EXPECT_EQ(last.packets_undecodable, 1);
  EXPECT_EQ(data->status[4].packets_undecodable, 0);
  EXPECT_EQ(last.crc_failures, 40);
  EXPECT_EQ(data->undecoded, 0);
}

TEST(ReadLog, BadFilesSayWhatIsWrong) {
  auto missing = readLog("/nonexistent/x.lcm");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("cannot open"), std::string::npos) << missing.message();
  const fs::path junk = fs::path(::testing::TempDir()) / "vn_report_junk.lcm";
  std::ofstream(junk) << "this is not an LCM log\n";
  auto bad = readLog(junk.string());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("LCM"), std::string::npos) << bad.message();
}

// vn-report on a fresh synthetic log in `dir` (emptied first), its page in
// dir/rep; returns what it printed.
std::string reportOnSyntheticLog(const fs::path& dir, int* status) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  writeSyntheticLog((dir / "drive.lcm").string());
  return run("'" + kReport + "' '" + (dir / "drive.lcm").string() + "' --out '" + (dir / "rep").string() + "'",
             status);
}

TEST(VnReportProgram, WritesPageAndPrintsAccuracy) {
  const fs::path dir = fs::path(::testing::TempDir()) / "vn_report_prog";
  int status = -1;
  const std::string out = reportOnSyntheticLog(dir, &status);
  ASSERT_EQ(status, 0) << out;
  // 1 m north, nothing else: horizontal RMS and max 1 m, no velocity error (3-D and horizontal),
  // yaw 0.5 deg, all within 3 sigma = 6 m.
  EXPECT_NE(out.find("vn-estimator (INS_STATE)"), std::string::npos) << out;
  const auto row = out.substr(out.find("vn-estimator (INS_STATE)"));
  EXPECT_NE(row.find(" 501 "), std::string::npos) << row;
  EXPECT_NE(row.find("    1.000     1.000     0.000     0.000     0.000    0.500"), std::string::npos) << row;
  EXPECT_NE(row.find("100.0"), std::string::npos) << row;
  EXPECT_NE(out.find("report: " + (dir / "rep" / "index.html").string()), std::string::npos) << out;

  std::ifstream html(dir / "rep" / "index.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  for (const char* png : {"trajectory.png", "attitude.png", "velocity.png", "error_position.png",
                          "error_velocity.png", "error_attitude.png", "heave.png", "driver_health.png"}) {
    EXPECT_NE(page.find(std::string("src=\"") + png + "\""), std::string::npos) << png;
    std::ifstream f(dir / "rep" / png, std::ios::binary);
    char sig[8] = {};
    f.read(sig, 8);
    EXPECT_EQ(std::string(sig + 1, 3), "PNG") << png << " is not a PNG";
  }
  EXPECT_NE(page.find("Calibration results"), std::string::npos);
  EXPECT_NE(page.find("synthetic"), std::string::npos);
}

// The counters of the last VN200_STATUS on stdout and on the page, and every
// status in status.csv with the four not-published counters in columns 8-11
// (the columns the health plot's fourth panel draws).
TEST(VnReportProgram, ShowsTheDriversNotPublishedCounters) {
  const fs::path dir = fs::path(::testing::TempDir()) / "vn_report_counters";
  int status = -1;
  const std::string out = reportOnSyntheticLog(dir, &status);
  ASSERT_EQ(status, 0) << out;
  const std::string expected = "not published: unexpected 20 implausible 30 unframed 10 undecodable 1";
  EXPECT_NE(out.find("driver: link STREAMING"), std::string::npos) << out;
  EXPECT_NE(out.find("CRC failures 40"), std::string::npos) << out;
  EXPECT_NE(out.find(expected), std::string::npos) << out;
  std::ifstream html(dir / "rep" / "index.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("Driver counters"), std::string::npos);
  EXPECT_NE(page.find(expected), std::string::npos);

  std::ifstream csv(dir / "rep" / "status.csv");
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(csv, line);) {
    std::istringstream in(line);
    std::vector<double> row;
    for (double v; in >> v;) row.push_back(v);
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 11u);
  for (size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), 11u) << "row " << k;
    EXPECT_DOUBLE_EQ(rows[k][7], 2.0 * static_cast<double>(k)) << "unexpected, row " << k;
    EXPECT_DOUBLE_EQ(rows[k][8], 3.0 * static_cast<double>(k)) << "implausible, row " << k;
    EXPECT_DOUBLE_EQ(rows[k][9], static_cast<double>(k)) << "unframed, row " << k;
    EXPECT_DOUBLE_EQ(rows[k][10], k >= 5 ? 1.0 : 0.0) << "undecodable, row " << k;
  }
}

std::string slurp(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// Folders in `dir` whose name starts with `prefix` (a report's partial folders).
int entriesStartingWith(const fs::path& dir, const std::string& prefix) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().rfind(prefix, 0) == 0;
  return n;
}

// gnuplot failing half way (one PNG drawn, then an error) left a half-filled
// --out folder, over a previous report a mix of both.  Now the report is whole
// or not at all: nothing at --out (or the previous report as it was), no
// partial folder, and gnuplot's messages kept beside it at OUT.gnuplot.log.
TEST(VnReportProgram, AFailingGnuplotLeavesNoHalfReportAndKeepsThePreviousOne) {
  const fs::path dir = fs::path(::testing::TempDir()) / "vn_report_whole";
  fs::remove_all(dir);
  fs::create_directories(dir);
  writeSyntheticLog((dir / "drive.lcm").string());
  const fs::path fake = dir / "failing-gnuplot";
  std::ofstream(fake) << "#!/bin/sh\n: > trajectory.png\necho 'line 3: unknown terminal pngcairo' >&2\nexit 1\n";
  fs::permissions(fake, fs::perms::owner_all);
  const fs::path rep = dir / "rep";
  const std::string report = "'" + kReport + "' '" + (dir / "drive.lcm").string() + "' --out '" + rep.string() + "'";
  const std::string log = rep.string() + ".gnuplot.log";

  int status = -1;
  std::string out = run(report + " --gnuplot '" + fake.string() + "'", &status);
  EXPECT_EQ(status, 1) << out;
  EXPECT_FALSE(fs::exists(rep)) << "a half report was left";
  EXPECT_EQ(entriesStartingWith(dir, "rep.partial"), 0) << "the partial folder was left";
  EXPECT_NE(out.find("failed with exit status 1"), std::string::npos) << out;
  EXPECT_NE(out.find("its messages are in " + log), std::string::npos) << out;
  EXPECT_NE(out.find("no report folder " + rep.string() + " was written"), std::string::npos) << out;
  EXPECT_NE(slurp(log).find("unknown terminal pngcairo"), std::string::npos) << slurp(log);

  // A whole report, then the same failure over it: the previous one stays as it was.
  out = run(report, &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_FALSE(fs::exists(log)) << "the log of the earlier failure would mislead";
  const std::string page = slurp(rep / "index.html"), png = slurp(rep / "trajectory.png");
  ASSERT_GT(png.size(), 8u);
  out = run(report + " --gnuplot '" + fake.string() + "'", &status);
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("the previous report in " + rep.string() + " is kept as it was"), std::string::npos) << out;
  EXPECT_EQ(slurp(rep / "index.html"), page);
  EXPECT_EQ(slurp(rep / "trajectory.png"), png) << "the failed run's empty PNG got in";
  EXPECT_EQ(entriesStartingWith(dir, "rep.partial"), 0);
  EXPECT_TRUE(fs::exists(log));

  // A new report replaces the previous one whole: a file only the old one had is gone.
  std::ofstream(rep / "stale.png") << "old";
  out = run(report, &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_FALSE(fs::exists(rep / "stale.png"));
  EXPECT_TRUE(fs::exists(rep / "index.html"));
  EXPECT_EQ(entriesStartingWith(dir, "rep.partial"), 0);

  // A folder that is not a report (a user's own) is never replaced, nor written into.
  const fs::path mine = dir / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "notes.txt") << "mine\n";
  out = run("'" + kReport + "' '" + (dir / "drive.lcm").string() + "' --out '" + mine.string() + "'", &status);
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find(mine.string() + " is not a vn-report folder: it holds notes.txt"), std::string::npos) << out;
  EXPECT_NE(out.find("give another --out"), std::string::npos) << out;
  EXPECT_EQ(slurp(mine / "notes.txt"), "mine\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(mine), fs::directory_iterator{}), 1);
  EXPECT_EQ(entriesStartingWith(dir, "mine.partial"), 0);
}

TEST(VnReportProgram, BadInputExitsOneWithOneLine) {
  int status = -1;
  std::string out = run("'" + kReport + "' /nonexistent.lcm", &status);
  EXPECT_EQ(status, 1) << out;
  out = run("'" + kReport + "'", &status);
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("--live"), std::string::npos) << out;
}

TEST(VnReportProgram, LiveLinePrintsErrorsAgainstTruthOnTheBus) {
  const std::string url = vn::driver::testing::uniqueLcm(10);
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  std::string out;
  std::thread reader([&] {
    out = run("'" + kReport + "' --live --lcm-url '" + url + "' --interval 0.2 --duration 3");
  });
  const double lat0 = 45.0, rm = meridianRadius(lat0 * kDeg) + 300.0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(3500);
  for (int i = 0; std::chrono::steady_clock::now() < until; ++i) {
    const int64_t t = 1'000'000'000 + i * 20'000'000LL;
    vn::sim_truth_t truth{};
    truth.time_startup_ns = t;
    truth.lat_deg = lat0;
    truth.lon_deg = 7.5;
    truth.alt_m = 300.0;
    yawQuat(10.0, truth.quat_xyzw);
    truth.ypr_deg[0] = 10.0;
    lcm.publish("SIM_TRUTH", &truth);
    vn::ins_state_t s{};
    s.time_startup_ns = t - 20'000'000;  // one step behind: the truth covers it
    s.ins_status = vn::ins_state_t::INS_MODE_TRACKING;
    s.lat_deg = lat0 + 2.0 / rm / kDeg;
    s.lon_deg = 7.5;
    s.alt_m = 300.0;
    s.ypr_deg[0] = 11.0;
    yawQuat(11.0, s.quat_xyzw);
    lcm.publish("INS_STATE", &s);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  reader.join();
  EXPECT_NE(out.find("vn-estimator TRACKING: pos err 2.00 m"), std::string::npos) << out;
  EXPECT_NE(out.find("att err 1.00 deg"), std::string::npos) << out;
}

}  // namespace
