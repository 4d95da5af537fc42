#include "vn/calib/mag_calibration.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

namespace vn::calib {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

// Parameters: the symmetric S as [s00 s11 s22 s01 s02 s12], then B.
using Params = Eigen::Matrix<double, 9, 1>;

Eigen::Matrix3d symmetricFrom(const double* p) {
  Eigen::Matrix3d S;
  S << p[0], p[3], p[4], p[3], p[1], p[5], p[4], p[5], p[2];
  return S;
}

// d(|S d|)/d(params), for the residual |S (m - B)| - F.
void normJacobian(const Eigen::Matrix3d& S, const Eigen::Vector3d& d, const Eigen::Vector3d& u, double* J) {
  J[0] = u(0) * d(0);
  J[1] = u(1) * d(1);
  J[2] = u(2) * d(2);
  J[3] = u(0) * d(1) + u(1) * d(0);
  J[4] = u(0) * d(2) + u(2) * d(0);
  J[5] = u(1) * d(2) + u(2) * d(1);
  const Eigen::Vector3d jb = -(S.transpose() * u);
  J[6] = jb(0);
  J[7] = jb(1);
  J[8] = jb(2);
}

// One sample's norm residual with its analytic Jacobian: autodiff would
// cost ~3x per evaluation for nothing (the derivative is two lines).
class NormResidual final : public ceres::SizedCostFunction<1, 9> {
 public:
  NormResidual(const Eigen::Vector3d& m, double reference) : m_(m), reference_(reference) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* p = parameters[0];
    const Eigen::Matrix3d S = symmetricFrom(p);
    const Eigen::Vector3d d = m_ - Eigen::Vector3d(p[6], p[7], p[8]);
    const Eigen::Vector3d y = S * d;
    const double n = y.norm();
    residuals[0] = n - reference_;
    if (jacobians && jacobians[0]) {
      if (!(n > 0.0)) return false;
      normJacobian(S, d, y / n, jacobians[0]);
    }
    return true;
  }

 private:
  Eigen::Vector3d m_;
  double reference_;
};

// The dip residual: g_hat . R x_hat - sin(dip) (gravity and field at a
// constant angle whatever the orientation).
struct DipResidual {
  DipResidual(const Eigen::Vector3d& x, const Eigen::Vector3d& g) : x_(x), g_(g) {}
  template <typename T>
  bool operator()(const T* const angle_axis, const T* const sin_dip, T* residual) const {
    const T x[3] = {T(x_(0)), T(x_(1)), T(x_(2))};
    T rx[3];
    ceres::AngleAxisRotatePoint(angle_axis, x, rx);
    residual[0] = T(g_(0)) * rx[0] + T(g_(1)) * rx[1] + T(g_(2)) * rx[2] - sin_dip[0];
    return true;
  }
  Eigen::Vector3d x_, g_;
};

std::string percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", fraction * 100.0);
  return buf;
}

ceres::LossFunction* makeLoss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::kNone: return nullptr;
    case RobustLoss::kHuber: return new ceres::HuberLoss(scale);
    case RobustLoss::kCauchy: return new ceres::CauchyLoss(scale);
  }
  return nullptr;
}

}  // namespace

NormResiduals normResiduals(std::span<const Eigen::Vector3d> samples, const Eigen::Matrix3d& C,
                            const Eigen::Vector3d& B, double reference_norm) {
  NormResiduals r;
  if (samples.empty()) return r;
  double sum = 0.0;
  for (const auto& m : samples) {
    const double e = (C * (m - B)).norm() - reference_norm;
    sum += e * e;
    r.max = std::max(r.max, std::abs(e));
  }
  r.rms = std::sqrt(sum / static_cast<double>(samples.size()));
  return r;
}

Result<std::pair<Eigen::Matrix3d, Eigen::Vector3d>> composeWithRecordingCompensation(
    const Eigen::Matrix3d& C_fit, const Eigen::Vector3d& B_fit, const Eigen::Matrix3d& C0, const Eigen::Vector3d& B0,
    const Eigen::Matrix3d& R) {
  const double det = C0.determinant();
  if (!(std::abs(det) > 1e-9) || !std::isfinite(det)) {
    return Status::Error("the compensation in effect while recording (register 23) has a singular C "
                         "(determinant " + std::to_string(det) + "); it cannot be composed with a new fit");
  }
  const Eigen::Matrix3d C = R.transpose() * C_fit * R * C0;
  const Eigen::Vector3d B = B0 + C0.inverse() * (R.transpose() * B_fit);
  return std::make_pair(C, B);
}

