#include "vn/report/accuracy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vn::report {

Accuracy accuracy(std::string name, const std::vector<NavError>& errors) {
  Accuracy a;
  a.name = std::move(name);
  // NOT_TRACKING (mode 0) solutions are no solutions: never compared.
  const bool any_tracking =
      std::any_of(errors.begin(), errors.end(), [](const NavError& e) { return e.mode >= 2; });
  a.tracking_only = any_tracking;
  double h2 = 0, v2 = 0, vel2 = 0, hvel2 = 0, y2 = 0, p2 = 0, r2 = 0;
  int sigma_axes = 0, within = 0;
  for (const NavError& e : errors) {
    if (e.mode == 0 || (any_tracking && e.mode < 2)) continue;
    ++a.samples;
    const double h = e.pos_ned_m[0] * e.pos_ned_m[0] + e.pos_ned_m[1] * e.pos_ned_m[1];
    h2 += h;
    a.horizontal_max_m = std::max(a.horizontal_max_m, std::sqrt(h));
    v2 += e.pos_ned_m[2] * e.pos_ned_m[2];
    for (double d : e.vel_ned_mps) vel2 += d * d;
    hvel2 += e.vel_ned_mps[0] * e.vel_ned_mps[0] + e.vel_ned_mps[1] * e.vel_ned_mps[1];
    y2 += e.ypr_deg[0] * e.ypr_deg[0];
    p2 += e.ypr_deg[1] * e.ypr_deg[1];
    r2 += e.ypr_deg[2] * e.ypr_deg[2];
    a.attitude_max_deg = std::max(a.attitude_max_deg, e.att_angle_deg);
    if (e.has_sigma)
      for (int i = 0; i < 3; ++i) {
        ++sigma_axes;
        if (std::abs(e.pos_ned_m[i]) <= 3.0 * e.pos_sigma_ned_m[i]) ++within;
      }
  }
  if (a.samples > 0) {
    const double n = a.samples;
    a.horizontal_rms_m = std::sqrt(h2 / n);
    a.vertical_rms_m = std::sqrt(v2 / n);
    a.velocity_rms_mps = std::sqrt(vel2 / n);
    a.horizontal_velocity_rms_mps = std::sqrt(hvel2 / n);
    a.yaw_rms_deg = std::sqrt(y2 / n);
    a.pitch_rms_deg = std::sqrt(p2 / n);
    a.roll_rms_deg = std::sqrt(r2 / n);
  }
  if (sigma_axes > 0) a.position_within_3sigma = static_cast<double>(within) / sigma_axes;
  return a;
}

std::string formatAccuracyTable(const std::vector<Accuracy>& rows) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-28s %7s %9s %9s %9s %9s %9s %8s %8s %8s %9s %8s\n", "solution vs SIM_TRUTH",
                "samples", "horiz RMS", "horiz max", "vert RMS", "vel RMS", "hvel RMS", "yaw RMS", "pitch", "roll",
                "att max", "in 3sig");
  out += line;
  std::snprintf(line, sizeof line, "%-28s %7s %9s %9s %9s %9s %9s %8s %8s %8s %9s %8s\n", "", "", "[m]", "[m]", "[m]",
                "[m/s]", "[m/s]", "[deg]", "[deg]", "[deg]", "[deg]", "[%]");
  out += line;
  for (const Accuracy& a : rows) {
    std::string name = a.name + (a.tracking_only ? "" : " *");
    if (a.samples == 0) {
      std::snprintf(line, sizeof line, "%-28s %7d   no solution: never left NOT_TRACKING\n", a.name.c_str(), 0);
      out += line;
      continue;
    }
    char sigma[16] = "-";
    if (a.position_within_3sigma >= 0) std::snprintf(sigma, sizeof sigma, "%.1f", 100.0 * a.position_within_3sigma);
    std::snprintf(line, sizeof line, "%-28s %7d %9.3f %9.3f %9.3f %9.3f %9.3f %8.3f %8.3f %8.3f %9.3f %8s\n",
                  name.c_str(), a.samples, a.horizontal_rms_m, a.horizontal_max_m, a.vertical_rms_m,
                  a.velocity_rms_mps, a.horizontal_velocity_rms_mps, a.yaw_rms_deg, a.pitch_rms_deg, a.roll_rms_deg, a.attitude_max_deg, sigma);
    out += line;
  }
  if (std::any_of(rows.begin(), rows.end(), [](const Accuracy& a) { return !a.tracking_only && a.samples > 0; }))
    out += "* never reached TRACKING mode: its ALIGNING solutions compared (NOT_TRACKING ones never are)\n";
  return out;
}

}  // namespace vn::report
