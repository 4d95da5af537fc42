#include "vn/nav/rotations.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace vn::nav {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

const Eigen::Vector3d kNorth(1, 0, 0);
const Eigen::Vector3d kEast(0, 1, 0);
const Eigen::Vector3d kDown(0, 0, 1);

Eigen::Vector3d ypr(double yaw_deg, double pitch_deg, double roll_deg) {
  return {yaw_deg * kDeg, pitch_deg * kDeg, roll_deg * kDeg};
}

// The 3-2-1 sequence built from Eigen's active elementary rotations, an
// independent route to C_nb = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Quaterniond referenceQnb(const Eigen::Vector3d& e) {
  return Eigen::AngleAxisd(e.x(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(e.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(e.z(), Eigen::Vector3d::UnitX());
}

double quaternionDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

TEST(Rotations, YawNinetyPutsNorthOnTheLeft) {
  // Yaw +90 deg is a right-handed turn about down: the nose (body X) swings from
  // north to east.  Seen from the body, north is then on the left, body -Y, and
  // east is straight ahead, body +X.
  const Eigen::Matrix3d C_bn = dcmFromYpr(ypr(90, 0, 0));
  EXPECT_LT((C_bn * kNorth - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);
  EXPECT_LT((C_bn * kEast - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((C_bn * kDown - kDown).norm(), 1e-15);
  // Its quaternion turns +90 deg about down: [x y z w] = [0 0 sin45 cos45].
  const Eigen::Vector4d xyzw = xyzwFromQuaternion(quaternionFromYpr(ypr(90, 0, 0)));
  EXPECT_LT((xyzw - Eigen::Vector4d(0, 0, std::sqrt(0.5), std::sqrt(0.5))).norm(), 1e-15);
}

TEST(Rotations, PitchUpAndRollRightSigns) {
  // Pitch +30 deg is nose up: the down direction falls behind the nose, so in
  // the body it has a negative X part; an accelerometer at rest, which reads
  // -g = (0, 0, -9.8) in NED, sees +X specific force.
  const Eigen::Vector3d down_b = dcmFromYpr(ypr(0, 30, 0)) * kDown;
  EXPECT_LT((down_b - Eigen::Vector3d(-0.5, 0, std::sqrt(3) / 2)).norm(), 1e-15);
  EXPECT_GT((dcmFromYpr(ypr(0, 30, 0)) * Eigen::Vector3d(0, 0, -9.8)).x(), 0.0);
  // Roll +30 deg is right wing down: down gains a +Y (right) part in the body.
  const Eigen::Vector3d down_r = dcmFromYpr(ypr(0, 0, 30)) * kDown;
  EXPECT_LT((down_r - Eigen::Vector3d(0, 0.5, std::sqrt(3) / 2)).norm(), 1e-15);
}

TEST(Rotations, DcmMatchesTheElementaryRotationProduct) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d e(u(rng), u(rng) / 2, u(rng));
    const Eigen::Matrix3d expected = referenceQnb(e).toRotationMatrix().transpose();
    EXPECT_LT((dcmFromYpr(e) - expected).norm(), 1e-14);
    EXPECT_LT(quaternionDistance(quaternionFromYpr(e), referenceQnb(e)), 1e-15);
    EXPECT_LT((dcmFromQuaternion(quaternionFromYpr(e)) - expected).norm(), 1e-14);
  }
}

TEST(Rotations, YprRoundTrips) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d e(u(rng), u(rng) / 2, u(rng));
    const Eigen::Vector3d back = yprFromDcm(dcmFromYpr(e));
    EXPECT_NEAR(back.x(), e.x(), 1e-12);
    EXPECT_NEAR(back.y(), e.y(), 1e-12);
    EXPECT_NEAR(back.z(), e.z(), 1e-12);
    const Eigen::Vector3d via_q = yprFromQuaternion(quaternionFromYpr(e));
    EXPECT_LT((via_q - e).norm(), 1e-12);
  }
}

TEST(Rotations, RangesAtTheEdges) {
  // Yaw 180 and -180 are the same attitude; roll likewise.  Both come back in [-pi, pi).
  const Eigen::Vector3d e = yprFromDcm(dcmFromYpr(ypr(180, 10, -180)));
  EXPECT_NEAR(std::abs(e.x()), kPi, 1e-12);
  EXPECT_NEAR(std::abs(e.z()), kPi, 1e-12);
  EXPECT_LT(e.x(), kPi);
  // Yaw 270 is -90.
  EXPECT_NEAR(yprFromDcm(dcmFromYpr(ypr(270, 0, 0))).x(), -kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(wrapPi(3 * kPi / 2), -kPi / 2);
  EXPECT_DOUBLE_EQ(wrapPi(-3 * kPi / 2), kPi / 2);
  EXPECT_DOUBLE_EQ(wrapPi(kPi), -kPi);
}

TEST(Rotations, GimbalLock) {
  // Pitch +90: C_bn depends only on roll - yaw (rows 2, 3 are functions of it),
  // so (yaw 30, roll 20) is the same attitude as (yaw 10, roll 0).
  // Pitch -90: only roll + yaw counts, so it is (yaw 50, roll 0).
  struct Case {
    Eigen::Vector3d in, expected;
  } cases[] = {{ypr(30, 90, 20), ypr(10, 90, 0)},
               {ypr(30, -90, 20), ypr(50, -90, 0)},
               {ypr(-170, 90, 40), ypr(150, 90, 0)},
               {ypr(0, 90, 0), ypr(0, 90, 0)}};
  for (const Case& c : cases) {
    const Eigen::Matrix3d C_bn = dcmFromYpr(c.in);
    const Eigen::Vector3d e = yprFromDcm(C_bn);
    EXPECT_TRUE(std::isfinite(e.x()) && std::isfinite(e.y()) && std::isfinite(e.z()));
    EXPECT_NEAR(e.x(), c.expected.x(), 1e-9) << c.in.transpose() / kDeg;
    EXPECT_NEAR(e.y(), c.expected.y(), 1e-9);
    EXPECT_EQ(e.z(), 0.0);
    // Whatever the split, the attitude is the same.
    EXPECT_LT((dcmFromYpr(e) - C_bn).norm(), 1e-12);
    EXPECT_LT((dcmFromYpr(yprFromQuaternion(quaternionFromDcm(C_bn))) - C_bn).norm(), 1e-12);
  }
  // Just off lock the attitude still comes back exactly, even though the split
  // between yaw and roll is poorly conditioned there.
  for (double off : {1e-6, 1e-8, 1e-9}) {
    const Eigen::Matrix3d C_bn = dcmFromYpr({0.4, kPi / 2 - off, -1.1});
    EXPECT_LT((dcmFromYpr(yprFromDcm(C_bn)) - C_bn).norm(), 1e-12) << off;
  }
  // Inside the lock band (cos(pitch) < 1e-10) roll is forced to 0, which drops
  // terms of size cos(pitch): the rebuilt DCM may differ by that much, no more.
  const double off = 1e-11;
  const Eigen::Matrix3d C_bn = dcmFromYpr({0.4, kPi / 2 - off, -1.1});
  EXPECT_EQ(yprFromDcm(C_bn).z(), 0.0);
  EXPECT_LT((dcmFromYpr(yprFromDcm(C_bn)) - C_bn).norm(), 3 * off);
}

// yprFromDcm as it was up to session 8 (hypot, and the yaw from the sine and
// cosine of the roll): the reference the cheaper form is held to.
Eigen::Vector3d yprFromDcmWithRollSinCos(const Eigen::Matrix3d& C_bn) {
  const double cos_pitch = std::hypot(C_bn(1, 2), C_bn(2, 2));
  const double pitch = std::atan2(-C_bn(0, 2), cos_pitch);
  const double roll = cos_pitch < 1e-10 ? 0.0 : std::atan2(C_bn(1, 2), C_bn(2, 2));
  const double sr = std::sin(roll), cr = std::cos(roll);
  const double yaw = std::atan2(sr * C_bn(2, 0) - cr * C_bn(1, 0), cr * C_bn(1, 1) - sr * C_bn(2, 1));
  return {wrapPi(yaw), pitch, wrapPi(roll)};
}

// wrapPi as it was: always through fmod.
double wrapPiByFmod(double angle) {
  double a = std::fmod(angle + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Rotations, WrapPiIsTheFmodFormToTheBit) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> in_range(-kPi, kPi), wide(-1e3, 1e3);
  std::vector<double> angles = {0.0, -0.0, kPi, -kPi, std::nextafter(kPi, 0.0), std::nextafter(-kPi, 0.0),
                                std::nextafter(kPi, 4.0), std::nextafter(-kPi, -4.0), 1e-300, -1e-300, 1e-20,
                                2 * kPi, -2 * kPi, 3 * kPi, 1e17, -1e17, NAN, INFINITY, -INFINITY};
  for (int i = 0; i < 100000; ++i) angles.push_back(in_range(rng));
  for (int i = 0; i < 10000; ++i) angles.push_back(wide(rng));
  for (double a : angles) {
    const double expected = wrapPiByFmod(a);
    if (std::isnan(expected)) {
      EXPECT_TRUE(std::isnan(wrapPi(a))) << a;
    } else {
      EXPECT_TRUE(sameBits(wrapPi(a), expected)) << a << ": " << wrapPi(a) << " vs " << expected;
    }
  }
}

// The attitudes the YPR tests sweep (YPR in rad, always the same 210 000):
// 100 000 anywhere, 100 000 near gimbal lock (pitch = +-(90 deg - 10^-1 ..
// 2e-10 rad)) and 10 000 inside the lock band (cos(pitch) < 1e-10, roll 0).
template <typename Check>
void forEachTestAttitude(Check&& check) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  std::uniform_real_distribution<double> log_off(-9.7, -1.0), log_off_locked(-13.0, -10.3);
  for (int i = 0; i < 100000; ++i) check({u(rng), u(rng) / 2, u(rng)});
  for (int i = 0; i < 100000; ++i) {
    const double off = std::pow(10.0, log_off(rng));
    check({u(rng), (i % 2 ? 1 : -1) * (kPi / 2 - off), u(rng)});
  }
  for (int i = 0; i < 10000; ++i) {
    const double off = std::pow(10.0, log_off_locked(rng));
    check({u(rng), (i % 2 ? 1 : -1) * (kPi / 2 - off), u(rng)});
  }
}

// The yaw from (C23 C31 - C33 C21, C33 C22 - C23 C32) is the old yaw with
// (sin, cos) of the roll replaced by (C23, C33) / cos(pitch): the same angle,
// different rounding.  Both read the same rounded inputs, so they differ by a
// few rounding errors of numbers of size 1 in atan2's arguments: a few 1e-16
// rad absolutely, whatever the attitude (near gimbal lock the split between
// yaw and roll is ill-conditioned, but both forms see the same C23, C33).
// Measured (session 8): 176 320 of 210 000 attitudes bit-identical, the yaw
// of the rest within 4 eps (8.9e-16 rad); pitch and roll identical.
TEST(Rotations, YprFromDcmIsTheSinCosFormWithinRounding) {
  double worst[3] = {0, 0, 0};
  int identical = 0, n = 0;
  auto check = [&](const Eigen::Vector3d& e) {
    // As the navigator builds it: a normalised quaternion's matrix.
    const Eigen::Matrix3d C_bn = quaternionFromYpr(e).normalized().toRotationMatrix().transpose();
    const Eigen::Vector3d now = yprFromDcm(C_bn), before = yprFromDcmWithRollSinCos(C_bn);
    ++n;
    identical += sameBits(now.x(), before.x()) && sameBits(now.y(), before.y()) && sameBits(now.z(), before.z());
    for (int k = 0; k < 3; ++k) {
      // Yaw and roll near +-pi may come back on either side of the cut.
      worst[k] = std::max(worst[k], std::abs(wrapPi(now[k] - before[k])));
    }
    if (now.z() != 0.0) {
      EXPECT_LT((dcmFromYpr(now) - C_bn).norm(), 1e-12) << e.transpose();
    }
  };
  forEachTestAttitude(check);
  for (int k = 0; k < 3; ++k) EXPECT_LE(worst[k], 4 * std::numeric_limits<double>::epsilon()) << k;
  std::printf("yprFromDcm vs the sin/cos form, %d attitudes: %d bit-identical; worst yaw %.3g, pitch %.3g, "
              "roll %.3g rad\n",
              n, identical, worst[0], worst[1], worst[2]);
}

// Distance in units in the last place between two finite doubles of the same
// sign (zero counts as either).
std::uint64_t ulpDistance(double a, double b) {
  if (a == b) return 0;
  if (std::signbit(a) != std::signbit(b)) return std::numeric_limits<std::uint64_t>::max();
  std::int64_t ia, ib;
  std::memcpy(&ia, &a, sizeof a);
  std::memcpy(&ib, &b, sizeof b);
  return static_cast<std::uint64_t>(ia > ib ? ia - ib : ib - ia);
}

// atan2Fast against glibc's atan2 (the reference): ratios over every octant,
// magnitudes from 1e-300 to 1e300, the table's interval edges (t = (2k+1)/16)
// and points (t = k/8), |y| = |x|, and the axes.  Designed to 2 ulp (one
// rounding of the table value plus the series, the division, the fold about
// pi/2 and pi); measured below.
TEST(Rotations, Atan2FastIsLibmsWithin2Ulp) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), log_mag(-300.0, 300.0);
  std::uint64_t worst = 0;
  std::size_t n = 0, identical = 0;
  auto check = [&](double y, double x) {
    const double fast = atan2Fast(y, x), libm = std::atan2(y, x);
    const std::uint64_t d = ulpDistance(fast, libm);
    ++n;
    identical += d == 0;
    worst = std::max(worst, d);
    EXPECT_LE(d, 2u) << "atan2(" << y << ", " << x << ") = " << libm << ", fast " << fast;
  };
  for (int i = 0; i < 400000; ++i) check(unit(rng), unit(rng));
  for (int i = 0; i < 100000; ++i) {
    const double scale = std::pow(10.0, log_mag(rng));
    check(unit(rng) * scale, unit(rng) * std::pow(10.0, log_mag(rng)));
    check(unit(rng) * scale, unit(rng) * scale);
  }
  for (int k = 0; k <= 16; ++k) {
    const double t = k / 16.0;
    for (double e : {-4e-16, -1e-16, 0.0, 1e-16, 4e-16}) {
      for (double sy : {1.0, -1.0}) {
        for (double sx : {1.0, -1.0}) {
          check(sy * (t + e), sx * 1.0);
          check(sy * 1.0, sx * (t + e));
        }
      }
    }
  }
  for (double v : {1.0, 1e-310, 3.0, 1e300}) {
    check(v, v), check(-v, v), check(v, -v), check(-v, -v);
    check(0.0, v), check(-0.0, v), check(0.0, -v), check(-0.0, -v), check(v, 0.0), check(-v, -0.0);
  }
  std::printf("atan2Fast vs atan2, %zu arguments: %zu bit-identical, worst %llu ulp\n", n, identical,
              static_cast<unsigned long long>(worst));
}