std::vector<Eigen::Vector3d> blockMeans(std::span<const Eigen::Vector3d> samples, int samples_per_block,
                                        double max_spread, std::span<const Eigen::Vector3d> gravity,
                                        std::vector<Eigen::Vector3d>* gravity_means) {
  std::vector<Eigen::Vector3d> means;
  const std::size_t n = std::max(samples_per_block, 1);
  means.reserve(samples.size() / n + 1);
  const bool with_gravity = gravity_means != nullptr && gravity.size() == samples.size();
  if (gravity_means) gravity_means->clear();
  std::size_t i = 0;
  while (i < samples.size()) {
    const Eigen::Vector3d& first = samples[i];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), gsum = Eigen::Vector3d::Zero();
    std::size_t k = 0;
    while (i < samples.size() && k < n && (k == 0 || (samples[i] - first).norm() <= max_spread)) {
      sum += samples[i];
      if (with_gravity) gsum += gravity[i];
      ++i;
      ++k;
    }
    means.push_back(sum / static_cast<double>(k));
    if (with_gravity) gravity_means->push_back(gsum / static_cast<double>(k));
  }
  return means;
}

namespace {

Result<MagCalibration> calibrateBlocks(std::span<const Eigen::Vector3d> samples, const MagCalibrationOptions& options,
                                       std::span<const Eigen::Vector3d> gravity,
                                       std::span<const Eigen::Vector3d> raw) {
  const std::size_t raw_count = raw.size();
  const double F = options.reference_norm;
  MagCalibration out;
  CompensationResult& r = out.result;
  r.kind = SensorKind::kMag;
  r.reference_norm = F;
  r.n_samples = static_cast<int>(raw_count);
  const NormResiduals before = normResiduals(samples, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), F);
  r.residual_rms_before = before.rms;
  r.residual_max_before = before.max;
  out.residual_percent_before = 100.0 * before.rms / F;

