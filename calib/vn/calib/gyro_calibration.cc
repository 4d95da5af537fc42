#include "vn/calib/gyro_calibration.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "vn/calib/fit_support.h"

namespace vn::calib {
namespace {

using detail::fixed;
using detail::general;

constexpr double kDeg = 180.0 / std::numbers::pi;

// q' = 1/2 q (x) (0, w): the attitude of the current body frame in the frame
// of the movement's start (Hamilton product, scalar first in this file).
template <typename T>
void quaternionRate(const T q[4], const T w[3], T out[4]) {
  out[0] = -0.5 * (q[1] * w[0] + q[2] * w[1] + q[3] * w[2]);
  out[1] = 0.5 * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]);
  out[2] = 0.5 * (q[0] * w[1] + q[3] * w[0] - q[1] * w[2]);
  out[3] = 0.5 * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
}

// w = C r with C row-major.
template <typename T>
void apply(const T* c, const Eigen::Vector3d& r, T w[3]) {
  for (int i = 0; i < 3; ++i) w[i] = c[3 * i] * r(0) + c[3 * i + 1] * r(1) + c[3 * i + 2] * r(2);
}

// RK4 over samples [0, n): rate linear between samples, so the midpoint stages
// use the mean of the two ends.  The quaternion is normalised once at the end:
// RK4 keeps its norm to O(h^5) per step, far below the residuals.
template <typename T>
void integrateMovement(const Eigen::Vector3d* r, const double* dt, std::size_t n, const T* c, T q[4]) {
  q[0] = T(1.0);
  q[1] = T(0.0);
  q[2] = T(0.0);
  q[3] = T(0.0);
  T w0[3], w1[3], wm[3], k1[4], k2[4], k3[4], k4[4], tmp[4];
  apply(c, r[0], w0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double h = dt[k];
    apply(c, r[k + 1], w1);
    for (int i = 0; i < 3; ++i) wm[i] = 0.5 * (w0[i] + w1[i]);
    quaternionRate(q, w0, k1);
    for (int i = 0; i < 4; ++i) tmp[i] = q[i] + (0.5 * h) * k1[i];
    quaternionRate(tmp, wm, k2);
    for (int i = 0; i < 4; ++i) tmp[i] = q[i] + (0.5 * h) * k2[i];
    quaternionRate(tmp, wm, k3);
    for (int i = 0; i < 4; ++i) tmp[i] = q[i] + h * k3[i];
    quaternionRate(tmp, w1, k4);
    for (int i = 0; i < 4; ++i) q[i] += (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    for (int i = 0; i < 3; ++i) w0[i] = w1[i];
  }
  using std::sqrt;
  const T norm = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) q[i] /= norm;
}

// R^T u: the start frame's vector u seen in the end frame, R the rotation of q.
template <typename T>
void rotateInverse(const T q[4], const Eigen::Vector3d& u, T out[3]) {
  const T &w = q[0], &x = q[1], &y = q[2], &z = q[3];
  // Columns of R are the rows of R^T.
  out[0] = (1.0 - 2.0 * (y * y + z * z)) * u(0) + 2.0 * (x * y + w * z) * u(1) + 2.0 * (x * z - w * y) * u(2);
  out[1] = 2.0 * (x * y - w * z) * u(0) + (1.0 - 2.0 * (x * x + z * z)) * u(1) + 2.0 * (y * z + w * x) * u(2);
  out[2] = 2.0 * (x * z + w * y) * u(0) + 2.0 * (y * z - w * x) * u(1) + (1.0 - 2.0 * (x * x + y * y)) * u(2);
}

struct MovementResidual {
  const Eigen::Vector3d* r;  // scaled bias-free rates of the movement's samples
  const double* dt;          // dt[k] = t[k + 1] - t[k]
  std::size_t n;
  Eigen::Vector3d u_before, u_after;  // unit gravity directions
  template <typename T>
  bool operator()(const T* c, T* residual) const {
    T q[4], predicted[3];
    integrateMovement(r, dt, n, c, q);
    rotateInverse(q, u_before, predicted);
    for (int i = 0; i < 3; ++i) residual[i] = u_after(i) - predicted[i];
    return true;
  }
};

