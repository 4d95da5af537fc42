#include "vn/sim/replay.h"

#include <charconv>
#include <cmath>
#include <fstream>

namespace vn::sim {
namespace {

constexpr double kDeg = 0.017453292519943295;

// Splits a data line into numbers; false with a reason when it cannot.
bool parseLine(const std::string& line, double* out, int max, int& count, std::string& why) {
  count = 0;
  const char* p = line.data();
  const char* end = p + line.size();
  while (p < end) {
    while (p < end && (*p == ' ' || *p == '\t' || *p == ',' || *p == '\r')) ++p;
    if (p == end) break;
    if (count == max) {
      why = "more than " + std::to_string(max) + " columns";
      return false;
    }
    double v = 0.0;
    auto [next, ec] = std::from_chars(p, end, v);
    if (ec != std::errc() || !std::isfinite(v) ||
        (next < end && *next != ' ' && *next != '\t' && *next != ',' && *next != '\r')) {
      why = "column " + std::to_string(count + 1) + " is not a number";
      return false;
    }
    out[count++] = v;
    p = next;
  }
  return true;
}

bool skip(const std::string& line) {
  for (char c : line) {
    if (c == '#') return true;
    if (c != ' ' && c != '\t' && c != '\r') return false;
  }
  return true;
}

}  // namespace

Result<std::vector<ReplayImuRecord>> readReplayImu(std::istream& in, const std::string& name) {
  std::vector<ReplayImuRecord> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (skip(line)) continue;
    double v[7];
    int n = 0;
    std::string why;
    const std::string where = name + " line " + std::to_string(number) + ": ";
    if (!parseLine(line, v, 7, n, why)) return Status::Error(where + why + "; expected t dthx dthy dthz dvx dvy dvz");
    if (n != 7) {
      return Status::Error(where + std::to_string(n) + " columns; expected 7: t dthx dthy dthz [rad] dvx dvy dvz [m/s]");
    }
    ReplayImuRecord r;
    r.time = v[0];
    r.delta_theta = {v[1], v[2], v[3]};
    r.delta_v = {v[4], v[5], v[6]};
    if (!out.empty()) {
      r.dt = r.time - out.back().time;
      if (!(r.dt > 0.0)) {
        return Status::Error(where + "time " + std::to_string(r.time) +
                             " does not increase; times must be strictly increasing");
      }
      if (out.size() == 1) out[0].dt = r.dt;
    }
    out.push_back(r);
  }
  if (out.size() < 2) return Status::Error(name + ": needs at least 2 IMU records, found " + std::to_string(out.size()));
  return out;
}

Result<std::vector<ReplayGnssRecord>> readReplayGnss(std::istream& in, const std::string& name) {
  std::vector<ReplayGnssRecord> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (skip(line)) continue;
    double v[13];
    int n = 0;
    std::string why;
    const std::string where = name + " line " + std::to_string(number) + ": ";
    if (!parseLine(line, v, 13, n, why)) return Status::Error(where + why + "; expected t lat lon h sN sE sD");
    if (n != 7 && n != 13) {
      return Status::Error(where + std::to_string(n) +
                           " columns; expected 7 (t lat[deg] lon[deg] h[m] sN sE sD[m]) or 13 (+ vN vE vD sVN sVE sVD)");
    }
    if (std::abs(v[1]) > 90.0 || std::abs(v[2]) > 360.0) {
      return Status::Error(where + "latitude must be within +-90 deg and longitude within +-360 deg");
    }
    if (v[4] < 0.0 || v[5] < 0.0 || v[6] < 0.0) return Status::Error(where + "sigmas must be >= 0");
    ReplayGnssRecord r;
    r.time = v[0];
    r.latitude = v[1] * kDeg;
    r.longitude = v[2] * kDeg;
    r.height = v[3];
    r.sigma_ned = {v[4], v[5], v[6]};
    if (n == 13) {
      r.has_velocity = true;
      r.velocity_ned = {v[7], v[8], v[9]};
      r.velocity_sigma_ned = {v[10], v[11], v[12]};
    }
    if (!out.empty() && !(r.time > out.back().time)) {
      return Status::Error(where + "time does not increase; times must be strictly increasing");
    }
    out.push_back(r);
  }
  return out;
}

Result<std::vector<ReplayImuRecord>> readReplayImuFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open the IMU file");
  return readReplayImu(in, path);
}

Result<std::vector<ReplayGnssRecord>> readReplayGnssFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open the GNSS file");
  return readReplayGnss(in, path);
}

ImuMeasurement replayMeasurement(const ReplayImuRecord& r) {
  ImuMeasurement m;
  m.dt = r.dt;
  m.delta_theta = r.delta_theta;
  m.delta_v = r.delta_v;
  if (r.dt > 0.0) {
    m.gyro = r.delta_theta / r.dt;
    m.accel = r.delta_v / r.dt;
  }
  return m;
}

GnssFix replayFix(const ReplayGnssRecord& r, int num_sats) {
  GnssFix f;
  f.time = r.time;
  f.delivery_time = r.time;
  f.fix = GnssFixType::k3D;
  f.num_sats = num_sats;
  f.latitude = r.latitude;
  f.longitude = r.longitude;
  f.height = r.height;
  f.velocity_ned = r.velocity_ned;
  f.position_sigma_ned = r.sigma_ned;
  f.speed_sigma = r.has_velocity ? r.velocity_sigma_ned.norm() : 0.0;
  return f;
}

TruthState replayTruth(double time) {
  TruthState t;
  t.time = time;
  t.valid = false;
  return t;
}

}  // namespace vn::sim
