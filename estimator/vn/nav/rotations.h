// Attitude representations and their conversions, in the VN-200 manual's
// conventions.
//
// Frames: n = local North-East-Down, b = body (X forward, Y right, Z down).
// The attitude of b relative to n is carried as
//  - C_bn, the direction cosine matrix mapping NED components to body
//    components, v_b = C_bn v_n (the manual's DCM);
//  - q_nb, the unit quaternion (Hamilton product) of the same attitude:
//    v_n = q_nb * v_b * conj(q_nb), i.e. R(q_nb) = C_nb = C_bn^T.  A pure yaw
//    psi is q_nb = (cos(psi/2); 0, 0, sin(psi/2));
//  - ypr = (yaw, pitch, roll), the 3-2-1 Euler sequence: yaw about down, then
//    pitch about the new Y, then roll about the new X; radians here.
// Inside vnstack quaternions are Eigen::Quaterniond.  Outside (messages, the
// device) they are 4 numbers [x y z w] with the scalar LAST, and YPR is in
// degrees; the *Xyzw and *Deg functions are the only crossings.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vn/nav/status.h"

namespace vn::nav {

// [v]x, the matrix with skew(a) * b = a x b.
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

// Angle wrapped to [-pi, pi).
double wrapPi(double angle);

Eigen::Matrix3d dcmFromYpr(const Eigen::Vector3d& ypr);
// Yaw and roll in [-pi, pi), pitch in [-pi/2, pi/2].  At gimbal lock (pitch
// within ~6e-9 deg of +-90) only yaw - roll (pitch up) or yaw + roll (pitch
// down) is defined: roll is reported as 0 and yaw carries the whole rotation.
// Away from lock every returned triple rebuilds C_bn to rounding.
Eigen::Vector3d yprFromDcm(const Eigen::Matrix3d& C_bn);
// yprFromDcm with atan2Fast for libm's atan2: within a few ulp of it
// (Rotations.YprFromDcmFastIsYprFromDcmWithinRounding).  The navigator's
// output solution takes it (three atan2 per sample at 800 Hz were a twentieth
// of vn-estimator --log --out); the filter's own arithmetic keeps yprFromDcm.
Eigen::Vector3d yprFromDcmFast(const Eigen::Matrix3d& C_bn);
// atan2(y, x) within 2 ulp for finite arguments, not both zero (those, with
// infinities and NaN, are std::atan2's): a table of atan(k/8) and a short
// series, about a third of glibc's instructions (Rotations.Atan2Fast*).
double atan2Fast(double y, double x);

Eigen::Quaterniond quaternionFromYpr(const Eigen::Vector3d& ypr);
Eigen::Vector3d yprFromQuaternion(const Eigen::Quaterniond& q_nb);

Eigen::Matrix3d dcmFromQuaternion(const Eigen::Quaterniond& q_nb);
// C_bn must be a rotation (orthonormal, det +1).  The result has w >= 0.
Eigen::Quaterniond quaternionFromDcm(const Eigen::Matrix3d& C_bn);

// The rotation by |phi| about phi / |phi|; exact through phi = 0.
Eigen::Quaterniond quaternionFromRotationVector(const Eigen::Vector3d& phi);
// The inverse, with |phi| in [0, pi] (q and -q give the same vector).
Eigen::Vector3d rotationVectorFromQuaternion(const Eigen::Quaterniond& q);

// The smallest rotation q with q * from = to (directions only; lengths are
// ignored).  With `from` a body vector and `to` the same vector in NED, q is
// one q_nb consistent with it (the rotation about the vector is unobservable).
// Opposite vectors turn by pi about an axis perpendicular to them.  Fails when
// either vector is zero or not finite.
Result<Eigen::Quaterniond> quaternionFromTwoVectors(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

// I/O: [x y z w], scalar last.  Values from outside are rejected unless finite
// with a norm within norm_tolerance of 1; accepted ones are normalised.
Result<Eigen::Quaterniond> quaternionFromXyzw(const Eigen::Vector4d& xyzw, double norm_tolerance = 1e-3);
Eigen::Vector4d xyzwFromQuaternion(const Eigen::Quaterniond& q);

// I/O: (yaw, pitch, roll) degrees <-> radians.
Eigen::Vector3d yprFromDegrees(const Eigen::Vector3d& ypr_deg);
Eigen::Vector3d yprToDegrees(const Eigen::Vector3d& ypr);

}  // namespace vn::nav
