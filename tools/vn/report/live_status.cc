#include "vn/report/live_status.h"

#include <cmath>
#include <cstdio>

#include "vn/report/nav_error.h"

namespace vn::report {

const char* insModeName(int mode) {
  switch (mode & 3) {
    case 0: return "NOT_TRACKING";
    case 1: return "ALIGNING";
    case 2: return "TRACKING";
    default: return "LOSS_OF_GNSS";
  }
}

std::string formatLiveStatus(const char* name, const std::optional<NavSample>& solution,
                             const std::optional<TruthSample>& truth) {
  char line[256];
  if (!solution || solution->mode == 0) {
    // NOT_TRACKING: the filter has no solution; its numbers mean nothing yet.
    std::snprintf(line, sizeof line, "%s: %s", name, solution ? "NOT_TRACKING, no solution yet" : "no solution yet");
    return line;
  }
  if (!truth) {
    std::snprintf(line, sizeof line, "%s %-12s  lat %.6f lon %.6f alt %.1f  ypr %.1f %.1f %.1f", name,
                  insModeName(solution->mode), solution->lat_deg, solution->lon_deg, solution->alt_m,
                  solution->ypr_deg[0], solution->ypr_deg[1], solution->ypr_deg[2]);
    return line;
  }
  const NavError e = navError(*solution, *truth);
  const double h = std::hypot(e.pos_ned_m[0], e.pos_ned_m[1]);
  std::snprintf(line, sizeof line, "%s %s: pos err %.2f m (h %.2f v %.2f), att err %.2f deg", name,
                insModeName(solution->mode), std::hypot(h, e.pos_ned_m[2]), h, std::abs(e.pos_ned_m[2]),
                e.att_angle_deg);
  return line;
}

}  // namespace vn::report

namespace vn::report {

std::string formatHeaveStatus(const HeaveSample& heave, const std::optional<TruthSample>& truth) {
  char line[128];
  if (!heave.valid) return "heave: not valid (initializing, or no sea: heave_t.lcm)";
  if (truth)
    std::snprintf(line, sizeof line, "heave %+.2f m (true %+.2f, err %.2f)", heave.heave_m, truth->heave_m,
                  std::abs(heave.heave_m - truth->heave_m));
  else
    std::snprintf(line, sizeof line, "heave %+.2f m", heave.heave_m);
  return line;
}

}  // namespace vn::report
