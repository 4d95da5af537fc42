// Pictures of a magnetometer calibration: raw and calibrated samples
// projected on the XY, YZ and XZ planes, the raw ones with the fitted
// ellipse (the outline of the fitted ellipsoid |C (m - B)| = F seen along
// the third axis), the calibrated ones with the ideal circle of radius F.  Writes gnuplot data and a script into a folder
// and runs gnuplot to make a PNG.
#pragma once
#include <Eigen/Core>
#include <span>
#include <string>

#include "vn/calib/calibration_result.h"

namespace vn::calib {

struct PlotOptions {
  std::string gnuplot = "gnuplot";  // program to run (looked up in PATH).  Default "gnuplot".
  int max_points = 4000;            // samples plotted, evenly thinned.  Default 4000.
  int width = 1500, height = 1000;  // PNG size in pixels.  Default 1500 x 1000.
};

struct PlotFiles {
  std::string script, raw_data, calibrated_data, curves_data, png;
};

// Writes <dir>/mag_calibration.{gp,png} and the .dat files (dir is created).
// Errors: the folder or a file cannot be written; gnuplot is missing (the
// message names the package) or fails (its output is in <dir>/gnuplot.log).
// The script and data are left in place either way, to run by hand.
Result<PlotFiles> writeMagCalibrationPlots(const std::string& dir, std::span<const Eigen::Vector3d> raw,
                                           const CompensationResult& result, const PlotOptions& options = {});

}  // namespace vn::calib
