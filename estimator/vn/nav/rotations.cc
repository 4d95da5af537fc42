#include "vn/nav/rotations.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace vn::nav {
namespace {

constexpr double kPi = std::numbers::pi;

// Below this cos(pitch), roll is indistinguishable from yaw and is set to 0.
// Above it the roll read from the DCM is good to ~1e-6 rad.
constexpr double kGimbalLockCosPitch = 1e-10;

std::string formatVector(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) {
    if (i) s += ' ';
    s += std::to_string(v[i]);
  }
  return s + "]";
}

Eigen::Quaterniond canonical(const Eigen::Quaterniond& q) {
  return q.w() < 0.0 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

}  // namespace

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(),
       v.z(), 0.0, -v.x(),
       -v.y(), v.x(), 0.0;
  return m;
}

double wrapPi(double angle) {
  // For 0 <= t < 2 pi, fmod(t, 2 pi) is t itself (exactly), so the common case
  // -- every atan2 result, at 800 Hz in yprFromDcm -- skips the libm call with
  // the same bits.
  const double t = angle + kPi;
  if (t >= 0.0 && t < 2.0 * kPi) return t - kPi;
  double a = std::fmod(t, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

Eigen::Matrix3d dcmFromYpr(const Eigen::Vector3d& ypr) {
  const double cy = std::cos(ypr.x()), sy = std::sin(ypr.x());
  const double cp = std::cos(ypr.y()), sp = std::sin(ypr.y());
  const double cr = std::cos(ypr.z()), sr = std::sin(ypr.z());
  // C_bn = R1(roll) R2(pitch) R3(yaw), each a frame (passive) rotation.
  Eigen::Matrix3d C_bn;
  C_bn << cp * cy,                cp * sy,                -sp,
          sr * sp * cy - cr * sy, sr * sp * sy + cr * cy, sr * cp,
          cr * sp * cy + sr * sy, cr * sp * sy - sr * cy, cr * cp;
  return C_bn;
}

namespace {

// atan2Fast's body, inline into yprFromDcmFast.
[[gnu::always_inline]] inline double atan2Inline(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  // One sum finds NaN, infinities and (0, 0): those (and a sum that
  // overflows, still correct) go to libm.
  const double sum = ax + ay;
  if (!(sum <= std::numeric_limits<double>::max()) || sum == 0.0) return std::atan2(y, x);
  const double num = std::min(ax, ay), den = std::max(ax, ay);
  // atan(k / 8) as the double nearest plus the rest (mpmath, 50 digits).
  static constexpr double kAtanHi[9] = {0.0,
                                        0.12435499454676144,
                                        0.24497866312686414,
                                        0.35877067027057225,
                                        0.4636476090008061,
                                        0.5585993153435624,
                                        0.6435011087932844,
                                        0.7188299996216245,
                                        0.7853981633974483};
  static constexpr double kAtanLo[9] = {0.0,
                                        -3.1253241424539383e-18,
                                        1.0698755618734451e-17,
                                        -2.4623815582638635e-17,
                                        2.2698777452961687e-17,
                                        -5.4556305485916264e-18,
                                        1.5834785051444286e-17,
                                        -2.1478388444456983e-17,
                                        3.061616997868383e-17};
  constexpr double kPiHi = 3.141592653589793, kPiLo = 1.2246467991473532e-16;
  constexpr double kHalfPiHi = 1.5707963267948966, kHalfPiLo = 6.123233995736766e-17;
  // t = tan of the angle folded into [0, pi/4]; atan(t) = atan(c) + atan(u)
  // with c = k/8 the nearest eighth and u = (t - c) / (1 + t c), |u| <= 1/16:
  // the series of atan(u) to u^13 leaves u^15/15, below 1e-18 relative.
  const bool swap = ay > ax;
  const double t = num / den;
  const int k = static_cast<int>(t * 8.0 + 0.5);
  const double c = static_cast<double>(k) * 0.125;
  const double u = (t - c) / (1.0 + t * c);
  const double z = u * u;
  const double series =
      z * (-1.0 / 3.0 + z * (1.0 / 5.0 + z * (-1.0 / 7.0 + z * (1.0 / 9.0 + z * (-1.0 / 11.0 + z * (1.0 / 13.0))))));
  double r = kAtanHi[k] + (kAtanLo[k] + (u + u * series));
  if (swap) r = (kHalfPiHi - r) + kHalfPiLo;
  if (x < 0.0) r = (kPiHi - r) + kPiLo;
  return std::signbit(y) ? -r : r;
}


// yprFromDcm's arithmetic with the atan2 given.
template <double (*Atan2)(double, double)>
Eigen::Vector3d yprFromDcmWith(const Eigen::Matrix3d& C_bn) {
  // Rows 2 and 3 of a rotation are unit vectors, so the square root cannot
  // overflow or underflow: hypot's scaling is not needed.
  const double cos_pitch = std::sqrt(C_bn(1, 2) * C_bn(1, 2) + C_bn(2, 2) * C_bn(2, 2));
  const double pitch = Atan2(-C_bn(0, 2), cos_pitch);
  // Yaw from rows 2 and 3 combined with the roll:
  //   sin(roll) C31 - cos(roll) C21 = sin(yaw),  cos(roll) C22 - sin(roll) C32 = cos(yaw)
  // for every pitch, so yaw stays consistent with roll even at gimbal lock
  // instead of being read from the vanishing first row.
  if (cos_pitch < kGimbalLockCosPitch) {
    // Roll 0: sin 0 = 0, cos 0 = 1.
    return {wrapPi(Atan2(-C_bn(1, 0), C_bn(1, 1))), pitch, 0.0};
  }
  // Otherwise (sin(roll), cos(roll)) = (C23, C33) / cos_pitch; atan2 does not
  // see the common positive factor, so yaw needs neither the division nor a
  // sin/cos of the roll.
  const double roll = Atan2(C_bn(1, 2), C_bn(2, 2));
  const double yaw = Atan2(C_bn(1, 2) * C_bn(2, 0) - C_bn(2, 2) * C_bn(1, 0),
                           C_bn(2, 2) * C_bn(1, 1) - C_bn(1, 2) * C_bn(2, 1));
  return {wrapPi(yaw), pitch, wrapPi(roll)};
}

double libmAtan2(double y, double x) { return std::atan2(y, x); }
[[gnu::always_inline]] inline double inlineAtan2(double y, double x) { return atan2Inline(y, x); }

}  // namespace

double atan2Fast(double y, double x) { return atan2Inline(y, x); }

Eigen::Vector3d yprFromDcm(const Eigen::Matrix3d& C_bn) { return yprFromDcmWith<&libmAtan2>(C_bn); }

Eigen::Vector3d yprFromDcmFast(const Eigen::Matrix3d& C_bn) { return yprFromDcmWith<&inlineAtan2>(C_bn); }

Eigen::Quaterniond quaternionFromYpr(const Eigen::Vector3d& ypr) {
  const double cy = std::cos(ypr.x() / 2), sy = std::sin(ypr.x() / 2);
  const double cp = std::cos(ypr.y() / 2), sp = std::sin(ypr.y() / 2);
  const double cr = std::cos(ypr.z() / 2), sr = std::sin(ypr.z() / 2);
  // q_nb = q3(yaw) q2(pitch) q1(roll), expanded.
  return canonical(Eigen::Quaterniond(cr * cp * cy + sr * sp * sy,   // w
                                      sr * cp * cy - cr * sp * sy,   // x
                                      cr * sp * cy + sr * cp * sy,   // y
                                      cr * cp * sy - sr * sp * cy)); // z
}

Eigen::Vector3d yprFromQuaternion(const Eigen::Quaterniond& q_nb) {
  return yprFromDcm(dcmFromQuaternion(q_nb));
}

Eigen::Matrix3d dcmFromQuaternion(const Eigen::Quaterniond& q_nb) {
  return q_nb.normalized().toRotationMatrix().transpose();
}

Eigen::Quaterniond quaternionFromDcm(const Eigen::Matrix3d& C_bn) {
  // Eigen's conversion picks the largest of w, x, y, z to divide by (Shepperd),
  // so it is accurate for every rotation.
  const Eigen::Matrix3d C_nb = C_bn.transpose();
  return canonical(Eigen::Quaterniond(C_nb).normalized());
}

Eigen::Quaterniond quaternionFromRotationVector(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  // sin(angle/2)/angle, with its series where the division would lose digits
  // (the next term, angle^4/3840, is below 1e-17 there).
  if (angle < 1e-4) {
    const Eigen::Vector3d v = (0.5 - angle * angle / 48.0) * phi;
    return Eigen::Quaterniond(std::cos(angle / 2), v.x(), v.y(), v.z());
  }
  // sin and cos of the same angle on one path: the compiler makes them one
  // sincos call (the same values as sin and cos), not two, per IMU sample.
  const double c = std::cos(angle / 2), s = std::sin(angle / 2);
  const Eigen::Vector3d v = (s / angle) * phi;
  return Eigen::Quaterniond(c, v.x(), v.y(), v.z());
}

Eigen::Vector3d rotationVectorFromQuaternion(const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond c = canonical(q.normalized());
  const Eigen::Vector3d v = c.vec();
  const double s = v.norm();
  // angle = 2 atan2(s, w) in [0, pi]; angle / s -> 2 / w as s -> 0.
  if (s < 1e-8) return (2.0 / c.w()) * (1.0 - s * s / (3.0 * c.w() * c.w())) * v;
  return (2.0 * std::atan2(s, c.w()) / s) * v;
}

Result<Eigen::Quaterniond> quaternionFromTwoVectors(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const double nf = from.norm();
  const double nt = to.norm();
  if (!std::isfinite(nf) || nf == 0.0 || !std::isfinite(nt) || nt == 0.0) {
    return Status::Error("quaternionFromTwoVectors: from " + formatVector(from.data(), 3) + " and to " +
                         formatVector(to.data(), 3) + " must both be finite and non-zero");
  }
  const Eigen::Vector3d a = from / nf;
  const Eigen::Vector3d b = to / nt;
  // The half-way construction: (1 + a.b, a x b) normalised is the rotation by
  // the angle between a and b about a x b.  Both parts are formed from s = a + b
  // (1 + a.b = |s|^2 / 2, a x b = a x s) so that they stay accurate when b is
  // nearly -a, where 1 + a.b computed directly would be pure rounding.
  const Eigen::Vector3d s = a + b;
  const double w = 0.5 * s.squaredNorm();
  const Eigen::Vector3d c = a.cross(s);
  if (w == 0.0 && c.squaredNorm() == 0.0) {
    // Exactly opposite: turn by pi about an axis perpendicular to a.
    Eigen::Vector3d axis = a.cross(Eigen::Vector3d::UnitX());
    if (axis.squaredNorm() < 0.5) axis = a.cross(Eigen::Vector3d::UnitY());
    axis.normalize();
    return Eigen::Quaterniond(0.0, axis.x(), axis.y(), axis.z());
  }
  return Eigen::Quaterniond(w, c.x(), c.y(), c.z()).normalized();
}

Result<Eigen::Quaterniond> quaternionFromXyzw(const Eigen::Vector4d& xyzw, double norm_tolerance) {
  const double n = xyzw.norm();
  if (!std::isfinite(n) || std::abs(n - 1.0) > norm_tolerance) {
    return Status::Error("quaternion [x y z w] = " + formatVector(xyzw.data(), 4) + " has norm " +
                         std::to_string(n) + "; an attitude quaternion needs norm 1 (within " +
                         std::to_string(norm_tolerance) + "), scalar last");
  }
  // Eigen's constructor takes (w, x, y, z): the scalar FIRST.  Spelled out so
  // that the order can't be confused with the [x y z w] layout of the data.
  const double x = xyzw[0], y = xyzw[1], z = xyzw[2], w = xyzw[3];
  return Eigen::Quaterniond(w / n, x / n, y / n, z / n);
}

Eigen::Vector4d xyzwFromQuaternion(const Eigen::Quaterniond& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}

Eigen::Vector3d yprFromDegrees(const Eigen::Vector3d& ypr_deg) { return ypr_deg * (kPi / 180.0); }

Eigen::Vector3d yprToDegrees(const Eigen::Vector3d& ypr) { return ypr * (180.0 / kPi); }

}  // namespace vn::nav
