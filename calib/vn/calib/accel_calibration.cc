#include "vn/calib/accel_calibration.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "vn/calib/fit_support.h"

namespace vn::calib {
namespace {

using detail::fixed;
using detail::general;

// |C (a - B)| - 1 for one normalised static mean; C upper-triangular as
// c = [c00, c01, c02, c11, c12, c22].
struct NormResidual {
  Eigen::Vector3d a;
  template <typename T>
  bool operator()(const T* c, const T* b, T* r) const {
    const T d0 = a(0) - b[0], d1 = a(1) - b[1], d2 = a(2) - b[2];
    const T x0 = c[0] * d0 + c[1] * d1 + c[2] * d2;
    const T x1 = c[3] * d1 + c[4] * d2;
    const T x2 = c[5] * d2;
    r[0] = sqrt(x0 * x0 + x1 * x1 + x2 * x2) - 1.0;
    return true;
  }
};

// Algebraic ellipsoid through the normalised means: x^T M x + 2 w^T x + d = 0,
// the smallest singular direction of the design matrix.  (x - b)^T M' (x - b) = 1
// with M' = C^T C and C upper-triangular is the Cholesky factor: exactly the
// model, so the result is a start the geometric fit only refines.
bool ellipsoidStart(const std::vector<Eigen::Vector3d>& x, double c[6], double b[3]) {
  Eigen::Matrix<double, 10, 10> ata = Eigen::Matrix<double, 10, 10>::Zero();
  for (const Eigen::Vector3d& p : x) {
    Eigen::Matrix<double, 10, 1> row;
    row << p(0) * p(0), p(1) * p(1), p(2) * p(2), 2 * p(0) * p(1), 2 * p(0) * p(2), 2 * p(1) * p(2), 2 * p(0),
        2 * p(1), 2 * p(2), 1.0;
    ata += row * row.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 10, 10>> es(ata);
  // One quadric through the points: a single small singular value.  Points in
  // a plane or on a line leave several, and any mix of them is a "solution".
  const auto& ev = es.eigenvalues();
  if (!(ev(1) > 1e-10 * ev(9))) return false;
  const Eigen::Matrix<double, 10, 1> v = es.eigenvectors().col(0);
  Eigen::Matrix3d m;
  m << v(0), v(3), v(4), v(3), v(1), v(5), v(4), v(5), v(2);
  const Eigen::Vector3d w(v(6), v(7), v(8));
  Eigen::LDLT<Eigen::Matrix3d> ldlt(m);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::Vector3d centre = -ldlt.solve(w);
  const double r = centre.dot(m * centre) - v(9);
  if (!std::isfinite(r) || r == 0.0) return false;
  Eigen::LLT<Eigen::Matrix3d> llt(m / r);
  if (llt.info() != Eigen::Success) return false;  // not an ellipsoid: a hyperboloid, or degenerate
  const Eigen::Matrix3d u = llt.matrixU();
  c[0] = u(0, 0); c[1] = u(0, 1); c[2] = u(0, 2); c[3] = u(1, 1); c[4] = u(1, 2); c[5] = u(2, 2);
  for (int i = 0; i < 3; ++i) b[i] = centre(i);
  return true;
}

std::vector<double> normErrors(const std::vector<Eigen::Vector3d>& means, const Eigen::Matrix3d& C,
                               const Eigen::Vector3d& B, double g) {
  std::vector<double> e;
  e.reserve(means.size());
  for (const Eigen::Vector3d& a : means) e.push_back((C * (a - B)).norm() - g);
  return e;
}

}  // namespace

Result<AccelCalibration> calibrateAccelerometer(const std::vector<Eigen::Vector3d>& static_means,
                                                const AccelCalibrationOptions& options) {
  const double g = options.gravity;
  if (!(g > 0.0) || !std::isfinite(g)) {
    return Status::Error("accelerometer calibration: gravity " + std::to_string(g) + " must be a positive magnitude (m/s^2, e.g. 9.80665)");
  }
  const int n = static_cast<int>(static_means.size());
  if (n < kMinAccelPositions) {
    return Status::Error("accelerometer calibration: " + std::to_string(n) + " static positions; C and B have 9 parameters, so at least " +
                         std::to_string(kMinAccelPositions) + " are needed (12 or more, each axis up and down, for a good fit)");
  }
  for (int i = 0; i < n; ++i) {
    if (!static_means[static_cast<std::size_t>(i)].allFinite()) {
      return Status::Error("accelerometer calibration: static mean " + std::to_string(i) + " is not finite");
    }
  }

  // Work on means centred and scaled to about the unit sphere, so the
  // parameters are of order one whatever the input units (raw counts or m/s^2).
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& a : static_means) centre += a;
  centre /= n;
  double spread = 0.0;
  for (const Eigen::Vector3d& a : static_means) spread += (a - centre).squaredNorm();
  spread = std::sqrt(spread / n);
  if (!(spread > 1e-12 * centre.norm())) {  // relative: the mean of equal values need not equal them exactly
    return Status::Error("accelerometer calibration: every static mean is the same; the positions must differ (turn the sensor)");
  }
  std::vector<Eigen::Vector3d> x;
  x.reserve(static_means.size());
  for (const Eigen::Vector3d& a : static_means) x.push_back((a - centre) / spread);

