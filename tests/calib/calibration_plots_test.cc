// The gnuplot pictures (calibration_plots.h).
#include "vn/calib/calibration_plots.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "mag_test_support.h"
#include "vn/calib/mag_calibration.h"

namespace vn::calib {
namespace {

using namespace vn::calib::testing;

std::string tempDir(const std::string& tag) {
  return (std::filesystem::temp_directory_path() / ("vn_calplots_" + tag + "_" + std::to_string(::getpid()))).string();
}

TEST(CalibrationPlots, WritesScriptDataAndAPng) {
  const Dataset d = makeDataset(1000, strongSymmetricDistortion(), 31);
  MagCalibrationOptions o;
  o.reference_norm = d.field;
  auto cal = calibrateMagnetometer(d.raw, o);
  ASSERT_TRUE(cal.ok());
  const std::string dir = tempDir("png");
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot not installed";
  auto files = writeMagCalibrationPlots(dir, d.raw, cal->result);
  ASSERT_TRUE(files.ok()) << files.message();
  std::ifstream png(files->png, std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  // Calibrated points lie on the ideal circle's sphere: |x| ~ F.
  std::ifstream cal_data(files->calibrated_data);
  std::string header;
  std::getline(cal_data, header);
  double x, y, z;
  int n = 0;
  while (cal_data >> x >> y >> z) {
    EXPECT_NEAR(std::sqrt(x * x + y * y + z * z), d.field, 0.03 * d.field);
    ++n;
  }
  EXPECT_EQ(n, 1000);
  // The fitted ellipse of the XY plane is the ellipsoid's outline: it spans
  // the raw samples' x range (to the spacing of 1000 samples, ~1 mG).
  std::ifstream curves(files->curves_data);
  std::getline(curves, header);
  double ex_max = -1e9, ex_min = 1e9, cols[12];
  while (curves >> cols[0]) {
    for (int k = 1; k < 12; ++k) curves >> cols[k];
    ex_max = std::max(ex_max, cols[0]);
    ex_min = std::min(ex_min, cols[0]);
  }
  double raw_max = -1e9, raw_min = 1e9;
  for (const auto& m : d.raw) {
    raw_max = std::max(raw_max, m.x());
    raw_min = std::min(raw_min, m.x());
  }
  EXPECT_NEAR(ex_max, raw_max, 0.01);
  EXPECT_NEAR(ex_min, raw_min, 0.01);
  std::filesystem::remove_all(dir);
}

TEST(CalibrationPlots, MissingGnuplotIsAnErrorNamingIt) {
  const Dataset d = makeDataset(300, strongSymmetricDistortion(), 32);
  CompensationResult r;
  r.reference_norm = d.field;
  PlotOptions o;
  o.gnuplot = "/nonexistent/gnuplot";
  const std::string dir = tempDir("missing");
  auto files = writeMagCalibrationPlots(dir, d.raw, r, o);
  ASSERT_FALSE(files.ok());
  EXPECT_NE(files.message().find("gnuplot not found"), std::string::npos) << files.message();
  EXPECT_TRUE(std::filesystem::exists(dir + "/mag_calibration.gp")) << "the script stays to run by hand";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vn::calib