struct Movement {
  std::size_t first = 0, last = 0;  // gyro samples [first, last], inclusive
  Eigen::Vector3d u_before, u_after;
};

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Result<std::vector<Movement>> findMovements(const Vector3Series& gyro, const std::vector<StaticPose>& poses) {
  std::vector<Movement> out;
  const auto& t = gyro.time;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const StaticPose& p = poses[i];
    if (!(p.end_time >= p.start_time) || !p.gravity.allFinite() || !(p.gravity.norm() > 0.0)) {
      return Status::Error("gyro calibration: static pose " + std::to_string(i) +
                           " has end before start or no gravity direction");
    }
    if (i > 0 && !(p.start_time > poses[i - 1].end_time)) {
      return Status::Error("gyro calibration: static pose " + std::to_string(i) +
                           " starts before the one before it ends; poses must be in time order");
    }
  }
  if (poses.front().start_time < t.front() || poses.back().end_time > t.back()) {
    return Status::Error("gyro calibration: the static poses span " + fixed(poses.front().start_time, 3) + " to " +
                         fixed(poses.back().end_time, 3) + " s but the gyro record spans " + fixed(t.front(), 3) +
                         " to " + fixed(t.back(), 3) + " s; accel and gyro must be the same recording");
  }
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    Movement m;
    // Last sample at or before the end of pose i, first at or after the start of pose i + 1.
    m.last = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), poses[i + 1].start_time) - t.begin());
    const auto after_end = std::upper_bound(t.begin(), t.end(), poses[i].end_time);
    m.first = static_cast<std::size_t>(after_end - t.begin()) - 1;
    if (m.last >= t.size() || m.last <= m.first) {
      return Status::Error("gyro calibration: no gyro samples between static poses " + std::to_string(i) + " and " +
                           std::to_string(i + 1) + " (" + fixed(poses[i].end_time, 3) + " to " +
                           fixed(poses[i + 1].start_time, 3) + " s)");
    }
    m.u_before = poses[i].gravity.normalized();
    m.u_after = poses[i + 1].gravity.normalized();
    out.push_back(m);
  }
  return out;
}

Result<Eigen::Vector3d> staticBias(const Vector3Series& gyro, const std::vector<StaticPose>& poses,
                                   GyroCalibrationOptions::BiasSource source) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  const std::size_t n_poses = source == GyroCalibrationOptions::BiasSource::kInitialInterval ? 1 : poses.size();
  for (std::size_t i = 0; i < n_poses; ++i) {
    const auto begin = std::lower_bound(gyro.time.begin(), gyro.time.end(), poses[i].start_time);
    const auto end = std::upper_bound(gyro.time.begin(), gyro.time.end(), poses[i].end_time);
    for (auto it = begin; it < end; ++it) sum += gyro.value[static_cast<std::size_t>(it - gyro.time.begin())];
    count += static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, end - begin));
  }
  if (count == 0) {
    return Status::Error("gyro calibration: no gyro samples inside the static pose(s) used for the bias (" +
                         fixed(poses[0].start_time, 3) + " to " + fixed(poses[0].end_time, 3) + " s)");
  }
  return Eigen::Vector3d(sum / static_cast<double>(count));
}

std::vector<double> movementErrors(const std::vector<Movement>& movements, const std::vector<Eigen::Vector3d>& r,
                                   const std::vector<double>& dt, const double c[9]) {
  std::vector<double> e;
  e.reserve(movements.size());
  for (const Movement& m : movements) {
    double q[4], predicted[3];
    integrateMovement(&r[m.first], &dt[m.first], m.last - m.first + 1, c, q);
    rotateInverse(q, m.u_before, predicted);
    const double angle = angleBetween(Eigen::Vector3d(predicted[0], predicted[1], predicted[2]), m.u_after);
    // A "before" compensation far from the truth (identity on raw counts)
    // makes the integration diverge: the prediction is then worthless, the
    // largest possible error.
    e.push_back(std::isfinite(angle) ? angle : std::numbers::pi);
  }
  return e;
}

