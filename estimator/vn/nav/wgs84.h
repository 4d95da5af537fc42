// The WGS-84 ellipsoid: constants, radii of curvature, geodetic <-> ECEF,
// the NED frame's orientation and the angular rates a NED mechanisation needs.
//
// Positions are geodetic LLA as (latitude rad, longitude rad, height above the
// ellipsoid m); ECEF in metres.  Names follow the strapdown textbooks
// (Groves; Titterton & Weston; KF-GINS): R_M meridian radius, R_N prime-vertical
// radius, C_ne rotation NED -> ECEF, omega_ie earth rate, omega_en transport rate.
#pragma once

#include <Eigen/Core>

namespace vn::nav {
namespace wgs84 {

// Defining parameters (NIMA TR8350.2).
inline constexpr double kA = 6378137.0;                // semi-major axis, m
inline constexpr double kF = 1.0 / 298.257223563;      // flattening
inline constexpr double kOmegaIe = 7.292115e-5;        // earth rotation rate, rad/s
inline constexpr double kGM = 3.986004418e14;          // gravitational constant incl. atmosphere, m^3/s^2
// Derived.
inline constexpr double kB = kA * (1.0 - kF);          // semi-minor axis, m
inline constexpr double kE2 = kF * (2.0 - kF);         // first eccentricity squared

}  // namespace wgs84

// Radius of curvature in the meridian, R_M = a (1 - e^2) / (1 - e^2 sin^2 lat)^(3/2).
double meridianRadius(double lat);
// Radius of curvature in the prime vertical, R_N = a / sqrt(1 - e^2 sin^2 lat).
double primeVerticalRadius(double lat);

// Geodetic (lat rad, lon rad, h m) -> ECEF (m).
Eigen::Vector3d ecefFromLla(const Eigen::Vector3d& lla);
// The same and C_ne of that position (rotationNedToEcef below) from the same
// sines and cosines (the long-double ones above, rounded: within an ulp of
// the libm's double ones that rotationNedToEcef takes), for the NavState at
// the IMU rate.
Eigen::Vector3d ecefFromLla(const Eigen::Vector3d& lla, Eigen::Matrix3d& C_ne);
// ecefFromLla(lla, C_ne) for a position that moves little from one call to
// the next (the navigator's solution at the IMU rate).  glibc's long-double
// sinl/cosl are x87 code, about 36 ns each on the test VM: the four of every
// 800 Hz solution were a tenth of `vn-estimator --log --out`'s CPU time.
// Here the long-double sines and cosines of the previous call are turned by
// the change of each angle (angle addition, the change's sine and cosine from
// their series: |d| <= kMaxStep leaves d^4/24 and d^5/120 below the long
// double's rounding), and taken afresh every kRefreshCalls calls, after a
// larger step and after reset().  Each turn adds about one long-double ulp
// (5e-20 relative), far below a double's (1.1e-16): the rounded results are
// those of ecefFromLla except, rarely, by one ulp (Wgs84.EcefTracker*).
class EcefTracker {
 public:
  static constexpr int kRefreshCalls = 16;
  static constexpr double kMaxStep = 1e-5;  // rad (64 m of latitude)

  Eigen::Vector3d ecefFromLla(const Eigen::Vector3d& lla, Eigen::Matrix3d& C_ne);
  void reset() { calls_ = 0; }

 private:
  struct Angle {
    double x = 0.0;  // rad, of the sine and cosine below
    long double s = 0.0L, c = 1.0L;
  };
  // Turns `a` to x (false: too far, the caller takes fresh values).
  static bool turn(Angle& a, double x);

  Angle lat_, lon_;
  int calls_ = 0;  // since fresh values; 0: none yet
};

// ECEF (m) -> geodetic (lat rad in [-pi/2, pi/2], lon rad in [-pi, pi], h m).
// Accurate to the last bits of a double at every latitude, poles included:
// LLA -> ECEF -> LLA comes back within 1 nm near the earth.
Eigen::Vector3d llaFromEcef(const Eigen::Vector3d& r_e);

// C_ne: the rotation taking NED components at (lat, lon) to ECEF components,
// v_e = C_ne v_n.  Its transpose is C_en.
Eigen::Matrix3d rotationNedToEcef(double lat, double lon);

// omega_ie^n: the earth's rotation seen in NED, (W cos lat, 0, -W sin lat) rad/s.
Eigen::Vector3d earthRateNed(double lat);
// omega_en^n: the rotation of NED relative to the earth caused by moving over
// the curved ellipsoid with velocity v_ned (m/s) at latitude lat and height h,
// (vE / (R_N + h), -vN / (R_M + h), -vE tan(lat) / (R_N + h)) rad/s.
// Singular at the poles (tan lat), as every NED mechanisation is.
Eigen::Vector3d transportRateNed(double lat, double h, const Eigen::Vector3d& v_ned);

}  // namespace vn::nav