// Zeros, infinities and NaN are std::atan2's own results, bit for bit.
TEST(Rotations, Atan2FastSpecialArgumentsAreLibms) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (double y : {0.0, -0.0, 1.0, -1.0, inf, -inf, nan}) {
    for (double x : {0.0, -0.0, 1.0, -1.0, inf, -inf, nan}) {
      const double fast = atan2Fast(y, x), libm = std::atan2(y, x);
      if (std::isnan(libm)) {
        EXPECT_TRUE(std::isnan(fast)) << y << ", " << x;
      } else {
        EXPECT_TRUE(sameBits(fast, libm)) << y << ", " << x << ": " << fast << " vs " << libm;
      }
    }
  }
}

// The output solution's YPR (yprFromDcmFast) against yprFromDcm on the
// attitudes of YprFromDcmIsTheSinCosFormWithinRounding: each angle a few ulp
// of atan2 apart (2 ulp of pi is 4 eps), the same everywhere else.
TEST(Rotations, YprFromDcmFastIsYprFromDcmWithinRounding) {
  double worst[3] = {0, 0, 0};
  int identical = 0, n = 0;
  auto check = [&](const Eigen::Vector3d& e) {
    const Eigen::Matrix3d C_bn = quaternionFromYpr(e).normalized().toRotationMatrix().transpose();
    const Eigen::Vector3d fast = yprFromDcmFast(C_bn), libm = yprFromDcm(C_bn);
    ++n;
    identical += sameBits(fast.x(), libm.x()) && sameBits(fast.y(), libm.y()) && sameBits(fast.z(), libm.z());
    for (int k = 0; k < 3; ++k) worst[k] = std::max(worst[k], std::abs(wrapPi(fast[k] - libm[k])));
  };
  forEachTestAttitude(check);
  for (int k = 0; k < 3; ++k) EXPECT_LE(worst[k], 4 * std::numeric_limits<double>::epsilon()) << k;
  std::printf("yprFromDcmFast vs yprFromDcm, %d attitudes: %d bit-identical; worst yaw %.3g, pitch %.3g, "
              "roll %.3g rad\n",
              n, identical, worst[0], worst[1], worst[2]);
}

