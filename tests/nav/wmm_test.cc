#include "vn/nav/wmm.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace vn::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kCof = std::string(VN_DATA_DIR) + "/wmm/WMM2025.COF";
const std::string kTestValues = std::string(VN_DATA_DIR) + "/wmm/WMM2025_TEST_VALUES.csv";

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct TestRow {
  double year, alt_km, lat_deg, lon_deg, x, y, z, h, f, incl_deg, decl_deg;
};

std::vector<TestRow> readTestValues() {
  std::ifstream in(kTestValues);
  std::vector<TestRow> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    for (char& c : line) {
      if (c == ',') c = ' ';
    }
    std::istringstream ls(line);
    TestRow r{};
    double gv = 0;
    ls >> r.year >> r.alt_km >> r.lat_deg >> r.lon_deg >> r.x >> r.y >> r.z >> r.h >> r.f >> r.incl_deg >> r.decl_deg >> gv;
    EXPECT_FALSE(ls.fail()) << line;
    rows.push_back(r);
  }
  return rows;
}

TEST(Wmm, LoadsTheShippedModel) {
  const auto model = MagneticModel::load(kCof);
  ASSERT_TRUE(model.ok()) << model.message();
  EXPECT_EQ(model->name(), "WMM2025");
  EXPECT_EQ(model->degree(), 12);
  EXPECT_DOUBLE_EQ(model->epoch(), 2025.0);
  EXPECT_DOUBLE_EQ(model->validFrom(), 2025.0);
  EXPECT_DOUBLE_EQ(model->validUntil(), 2030.0);
}

TEST(Wmm, EveryPublishedTestValue) {
  const auto model = MagneticModel::load(kCof);
  ASSERT_TRUE(model.ok()) << model.message();
  const std::vector<TestRow> rows = readTestValues();
  ASSERT_EQ(rows.size(), 100u);
  double worst_nT = 0.0;
  double worst_deg = 0.0;
  for (const TestRow& r : rows) {
    const MagneticField b = model->field(r.lat_deg * kDeg, r.lon_deg * kDeg, r.alt_km * 1000.0, r.year);
    const std::string where = std::to_string(r.year) + " " + std::to_string(r.alt_km) + " km " +
                              std::to_string(r.lat_deg) + " " + std::to_string(r.lon_deg);
    // The table prints the field to 1e-6 nT; 0.01 nT is ten times tighter than
    // the 0.1 nT an implementation must reach.
    EXPECT_NEAR(b.ned_nT.x(), r.x, 0.01) << where;
    EXPECT_NEAR(b.ned_nT.y(), r.y, 0.01) << where;
    EXPECT_NEAR(b.ned_nT.z(), r.z, 0.01) << where;
    EXPECT_NEAR(b.horizontal_nT, r.h, 0.01) << where;
    EXPECT_NEAR(b.total_nT, r.f, 0.01) << where;
    // Angles are printed rounded to 0.01 deg, so the printed value is only
    // known to +-0.005 deg ...
    EXPECT_NEAR(b.inclination / kDeg, r.incl_deg, 0.00501) << where;
    EXPECT_NEAR(b.declination / kDeg, r.decl_deg, 0.00501) << where;
    // ... but the table's own X Y Z pin them much closer (1e-3 nT in a
    // horizontal field of >1500 nT is < 4e-5 deg).
    EXPECT_NEAR(b.inclination / kDeg, std::atan2(r.z, std::hypot(r.x, r.y)) / kDeg, 1e-4) << where;
    EXPECT_NEAR(b.declination / kDeg, std::atan2(r.y, r.x) / kDeg, 1e-4) << where;
    EXPECT_TRUE(b.date_within_validity);
    for (double d : {b.ned_nT.x() - r.x, b.ned_nT.y() - r.y, b.ned_nT.z() - r.z, b.horizontal_nT - r.h,
                     b.total_nT - r.f}) {
      worst_nT = std::max(worst_nT, std::abs(d));
    }
    worst_deg = std::max({worst_deg, std::abs(b.inclination / kDeg - r.incl_deg),
                          std::abs(b.declination / kDeg - r.decl_deg)});
  }
  RecordProperty("worst_field_error_nT", std::to_string(worst_nT));
  RecordProperty("worst_angle_error_deg", std::to_string(worst_deg));
  std::printf("worst field error %.3g nT, worst angle error %.3g deg\n", worst_nT, worst_deg);
}

