#include "vn/calib/calibration_plots.h"

#include <sys/wait.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>

namespace vn::calib {
namespace {

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

Result<PlotFiles> writeMagCalibrationPlots(const std::string& dir, std::span<const Eigen::Vector3d> raw,
                                           const CompensationResult& result, const PlotOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::Error("cannot create plot folder " + dir + ": " + ec.message());
  if (raw.empty()) return Status::Error("no samples to plot");
  if (std::abs(result.C.determinant()) < 1e-12) return Status::Error("cannot plot: C is singular");
  const double F = result.reference_norm > 0.0 ? result.reference_norm : 1.0;
  PlotFiles files;
  files.script = dir + "/mag_calibration.gp";
  files.raw_data = dir + "/mag_raw.dat";
  files.calibrated_data = dir + "/mag_calibrated.dat";
  files.curves_data = dir + "/mag_curves.dat";
  files.png = dir + "/mag_calibration.png";

  const std::size_t step = std::max<std::size_t>(1, raw.size() / static_cast<std::size_t>(std::max(1, options.max_points)));
  {
    std::ofstream r(files.raw_data), c(files.calibrated_data);
    if (!r || !c) return Status::Error("cannot write the plot data in " + dir);
    r << "# raw x y z [input unit]\n";
    c << "# calibrated x y z = C (raw - B)\n";
    for (std::size_t i = 0; i < raw.size(); i += step) {
      const Eigen::Vector3d x = result.C * (raw[i] - result.B);
      r << raw[i].x() << ' ' << raw[i].y() << ' ' << raw[i].z() << '\n';
      c << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
    }
    if (!r || !c) return Status::Error("writing the plot data in " + dir + " failed (disk full?)");
  }
  {
    // Columns per plane p (XY, YZ, XZ): ellipse a, ellipse b, circle a, circle b.
    std::ofstream f(files.curves_data);
    if (!f) return Status::Error("cannot write " + files.curves_data);
    // The outline of the fitted ellipsoid |C (m - B)| = F seen along the third
    // axis: the ellipse whose matrix is the plane's block of F^2 C^-1 C^-T.
    const Eigen::Matrix3d Ci = result.C.inverse();
    const Eigen::Matrix3d K = F * F * Ci * Ci.transpose();
    const int axes[3][2] = {{0, 1}, {1, 2}, {0, 2}};
    f << "# per plane XY, YZ, XZ: fitted ellipse (2 columns), ideal circle (2 columns)\n";
    Eigen::Matrix2d L[3];
    for (int p = 0; p < 3; ++p) {
      Eigen::Matrix2d block;
      block << K(axes[p][0], axes[p][0]), K(axes[p][0], axes[p][1]), K(axes[p][1], axes[p][0]), K(axes[p][1], axes[p][1]);
      L[p] = block.llt().matrixL();
    }
    for (int k = 0; k <= 360; ++k) {
      const double t = k * std::numbers::pi / 180.0;
      const Eigen::Vector2d unit(std::cos(t), std::sin(t));
      for (int p = 0; p < 3; ++p) {
        const Eigen::Vector2d e = Eigen::Vector2d(result.B(axes[p][0]), result.B(axes[p][1])) + L[p] * unit;
        f << e(0) << ' ' << e(1) << ' ' << F * unit(0) << ' ' << F * unit(1) << ' ';
      }
      f << '\n';
    }
  }
  {
    std::ofstream s(files.script);
    if (!s) return Status::Error("cannot write " + files.script);
    const char* names[3][2] = {{"X", "Y"}, {"Y", "Z"}, {"X", "Z"}};
    const int cols[3][2] = {{1, 2}, {2, 3}, {1, 3}};
    s << "# vn-calib magnetometer calibration plots: gnuplot " << fs::path(files.script).filename().string() << "\n"
      << "set terminal pngcairo size " << options.width << "," << options.height << "\n"
      << "set output " << quoted(fs::path(files.png).filename().string()) << "\n"
      << "set multiplot layout 2,3 title " << quoted(std::string("magnetometer ") + verdictName(result.verdict) +
                                                     ": " + result.reason) << " noenhanced\n"
      << "set size ratio -1\nset grid\nset key bottom right\n";
    for (int row = 0; row < 2; ++row) {
      for (int p = 0; p < 3; ++p) {
        const bool raw_row = row == 0;
        s << "set title '" << (raw_row ? "raw " : "calibrated ") << names[p][0] << names[p][1] << "'\n"
          << "set xlabel '" << names[p][0] << "'\nset ylabel '" << names[p][1] << "'\n"
          << "plot '" << fs::path(raw_row ? files.raw_data : files.calibrated_data).filename().string() << "' using "
          << cols[p][0] << ":" << cols[p][1] << " with dots lc rgb '#3060c0' title 'samples', '"
          << fs::path(files.curves_data).filename().string() << "' using " << (4 * p + (raw_row ? 1 : 3)) << ":"
          << (4 * p + (raw_row ? 2 : 4)) << " with lines lw 2 lc rgb '#d02020' title '"
          << (raw_row ? "fitted ellipse" : "ideal circle") << "'\n";
      }
    }
    s << "unset multiplot\n";
    if (!s) return Status::Error("writing " + files.script + " failed (disk full?)");
  }
  const std::string command = "cd " + quoted(dir) + " && " + quoted(options.gnuplot) + " mag_calibration.gp > gnuplot.log 2>&1";
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status)) return Status::Error("cannot run gnuplot (" + command + ")");
  if (WEXITSTATUS(status) == 127) {
    return Status::Error("gnuplot not found ('" + options.gnuplot + "'): install it (Debian: apt-get install "
                         "gnuplot-nox) or run " + files.script + " elsewhere");
  }
  if (WEXITSTATUS(status) != 0) {
    return Status::Error("gnuplot failed on " + files.script + " (exit " + std::to_string(WEXITSTATUS(status)) +
                         "); see " + dir + "/gnuplot.log");
  }
  if (!fs::exists(files.png)) return Status::Error("gnuplot made no " + files.png + "; see " + dir + "/gnuplot.log");
  return files;
}

}  // namespace vn::calib
