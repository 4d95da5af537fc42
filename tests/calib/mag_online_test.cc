// The continuous calibration (mag_online.h) on a synthetic stream.
#include "vn/calib/mag_online.h"

#include <gtest/gtest.h>

#include "mag_test_support.h"

namespace vn::calib {
namespace {

using namespace vn::calib::testing;

MagOnlineOptions onlineOptions(double field) {
  MagOnlineOptions o;
  o.calibration.reference_norm = field;
  return o;
}

TEST(MagOnline, ConvergesToTheTruthAndBoundsItsMemory) {
  const Distortion truth = strongSymmetricDistortion();
  const Dataset d = makeDataset(20000, truth, 21);
  auto online = MagOnlineCalibrator::create(onlineOptions(d.field));
  ASSERT_TRUE(online.ok()) << online.message();
  int updates = 0;
  for (const auto& m : d.raw) updates += online->add(m);
  EXPECT_EQ(updates, online->updates());
  EXPECT_GE(updates, 20000 / 400 - 1);
  ASSERT_TRUE(online->estimate().has_value());
  const auto& r = online->estimate()->result;
  EXPECT_EQ(r.verdict, Verdict::kAccept) << r.reason;
  EXPECT_LE((r.C - truth.S.inverse()).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LE((r.B - truth.B).norm(), 0.002);
  EXPECT_EQ(online->samplesSeen(), 20000);
  EXPECT_LE(online->samplesHeld(), 288 * 12);
  EXPECT_GT(online->coverage(), 0.9);
}

TEST(MagOnline, FollowsAChangedInstallation) {
  Distortion first = strongSymmetricDistortion();
  Distortion second = first;
  second.B += Eigen::Vector3d(0.05, -0.04, 0.03);  // e.g. a magnet mounted nearby
  const Dataset a = makeDataset(8000, first, 22), b = makeDataset(40000, second, 23);
  auto online = MagOnlineCalibrator::create(onlineOptions(a.field));
  ASSERT_TRUE(online.ok());
  for (const auto& m : a.raw) online->add(m);
  ASSERT_LE((online->estimate()->result.B - first.B).norm(), 0.002);
  for (const auto& m : b.raw) online->add(m);
  EXPECT_LE((online->estimate()->result.B - second.B).norm(), 0.002) << online->estimate()->result.B.transpose();
}

TEST(MagOnline, SlowerConvergenceMovesLessPerUpdate) {
  Distortion first = strongSymmetricDistortion();
  Distortion second = first;
  second.B += Eigen::Vector3d(0.05, 0, 0);
  // 1600 new samples: four updates, after which a rate of 0.2 has moved at
  // most 1 - 0.8^4 = 59 % of the way the fits went.
  const Dataset a = makeDataset(8000, first, 24), b = makeDataset(1600, second, 25);
  double moved[2];
  const double rates[2] = {1.0, 0.2};
  for (int k = 0; k < 2; ++k) {
    MagOnlineOptions o = onlineOptions(a.field);
    o.convergence = rates[k];
    auto online = MagOnlineCalibrator::create(o);
    ASSERT_TRUE(online.ok());
    for (const auto& m : a.raw) online->add(m);
    const double x0 = online->estimate()->result.B.x();
    for (const auto& m : b.raw) online->add(m);
    moved[k] = online->estimate()->result.B.x() - x0;
  }
  EXPECT_GT(moved[0], 0.01);
  EXPECT_LT(moved[1], 0.65 * moved[0]) << moved[0] << " vs " << moved[1];
}

TEST(MagOnline, RefusesBadOptions) {
  MagOnlineOptions o;
  EXPECT_FALSE(MagOnlineCalibrator::create(o).ok());  // no reference norm
  o.calibration.reference_norm = 0.5;
  o.convergence = 0.0;
  auto zero = MagOnlineCalibrator::create(o);
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.message().find("(0, 1]"), std::string::npos);
  o.convergence = 0.5;
  o.update_every = 0;
  EXPECT_FALSE(MagOnlineCalibrator::create(o).ok());
}

}  // namespace
}  // namespace vn::calib