TEST(Wmm, SecularVariationIsLinearInTime) {
  // The model is g(t) = g + (t - epoch) dg, so the field is affine in t:
  // B(2027.5) is the mean of B(2025) and B(2030).
  const auto model = MagneticModel::load(kCof);
  ASSERT_TRUE(model.ok()) << model.message();
  const double lat = 51.5 * kDeg, lon = -0.1 * kDeg, h = 100.0;
  const Eigen::Vector3d b0 = model->field(lat, lon, h, 2025.0).ned_nT;
  const Eigen::Vector3d b1 = model->field(lat, lon, h, 2030.0).ned_nT;
  const Eigen::Vector3d bm = model->field(lat, lon, h, 2027.5).ned_nT;
  EXPECT_LT((bm - (b0 + b1) / 2).norm(), 1e-8);
  EXPECT_GT((b1 - b0).norm(), 10.0);  // it does change
}

TEST(Wmm, GeocentricDipoleTermAlone) {
  // A model with only g10 = -30000 nT is an axial dipole; with r the geocentric
  // radius and psi the geocentric latitude, B_r = -2 g10 (a/r)^3 sin psi and the
  // northward B_psi = -g10 (a/r)^3 cos psi (from B = -grad V).  At the poles the
  // geodetic and geocentric verticals coincide.
  const auto model = MagneticModel::parse(
      "2025.0 DIPOLE 01/01/2025\n 1 0 -30000.0 0.0 0.0 0.0\n 1 1 0 0 0 0\n");
  ASSERT_TRUE(model.ok()) << model.message();
  const double a = 6371200.0;
  const double b_polar = 6356752.314245;
  const MagneticField north = model->field(90 * kDeg, 0.0, 0.0, 2025.0);
  const double q3 = std::pow(a / b_polar, 3);
  EXPECT_NEAR(north.ned_nT.z(), 2 * 30000.0 * q3, 1e-6);  // down, B_r = -Z
  EXPECT_NEAR(north.horizontal_nT, 0.0, 1e-6);
  // On the equator geodetic = geocentric too: horizontal northward field g10 (a/r)^3.
  const MagneticField eq = model->field(0.0, 1.0, 0.0, 2025.0);
  EXPECT_NEAR(eq.ned_nT.x(), 30000.0 * std::pow(a / 6378137.0, 3), 1e-6);
  EXPECT_NEAR(eq.ned_nT.z(), 0.0, 1e-6);
  EXPECT_NEAR(eq.declination, 0.0, 1e-12);
}

TEST(Wmm, ValidityWindowIsReported) {
  const auto model = MagneticModel::load(kCof);
  ASSERT_TRUE(model.ok()) << model.message();
  EXPECT_TRUE(model->checkDate(2025.0).ok());
  EXPECT_TRUE(model->checkDate(2029.99).ok());
  EXPECT_TRUE(model->checkDate(2030.0).ok());
  const Status late = model->checkDate(2030.5);
  ASSERT_FALSE(late.ok());
  EXPECT_NE(late.message().find("2025.0-2030.0"), std::string::npos) << late.message();
  EXPECT_NE(late.message().find("WMM2025"), std::string::npos) << late.message();
  EXPECT_FALSE(model->checkDate(2024.9).ok());
  EXPECT_FALSE(model->checkDate(NAN).ok());
  EXPECT_FALSE(model->field(0.5, 0.5, 0.0, 2031.0).date_within_validity);
  EXPECT_FALSE(model->field(0.5, 0.5, 0.0, 2024.0).date_within_validity);
  EXPECT_TRUE(model->field(0.5, 0.5, 0.0, 2026.0).date_within_validity);
}

TEST(Wmm, MissingFileIsAnError) {
  const auto model = MagneticModel::load("/nonexistent/WMM.COF");
  ASSERT_FALSE(model.ok());
  EXPECT_NE(model.message().find("/nonexistent/WMM.COF"), std::string::npos) << model.message();
}

