// Normal gravity of the WGS-84 ellipsoid (Somigliana's closed form on the
// surface, the exact normal field above and below it).  "Gravity" here is what a
// plumb line and an accelerometer at rest feel: mass attraction plus the
// centrifugal term of the earth's rotation.  "Gravitation" is the attraction alone.
// The normal field has no deflection of the vertical or anomalies (tens of mGal).
#pragma once

#include <Eigen/Core>

namespace vn::nav {

// |g| in m/s^2 at geodetic latitude lat (rad) and height h (m) above the ellipsoid.
// On the surface: 9.7803253359 at the equator, 9.8321849378 at the poles.
double normalGravity(double lat, double h);

// Gravity in NED at (lat, h): (g_N, 0, g_D) with g_D > 0.  g_N is zero on the
// ellipsoid (it is an equipotential surface).  Above it gravitation weakens
// while the centrifugal term grows, so the plumb line tilts towards the
// equator: g_N is about -8.1e-6 m/s^2 per km of height at 45 N, ignored by most
// mechanisations but kept here because it costs nothing.
Eigen::Vector3d gravityNed(double lat, double h);

// Gravity in ECEF at r_e (m), including the centrifugal term.
Eigen::Vector3d gravityEcef(const Eigen::Vector3d& r_e);

// Gravitation only (no centrifugal term) in ECEF at r_e, for mechanisations
// that carry the -omega_ie x (omega_ie x r) term themselves.
Eigen::Vector3d gravitationEcef(const Eigen::Vector3d& r_e);

}  // namespace vn::nav
