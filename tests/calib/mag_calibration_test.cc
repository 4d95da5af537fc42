// Hard/soft-iron calibration against synthetic distortions with known truth
// (mag_test_support.h): the targets of issue 6.
#include "vn/calib/mag_calibration.h"

#include <gtest/gtest.h>

#include "mag_test_support.h"

namespace vn::calib {
namespace {

using namespace vn::calib::testing;

double maxAbs(const Eigen::Matrix3d& m) { return m.cwiseAbs().maxCoeff(); }

struct HeadingErrors {
  double rms = 0, max = 0;
};
HeadingErrors headingErrors(const Dataset& d, const Eigen::Matrix3d& C, const Eigen::Vector3d& B) {
  HeadingErrors h;
  double sum = 0;
  for (std::size_t i = 0; i < d.raw.size(); ++i) {
    const double e = angleDiff(compassHeading(C * (d.raw[i] - B), d.attitude[i], d.declination), d.attitude[i].yaw);
    sum += e * e;
    h.max = std::max(h.max, std::abs(e));
  }
  h.rms = std::sqrt(sum / static_cast<double>(d.raw.size())) / kDeg;
  h.max /= kDeg;
  return h;
}

// The field-norm error of the calibration itself: C, B applied to the
// noise-free distorted field S m_b + B, against |m_b|.
double cleanNormErrorRms(const Dataset& d, const Distortion& truth, const Eigen::Matrix3d& C, const Eigen::Vector3d& B) {
  double sum = 0;
  for (const auto& mb : d.truth_body) {
    const double e = (C * (truth.S * mb + truth.B - B)).norm() - mb.norm();
    sum += e * e;
  }
  return std::sqrt(sum / static_cast<double>(d.truth_body.size()));
}

MagCalibrationOptions optionsFor(const Dataset& d) {
  MagCalibrationOptions o;
  o.reference_norm = d.field;
  return o;
}

// C_true = S^-1 is symmetric here, so C and B compare directly.
TEST(MagCalibration, RecoversStrongSymmetricDistortion) {
  const Distortion truth = strongSymmetricDistortion();
  const Dataset d = makeDataset(3000, truth, 1);
  auto cal = calibrateMagnetometer(d.raw, optionsFor(d));
  ASSERT_TRUE(cal.ok()) << cal.message();
  const Eigen::Matrix3d C_true = truth.S.inverse();
  EXPECT_LE(maxAbs(cal->result.C - C_true), 0.01 * maxAbs(C_true)) << cal->result.C << "\nvs\n" << C_true;
  EXPECT_LE((cal->result.B - truth.B).norm(), 0.002) << cal->result.B.transpose();
  // The calibration's own field-norm error is far below 0.3 %.  On the
  // noisy samples the residual cannot be: 1.5 mG per axis on the 0.47 G
  // field is 0.32 % by itself (C amplifies it a little more), so there the
  // fit is held to within 2 % of what the true C, B leave.
  EXPECT_LE(cleanNormErrorRms(d, truth, cal->result.C, cal->result.B) / d.field, 0.003);
  const double floor = normResiduals(d.raw, C_true, truth.B, d.field).rms;
  EXPECT_LE(cal->result.residual_rms_after, 1.02 * floor) << floor;
  EXPECT_GT(cal->result.residual_rms_before / d.field, 0.2);
  EXPECT_EQ(cal->result.verdict, Verdict::kAccept) << cal->result.reason;
  EXPECT_GT(cal->result.coverage, 0.9);
}

TEST(MagCalibration, HeadingErrorAfterIsBelowHalfADegree) {
  const Distortion truth = strongSymmetricDistortion();
  const Dataset d = makeDataset(3000, truth, 2);
  auto cal = calibrateMagnetometer(d.raw, optionsFor(d));
  ASSERT_TRUE(cal.ok()) << cal.message();
  const HeadingErrors before = headingErrors(d, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  const HeadingErrors after = headingErrors(d, cal->result.C, cal->result.B);
  EXPECT_GT(before.rms, 20.0);
  EXPECT_LE(after.rms, 0.5) << "max " << after.max;
}

// A general C (soft iron times a rotation): the norm observes only the
// symmetric polar factor, so that is what is compared; with gravity the
// alignment recovers the rotation and the full C.
TEST(MagCalibration, GeneralSoftIronMatchesUpToRotationAndGravityAlignsIt) {
  Distortion truth = strongSymmetricDistortion();
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(4.0 * kDeg, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  truth.S = truth.S * rotation;  // C_true = S^-1 = R^T S_sym^-1: not symmetric
  const Dataset d = makeDataset(3000, truth, 3);
  const Eigen::Matrix3d C_true = truth.S.inverse();
  ASSERT_GT(maxAbs(C_true - C_true.transpose()), 0.02);

  auto plain = calibrateMagnetometer(d.raw, optionsFor(d));
  ASSERT_TRUE(plain.ok()) << plain.message();
  EXPECT_LE(maxAbs(symmetricPolarFactor(plain->result.C) - symmetricPolarFactor(C_true)), 0.01);
  EXPECT_LE((plain->result.B - truth.B).norm(), 0.002);
  EXPECT_GT(headingErrors(d, plain->result.C, plain->result.B).rms, 1.0);  // the rotation is not observed

  auto aligned = calibrateMagnetometer(d.raw, optionsFor(d), d.specific_force);
  ASSERT_TRUE(aligned.ok()) << aligned.message();
  ASSERT_TRUE(aligned->aligned);
  EXPECT_LE(maxAbs(aligned->result.C - C_true), 0.01) << aligned->result.C << "\nvs\n" << C_true;
  EXPECT_LE(headingErrors(d, aligned->result.C, aligned->result.B).rms, 0.5);
  // The dip of WMM2025 at 45 N 7.5 E, 2026.0, from the model directly.
  auto model = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  const double inclination = model->field(45.0 * kDeg, 7.5 * kDeg, 300.0, 2026.0).inclination / kDeg;
  EXPECT_NEAR(aligned->dip_deg, inclination, 0.2);
}

TEST(MagCalibration, RobustLossWithFivePercentOutliers) {
  const Distortion truth = strongSymmetricDistortion();
  Dataset d = makeDataset(4000, truth, 4);
  std::mt19937 rng(44);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < d.raw.size(); i += 20) {  // 5 %: a nearby magnet, 0.1-0.3 G off
    d.raw[i] += Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * (0.2 + 0.1 * u(rng));
  }
  const Eigen::Matrix3d C_true = truth.S.inverse();
  auto robust = calibrateMagnetometer(d.raw, optionsFor(d));
  ASSERT_TRUE(robust.ok()) << robust.message();
  EXPECT_LE(maxAbs(robust->result.C - C_true), 0.01);
  EXPECT_LE((robust->result.B - truth.B).norm(), 0.002);
  EXPECT_LE(cleanNormErrorRms(d, truth, robust->result.C, robust->result.B) / d.field, 0.003);
  // Flagged: the injected samples the true calibration puts beyond 5 % of the field.
  int expected_outliers = 0;
  for (const auto& m : d.raw) {
    expected_outliers += std::abs((C_true * (m - truth.B)).norm() - d.field) > 0.05 * d.field;
  }
  EXPECT_NEAR(robust->outliers, expected_outliers, 5);
  EXPECT_GT(expected_outliers, 100);

  MagCalibrationOptions plain_options = optionsFor(d);
  plain_options.loss = RobustLoss::kNone;
  auto plain = calibrateMagnetometer(d.raw, plain_options);
  ASSERT_TRUE(plain.ok());
  // Without the robust loss the outliers pull the solution off.
  EXPECT_GT(std::max(maxAbs(plain->result.C - C_true) / 0.01, (plain->result.B - truth.B).norm() / 0.002), 1.0);
}

TEST(MagCalibration, LevelTurnsOnlyAreNotAccepted) {
  const Dataset d = makeDataset(3000, strongSymmetricDistortion(), 5, /*level_only=*/true);
  auto cal = calibrateMagnetometer(d.raw, optionsFor(d));
  ASSERT_TRUE(cal.ok()) << cal.message();
  EXPECT_NE(cal->result.verdict, Verdict::kAccept) << cal->result.reason;
  EXPECT_NE(cal->result.reason.find("orientations"), std::string::npos) << cal->result.reason;
}

TEST(MagCalibration, TooFewSamplesAreRejected) {
  const Dataset d = makeDataset(50, strongSymmetricDistortion(), 6);
  auto cal = calibrateMagnetometer(d.raw, optionsFor(d));
  ASSERT_TRUE(cal.ok()) << cal.message();
  EXPECT_EQ(cal->result.verdict, Verdict::kReject);
  EXPECT_NE(cal->result.reason.find("at least 200"), std::string::npos) << cal->result.reason;
}

TEST(MagCalibration, WrongFieldStrengthIsDisturbed) {
  // Half the samples 25 % stronger (a second field: indoors near iron)
  // cannot lie on one ellipsoid: the residual says disturbed.
  Dataset d = makeDataset(2000, strongSymmetricDistortion(), 7);
  for (std::size_t i = 0; i < d.raw.size(); i += 2) d.raw[i] = 1.25 * (d.raw[i] - strongSymmetricDistortion().B) +
                                                              strongSymmetricDistortion().B;
  auto cal = calibrateMagnetometer(d.raw, optionsFor(d));
  ASSERT_TRUE(cal.ok());
  EXPECT_EQ(cal->result.verdict, Verdict::kReject) << cal->result.reason;
  EXPECT_NE(cal->result.reason.find("disturbed"), std::string::npos) << cal->result.reason;
}

TEST(MagCalibration, RefusesUnusableInput) {
  const Dataset d = makeDataset(300, strongSymmetricDistortion(), 8);
  MagCalibrationOptions o;  // no reference norm
  auto no_norm = calibrateMagnetometer(d.raw, o);
  ASSERT_FALSE(no_norm.ok());
  EXPECT_NE(no_norm.message().find("reference_norm"), std::string::npos);
  auto empty = calibrateMagnetometer({}, optionsFor(d));
  EXPECT_FALSE(empty.ok());
  std::vector<Eigen::Vector3d> bad = d.raw;
  bad[3].x() = std::nan("");
  EXPECT_FALSE(calibrateMagnetometer(bad, optionsFor(d)).ok());
  std::vector<Eigen::Vector3d> short_gravity(d.raw.size() - 1, Eigen::Vector3d::UnitZ());
  auto mismatch = calibrateMagnetometer(d.raw, optionsFor(d), short_gravity);
  ASSERT_FALSE(mismatch.ok());
  EXPECT_NE(mismatch.message().find("one per sample"), std::string::npos);
}

TEST(MagCalibration, EllipsoidFitAloneIsCloseAndRefusesAPlane) {
  Distortion truth = strongSymmetricDistortion();
  truth.noise = 0.0;
  const Dataset d = makeDataset(500, truth, 9);
  auto fit = fitEllipsoid(d.raw);
  ASSERT_TRUE(fit.ok()) << fit.message();
  // Noise-free: the algebraic fit is exact.
  EXPECT_LE((fit->centre - truth.B).norm(), 1e-9);
  EXPECT_LE(maxAbs(d.field * fit->shape - truth.S.inverse()), 1e-9);
  std::vector<Eigen::Vector3d> plane;
  for (int i = 0; i < 100; ++i) plane.emplace_back(std::cos(i * 0.1), std::sin(i * 0.1), 0.3);
  auto flat = fitEllipsoid(plane);
  ASSERT_FALSE(flat.ok());
  EXPECT_NE(flat.message().find("orientations"), std::string::npos) << flat.message();
}

// Worked by hand: U = R C0 (M - B0), X = C_fit (U - B_fit) must equal
// R C (M - B) with the composed register value, for any M.
TEST(MagCalibration, ComposesWithTheCompensationInEffect) {
  Eigen::Matrix3d C0;
  C0 << 1.1, 0.05, 0, 0.05, 0.9, 0.02, 0, 0.02, 1.0;
  const Eigen::Vector3d B0(0.01, -0.02, 0.03);
  Eigen::Matrix3d C_fit;
  C_fit << 0.95, -0.03, 0.01, -0.03, 1.08, 0.0, 0.01, 0.0, 0.99;
  const Eigen::Vector3d B_fit(0.1, 0.2, -0.05);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  auto composed = composeWithRecordingCompensation(C_fit, B_fit, C0, B0, R);
  ASSERT_TRUE(composed.ok());
  for (const Eigen::Vector3d& M : {Eigen::Vector3d(0.3, -0.1, 0.4), Eigen::Vector3d(-0.5, 0.2, 0.05)}) {
    const Eigen::Vector3d U = R * C0 * (M - B0);
    const Eigen::Vector3d expected = C_fit * (U - B_fit);
    EXPECT_LE((R * composed->first * (M - composed->second) - expected).norm(), 1e-12);
  }
  EXPECT_FALSE(composeWithRecordingCompensation(C_fit, B_fit, Eigen::Matrix3d::Zero(), B0).ok());
}

}  // namespace
}  // namespace vn::calib
