#include "vn/calib/ellipsoid_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

namespace vn::calib {

Result<EllipsoidFit> fitEllipsoid(std::span<const Eigen::Vector3d> samples, const EllipsoidFitOptions& options) {
  if (samples.size() < 9) {
    return Status::Error("ellipsoid fit: " + std::to_string(samples.size()) +
                         " samples; needs at least 9 (hundreds, in all orientations, for a good fit)");
  }
  // Centre the data first: the normal equations of raw Gauss values with an
  // offset of 0.5 G are poorly scaled.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& m : samples) {
    if (!m.allFinite()) return Status::Error("ellipsoid fit: a sample is not finite (NaN or infinity)");
    mean += m;
  }
  mean /= static_cast<double>(samples.size());
  double scale = 0.0;
  for (const auto& m : samples) scale += (m - mean).squaredNorm();
  scale = std::sqrt(scale / static_cast<double>(samples.size()));
  if (!(scale > 0.0)) return Status::Error("ellipsoid fit: every sample is the same; rotate the sensor");

  // Row d = [x^2, y^2, z^2, 2xy, 2xz, 2yz, x, y, z] . p = 1.
  Eigen::Matrix<double, 9, 9> N = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 1> r = Eigen::Matrix<double, 9, 1>::Zero();
  for (const auto& m : samples) {
    const Eigen::Vector3d x = (m - mean) / scale;
    Eigen::Matrix<double, 9, 1> d;
    d << x.x() * x.x(), x.y() * x.y(), x.z() * x.z(), 2 * x.x() * x.y(), 2 * x.x() * x.z(), 2 * x.y() * x.z(),
        x.x(), x.y(), x.z();
    N.selfadjointView<Eigen::Lower>().rankUpdate(d);
    r += d;
  }
  N = N.selfadjointView<Eigen::Lower>();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> normal_eig(N, Eigen::EigenvaluesOnly);
  const double lmax = normal_eig.eigenvalues().maxCoeff(), lmin = normal_eig.eigenvalues().minCoeff();
  if (!(lmin > options.min_rcond * lmax)) {
    return Status::Error("ellipsoid fit: degenerate (the samples lie on a plane or a line); "
                         "rotate the sensor through more orientations, about every axis");
  }
  const Eigen::Matrix<double, 9, 1> p = N.ldlt().solve(r);

  Eigen::Matrix3d A;
  A << p(0), p(3), p(4), p(3), p(1), p(5), p(4), p(5), p(2);
  const Eigen::Vector3d v = p.tail<3>();
  // x^T A x + v^T x = 1  <=>  (x - c)^T A (x - c) = 1 + c^T A c,  c = -A^-1 v / 2.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> a_eig(A);
  const Eigen::Vector3d ev = a_eig.eigenvalues();
  if (!(ev(0) > 0.0) || !(ev(0) > options.min_axis_ratio * ev(2))) {
    return Status::Error("ellipsoid fit: the samples do not close an ellipsoid (they cover too few orientations, "
                         "or are disturbed); rotate the sensor through all orientations");
  }
  const Eigen::Vector3d c = -0.5 * a_eig.eigenvectors() * (ev.cwiseInverse().asDiagonal() *
                                                           (a_eig.eigenvectors().transpose() * v));
  const double k = 1.0 + c.dot(A * c);
  if (!(k > 0.0)) return Status::Error("ellipsoid fit: the fitted quadric is imaginary; the samples are disturbed");

  EllipsoidFit fit;
  fit.centre = mean + scale * c;
  // A / k = L^2 in the scaled coordinates; back to Gauss divides by scale.
  const Eigen::Vector3d s = (ev / k).cwiseSqrt() / scale;
  fit.shape = a_eig.eigenvectors() * s.asDiagonal() * a_eig.eigenvectors().transpose();
  fit.radii = s.cwiseInverse();
  std::sort(fit.radii.data(), fit.radii.data() + 3);
  fit.normal_condition = lmax / lmin;
  return fit;
}

}  // namespace vn::calib
