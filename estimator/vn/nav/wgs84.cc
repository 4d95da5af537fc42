#include "vn/nav/wgs84.h"

#include <cmath>
#include <limits>

namespace vn::nav {
namespace {

// LLA <-> ECEF is done here rather than with GeographicLib::Geocentric, whose
// documented error bound is 7 nm: vnstack wants round trips below 1 nm, which is
// close to the resolution of a double itself (one ulp of a 6.4e6 m coordinate
// is 0.93 nm, one ulp of a latitude above 1 rad is 1.4 nm).  The arithmetic is
// carried in long double (64-bit mantissa on x86-64) so that only the final
// rounding to double is left.  Where long double is plain double the results
// are still right, to a few nm.
using Real = long double;

constexpr Real kA = wgs84::kA;
constexpr Real kF = 1.0L / 298.257223563L;
constexpr Real kE2 = kF * (2.0L - kF);
constexpr Real kB = kA * (1.0L - kF);
constexpr Real kEp2 = kE2 / ((1.0L - kF) * (1.0L - kF));  // second eccentricity squared

// sin and cos in long double.  glibc's sinl/cosl reduce every argument beyond
// pi/4 with its multi-precision __kernel_rem_pio2 (about 0.3 us per call,
// most of ecefFromLla's cost and a third of `vn-estimator --log`'s time at
// the IMU rate); for the angles of a position (|x| <= 2 pi) a reduction by a
// three-part pi/2 is exact to long double precision.  kHalfPi1 and kHalfPi2
// carry 32 significant bits each, so n * kHalfPi1/2 are exact for |n| <= 8
// and x - n * kHalfPi1 is exact (Sterbenz); the rounding left is that of
// n * kHalfPi3, ~2^-64 of the reduced argument.
constexpr Real kHalfPi1 = 1.570796326734125614166259765625L;     // 0x1.921fb544p0
constexpr Real kHalfPi2 = 6.077100506303965976595549136618501506746e-11L;  // the next 32 bits
constexpr Real kHalfPi3 = 2.022266248795950732399684620094757716476e-21L;  // the rest
constexpr Real kTwoOverPi = 0.6366197723675813430755350534900574481378L;

void sinCos(Real x, Real& s, Real& c) {
  if (!(std::abs(x) <= 8.0L)) {  // not an angle of a position (or NaN): the library's own reduction
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  // Rounded to the nearest quadrant by a conversion (nearbyintl saves and
  // restores the floating-point environment: slower than the sine).
  const Real q = x * kTwoOverPi;
  const int k = static_cast<int>(q + (q >= 0.0L ? 0.5L : -0.5L));
  const Real n = static_cast<Real>(k);
  const Real r = ((x - n * kHalfPi1) - n * kHalfPi2) - n * kHalfPi3;
  const Real sr = std::sin(r), cr = std::cos(r);  // |r| <= pi/4 (+ rounding): the direct kernels
  switch (k & 3) {
    case 0: s = sr; c = cr; break;
    case 1: s = cr; c = -sr; break;
    case 2: s = -sr; c = -cr; break;
    default: s = -cr; c = sr; break;
  }
}

}  // namespace

double meridianRadius(double lat) {
  const double s = std::sin(lat);
  const double w2 = 1.0 - wgs84::kE2 * s * s;
  return wgs84::kA * (1.0 - wgs84::kE2) / (w2 * std::sqrt(w2));
}

double primeVerticalRadius(double lat) {
  const double s = std::sin(lat);
  return wgs84::kA / std::sqrt(1.0 - wgs84::kE2 * s * s);
}

namespace {

// ECEF from the position's sines and cosines.
Eigen::Vector3d ecefFromSines(Real sin_lat, Real cos_lat, Real sin_lon, Real cos_lon, double height) {
  const Real h = height;
  const Real rn = kA / std::sqrt(1.0L - kE2 * sin_lat * sin_lat);
  const Real rho = (rn + h) * cos_lat;  // distance from the polar axis
  return {static_cast<double>(rho * cos_lon),
          static_cast<double>(rho * sin_lon),
          static_cast<double>((rn * (1.0L - kE2) + h) * sin_lat)};
}

// ecefFromLla, leaving the sines and cosines it used.
Eigen::Vector3d ecefFromLlaWith(const Eigen::Vector3d& lla, Real& sin_lat, Real& cos_lat, Real& sin_lon,
                                Real& cos_lon) {
  sinCos(static_cast<Real>(lla.x()), sin_lat, cos_lat);
  sinCos(static_cast<Real>(lla.y()), sin_lon, cos_lon);
  return ecefFromSines(sin_lat, cos_lat, sin_lon, cos_lon, lla.z());
}

Eigen::Matrix3d nedToEcefFrom(double sl, double cl, double so, double co) {
  // Columns are the north, east and down unit vectors in ECEF.
  Eigen::Matrix3d C_ne;
  C_ne << -sl * co, -so, -cl * co,
          -sl * so,  co, -cl * so,
                cl, 0.0,      -sl;
  return C_ne;
}

}  // namespace

Eigen::Vector3d ecefFromLla(const Eigen::Vector3d& lla) {
  Real sin_lat, cos_lat, sin_lon, cos_lon;
  return ecefFromLlaWith(lla, sin_lat, cos_lat, sin_lon, cos_lon);
}

Eigen::Vector3d ecefFromLla(const Eigen::Vector3d& lla, Eigen::Matrix3d& C_ne) {
  Real sin_lat, cos_lat, sin_lon, cos_lon;
  const Eigen::Vector3d r_e = ecefFromLlaWith(lla, sin_lat, cos_lat, sin_lon, cos_lon);
  C_ne = nedToEcefFrom(static_cast<double>(sin_lat), static_cast<double>(cos_lat), static_cast<double>(sin_lon),
                       static_cast<double>(cos_lon));
  return r_e;
}

bool EcefTracker::turn(Angle& a, double x) {
  // x - a.x of two doubles this close is exact (Sterbenz) or, across zero,
  // exact in long double's wider mantissa.
  const Real d = static_cast<Real>(x) - static_cast<Real>(a.x);
  if (!(std::abs(d) <= kMaxStep)) return false;
  const Real d2 = d * d;
  constexpr Real kSixth = 1.0L / 6.0L;  // a product, not an x87 division (d^3 / 6 is 1e-10 of d here)
  const Real sd = d - d * d2 * kSixth, cd = 1.0L - d2 * 0.5L;
  const Real s = a.s * cd + a.c * sd, c = a.c * cd - a.s * sd;
  a = Angle{x, s, c};
  return true;
}

Eigen::Vector3d EcefTracker::ecefFromLla(const Eigen::Vector3d& lla, Eigen::Matrix3d& C_ne) {
  if (calls_ == 0 || calls_ >= kRefreshCalls || !turn(lat_, lla.x()) || !turn(lon_, lla.y())) {
    lat_.x = lla.x();
    lon_.x = lla.y();
    sinCos(static_cast<Real>(lla.x()), lat_.s, lat_.c);
    sinCos(static_cast<Real>(lla.y()), lon_.s, lon_.c);
    calls_ = 0;
  }
  ++calls_;
  C_ne = nedToEcefFrom(static_cast<double>(lat_.s), static_cast<double>(lat_.c), static_cast<double>(lon_.s),
                       static_cast<double>(lon_.c));
  return ecefFromSines(lat_.s, lat_.c, lon_.s, lon_.c, lla.z());
}

Eigen::Vector3d llaFromEcef(const Eigen::Vector3d& r_e) {
  const Real x = r_e.x();
  const Real y = r_e.y();
  const Real z = r_e.z();
  const Real p = std::sqrt(x * x + y * y);  // long double's range makes hypot's care unneeded
  // Bowring's iteration on the reduced latitude beta (tan beta = (1 - f) tan lat),
  // kept as unnormalised (sin, cos) pairs so that no trigonometric function is
  // needed inside the loop and the poles (p = 0) are ordinary points.
  // Near the surface it converges to long double precision in three passes.
  Real sin_beta = z;
  Real cos_beta = (1.0L - kF) * p;
  Real sin_lat = 0.0L;
  Real cos_lat = 0.0L;
  for (int pass = 0; pass < 8; ++pass) {
    const Real norm = std::sqrt(sin_beta * sin_beta + cos_beta * cos_beta);
    if (norm == 0.0L) {  // the earth's centre: call it the north pole, h = -b
      sin_beta = 1.0L;
      cos_beta = 0.0L;
    } else {
      sin_beta /= norm;
      cos_beta /= norm;
    }
    const Real num = z + kEp2 * kB * sin_beta * sin_beta * sin_beta;
    const Real den = p - kE2 * kA * cos_beta * cos_beta * cos_beta;
    const Real len = std::sqrt(num * num + den * den);
    const Real new_sin = num / len;
    const Real new_cos = den / len;
    const bool converged = std::abs(new_sin - sin_lat) + std::abs(new_cos - cos_lat) <=
                           4.0L * std::numeric_limits<Real>::epsilon();
    sin_lat = new_sin;
    cos_lat = new_cos;
    if (converged) break;
    sin_beta = (1.0L - kF) * sin_lat;
    cos_beta = cos_lat;
  }
  // Height along the normal; well conditioned at every latitude (no 1 / cos).
  const Real h = p * cos_lat + z * sin_lat - kA * std::sqrt(1.0L - kE2 * sin_lat * sin_lat);
  return {static_cast<double>(std::atan2(sin_lat, cos_lat)), static_cast<double>(std::atan2(y, x)),
          static_cast<double>(h)};
}

Eigen::Matrix3d rotationNedToEcef(double lat, double lon) {
  return nedToEcefFrom(std::sin(lat), std::cos(lat), std::sin(lon), std::cos(lon));
}

Eigen::Vector3d earthRateNed(double lat) {
  return {wgs84::kOmegaIe * std::cos(lat), 0.0, -wgs84::kOmegaIe * std::sin(lat)};
}

Eigen::Vector3d transportRateNed(double lat, double h, const Eigen::Vector3d& v_ned) {
  const double rn_h = primeVerticalRadius(lat) + h;
  const double rm_h = meridianRadius(lat) + h;
  return {v_ned.y() / rn_h, -v_ned.x() / rm_h, -v_ned.y() * std::tan(lat) / rn_h};
}

}  // namespace vn::nav
