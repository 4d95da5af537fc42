#include "vn/report/nav_error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"

namespace vn::report {
namespace {

constexpr double kDeg = M_PI / 180.0;

double wrap180(double deg) {
  double w = std::fmod(deg + 180.0, 360.0);
  if (w < 0) w += 360.0;
  return w - 180.0;
}

Eigen::Quaterniond quat(const double xyzw[4]) {
  Eigen::Quaterniond q(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
  return q.normalized();
}

template <class T>
bool earlier(const T& a, const T& b) {
  return a.time_startup_ns < b.time_startup_ns;
}

}  // namespace

std::optional<TruthSample> interpolateTruth(const std::vector<TruthSample>& truth, int64_t t, int64_t max_gap_ns) {
  if (truth.empty() || t < truth.front().time_startup_ns || t > truth.back().time_startup_ns) return std::nullopt;
  auto hi = std::lower_bound(truth.begin(), truth.end(), t,
                             [](const TruthSample& s, int64_t v) { return s.time_startup_ns < v; });
  if (hi->time_startup_ns == t) return *hi;
  auto lo = hi - 1;
  const int64_t span = hi->time_startup_ns - lo->time_startup_ns;
  if (span > max_gap_ns) return std::nullopt;
  const double f = static_cast<double>(t - lo->time_startup_ns) / static_cast<double>(span);
  auto mix = [f](double a, double b) { return a + f * (b - a); };
  TruthSample s = *lo;
  s.time_startup_ns = t;
  s.lat_deg = mix(lo->lat_deg, hi->lat_deg);
  s.lon_deg = lo->lon_deg + f * wrap180(hi->lon_deg - lo->lon_deg);
  s.alt_m = mix(lo->alt_m, hi->alt_m);
  s.heave_m = mix(lo->heave_m, hi->heave_m);
  for (int i = 0; i < 3; ++i) s.vel_ned_mps[i] = mix(lo->vel_ned_mps[i], hi->vel_ned_mps[i]);
  const Eigen::Quaterniond q = quat(lo->quat_xyzw).slerp(f, quat(hi->quat_xyzw));
  const Eigen::Vector4d xyzw = nav::xyzwFromQuaternion(q);
  for (int i = 0; i < 4; ++i) s.quat_xyzw[i] = xyzw[i];
  const Eigen::Vector3d ypr = nav::yprToDegrees(nav::yprFromQuaternion(q));
  for (int i = 0; i < 3; ++i) s.ypr_deg[i] = ypr[i];
  return s;
}

NavError navError(const NavSample& est, const TruthSample& truth) {
  NavError e;
  e.time_startup_ns = est.time_startup_ns;
  e.mode = est.mode;
  const double lat = truth.lat_deg * kDeg, lon = truth.lon_deg * kDeg;
  const Eigen::Vector3d r_est = nav::ecefFromLla({est.lat_deg * kDeg, est.lon_deg * kDeg, est.alt_m});
  const Eigen::Vector3d r_true = nav::ecefFromLla({lat, lon, truth.alt_m});
  const Eigen::Vector3d d_ned = nav::rotationNedToEcef(lat, lon).transpose() * (r_est - r_true);
  for (int i = 0; i < 3; ++i) {
    e.pos_ned_m[i] = d_ned[i];
    e.vel_ned_mps[i] = est.vel_ned_mps[i] - truth.vel_ned_mps[i];
    e.ypr_deg[i] = wrap180(est.ypr_deg[i] - truth.ypr_deg[i]);
  }
  const double dot = std::abs(quat(est.quat_xyzw).dot(quat(truth.quat_xyzw)));
  e.att_angle_deg = 2.0 * std::acos(std::min(1.0, dot)) / kDeg;
  e.has_sigma = est.has_sigma;
  for (int i = 0; i < 3; ++i) {
    e.att_sigma_deg[i] = est.att_sigma_deg[i];
    e.pos_sigma_ned_m[i] = est.pos_sigma_ned_m[i];
    e.vel_sigma_ned_mps[i] = est.vel_sigma_ned_mps[i];
  }
  return e;
}

std::vector<NavError> navErrors(const std::vector<NavSample>& solutions, const std::vector<TruthSample>& truth) {
  std::vector<NavError> errors;
  errors.reserve(solutions.size());
  for (const NavSample& s : solutions)
    if (auto t = interpolateTruth(truth, s.time_startup_ns)) errors.push_back(navError(s, *t));
  return errors;
}

void sortByTime(LogData& data) {
  std::stable_sort(data.estimator.begin(), data.estimator.end(), earlier<NavSample>);
  std::stable_sort(data.device.begin(), data.device.end(), earlier<NavSample>);
  std::stable_sort(data.truth.begin(), data.truth.end(), earlier<TruthSample>);
  std::stable_sort(data.heave.begin(), data.heave.end(), earlier<HeaveSample>);
}

}  // namespace vn::report