std::vector<double> periods(const std::vector<double>& t) {
  std::vector<double> dt(t.size(), 0.0);
  for (std::size_t k = 0; k + 1 < t.size(); ++k) dt[k] = t[k + 1] - t[k];
  return dt;
}

double sumSquares(const std::vector<double>& e) {
  double s = 0.0;
  for (double v : e) s += v * v;
  return s;
}

// The starting scale: over a movement the gravity direction turns by at
// most the rotation angle, which is at most s times the integrated raw rate;
// for a turn about one axis across gravity the two are equal.  The largest
// ratio over the movements is therefore close to s from below; the few
// multiples tried above it take up the rest.
double estimateScale(const std::vector<Movement>& movements, const std::vector<Eigen::Vector3d>& bias_free,
                     const std::vector<double>& dt) {
  std::vector<double> ratios;
  for (const Movement& m : movements) {
    const double turn = angleBetween(m.u_before, m.u_after);
    if (turn < 20.0 / kDeg) continue;  // small turns say little about the scale
    double path = 0.0;
    for (std::size_t k = m.first; k < m.last; ++k) path += 0.5 * (bias_free[k].norm() + bias_free[k + 1].norm()) * dt[k];
    if (path > 0.0) ratios.push_back(turn / path);
  }
  if (ratios.empty()) return 0.0;
  // The second largest, when there are enough: one movement with a wrong
  // gravity direction must not set the scale.
  std::sort(ratios.begin(), ratios.end());
  return ratios.size() >= 4 ? ratios[ratios.size() - 2] : ratios.back();
}

}  // namespace

std::vector<double> rotationErrors(const Vector3Series& gyro, const std::vector<StaticPose>& poses,
                                   const Eigen::Matrix3d& C, const Eigen::Vector3d& B) {
  if (poses.size() < 2 || gyro.size() < 2) return {};
  auto movements = findMovements(gyro, poses);
  if (!movements) return {};
  std::vector<Eigen::Vector3d> r(gyro.size());
  for (std::size_t k = 0; k < gyro.size(); ++k) r[k] = gyro.value[k] - B;
  const double c[9] = {C(0, 0), C(0, 1), C(0, 2), C(1, 0), C(1, 1), C(1, 2), C(2, 0), C(2, 1), C(2, 2)};
  return movementErrors(*movements, r, periods(gyro.time), c);
}

