#include "vn/estimator/i2nav_format.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include "vn/nav/rotations.h"

namespace vn::estimator {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr std::size_t kMaxColumns = 16;

struct Line {
  int number = 0;
  std::size_t count = 0;
  double v[kMaxColumns] = {};
};

// Reads the next record line into `line`; false at the end.  A field that is
// not a finite number is an error naming it.
Result<bool> nextLine(std::istream& in, const std::string& name, std::string& text, Line& line) {
  while (std::getline(in, text)) {
    ++line.number;
    std::size_t i = 0;
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
    if (i == text.size() || text[i] == '#') continue;
    line.count = 0;
    const char* p = text.c_str() + i;
    while (true) {
      while (*p == ' ' || *p == '\t' || *p == ',' || *p == '\r') ++p;
      if (*p == '\0') break;
      if (line.count == kMaxColumns) {
        return Status::Error(name + ":" + std::to_string(line.number) + ": more than " +
                             std::to_string(kMaxColumns) + " fields");
      }
      char* end = nullptr;
      errno = 0;
      const double value = std::strtod(p, &end);
      const bool separator_follows = *end == '\0' || *end == ' ' || *end == '\t' || *end == ',' || *end == '\r';
      if (end == p || !separator_follows || !std::isfinite(value)) {
        const char* stop = p;
        while (*stop != '\0' && *stop != ' ' && *stop != '\t' && *stop != ',' && *stop != '\r') ++stop;
        return Status::Error(name + ":" + std::to_string(line.number) + ": field " + std::to_string(line.count + 1) +
                             " '" + std::string(p, stop) + "' is not a finite number");
      }
      line.v[line.count++] = value;
      p = end;
    }
    return true;
  }
  return false;
}

Status lineError(const std::string& name, const Line& line, const std::string& what) {
  return Status::Error(name + ":" + std::to_string(line.number) + ": " + what);
}

// Calls on_line(line) for every record line; the first error, a field that
// is not a number or what on_line returns, ends the read.
template <typename OnLine>
Status forEachLine(std::istream& in, const std::string& name, OnLine on_line) {
  std::string text;
  Line line;
  while (true) {
    auto more = nextLine(in, name, text, line);
    if (!more) return more.status();
    if (!*more) return Status::Ok();
    if (Status s = on_line(line); !s.ok()) return s;
  }
}

Status notAfterPrevious(const std::string& name, const Line& line, double time, double previous) {
  return lineError(name, line,
                   "time " + std::to_string(time) + " s is not after the previous record's " +
                       std::to_string(previous) + " s; expected strictly increasing times");
}

template <typename T, typename Reader>
Result<T> readFile(const std::string& path, Reader reader) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open the file");
  return reader(in, path);
}

}  // namespace

Result<std::vector<nav::ImuSample>> readI2navImu(std::istream& in, const std::string& name) {
  std::vector<nav::ImuSample> out;
  const Status read = forEachLine(in, name, [&](const Line& line) -> Status {
    if (line.count != 7 && line.count != 8) {
      return lineError(name, line,
                       std::to_string(line.count) +
                           " fields; expected 7: t dtheta_x dtheta_y dtheta_z [rad] dv_x dv_y dv_z [m/s] "
                           "(an 8th, odometer, is allowed)");
    }
    nav::ImuSample s;
    s.time = line.v[0];
    s.delta_theta = {line.v[1], line.v[2], line.v[3]};
    s.delta_v = {line.v[4], line.v[5], line.v[6]};
    if (!out.empty()) {
      const double dt = s.time - out.back().time;
      if (!(dt > 0.0)) return notAfterPrevious(name, line, s.time, out.back().time);
      s.dt = dt < 0.1 ? dt : out.back().dt;
      if (out.size() == 1) out.front().dt = s.dt;
    }
    out.push_back(s);
    return Status::Ok();
  });
  if (!read.ok()) return read;
  if (out.size() < 2) {
    return Status::Error(name + ": " + std::to_string(out.size()) +
                         " IMU records; expected at least 2 (the interval comes from the times)");
  }
  return out;
}

Result<std::vector<nav::GnssSample>> readI2navGnss(std::istream& in, const std::string& name, int num_sats) {
  std::vector<nav::GnssSample> out;
  const Status read = forEachLine(in, name, [&](const Line& line) -> Status {
    if (line.count != 7 && line.count != 13) {
      return lineError(name, line,
                       std::to_string(line.count) +
                           " fields; expected 7: t lat [deg] lon [deg] h [m] sigma_N sigma_E sigma_D [m] (or 13 "
                           "with vN vE vD after h and their sigmas at the end)");
    }
    const double* v = line.v;
    if (std::abs(v[1]) > 90.0 || v[2] < -180.0 || v[2] > 360.0) {
      return lineError(name, line, "latitude " + std::to_string(v[1]) + " / longitude " + std::to_string(v[2]) +
                                       " deg out of range; expected |lat| <= 90, -180 <= lon <= 360");
    }
    nav::GnssSample g;
    g.time = v[0];
    g.fix = 3;
    g.num_sats = num_sats;
    g.latitude = v[1] * kDegToRad;
    g.longitude = v[2] * kDegToRad;
    g.height = v[3];
    const int sigma_at = line.count == 7 ? 4 : 7;
    g.position_sigma = {v[sigma_at], v[sigma_at + 1], v[sigma_at + 2]};
    if (!(g.position_sigma.minCoeff() > 0.0)) {
      return lineError(name, line, "position sigmas must be > 0 m (columns " + std::to_string(sigma_at + 1) + "-" +
                                       std::to_string(sigma_at + 3) + ")");
    }
    if (line.count == 13) {
      g.has_velocity = true;
      g.velocity_ned = {v[4], v[5], v[6]};
      g.velocity_sigma = std::max({v[10], v[11], v[12]});
      if (!(std::min({v[10], v[11], v[12]}) > 0.0)) {
        return lineError(name, line, "velocity sigmas must be > 0 m/s (columns 11-13)");
      }
    }
    if (!out.empty() && !(g.time > out.back().time)) return notAfterPrevious(name, line, g.time, out.back().time);
    out.push_back(g);
    return Status::Ok();
  });
  if (!read.ok()) return read;
  return out;
}