  // Start: the ellipsoid fit, or (when it fails) the mean as centre and a
  // scale to the reference: enough for Ceres when the data is merely thin.
  Params p;
  Eigen::Matrix3d S0 = Eigen::Matrix3d::Identity();
  Eigen::Vector3d B0 = Eigen::Vector3d::Zero();
  std::string start_problem;
  if (auto fit = fitEllipsoid(samples, options.ellipsoid)) {
    out.start = *fit;
    out.start_ok = true;
    S0 = F * fit->shape;
    B0 = fit->centre;
  } else {
    start_problem = fit.message();
    for (const auto& m : samples) B0 += m;
    B0 /= static_cast<double>(samples.size());
    double mean_radius = 0.0;
    for (const auto& m : samples) mean_radius += (m - B0).norm();
    mean_radius /= static_cast<double>(samples.size());
    S0 *= mean_radius > 0.0 ? F / mean_radius : 1.0;
  }
  p << S0(0, 0), S0(1, 1), S0(2, 2), S0(0, 1), S0(0, 2), S0(1, 2), B0(0), B0(1), B0(2);

  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::unique_ptr<ceres::LossFunction> loss(makeLoss(options.loss, options.loss_scale * F));
  for (const auto& m : samples) problem.AddResidualBlock(new NormResidual(m, F), loss.get(), p.data());
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size());

  out.soft_iron = symmetricFrom(p.data());
  r.C = out.soft_iron;
  r.B = p.tail<3>();

  // Figures after, outliers, and the conditioning of the normalised problem
  // (residual / F, B / F: every parameter then has unit scale).
  Eigen::Matrix<double, 9, 9> JtJ = Eigen::Matrix<double, 9, 9>::Zero();
  double sum_all = 0.0, sum_in = 0.0, max_after = 0.0;
  int inliers = 0;
  for (const auto& m : samples) {
    const Eigen::Vector3d d = m - r.B;
    const Eigen::Vector3d y = out.soft_iron * d;
    const double n = y.norm();
    const double e = n - F;
    sum_all += e * e;
    max_after = std::max(max_after, std::abs(e));
    if (std::abs(e) > options.outlier_threshold * F) {
      ++out.outliers;
    } else {
      sum_in += e * e;
      ++inliers;
    }
    if (n > 0.0) {
      Eigen::Matrix<double, 9, 1> j;
      normJacobian(out.soft_iron, d / F, y / n, j.data());
      JtJ.selfadjointView<Eigen::Lower>().rankUpdate(j);
    }
  }
  JtJ = JtJ.selfadjointView<Eigen::Lower>();
  const auto ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>>(JtJ, Eigen::EigenvaluesOnly).eigenvalues();
  r.condition_number = ev(0) > 0.0 ? ev(8) / ev(0) : std::numeric_limits<double>::infinity();
  r.residual_rms_after = std::sqrt(sum_all / static_cast<double>(samples.size()));
  r.residual_max_after = max_after;
  out.residual_percent_after = 100.0 * r.residual_rms_after / F;
  out.inlier_rms_after = inliers > 0 ? std::sqrt(sum_in / inliers) : std::numeric_limits<double>::infinity();
  // Coverage counts the directions visited, so every sample counts, not
  // only the block means.
  r.coverage = sphereCoverage(raw, r.C, r.B, options.coverage);

  // Alignment to the accelerometer frame from the dip.
  if (!gravity.empty()) {
    std::vector<double> g_norms;
    g_norms.reserve(gravity.size());
    for (const auto& g : gravity) g_norms.push_back(g.norm());
    std::nth_element(g_norms.begin(), g_norms.begin() + static_cast<std::ptrdiff_t>(g_norms.size() / 2), g_norms.end());
    const double g_median = g_norms[g_norms.size() / 2];
    ceres::Problem dip_problem(problem_options);  // the loss below is shared, not owned per block
    ceres::HuberLoss dip_loss(0.01);
    double angle_axis[3] = {0.0, 0.0, 0.0};
    double sin_dip = 0.0;
    int used = 0;
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pairs;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Eigen::Vector3d& g = gravity[i];
      if (!g.allFinite() || !(g_median > 0.0) || std::abs(g.norm() - g_median) > options.gravity_tolerance * g_median)
        continue;
      const Eigen::Vector3d x = r.C * (samples[i] - r.B);
      if (std::abs(x.norm() - F) > options.outlier_threshold * F) continue;
      pairs.emplace_back(x.normalized(), g.normalized());
    }
    for (const auto& [x, g] : pairs) sin_dip += g.dot(x);
    if (!pairs.empty()) sin_dip /= static_cast<double>(pairs.size());
    for (const auto& [x, g] : pairs) {
      dip_problem.AddResidualBlock(new ceres::AutoDiffCostFunction<DipResidual, 1, 3, 1>(new DipResidual(x, g)),
                                   &dip_loss, angle_axis, &sin_dip);
      ++used;
    }
    if (used >= options.min_samples) {
      ceres::Solver::Summary dip_summary;
      ceres::Solve(solver, &dip_problem, &dip_summary);
      double Rm[9];
      ceres::AngleAxisToRotationMatrix(angle_axis, Rm);  // column-major
      out.alignment = Eigen::Map<const Eigen::Matrix3d>(Rm);
      out.aligned = true;
      double sum = 0.0;
      for (const auto& [x, g] : pairs) {
        const double e = std::asin(std::clamp(g.dot(out.alignment * x), -1.0, 1.0)) - std::asin(std::clamp(sin_dip, -1.0, 1.0));
        sum += e * e;
      }
      // Specific force points up at rest, so the field's dip below the
      // horizon is the negative of its elevation towards g_hat.
      out.dip_deg = -std::asin(std::clamp(sin_dip, -1.0, 1.0)) * kRadToDeg;
      out.dip_residual_deg = std::sqrt(sum / used) * kRadToDeg;
      r.C = out.alignment * out.soft_iron;
    }
  }

  // The verdict, first failure wins.
  const double inlier_fraction = out.inlier_rms_after / F;
  const double outlier_fraction = static_cast<double>(out.outliers) / static_cast<double>(samples.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> s_eig(out.soft_iron, Eigen::EigenvaluesOnly);
  const bool degenerate = !r.C.allFinite() || !r.B.allFinite() || !(s_eig.eigenvalues()(0) > 0.0) ||
                          !(summary.termination_type == ceres::CONVERGENCE ||
                            summary.termination_type == ceres::NO_CONVERGENCE);
  auto reject = [&](std::string why) { r.verdict = Verdict::kReject; r.reason = std::move(why); };
  auto marginal = [&](std::string why) { r.verdict = Verdict::kMarginal; r.reason = std::move(why); };
  const std::string cov = percent(r.coverage) + " of the sphere covered";
  if (static_cast<int>(raw_count) < options.min_samples) {
    reject(std::to_string(raw_count) + " samples; needs at least " + std::to_string(options.min_samples) +
           ": record longer while turning the sensor through all orientations");
  } else if (degenerate) {
    reject("the fit is degenerate (" + (start_problem.empty() ? summary.message : start_problem) +
           "); turn the sensor through all orientations, away from iron");
  } else if (r.coverage < options.reject_coverage) {
    reject("needs more orientations: " + cov + " (accept from " + percent(options.accept_coverage) +
           "); turn the sensor about every axis, upside down too");
  } else if (r.condition_number > options.max_condition) {
    reject("needs more orientations: the fit is poorly determined (condition number " +
           std::to_string(r.condition_number) + " > " + std::to_string(options.max_condition) + ")");
  } else if (inlier_fraction > options.reject_residual || outlier_fraction > 2.0 * options.max_outlier_fraction) {
    reject("disturbed: field-norm residual " + percent(inlier_fraction) + " of the field, " +
           percent(outlier_fraction) + " outliers; move away from iron and moving metal, or check the field strength");
  } else if (r.coverage < options.accept_coverage) {
    marginal("needs more orientations: " + cov + " (accept from " + percent(options.accept_coverage) + ")");
  } else if (inlier_fraction > options.accept_residual || outlier_fraction > options.max_outlier_fraction) {
    marginal("partly disturbed: field-norm residual " + percent(inlier_fraction) + " of the field (accept up to " +
             percent(options.accept_residual) + "), " + percent(outlier_fraction) + " outliers");
  } else {
    r.verdict = Verdict::kAccept;
    r.reason = "good: field-norm residual " + percent(inlier_fraction) + " of the field (before " +
               percent(before.rms / F) + "), " + cov + (out.aligned ? ", aligned to gravity" : "");
  }
  return out;
}

}  // namespace

