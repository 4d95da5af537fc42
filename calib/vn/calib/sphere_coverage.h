// How much of the sphere of field directions a set of samples covers: the
// unit sphere cut into cells of equal area (bands of equal height in z times
// sectors of equal longitude: by Archimedes' theorem every band of equal
// height has equal area), counting the cells that hold samples.  A full
// tumble covers nearly 1; turning on a table (one plane) covers a belt,
// ~1/bands per band crossed.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace vn::calib {

struct CoverageGridOptions {
  int bands = 12;          // equal-height bands in z.  Default 12.
  int sectors = 24;        // equal longitude sectors per band.  Default 24 (288 cells of ~143 deg^2).
  int min_per_cell = 2;    // samples a cell needs to count as covered (one stray outlier does not).  Default 2.
};

class CoverageGrid {
 public:
  explicit CoverageGrid(const CoverageGridOptions& options = {});

  // The cell of a direction (need not be unit length; zero vectors are ignored, -1).
  int cellOf(const Eigen::Vector3d& direction) const;
  // Allocation-free.
  void add(const Eigen::Vector3d& direction);
  void clear();

  int cells() const { return static_cast<int>(counts_.size()); }
  int coveredCells() const { return covered_; }
  double coverage() const { return static_cast<double>(covered_) / static_cast<double>(counts_.size()); }
  std::uint32_t count(int cell) const { return counts_[static_cast<std::size_t>(cell)]; }

 private:
  CoverageGridOptions options_;
  std::vector<std::uint32_t> counts_;
  int covered_ = 0;
};

// Coverage of the directions C (m - B) of raw samples m.
double sphereCoverage(std::span<const Eigen::Vector3d> samples, const Eigen::Matrix3d& C, const Eigen::Vector3d& B,
                      const CoverageGridOptions& options = {});

}  // namespace vn::calib