TEST(Rotations, QuaternionDcmRoundTrips) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    q.normalize();
    const Eigen::Quaterniond back = quaternionFromDcm(dcmFromQuaternion(q));
    EXPECT_GE(back.w(), 0.0);
    EXPECT_LT(quaternionDistance(back, q), 1e-14);
  }
  // Rotations by pi (w = 0), where the trace-based formula would divide by zero.
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 1).normalized()}) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(kPi, axis));
    EXPECT_LT(quaternionDistance(quaternionFromDcm(dcmFromQuaternion(q)), q), 1e-14);
  }
}

TEST(Rotations, DcmFromQuaternionMapsNedToBody) {
  // q_nb turns body vectors into NED: q_nb * v_b = v_n, so C_bn = R(q_nb)^T.
  const Eigen::Quaterniond q_nb = quaternionFromYpr(ypr(35, -12, 60));
  const Eigen::Vector3d v_b(0.3, -1.2, 2.0);
  const Eigen::Vector3d v_n = q_nb * v_b;
  EXPECT_LT((dcmFromQuaternion(q_nb) * v_n - v_b).norm(), 1e-14);
}

TEST(Rotations, RotationVector) {
  // (0, 0, pi/2) is the yaw +90 turn.
  EXPECT_LT(quaternionDistance(quaternionFromRotationVector({0, 0, kPi / 2}), quaternionFromYpr(ypr(90, 0, 0))),
            1e-15);
  // Zero and tiny vectors: exact identity, and first order q = (1, phi / 2).
  const Eigen::Quaterniond id = quaternionFromRotationVector(Eigen::Vector3d::Zero());
  EXPECT_EQ(id.w(), 1.0);
  EXPECT_EQ(id.vec().norm(), 0.0);
  const Eigen::Vector3d tiny(1e-12, -2e-12, 3e-12);
  EXPECT_LT((quaternionFromRotationVector(tiny).vec() - tiny / 2).norm(), 1e-28);
  EXPECT_LT((rotationVectorFromQuaternion(quaternionFromRotationVector(tiny)) - tiny).norm(), 1e-27);
  // Round trips over all angles up to pi, compared with Eigen's AngleAxis.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> angle(0.0, kPi);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const double a = i < 10 ? std::pow(10.0, -i) : angle(rng);  // include 1e-9 ... 1
    const Eigen::Vector3d phi = a * axis;
    const Eigen::Quaterniond q = quaternionFromRotationVector(phi);
    EXPECT_LT(quaternionDistance(q, Eigen::Quaterniond(Eigen::AngleAxisd(a, axis))), 1e-15);
    EXPECT_LT((rotationVectorFromQuaternion(q) - phi).norm(), 1e-14);
    EXPECT_LT((rotationVectorFromQuaternion(Eigen::Quaterniond(-q.coeffs())) - phi).norm(), 1e-14);
  }
  EXPECT_NEAR(rotationVectorFromQuaternion(Eigen::Quaterniond(0, 0, 1, 0)).norm(), kPi, 1e-15);
}