TEST(Wmm, MalformedFilesAreErrorsNamingTheProblem) {
  const std::string good = readFile(kCof);
  ASSERT_FALSE(good.empty());
  struct Case {
    std::string text, expect;
  } cases[] = {
      {"", "header"},
      {"WMM2025 2025.0 11/13/2024\n 1 0 -29351.8 0.0 12.0 0.0\n", "header"},
      {"2025.0 WMM2025 11/13/2024\n", "no coefficient"},
      {"2025.0 WMM2025 11/13/2024\n 1 0 -29351.8 0.0 12.0\n", "6 numbers"},
      {"2025.0 WMM2025 11/13/2024\n 1 0 -29351.8 0.0 12.0 0.0 7\n", "6 numbers"},
      {"2025.0 WMM2025 11/13/2024\n 1 0 -29351.8 x 12.0 0.0\n", "line 2"},
      {"2025.0 WMM2025 11/13/2024\n 1 2 -29351.8 0.0 12.0 0.0\n", "order m 0..n"},
      {"2025.0 WMM2025 11/13/2024\n 0 0 -29351.8 0.0 12.0 0.0\n", "degree n"},
      {"2025.0 WMM2025 11/13/2024\n 1 0 -29351.8 5.0 12.0 0.0\n 1 1 1 1 1 1\n", "m = 0"},
      {"2025.0 WMM2025 11/13/2024\n 1 0 1 0 0 0\n 1 0 1 0 0 0\n 1 1 1 1 1 1\n", "twice"},
      {"2025.0 WMM2025 11/13/2024\n 1 0 -3e7 0.0 12.0 0.0\n 1 1 1 1 1 1\n", "1e6 nT"},
      {"2025.0 WMM2025 11/13/2024\n 1 0 -29351.8 0.0 nan 0.0\n 1 1 1 1 1 1\n", "6 numbers"},
  };
  for (const Case& c : cases) {
    const auto model = MagneticModel::parse(c.text);
    ASSERT_FALSE(model.ok()) << c.text;
    EXPECT_NE(model.message().find(c.expect), std::string::npos) << c.text << " -> " << model.message();
  }
  // Truncated in the middle: the missing coefficients are named.
  const auto truncated = MagneticModel::parse(good.substr(0, good.find(" 7  3 ")));
  ASSERT_FALSE(truncated.ok());
  EXPECT_NE(truncated.message().find("n=7 m=3 is missing"), std::string::npos) << truncated.message();
  // A bad line keeps its line number.
  std::string bad = good;
  bad.replace(bad.find("-2556.6"), 7, "-25x6.6");
  const auto bad_line = MagneticModel::parse(bad);
  ASSERT_FALSE(bad_line.ok());
  EXPECT_NE(bad_line.message().find("line 4"), std::string::npos) << bad_line.message();
  // Windows line endings and no terminator are fine.
  std::string crlf;
  for (char c : good.substr(0, good.find("999999"))) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  const auto ok = MagneticModel::parse(crlf);
  ASSERT_TRUE(ok.ok()) << ok.message();
  EXPECT_EQ(ok->degree(), 12);
}

TEST(Wmm, DecimalYear) {
  EXPECT_DOUBLE_EQ(*decimalYear(2025, 1, 1), 2025.0);
  EXPECT_DOUBLE_EQ(*decimalYear(2025, 7, 2), 2025.0 + 182.0 / 365.0);
  EXPECT_DOUBLE_EQ(*decimalYear(2028, 3, 1, 43200), 2028.0 + 60.5 / 366.0);  // leap year
  EXPECT_DOUBLE_EQ(*decimalYear(2029, 12, 31, 86400), 2030.0);
  EXPECT_FALSE(decimalYear(2025, 2, 29).ok());
  EXPECT_TRUE(decimalYear(2028, 2, 29).ok());
  EXPECT_FALSE(decimalYear(2025, 13, 1).ok());
  const auto bad = decimalYear(2025, 4, 31);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("1..30"), std::string::npos) << bad.message();
}

}  // namespace
}  // namespace vn::nav
