#include "vn/nav/geoid.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace vn::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kGrid = std::string(VN_DATA_DIR) + "/egm96/WW15MGH_721x1440_int16be_cm.bin";
const std::string kTestValues = std::string(VN_DATA_DIR) + "/egm96/EGM96_TEST_VALUES.csv";

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The grid value at row i, column j, read straight from the file's bytes.
double rawCell(const std::string& bytes, int i, int j) {
  const std::size_t k = 2 * (static_cast<std::size_t>(i) * 1440 + j);
  const auto v = static_cast<std::int16_t>((static_cast<unsigned char>(bytes[k]) << 8) |
                                           static_cast<unsigned char>(bytes[k + 1]));
  return v / 100.0;
}

TEST(Geoid, EveryPublishedTestValue) {
  const auto geoid = Geoid::load(kGrid);
  ASSERT_TRUE(geoid.ok()) << geoid.message();
  std::ifstream in(kTestValues);
  std::string line;
  std::getline(in, line);  // header
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    double lat = 0, lon = 0, n = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &lat, &lon, &n), 3) << line;
    // Printed to 0.1 mm: rounding is the only slack.
    EXPECT_NEAR(geoid->undulation(lat * kDeg, lon * kDeg), n, 0.51e-4) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 15);
}

TEST(Geoid, GridNodesAreTheFileValues) {
  const std::string bytes = readFile(kGrid);
  const auto geoid = Geoid::parse(bytes);
  ASSERT_TRUE(geoid.ok()) << geoid.message();
  for (int i : {0, 1, 200, 360, 719, 720}) {
    for (int j : {0, 1, 500, 1439}) {
      const double lat = (90.0 - 0.25 * i) * kDeg;
      const double lon = 0.25 * j * kDeg;
      EXPECT_NEAR(geoid->undulation(lat, lon), rawCell(bytes, i, j), 1e-9) << i << " " << j;
      // The same meridian written west of Greenwich.
      EXPECT_NEAR(geoid->undulation(lat, lon - 2 * std::numbers::pi), rawCell(bytes, i, j), 1e-9);
    }
  }
  // Known landmarks of EGM96: the Indian Ocean low (-106.99 m at 4.75 N 78.75 E),
  // the New Guinea high (+85.39 m at 8.25 S 147.25 E), the poles at +13.61 and -29.53 m.
  EXPECT_NEAR(geoid->undulation(4.75 * kDeg, 78.75 * kDeg), -106.99, 1e-9);
  EXPECT_NEAR(geoid->undulation(-8.25 * kDeg, 147.25 * kDeg), 85.39, 1e-9);
  EXPECT_NEAR(geoid->undulation(90 * kDeg, 1.0), 13.61, 1e-9);
  EXPECT_NEAR(geoid->undulation(-90 * kDeg, -2.0), -29.53, 1e-9);
}

TEST(Geoid, WrapsAtTheAntimeridianAndGreenwich) {
  const std::string bytes = readFile(kGrid);
  const auto geoid = Geoid::parse(bytes);
  ASSERT_TRUE(geoid.ok()) << geoid.message();
  // Half-way between column 1439 (359.75 E) and column 0 (0 E) on row 200.
  const double lat = (90.0 - 50.0) * kDeg;
  const double expected = (rawCell(bytes, 200, 1439) + rawCell(bytes, 200, 0)) / 2;
  EXPECT_NEAR(geoid->undulation(lat, -0.125 * kDeg), expected, 1e-9);
  EXPECT_NEAR(geoid->undulation(lat, 359.875 * kDeg), expected, 1e-9);
  // 180 E and 180 W are the same place.
  EXPECT_NEAR(geoid->undulation(12 * kDeg, 180 * kDeg), geoid->undulation(12 * kDeg, -180 * kDeg), 1e-9);
  // Latitudes past the poles clamp, non-finite input gives NaN (never a wild read).
  EXPECT_NEAR(geoid->undulation(1.7, 0.3), 13.61, 1e-9);
  EXPECT_TRUE(std::isnan(geoid->undulation(NAN, 0.0)));
  EXPECT_TRUE(std::isnan(geoid->undulation(0.0, INFINITY)));
  EXPECT_TRUE(std::isfinite(geoid->undulation(0.0, 1e300)));
}

TEST(Geoid, MslAndEllipsoidHeights) {
  const auto geoid = Geoid::load(kGrid);
  ASSERT_TRUE(geoid.ok()) << geoid.message();
  // 45 N 120 W: N = -19.17 m (test table), so 500 m MSL is 480.83 m above the ellipsoid.
  EXPECT_NEAR(geoid->ellipsoidHeightFromMsl(500.0, 45 * kDeg, -120 * kDeg), 480.83, 1e-9);
  EXPECT_NEAR(geoid->mslFromEllipsoidHeight(480.83, 45 * kDeg, -120 * kDeg), 500.0, 1e-9);
}

TEST(Geoid, BadFilesAreErrors) {
  const auto missing = Geoid::load("/nonexistent/egm96.bin");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("/nonexistent/egm96.bin"), std::string::npos) << missing.message();

  std::string bytes = readFile(kGrid);
  const auto short_file = Geoid::parse(std::string_view(bytes).substr(0, bytes.size() - 2));
  ASSERT_FALSE(short_file.ok());
  EXPECT_NE(short_file.message().find("expected 2076480"), std::string::npos) << short_file.message();

  // Little-endian bytes: the values become absurd and are refused.
  for (std::size_t k = 0; k + 1 < bytes.size(); k += 2) std::swap(bytes[k], bytes[k + 1]);
  const auto swapped = Geoid::parse(bytes);
  ASSERT_FALSE(swapped.ok());
  EXPECT_NE(swapped.message().find("byte order"), std::string::npos) << swapped.message();
}

}  // namespace
}  // namespace vn::nav
