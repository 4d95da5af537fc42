#include "vn/calib/sphere_coverage.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vn::calib {

CoverageGrid::CoverageGrid(const CoverageGridOptions& options)
    : options_(options),
      counts_(static_cast<std::size_t>(std::max(1, options.bands) * std::max(1, options.sectors)), 0u) {
  options_.bands = std::max(1, options.bands);
  options_.sectors = std::max(1, options.sectors);
  options_.min_per_cell = std::max(1, options.min_per_cell);
}

int CoverageGrid::cellOf(const Eigen::Vector3d& d) const {
  const double n = d.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return -1;
  const double z = std::clamp(d.z() / n, -1.0, 1.0);
  int band = static_cast<int>((z + 1.0) * 0.5 * options_.bands);
  band = std::min(band, options_.bands - 1);
  const double lon = std::atan2(d.y(), d.x()) + std::numbers::pi;  // 0 .. 2 pi
  int sector = static_cast<int>(lon / (2.0 * std::numbers::pi) * options_.sectors);
  sector = std::clamp(sector, 0, options_.sectors - 1);
  return band * options_.sectors + sector;
}

void CoverageGrid::add(const Eigen::Vector3d& direction) {
  const int cell = cellOf(direction);
  if (cell < 0) return;
  auto& c = counts_[static_cast<std::size_t>(cell)];
  if (++c == static_cast<std::uint32_t>(options_.min_per_cell)) ++covered_;
}

void CoverageGrid::clear() {
  std::fill(counts_.begin(), counts_.end(), 0u);
  covered_ = 0;
}

double sphereCoverage(std::span<const Eigen::Vector3d> samples, const Eigen::Matrix3d& C, const Eigen::Vector3d& B,
                      const CoverageGridOptions& options) {
  CoverageGrid grid(options);
  for (const auto& m : samples) grid.add(C * (m - B));
  return grid.coverage();
}

}  // namespace vn::calib