Result<GyroCalibration> calibrateGyro(const Vector3Series& gyro, const std::vector<StaticPose>& poses,
                                      const GyroCalibrationOptions& options) {
  if (poses.size() < static_cast<std::size_t>(kMinGyroMovements) + 1) {
    return Status::Error("gyro calibration: " + std::to_string(poses.size()) + " static poses give " +
                         std::to_string(poses.empty() ? 0 : poses.size() - 1) + " movements; C has 9 parameters and needs at least " +
                         std::to_string(kMinGyroMovements) + " movements (12 or more, turning about every axis, for a good fit)");
  }
  if (gyro.size() < 2) return Status::Error("gyro calibration: fewer than 2 gyro samples");
  auto found = findMovements(gyro, poses);
  if (!found) return found.status();
  const std::vector<Movement>& movements = *found;
  auto bias = staticBias(gyro, poses, options.bias_source);
  if (!bias) return bias.status();

  const std::vector<double> dt = periods(gyro.time);
  std::vector<Eigen::Vector3d> bias_free(gyro.size());
  for (std::size_t k = 0; k < gyro.size(); ++k) bias_free[k] = gyro.value[k] - *bias;

  double s0 = options.initial_scale;
  if (!(s0 > 0.0)) {
    const double lower = estimateScale(movements, bias_free, dt);
    if (!(lower > 0.0)) {
      return Status::Error("gyro calibration: no movement between the static poses turns the gravity direction by 20 deg "
                           "or more; nothing to fit the scale to (turn the sensor between positions)");
    }
    // Try a few multiples of the lower bound with C = s I and keep the best.
    double best = INFINITY;
    for (double f : {1.0, 1.1, 1.25, 1.4}) {
      const double c[9] = {lower * f, 0, 0, 0, lower * f, 0, 0, 0, lower * f};
      const double cost = sumSquares(movementErrors(movements, bias_free, dt, c));
      if (cost < best) {
        best = cost;
        s0 = lower * f;
      }
    }
  }

  // The fit works on rates scaled by s0 so its parameters start at identity.
  std::vector<Eigen::Vector3d> scaled(bias_free.size());
  for (std::size_t k = 0; k < bias_free.size(); ++k) scaled[k] = s0 * bias_free[k];
  double c[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  ceres::Problem problem;
  for (const Movement& m : movements) {
    auto* functor = new MovementResidual{&scaled[m.first], &dt[m.first], m.last - m.first + 1, m.u_before, m.u_after};
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MovementResidual, 3, 9>(functor),
                             new ceres::HuberLoss(options.robust_loss_scale), c);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(detail::quietSolverOptions(options.max_iterations), &problem, &summary);
  if (!summary.IsSolutionUsable()) return Status::Error("gyro calibration: the fit failed (" + summary.message + ")");

  GyroCalibration out;
  CompensationResult& r = out.result;
  r.kind = SensorKind::kGyro;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.C(i, j) = s0 * c[3 * i + j];
  }
  r.B = *bias;
  r.reference_norm = 0.0;  // no magnitude is fitted: gravity directions are unit vectors
  r.n_samples = static_cast<int>(movements.size());
  r.condition_number = detail::conditionNumber(problem);
  out.initial_scale = s0;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.rotation_error_after = movementErrors(movements, scaled, dt, c);
  {
    std::vector<Eigen::Vector3d> before(gyro.size());
    for (std::size_t k = 0; k < gyro.size(); ++k) before[k] = gyro.value[k] - options.before_B;
    const Eigen::Matrix3d& C = options.before_C;
    const double cb[9] = {C(0, 0), C(0, 1), C(0, 2), C(1, 0), C(1, 1), C(1, 2), C(2, 0), C(2, 1), C(2, 2)};
    out.rotation_error_before = movementErrors(movements, before, dt, cb);
  }
  detail::rmsMax(out.rotation_error_before, r.residual_rms_before, r.residual_max_before);
  detail::rmsMax(out.rotation_error_after, r.residual_rms_after, r.residual_max_after);

  const double rms_deg = r.residual_rms_after * kDeg;
  const int n = r.n_samples;
  const std::string figures = "rotation-matching RMS " + fixed(rms_deg, 3) + " deg over " + std::to_string(n) + " movements";
  if (!(r.condition_number <= options.max_condition_number)) {
    r.verdict = Verdict::kReject;
    r.reason = "the movements do not determine all 9 entries of C (condition number " + general(r.condition_number) +
               "); needs more orientations: turn about every axis, not about gravity";
  } else if (rms_deg > options.marginal_rms_deg) {
    r.verdict = Verdict::kReject;
    r.reason = figures + ", above " + fixed(options.marginal_rms_deg, 2) +
               " deg: the static intervals were disturbed or the gyro saturated during a movement";
  } else if (rms_deg > options.accept_rms_deg) {
    r.verdict = Verdict::kMarginal;
    r.reason = figures + ", above the " + fixed(options.accept_rms_deg, 2) + " deg accept limit";
  } else if (n < options.accept_min_movements) {
    r.verdict = Verdict::kMarginal;
    r.reason = figures + "; needs more orientations: " + std::to_string(options.accept_min_movements) +
               " or more movements make the fit trustworthy";
  } else {
    r.verdict = Verdict::kAccept;
    r.reason = figures;
  }
  return out;
}

}  // namespace vn::calib