Result<std::vector<I2navNavRecord>> readI2navNav(std::istream& in, const std::string& name) {
  std::vector<I2navNavRecord> out;
  const Status read = forEachLine(in, name, [&](const Line& line) -> Status {
    if (line.count != 11) {
      return lineError(name, line,
                       std::to_string(line.count) +
                           " fields; expected 11: week t lat lon [deg] h [m] vN vE vD [m/s] roll pitch yaw [deg]");
    }
    const double* v = line.v;
    if (v[0] != std::floor(v[0]) || v[0] < 0.0) {
      return lineError(name, line, "week '" + std::to_string(v[0]) + "' is not a whole number >= 0");
    }
    I2navNavRecord r;
    r.week = static_cast<int>(v[0]);
    r.time = v[1];
    r.latitude_deg = v[2];
    r.longitude_deg = v[3];
    r.height = v[4];
    r.velocity_ned = {v[5], v[6], v[7]};
    r.roll_deg = v[8];
    r.pitch_deg = v[9];
    r.yaw_deg = v[10];
    out.push_back(r);
    return Status::Ok();
  });
  if (!read.ok()) return read;
  return out;
}

Result<std::vector<nav::ImuSample>> readI2navImuFile(const std::string& path) {
  return readFile<std::vector<nav::ImuSample>>(path, [](std::istream& in, const std::string& n) {
    return readI2navImu(in, n);
  });
}
Result<std::vector<nav::GnssSample>> readI2navGnssFile(const std::string& path, int num_sats) {
  return readFile<std::vector<nav::GnssSample>>(path, [num_sats](std::istream& in, const std::string& n) {
    return readI2navGnss(in, n, num_sats);
  });
}
Result<std::vector<I2navNavRecord>> readI2navNavFile(const std::string& path) {
  return readFile<std::vector<I2navNavRecord>>(path, [](std::istream& in, const std::string& n) {
    return readI2navNav(in, n);
  });
}

void writeI2navImu(std::ostream& out, const nav::ImuSample& s) {
  char buf[256];
  const int n = std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", s.time,
                              s.delta_theta.x(), s.delta_theta.y(), s.delta_theta.z(), s.delta_v.x(), s.delta_v.y(),
                              s.delta_v.z());
  out.write(buf, n);
}

void writeI2navGnss(std::ostream& out, const nav::GnssSample& g) {
  char buf[400];
  int n = std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g", g.time, g.latitude * kRadToDeg,
                        g.longitude * kRadToDeg, g.height);
  if (g.has_velocity) {
    n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), " %.17g %.17g %.17g", g.velocity_ned.x(),
                       g.velocity_ned.y(), g.velocity_ned.z());
  }
  n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), " %.17g %.17g %.17g", g.position_sigma.x(),
                     g.position_sigma.y(), g.position_sigma.z());
  if (g.has_velocity) {
    n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), " %.17g %.17g %.17g", g.velocity_sigma,
                       g.velocity_sigma, g.velocity_sigma);
  }
  buf[n++] = '\n';
  out.write(buf, n);
}

void writeI2navNav(std::ostream& out, const I2navNavRecord& r) {
  char buf[320];
  const int n = std::snprintf(buf, sizeof buf, "%d %.6f %.10f %.10f %.4f %.4f %.4f %.4f %.6f %.6f %.6f\n", r.week,
                              r.time, r.latitude_deg, r.longitude_deg, r.height, r.velocity_ned.x(),
                              r.velocity_ned.y(), r.velocity_ned.z(), r.roll_deg, r.pitch_deg, r.yaw_deg);
  out.write(buf, n);
}

I2navNavRecord navRecordFromSolution(const nav::NavSolution& s, int week) {
  I2navNavRecord r;
  r.week = week;
  r.time = s.time;
  r.latitude_deg = s.latitude * kRadToDeg;
  r.longitude_deg = s.longitude * kRadToDeg;
  r.height = s.height;
  r.velocity_ned = s.velocity_ned;
  // Wrapping only what is out of range: wrapPi's arithmetic would cost an ulp or two of every angle.
  auto inRange = [](double a) { return a >= -std::numbers::pi && a < std::numbers::pi ? a : nav::wrapPi(a); };
  r.yaw_deg = inRange(s.ypr.x()) * kRadToDeg;
  r.pitch_deg = s.ypr.y() * kRadToDeg;
  r.roll_deg = inRange(s.ypr.z()) * kRadToDeg;
  return r;
}

}  // namespace vn::estimator
