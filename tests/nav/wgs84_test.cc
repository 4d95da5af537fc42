#include "vn/nav/wgs84.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace vn::nav {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Distance in metres between two geodetic positions that should be the same
// point, measured along north, east and up.  East shrinks with cos(lat), so the
// undefined longitude at a pole costs nothing; cos(-90 * kDeg) is 6e-17, not 0,
// which is why the pole is special-cased rather than trusted to std::cos.
double llaErrorMetres(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double r = wgs84::kA + a.z();
  const double dlon = std::remainder(a.y() - b.y(), 2.0 * kPi);
  const double cos_lat = std::abs(a.x()) == kPi / 2 ? 0.0 : std::cos(a.x());
  const Eigen::Vector3d d((a.x() - b.x()) * r, dlon * r * cos_lat, a.z() - b.z());
  return d.norm();
}

TEST(Wgs84, ConstantsMatchPublishedValues) {
  // NIMA TR8350.2 table 3.3.
  EXPECT_NEAR(wgs84::kB, 6356752.3142, 1e-4);
  EXPECT_NEAR(wgs84::kE2, 6.69437999014e-3, 1e-14);
}

TEST(Wgs84, RadiiOfCurvatureAtEquatorAndPole) {
  // Equator: R_N = a, R_M = b^2 / a.  Pole: both equal the polar radius of
  // curvature c = a^2 / b = 6399593.6258 m (TR8350.2 table 3.3).
  EXPECT_NEAR(primeVerticalRadius(0.0), 6378137.0, 1e-6);
  EXPECT_NEAR(meridianRadius(0.0), 6335439.3273, 1e-4);
  EXPECT_NEAR(primeVerticalRadius(kPi / 2), 6399593.6258, 1e-4);
  EXPECT_NEAR(meridianRadius(kPi / 2), 6399593.6258, 1e-4);
  EXPECT_NEAR(meridianRadius(-kPi / 2), 6399593.6258, 1e-4);
}

TEST(Wgs84, EcefOfNamedPoints) {
  const double b = 6356752.314245;
  EXPECT_LT((ecefFromLla({0, 0, 0}) - Eigen::Vector3d(6378137.0, 0, 0)).norm(), 1e-9);
  EXPECT_LT((ecefFromLla({0, 90 * kDeg, 100}) - Eigen::Vector3d(0, 6378237.0, 0)).norm(), 1e-9);
  EXPECT_LT((ecefFromLla({0, 180 * kDeg, 0}) - Eigen::Vector3d(-6378137.0, 0, 0)).norm(), 1e-9);
  EXPECT_LT((ecefFromLla({90 * kDeg, 0, 0}) - Eigen::Vector3d(0, 0, b)).norm(), 1e-6);
  EXPECT_LT((ecefFromLla({-90 * kDeg, 33 * kDeg, 10}) - Eigen::Vector3d(0, 0, -b - 10)).norm(), 1e-6);
}

TEST(Wgs84, EcefMatchesClosedForm) {
  // The textbook closed form, written out here independently of the library.
  const double a = 6378137.0;
  const double e2 = 0.00669437999014;
  for (double lat_deg = -89.0; lat_deg <= 89.0; lat_deg += 17.8) {
    for (double lon_deg = -179.0; lon_deg <= 179.0; lon_deg += 35.8) {
      for (double h : {-400.0, 0.0, 8848.0, 35786e3}) {
        const double lat = lat_deg * kDeg;
        const double lon = lon_deg * kDeg;
        const double rn = a / std::sqrt(1 - e2 * std::sin(lat) * std::sin(lat));
        const Eigen::Vector3d expected((rn + h) * std::cos(lat) * std::cos(lon),
                                       (rn + h) * std::cos(lat) * std::sin(lon),
                                       (rn * (1 - e2) + h) * std::sin(lat));
        // e2 has 12 significant digits: ~1e-14 relative in it moves Z by < 1e-6 m.
        EXPECT_LT((ecefFromLla({lat, lon, h}) - expected).norm(), 1e-6)
            << lat_deg << " " << lon_deg << " " << h;
      }
    }
  }
}