Result<MagCalibration> calibrateMagnetometer(std::span<const Eigen::Vector3d> samples,
                                             const MagCalibrationOptions& options,
                                             std::span<const Eigen::Vector3d> gravity) {
  const double F = options.reference_norm;
  if (!(F > 0.0) || !std::isfinite(F)) {
    return Status::Error("magnetometer calibration: reference_norm " + std::to_string(F) +
                         " must be the local field strength > 0 (WMM2025 total intensity, ~0.25-0.65 G)");
  }
  if (samples.empty()) return Status::Error("magnetometer calibration: no samples");
  if (!gravity.empty() && gravity.size() != samples.size()) {
    return Status::Error("magnetometer calibration: " + std::to_string(gravity.size()) + " gravity samples for " +
                         std::to_string(samples.size()) + " magnetometer samples; give one per sample or none");
  }
  for (const auto& m : samples) {
    if (!m.allFinite()) return Status::Error("magnetometer calibration: a sample is not finite (NaN or infinity)");
  }
  if (!(options.loss_scale > 0.0) || options.max_iterations < 1) {
    return Status::Error("magnetometer calibration: loss_scale must be > 0 and max_iterations >= 1");
  }
  if (options.samples_per_block < 1 || !(options.block_spread > 0.0)) {
    return Status::Error("magnetometer calibration: samples_per_block must be >= 1 (1: no averaging) and "
                         "block_spread > 0 (a fraction of the field, default 0.05)");
  }
  if (options.samples_per_block == 1) {
    auto out = calibrateBlocks(samples, options, gravity, samples);
    if (out) out->result.residual_rms_after_raw = out->result.residual_rms_after;
    return out;
  }
  std::vector<Eigen::Vector3d> gravity_means;
  const std::vector<Eigen::Vector3d> means = blockMeans(samples, options.samples_per_block, options.block_spread * F,
                                                        gravity, gravity.empty() ? nullptr : &gravity_means);
  auto out = calibrateBlocks(means, options, gravity_means, samples);
  if (!out) return out;
  out->result.samples_per_block = options.samples_per_block;
  out->result.residual_rms_after_raw = normResiduals(samples, out->result.C, out->result.B, F).rms;
  return out;

}

}  // namespace vn::calib
