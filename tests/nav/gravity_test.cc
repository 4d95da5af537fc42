#include "vn/nav/gravity.h"

#include <cmath>
#include <numbers>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "vn/nav/wgs84.h"

namespace vn::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// WGS-84 normal gravity constants as published (NIMA TR8350.2 tables 3.4, 4.1).
constexpr double kGammaEquator = 9.7803253359;
constexpr double kGammaPole = 9.8321849378;
constexpr double kSomiglianaK = 0.00193185265241;
constexpr double kE2 = 0.00669437999014;
constexpr double kM = 0.00344978650684;  // omega^2 a^2 b / GM
constexpr double kJ2 = 1.082629821e-3;   // -sqrt(5) * C20, C20 = -0.484166774985e-3

TEST(Gravity, PublishedEquatorAndPoleValues) {
  EXPECT_NEAR(normalGravity(0.0, 0.0), kGammaEquator, 1e-10);
  EXPECT_NEAR(normalGravity(90 * kDeg, 0.0), kGammaPole, 1e-10);
  EXPECT_NEAR(normalGravity(-90 * kDeg, 0.0), kGammaPole, 1e-10);
}

TEST(Gravity, SurfaceFollowsSomigliana) {
  // TR8350.2 eq. 4-1, written out here; k and e^2 are published to 12 digits.
  for (double lat_deg = -90.0; lat_deg <= 90.0; lat_deg += 7.5) {
    const double s2 = std::pow(std::sin(lat_deg * kDeg), 2);
    const double expected = kGammaEquator * (1 + kSomiglianaK * s2) / std::sqrt(1 - kE2 * s2);
    EXPECT_NEAR(normalGravity(lat_deg * kDeg, 0.0), expected, 1e-10) << lat_deg;
  }
}

TEST(Gravity, HeightDependenceFollowsTheTr8350Series) {
  // TR8350.2 eq. 4-3: gamma_h = gamma [1 - 2/a (1 + f + m - 2 f sin^2) h + 3 h^2 / a^2].
  // The series is first order in f: it drops terms of order f^2 * 2 gamma h / a,
  // about 3.4e-8 m/s^2 per km with coefficients of a few, hence 2e-7 per km.
  const double a = 6378137.0;
  const double f = 1 / 298.257223563;
  for (double lat_deg : {0.0, 20.0, 45.0, 70.0, 90.0}) {
    for (double h : {100.0, 1000.0, 5000.0, 20000.0}) {
      const double s2 = std::pow(std::sin(lat_deg * kDeg), 2);
      const double g0 = kGammaEquator * (1 + kSomiglianaK * s2) / std::sqrt(1 - kE2 * s2);
      const double expected = g0 * (1 - 2 / a * (1 + f + kM - 2 * f * s2) * h + 3 * h * h / (a * a));
      EXPECT_NEAR(normalGravity(lat_deg * kDeg, h), expected, 2e-7 * h / 1000) << lat_deg << " " << h;
    }
  }
  // The textbook free-air gradient, 0.3086 mGal/m.
  const double gradient = (normalGravity(45 * kDeg, 0) - normalGravity(45 * kDeg, 100)) / 100;
  EXPECT_NEAR(gradient, 3.086e-6, 0.002e-6);
}

TEST(Gravity, NedVectorIsTheEcefVectorRotated) {
  // gravityNed uses GeographicLib's (lat, h) evaluation and gravityEcef its
  // Cartesian one; rotating the second with our C_ne checks the NED signs.
  for (double lat_deg : {-80.0, -45.0, 0.0, 30.0, 45.0, 89.0}) {
    for (double h : {0.0, 1000.0, 30000.0}) {
      const double lat = lat_deg * kDeg;
      const double lon = 2.1;
      const Eigen::Vector3d g_n = gravityNed(lat, h);
      const Eigen::Vector3d from_ecef =
          rotationNedToEcef(lat, lon).transpose() * gravityEcef(ecefFromLla({lat, lon, h}));
      EXPECT_LT((g_n - from_ecef).norm(), 1e-12) << lat_deg << " " << h;
      EXPECT_EQ(g_n.y(), 0.0);
      EXPECT_GT(g_n.z(), 9.6);  // 30 km up it is 9.69
      EXPECT_NEAR(g_n.norm(), normalGravity(lat, h), 1e-15);
    }
  }
  // On the ellipsoid gravity is normal to it; above it, at 45 N it tilts south.
  EXPECT_NEAR(gravityNed(45 * kDeg, 0).x(), 0.0, 1e-14);
  EXPECT_LT(gravityNed(45 * kDeg, 10000).x(), -5e-5);
  EXPECT_GT(gravityNed(-45 * kDeg, 10000).x(), 5e-5);
}

TEST(Gravity, GravityIsGravitationPlusCentrifugal) {
  const double w = 7.292115e-5;
  for (double lat_deg : {-60.0, 0.0, 35.0, 90.0}) {
    const Eigen::Vector3d r = ecefFromLla({lat_deg * kDeg, -1.0, 500.0});
    const Eigen::Vector3d centrifugal(w * w * r.x(), w * w * r.y(), 0.0);
    EXPECT_LT((gravityEcef(r) - gravitationEcef(r) - centrifugal).norm(), 1e-12) << lat_deg;
  }
}

TEST(Gravity, GravitationFarAwayIsPointMassPlusJ2) {
  // At geostationary radius the J4 term is ~1e-9 relative, so GM/r^2 (1 - 3 J2 (a/r)^2 P2)
  // must hold to 1e-8 relative; equator P2 = -1/2, pole P2 = 1.
  const double gm = 3.986004418e14;
  const double a = 6378137.0;
  const double r = 42164e3;
  const double q2 = (a / r) * (a / r);
  const Eigen::Vector3d eq = gravitationEcef({0, r, 0});
  EXPECT_NEAR(-eq.y() / (gm / (r * r) * (1 + 1.5 * kJ2 * q2)), 1.0, 1e-8);
  EXPECT_NEAR(eq.x(), 0.0, 1e-15);
  const Eigen::Vector3d pole = gravitationEcef({0, 0, -r});
  EXPECT_NEAR(pole.z() / (gm / (r * r) * (1 - 3 * kJ2 * q2)), 1.0, 1e-8);
}

}  // namespace
}  // namespace vn::nav