TEST(Wgs84, LlaEcefRoundTripOverTheGlobe) {
  // Poles, the dateline from both sides, the equator and points in between.
  const double lats[] = {-90, -89.999999, -60, -45, -1e-9, 0, 1e-9, 30, 45, 89.999999, 90};
  const double lons[] = {-180, -179.999999, -90, 0, 45, 90, 179.999999, 180};
  const double heights[] = {-1000.0, 0.0, 1.5, 10000.0, 100000.0};
  double worst = 0.0;
  for (double lat : lats) {
    for (double lon : lons) {
      for (double h : heights) {
        const Eigen::Vector3d lla(lat * kDeg, lon * kDeg, h);
        const Eigen::Vector3d back = llaFromEcef(ecefFromLla(lla));
        const double err = llaErrorMetres(lla, back);
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-9) << lat << " " << lon << " " << h;
        EXPECT_LE(std::abs(back.y()), kPi);
      }
    }
  }
  // And 200000 random points, a tenth of them within 0.1 mrad of a pole.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200000; ++i) {
    double lat = u(rng) * kPi / 2;
    if (i % 10 == 0) lat = std::copysign(kPi / 2 - 1e-4 * std::abs(u(rng)), lat);
    const Eigen::Vector3d lla(lat, u(rng) * kPi, 50000.0 + 51000.0 * u(rng));
    const double err = llaErrorMetres(lla, llaFromEcef(ecefFromLla(lla)));
    worst = std::max(worst, err);
    if (err >= 1e-9) ADD_FAILURE() << lla.transpose() << " err " << err;
  }
  RecordProperty("worst_lla_round_trip_m", std::to_string(worst));
  std::printf("worst LLA round trip %.3g m\n", worst);
}

TEST(Wgs84, EcefLlaRoundTripOfEcefPoints) {
  // Starting from ECEF, two roundings are unavoidable and add up: latitude and
  // longitude stored as doubles (half an ulp of a value in [1, 4) rad is up to
  // 2.2e-16 rad = 1.4 nm on the ground, 0.7 nm in latitude), then the ECEF
  // coordinates stored again (half an ulp of 4e6..8e6 m is 0.47 nm per axis).
  // Their sum bounds this direction at 2 nm; the LLA-first direction above
  // stays below 1 nm because its ECEF values are already representable.
  double worst = 0.0;
  for (double x = -7e6; x <= 7e6; x += 7e5) {
    for (double y = -7e6; y <= 7e6; y += 1.4e6) {
      for (double z : {-6.4e6, -3e6, 0.0, 1.0, 4.5e6, 6.4e6}) {
        const Eigen::Vector3d r(x, y, z);
        if (r.norm() < 6.2e6 || r.norm() > 6.6e6) continue;  // near the surface
        const double err = (ecefFromLla(llaFromEcef(r)) - r).norm();
        worst = std::max(worst, err);
        EXPECT_LT(err, 2e-9) << r.transpose();
      }
    }
  }
  RecordProperty("worst_ecef_round_trip_m", std::to_string(worst));
}