  double c[6], b[3];
  if (!ellipsoidStart(x, c, b)) {
    return Status::Error("accelerometer calibration: the " + std::to_string(n) +
                         " static means do not determine an ellipsoid (positions too similar, or all in one plane); "
                         "needs more orientations, each axis up and down");
  }

  ceres::Problem problem;
  for (const Eigen::Vector3d& p : x) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<NormResidual, 1, 6, 3>(new NormResidual{p}),
                             new ceres::HuberLoss(options.robust_loss_scale), c, b);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(detail::quietSolverOptions(options.max_iterations), &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    return Status::Error("accelerometer calibration: the fit failed (" + summary.message + ")");
  }
  const double condition = detail::conditionNumber(problem);

  Eigen::Matrix3d cn;
  cn << c[0], c[1], c[2], 0.0, c[3], c[4], 0.0, 0.0, c[5];
  AccelCalibration out;
  CompensationResult& r = out.result;
  r.kind = SensorKind::kAccel;
  r.C = cn * (g / spread);
  r.B = centre + spread * Eigen::Vector3d(b[0], b[1], b[2]);
  // A fit may converge to the mirrored solution (-C gives the same norms);
  // the compensation keeps each axis's sign.
  for (int i = 0; i < 3; ++i) {
    if (r.C(i, i) < 0.0) r.C.row(i) *= -1.0;
  }
  r.reference_norm = g;
  r.n_samples = n;
  r.condition_number = condition;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.norm_error_before = normErrors(static_means, options.before_C, options.before_B, g);
  out.norm_error_after = normErrors(static_means, r.C, r.B, g);
  detail::rmsMax(out.norm_error_before, r.residual_rms_before, r.residual_max_before);
  detail::rmsMax(out.norm_error_after, r.residual_rms_after, r.residual_max_after);

  const std::string figures = "norm error RMS " + general(r.residual_rms_after) + " m/s^2 (" +
                              fixed(100.0 * r.residual_rms_after / g, 3) + " % of g) over " + std::to_string(n) +
                              " static positions";
  if (!(condition <= options.max_condition_number)) {
    r.verdict = Verdict::kReject;
    r.reason = "the static positions do not determine all 9 parameters (condition number " + general(condition) +
               "); needs more orientations: hold each axis up and down";
  } else if (r.residual_rms_after > options.marginal_rms * g) {
    r.verdict = Verdict::kReject;
    r.reason = figures + ", above " + fixed(100.0 * options.marginal_rms, 2) +
               " %: the intervals were not static (disturbed) or the gravity value is wrong";
  } else if (r.residual_rms_after > options.accept_rms * g) {
    r.verdict = Verdict::kMarginal;
    r.reason = figures + ", above the " + fixed(100.0 * options.accept_rms, 2) +
               " % accept limit: hold each position steadier and longer";
  } else if (n < options.accept_min_intervals) {
    r.verdict = Verdict::kMarginal;
    r.reason = figures + "; needs more orientations: " + std::to_string(options.accept_min_intervals) +
               " or more make the fit trustworthy";
  } else {
    r.verdict = Verdict::kAccept;
    r.reason = figures;
  }
  return out;
}

}  // namespace vn::calib
