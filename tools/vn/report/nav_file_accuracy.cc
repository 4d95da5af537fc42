#include "vn/report/nav_file_accuracy.h"

#include <cmath>

#include "vn/nav/rotations.h"
#include "vn/report/nav_error.h"

namespace vn::report {
namespace {

std::int64_t towNs(double tow_s) { return std::llround(tow_s * 1e9); }

template <typename Sample>
void fillCommon(const estimator::I2navNavRecord& r, Sample& s) {
  s.time_startup_ns = towNs(r.time);
  s.lat_deg = r.latitude_deg;
  s.lon_deg = r.longitude_deg;
  s.alt_m = r.height;
  s.ypr_deg[0] = r.yaw_deg;
  s.ypr_deg[1] = r.pitch_deg;
  s.ypr_deg[2] = r.roll_deg;
  const Eigen::Vector4d q =
      nav::xyzwFromQuaternion(nav::quaternionFromYpr(nav::yprFromDegrees({r.yaw_deg, r.pitch_deg, r.roll_deg})));
  for (int i = 0; i < 4; ++i) s.quat_xyzw[i] = q[i];
  for (int i = 0; i < 3; ++i) s.vel_ned_mps[i] = r.velocity_ned[i];
}

}  // namespace

protocol::Result<Accuracy> navFileAccuracy(const std::string& name, const std::vector<estimator::I2navNavRecord>& result,
                                           const std::vector<estimator::I2navNavRecord>& truth,
                                           const NavFileScoreOptions& options) {
  if (truth.empty()) return protocol::Status::Error("the truth .nav has no records");
  std::vector<TruthSample> truth_samples(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) fillCommon(truth[i], truth_samples[i]);
  const std::int64_t from = towNs(truth.front().time + options.skip_s);
  std::vector<NavSample> solutions;
  solutions.reserve(result.size());
  for (const auto& r : result) {
    NavSample s;
    fillCommon(r, s);
    s.mode = 2;  // a .nav has no status: every record is a solution
    if (s.time_startup_ns >= from) solutions.push_back(s);
  }
  // Epochs of both files fall on the same instants; a truth sample never
  // lies more than a few IMU intervals from the next.
  const std::vector<NavError> errors = navErrors(solutions, truth_samples);
  if (errors.empty())
    return protocol::Status::Error("no result epoch lies inside the truth's span (" + std::to_string(truth.front().time) +
                                   " to " + std::to_string(truth.back().time) + " s of week) after skipping " +
                                   std::to_string(options.skip_s) + " s: are they the same run?");
  return accuracy(name, errors);
}

}  // namespace vn::report