TEST(Wgs84, RoundTripAtOrbitalHeightsAndInsideTheEarth) {
  // GNSS (20200 km) and geostationary heights: one ulp of a 4e7 m coordinate is
  // 7.5 nm, so 1e-8 m is the representational limit there, not a loose bound.
  for (double h : {20200e3, 35786e3}) {
    for (double lat_deg : {-90.0, -55.0, 0.0, 20.0, 89.0}) {
      const Eigen::Vector3d lla(lat_deg * kDeg, 2.0, h);
      EXPECT_LT(llaErrorMetres(lla, llaFromEcef(ecefFromLla(lla))), 1e-8) << lat_deg << " " << h;
    }
  }
  // 100 km under the surface (still outside the evolute near the centre).
  const Eigen::Vector3d deep(0.7, -2.5, -100e3);
  EXPECT_LT(llaErrorMetres(deep, llaFromEcef(ecefFromLla(deep))), 1e-9);
  // The centre has no geodetic latitude; it is reported as the north pole at h = -b.
  const Eigen::Vector3d centre = llaFromEcef(Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(centre.x(), kPi / 2);
  EXPECT_NEAR(centre.z(), -6356752.314245, 1e-6);
}

TEST(Wgs84, LlaOfPolesAndAxes) {
  const Eigen::Vector3d north = llaFromEcef({0, 0, 6356752.314245 + 5});
  EXPECT_NEAR(north.x(), kPi / 2, 1e-15);
  EXPECT_NEAR(north.z(), 5.0, 1e-6);
  const Eigen::Vector3d south = llaFromEcef({0, 0, -6356752.314245});
  EXPECT_NEAR(south.x(), -kPi / 2, 1e-15);
  EXPECT_NEAR(south.z(), 0.0, 1e-6);
  const Eigen::Vector3d dateline = llaFromEcef({-6378137.0, 0, 0});
  EXPECT_NEAR(std::abs(dateline.y()), kPi, 1e-15);
  EXPECT_NEAR(dateline.x(), 0.0, 1e-15);
}

TEST(Wgs84, NedToEcefAtNamedPoints) {
  // At lat 0 lon 0: north = +Z_e, east = +Y_e, down = -X_e.
  Eigen::Matrix3d expected;
  expected << 0, 0, -1,
              0, 1, 0,
              1, 0, 0;
  EXPECT_TRUE(rotationNedToEcef(0, 0).isApprox(expected, 1e-15));
  // At the north pole on the Greenwich meridian: north = -X_e, east = +Y_e, down = -Z_e.
  expected << -1, 0, 0,
               0, 1, 0,
               0, 0, -1;
  EXPECT_LT((rotationNedToEcef(kPi / 2, 0) - expected).norm(), 1e-15);
}

TEST(Wgs84, NedAxesAreTheDerivativesOfPosition) {
  // North points along d r_e / d lat, east along d r_e / d lon, down along -d r_e / d h:
  // an independent check of C_ne by finite differences of the geodetic conversion.
  for (double lat_deg : {-70.0, -10.0, 0.0, 33.0, 80.0}) {
    for (double lon_deg : {-170.0, -20.0, 0.0, 100.0}) {
      const double lat = lat_deg * kDeg;
      const double lon = lon_deg * kDeg;
      const Eigen::Matrix3d C_ne = rotationNedToEcef(lat, lon);
      EXPECT_LT((C_ne.transpose() * C_ne - Eigen::Matrix3d::Identity()).norm(), 1e-15);
      EXPECT_NEAR(C_ne.determinant(), 1.0, 1e-15);
      const double d = 1e-7;
      const Eigen::Vector3d r0 = ecefFromLla({lat, lon, 100});
      const Eigen::Vector3d dn = (ecefFromLla({lat + d, lon, 100}) - r0).normalized();
      const Eigen::Vector3d de = (ecefFromLla({lat, lon + d, 100}) - r0).normalized();
      const Eigen::Vector3d dd = -(ecefFromLla({lat, lon, 101}) - r0).normalized();
      EXPECT_LT((C_ne.col(0) - dn).norm(), 1e-6);
      EXPECT_LT((C_ne.col(1) - de).norm(), 1e-6);
      EXPECT_LT((C_ne.col(2) - dd).norm(), 1e-6);
    }
  }
}

// The NavState's ECEF position and NED -> ECEF rotation from one set of
// sines (fillSolution at 800 Hz): the position is ecefFromLla's to the bit,
// the rotation rotationNedToEcef's within an ulp of each entry (products of
// the long-double sines rounded against the libm's double ones).
TEST(Wgs84, EcefWithItsNedRotationIsBothFunctionsOfThePosition) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> lat(-kPi / 2, kPi / 2), lon(-kPi, kPi), h(-1000.0, 1e5);
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d lla(lat(rng), lon(rng), h(rng));
    Eigen::Matrix3d C_ne;
    const Eigen::Vector3d r_e = ecefFromLla(lla, C_ne);
    const Eigen::Vector3d expected = ecefFromLla(lla);
    ASSERT_EQ(r_e.x(), expected.x()) << i;
    ASSERT_EQ(r_e.y(), expected.y()) << i;
    ASSERT_EQ(r_e.z(), expected.z()) << i;
    const Eigen::Matrix3d C = rotationNedToEcef(lla.x(), lla.y());
    ASSERT_LE((C_ne - C).cwiseAbs().maxCoeff(), 2.3e-16) << i;  // 2^-52: an ulp of entries near 1
  }
}