TEST(Rotations, QuaternionFromTwoVectors) {
  // North to east is yaw +90 (in the active sense q * from = to).
  const auto q = quaternionFromTwoVectors(kNorth, 5.0 * kEast);
  ASSERT_TRUE(q.ok()) << q.message();
  EXPECT_LT(quaternionDistance(*q, quaternionFromYpr(ypr(90, 0, 0))), 1e-15);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d a(n(rng), n(rng), n(rng));
    Eigen::Vector3d b(n(rng), n(rng), n(rng));
    if (i % 3 == 0) b = a + 1e-9 * b;  // nearly parallel
    if (i % 3 == 1) b = -a + 1e-9 * b;  // nearly opposite
    const auto r = quaternionFromTwoVectors(a, b);
    ASSERT_TRUE(r.ok());
    EXPECT_LT((*r * a.normalized() - b.normalized()).norm(), 1e-12);
    EXPECT_NEAR(r->norm(), 1.0, 1e-15);
    // Smallest rotation: its angle is the angle between the vectors.
    EXPECT_NEAR(Eigen::AngleAxisd(*r).angle(), std::atan2(a.cross(b).norm(), a.dot(b)), 1e-12);
  }
  // Exactly opposite, along an axis and not.
  for (const Eigen::Vector3d& a : {kNorth, kDown, Eigen::Vector3d(1, 2, 3)}) {
    const auto r = quaternionFromTwoVectors(a, -a);
    ASSERT_TRUE(r.ok());
    EXPECT_LT((*r * a + a).norm(), 1e-14);
  }
  // Accelerometer levelling: the body specific force at rest points up in NED.
  const Eigen::Matrix3d C_bn = dcmFromYpr(ypr(0, 10, -20));
  const Eigen::Vector3d f_b = C_bn * Eigen::Vector3d(0, 0, -9.8);
  const auto level = quaternionFromTwoVectors(f_b, -kDown);
  ASSERT_TRUE(level.ok());
  const Eigen::Vector3d e = yprFromQuaternion(*level);
  EXPECT_NEAR(e.y(), 10 * kDeg, 0.5 * kDeg);  // pitch and roll recovered up to the
  EXPECT_NEAR(e.z(), -20 * kDeg, 0.5 * kDeg); // unobservable yaw coupling

  const auto bad = quaternionFromTwoVectors(Eigen::Vector3d::Zero(), kEast);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("non-zero"), std::string::npos) << bad.message();
  EXPECT_FALSE(quaternionFromTwoVectors(kNorth, Eigen::Vector3d(NAN, 0, 0)).ok());
}

TEST(Rotations, XyzwIsScalarLast) {
  // [0 0 sin45 cos45] is yaw +90; read as scalar-first it would be a turn
  // about body Y instead, which this catches.
  const auto q = quaternionFromXyzw({0, 0, std::sqrt(0.5), std::sqrt(0.5)});
  ASSERT_TRUE(q.ok()) << q.message();
  EXPECT_DOUBLE_EQ(q->w(), std::sqrt(0.5));
  EXPECT_DOUBLE_EQ(q->z(), std::sqrt(0.5));
  EXPECT_NEAR(yprToDegrees(yprFromQuaternion(*q)).x(), 90.0, 1e-12);
  const Eigen::Vector4d raw(0.1, -0.2, 0.3, 0.9);
  const auto r = quaternionFromXyzw(raw / raw.norm());
  ASSERT_TRUE(r.ok());
  EXPECT_LT((xyzwFromQuaternion(*r) - raw / raw.norm()).norm(), 1e-15);
  // Float-precision input is normalised.
  const auto f = quaternionFromXyzw({0.0f, 0.0f, 0.7071069f, 0.7071069f});
  ASSERT_TRUE(f.ok());
  EXPECT_NEAR(f->norm(), 1.0, 1e-15);
}

TEST(Rotations, XyzwRejectsNonUnitInput) {
  const auto zero = quaternionFromXyzw(Eigen::Vector4d::Zero());
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.message().find("norm"), std::string::npos) << zero.message();
  EXPECT_FALSE(quaternionFromXyzw({1, 2, 3, 4}).ok());
  EXPECT_FALSE(quaternionFromXyzw({0, 0, 0, NAN}).ok());
  EXPECT_FALSE(quaternionFromXyzw({0, 0, 0, INFINITY}).ok());
  EXPECT_TRUE(quaternionFromXyzw({0, 0, 0, 1.0005}).ok());
  EXPECT_FALSE(quaternionFromXyzw({0, 0, 0, 1.0005}, 1e-4).ok());
}

TEST(Rotations, DegreesAndSkew) {
  EXPECT_LT((yprFromDegrees({180, 90, -45}) - Eigen::Vector3d(kPi, kPi / 2, -kPi / 4)).norm(), 1e-15);
  EXPECT_LT((yprToDegrees(yprFromDegrees({12.5, -3, 170})) - Eigen::Vector3d(12.5, -3, 170)).norm(), 1e-12);
  const Eigen::Vector3d a(1, -2, 3), b(-0.5, 4, 2);
  EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_LT((skew(a) + skew(a).transpose()).norm(), 0.0 + 1e-300);
}

}  // namespace
}  // namespace vn::nav