// The solution's tracker against the long-double function on a track at the
// IMU rate (800 Hz, up to 300 m/s), with jumps (filter corrections, the
// longitude wrapping at 180 deg) that make it take fresh sines.
TEST(Wgs84, EcefTrackerIsEcefFromLlaToTheLastBitNearlyAlways) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  EcefTracker tracker;
  Eigen::Vector3d lla(0.9, kPi - 2e-4, 120.0);  // crosses the antimeridian after a few seconds
  Eigen::Vector3d v(250.0, 280.0, -3.0);        // m/s NED
  const double dt = 1.0 / 800.0;
  std::size_t values = 0, identical = 0, fresh_jumps = 0;
  for (int i = 0; i < 40000; ++i) {
    lla.x() += v.x() * dt / 6.4e6;
    lla.y() += v.y() * dt / (6.4e6 * std::cos(lla.x()));
    lla.z() -= v.z() * dt;
    if (lla.y() > kPi) lla.y() -= 2.0 * kPi;
    if (i % 4000 == 3999) {  // a correction larger than the tracker turns (64 m)
      lla.x() += 3e-5 * unit(rng);
      ++fresh_jumps;
    }
    if (i % 800 == 0) v += Eigen::Vector3d(unit(rng), unit(rng), 0.1 * unit(rng)) * 20.0;
    if (i == 20000) tracker.reset();
    Eigen::Matrix3d C_ne, C_expected;
    const Eigen::Vector3d r_e = tracker.ecefFromLla(lla, C_ne);
    const Eigen::Vector3d expected = ecefFromLla(lla, C_expected);
    for (int k = 0; k < 3; ++k) {
      ++values;
      identical += r_e[k] == expected[k];
      // One ulp at most: the next double away from the expected one.
      ASSERT_LE(std::abs(r_e[k] - expected[k]),
                std::abs(std::nextafter(expected[k], 2.0 * expected[k] + 1.0) - expected[k])) << i << " " << k;
    }
    for (int k = 0; k < 9; ++k) {
      ++values;
      identical += C_ne(k) == C_expected(k);
      ASSERT_LE(std::abs(C_ne(k) - C_expected(k)), 2.3e-16) << i;  // 2^-52: an ulp of entries near 1
    }
  }
  const double share = static_cast<double>(identical) / static_cast<double>(values);
  std::printf("EcefTracker: %zu of %zu values bit-identical (%.4f %%), %zu jumps\n", identical, values, 100.0 * share,
              fresh_jumps);
  EXPECT_GE(share, 0.99);
}

TEST(Wgs84, EarthRateIsTheEcefZAxisRotation) {
  for (double lat_deg : {-90.0, -45.0, 0.0, 12.0, 60.0, 90.0}) {
    const double lat = lat_deg * kDeg;
    const Eigen::Vector3d w_e = rotationNedToEcef(lat, 1.0) * earthRateNed(lat);
    EXPECT_LT((w_e - Eigen::Vector3d(0, 0, 7.292115e-5)).norm(), 1e-18) << lat_deg;
  }
}

TEST(Wgs84, TransportRateMatchesTheFrameRotationAlongTheTrack) {
  // Move with a constant NED velocity for a short time and measure how the NED
  // frame turned: C_en(t) C_ne(t + dt) = I + [omega_en dt]x to first order.
  const double lat = 40 * kDeg;
  const double lon = -75 * kDeg;
  const double h = 2000.0;
  const Eigen::Vector3d v(120.0, -80.0, 0.0);
  const double dt = 1e-3;
  const double rm = 6378137.0 * (1 - 0.00669437999014) /
                    std::pow(1 - 0.00669437999014 * std::sin(lat) * std::sin(lat), 1.5);
  const double rn = 6378137.0 / std::sqrt(1 - 0.00669437999014 * std::sin(lat) * std::sin(lat));
  // Advance half a step either side (central difference).
  const double dlat = v.x() / (rm + h) * dt / 2;
  const double dlon = v.y() / ((rn + h) * std::cos(lat)) * dt / 2;
  const Eigen::Matrix3d dC = rotationNedToEcef(lat - dlat, lon - dlon).transpose() *
                             rotationNedToEcef(lat + dlat, lon + dlon);
  const Eigen::Vector3d w_measured(dC(2, 1) - dC(1, 2), dC(0, 2) - dC(2, 0), dC(1, 0) - dC(0, 1));
  const Eigen::Vector3d w = transportRateNed(lat, h, v);
  EXPECT_LT((w_measured / (2 * dt) - w).norm(), 1e-11) << w.transpose();
  // Named signs: moving east turns NED about +north, moving north about -east.
  EXPECT_GT(transportRateNed(lat, h, {0, 10, 0}).x(), 0.0);
  EXPECT_LT(transportRateNed(lat, h, {10, 0, 0}).y(), 0.0);
}

}  // namespace
}  // namespace vn::nav
