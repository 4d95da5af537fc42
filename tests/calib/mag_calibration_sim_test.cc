// The magnetometer calibration on vn-sim's `calibration` scenario, run
// in-process (PhysicsSimulation): the truth (SIM_TRUTH's mag_hard_iron and
// mag_compensation = S^-1) is the sim's own installation model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mag_test_support.h"
#include "vn/calib/mag_calibration.h"
#include "vn/sim/physics.h"

namespace vn::calib {
namespace {

using namespace vn::calib::testing;

struct SimRun {
  std::vector<Eigen::Vector3d> mag, accel, clean;  // clean: S m_b + B, without the noise
  std::vector<Eigen::Vector3d> truth_body;         // m_b
  std::vector<Attitude> attitude;
  Eigen::Matrix3d C_true;
  Eigen::Vector3d B_true;
  double field = 0, declination = 0;
};

SimRun runCalibrationScenario(const std::string& mag_yaml, double duration) {
  auto config = vn::sim::simConfigFromYamlText("seed: 11\nscenario: {name: calibration, duration: " +
                                               std::to_string(duration) + "}\nmag: " + mag_yaml + "\n");
  EXPECT_TRUE(config.ok()) << config.message();
  auto sim = vn::sim::PhysicsSimulation::create(*config, VN_DATA_DIR);
  EXPECT_TRUE(sim.ok()) << sim.message();
  SimRun run;
  vn::sim::SimTruthRecord truth;
  long tick = 0;
  while (!sim->done()) {
    const vn::sim::PhysicsSample& s = sim->step();
    if (tick++ % 8 != 0) continue;  // 100 Hz is plenty
    sim->fillTruth(truth);
    run.mag.push_back(s.mag);
    run.accel.push_back(s.imu.accel);
    run.attitude.push_back({truth.ypr_deg[0] * kDeg, truth.ypr_deg[1] * kDeg, truth.ypr_deg[2] * kDeg});
    const Eigen::Matrix3d S = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(truth.mag_soft_iron.data());
    run.clean.push_back(S * Eigen::Map<const Eigen::Vector3d>(truth.mag_body.data()) +
                        Eigen::Map<const Eigen::Vector3d>(truth.mag_hard_iron.data()));
    run.truth_body.push_back(Eigen::Map<const Eigen::Vector3d>(truth.mag_body.data()));
    run.C_true = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(truth.mag_compensation.data());
    run.B_true = Eigen::Map<const Eigen::Vector3d>(truth.mag_hard_iron.data());
    const Eigen::Vector3d ned = Eigen::Map<const Eigen::Vector3d>(truth.mag_ned.data());
    run.field = ned.norm();
    run.declination = std::atan2(ned.y(), ned.x());
  }
  return run;
}

// Heading is undefined near pitch +-90 deg (yaw and roll coincide): those
// holds are left out of the heading figures.
double headingRms(const SimRun& run, const Eigen::Matrix3d& C, const Eigen::Vector3d& B, bool clean = false) {
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < run.mag.size(); ++i) {
    if (std::abs(run.attitude[i].pitch) > 80 * kDeg) continue;
    const Eigen::Vector3d& m = clean ? run.clean[i] : run.mag[i];
    const double e = angleDiff(compassHeading(C * (m - B), run.attitude[i], run.declination),
                               run.attitude[i].yaw);
    sum += e * e;
    ++n;
  }
  return std::sqrt(sum / n) / kDeg;
}

TEST(MagCalibrationSim, CalibrationScenarioStrongDistortion) {
  const SimRun run = runCalibrationScenario(
      "{noise: 0.0015, hard_iron: [0.5, -0.35, 0.25], "
      "soft_iron: [1.3, 0.2, -0.12, 0.2, 0.7, 0.15, -0.12, 0.15, 1.1]}",
      200.0);
  ASSERT_GT(run.mag.size(), 10000u);
  MagCalibrationOptions o;
  o.reference_norm = run.field;
  auto cal = calibrateMagnetometer(run.mag, o);
  ASSERT_TRUE(cal.ok()) << cal.message();
  EXPECT_EQ(cal->result.verdict, Verdict::kAccept) << cal->result.reason;
  // The sim's S is symmetric, so is C = S^-1: compared directly.
  EXPECT_LE((cal->result.C - run.C_true).cwiseAbs().maxCoeff(), 0.01) << cal->result.C << "\nvs\n" << run.C_true;
  EXPECT_LE((cal->result.B - run.B_true).norm(), 0.002) << cal->result.B.transpose();
  // The target, on the fitted samples as the calibration reports
  // them: the means of blocks of consecutive samples (default-on
  // pre-averaging, MagCalibrationOptions::samples_per_block).
  ASSERT_GT(cal->result.samples_per_block, 1) << "the default pre-averaging";
  EXPECT_LE(cal->result.residual_rms_after / run.field, 0.003);
  // Over the individual samples the noise sets the figure: the true C, B
  // leave the same (noise floor).
  const double floor = normResiduals(run.mag, run.C_true, run.B_true, run.field).rms;
  EXPECT_LE(cal->result.residual_rms_after_raw, 1.02 * floor);
  // The calibration's own error: the fitted C, B on the noise-free distorted
  // field (S m_b + B from SIM_TRUTH) against the true field m_b.
  double norm_sum = 0, vector_sum = 0;
  for (std::size_t i = 0; i < run.clean.size(); ++i) {
    const Eigen::Vector3d x = cal->result.C * (run.clean[i] - cal->result.B);
    norm_sum += std::pow(x.norm() - run.truth_body[i].norm(), 2);
    vector_sum += (x - run.truth_body[i]).squaredNorm();
  }
  const double clean_norm_rms = std::sqrt(norm_sum / static_cast<double>(run.clean.size()));
  const double clean_vector_rms = std::sqrt(vector_sum / static_cast<double>(run.clean.size()));
  EXPECT_LE(clean_norm_rms / run.field, 0.003);
  const double heading_before = headingRms(run, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  const double heading_after = headingRms(run, cal->result.C, cal->result.B);
  EXPECT_GT(heading_before, 20.0);
  EXPECT_LE(heading_after, 0.5);
  // Most of that is the noise of each sample (1.5 mG on the ~0.2 G horizontal
  // field, ~0.4 deg); on the noise-free field the calibration's own error:
  const double heading_clean = headingRms(run, cal->result.C, cal->result.B, true);
  EXPECT_LE(heading_clean, 0.05);
  std::printf("figures: %zu samples in blocks of up to %d, |C - C_true|max %.5f, |B - B_true| %.5f G, norm RMS "
              "%.3f %% of block means, %.3f %% of samples (noise floor %.3f %%), noise-free field: norm RMS %.4f %%, "
              "vector RMS %.4f %%; heading RMS %.1f -> %.3f deg (noise-free %.4f), coverage %.2f\n",
              run.mag.size(), cal->result.samples_per_block, (cal->result.C - run.C_true).cwiseAbs().maxCoeff(),
              (cal->result.B - run.B_true).norm(), 100 * cal->result.residual_rms_after / run.field,
              100 * cal->result.residual_rms_after_raw / run.field, 100 * floor / run.field,
              100 * clean_norm_rms / run.field, 100 * clean_vector_rms / run.field, heading_before, heading_after,
              heading_clean, cal->result.coverage);
}

TEST(MagCalibrationSim, DefaultMildDistortionWithLowerNoiseMeetsTheNormTarget) {
  // 0.5 mG noise: the field-norm residual on the samples themselves must be <= 0.3 %.
  const SimRun run = runCalibrationScenario(
      "{noise: 0.0005, hard_iron: [0.02, -0.015, 0.01], "
      "soft_iron: [1.03, 0.02, -0.01, 0.02, 0.97, 0.015, -0.01, 0.015, 1.01]}",
      190.0);
  MagCalibrationOptions o;
  o.reference_norm = run.field;
  auto cal = calibrateMagnetometer(run.mag, o);
  ASSERT_TRUE(cal.ok()) << cal.message();
  EXPECT_LE(cal->result.residual_rms_after / run.field, 0.003);
  std::printf("figures: norm RMS after %.3f %%\n", 100 * cal->result.residual_rms_after / run.field);
  EXPECT_LE((cal->result.C - run.C_true).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LE((cal->result.B - run.B_true).norm(), 0.002);
}

// A soft iron that is not symmetric (the magnetometer turned 4 deg against
// the accelerometer): the norm fit gets the symmetric polar factor, the
// gravity directions from the sim's own accelerometer the rest.
TEST(MagCalibrationSim, AlignmentToTheAccelerometerFromGravity) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(4.0 * kDeg, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  Eigen::Matrix3d S;
  S << 1.3, 0.2, -0.12, 0.2, 0.7, 0.15, -0.12, 0.15, 1.1;
  S = S * R;
  char yaml[256];
  std::snprintf(yaml, sizeof yaml, "{noise: 0.0015, hard_iron: [0.5, -0.35, 0.25], soft_iron: [%.12f, %.12f, %.12f, "
                "%.12f, %.12f, %.12f, %.12f, %.12f, %.12f]}", S(0, 0), S(0, 1), S(0, 2), S(1, 0), S(1, 1), S(1, 2),
                S(2, 0), S(2, 1), S(2, 2));
  const SimRun run = runCalibrationScenario(yaml, 200.0);
  MagCalibrationOptions o;
  o.reference_norm = run.field;
  auto plain = calibrateMagnetometer(run.mag, o);
  ASSERT_TRUE(plain.ok());
  EXPECT_LE((symmetricPolarFactor(plain->result.C) - symmetricPolarFactor(run.C_true)).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_GT(headingRms(run, plain->result.C, plain->result.B, true), 1.0);
  auto aligned = calibrateMagnetometer(run.mag, o, run.accel);
  ASSERT_TRUE(aligned.ok());
  ASSERT_TRUE(aligned->aligned);
  EXPECT_LE((aligned->result.C - run.C_true).cwiseAbs().maxCoeff(), 0.01) << aligned->result.C << "\nvs\n" << run.C_true;
  EXPECT_LE((aligned->result.B - run.B_true).norm(), 0.002);
  const double heading = headingRms(run, aligned->result.C, aligned->result.B);
  EXPECT_LE(heading, 0.5);
  std::printf("figures: aligned |C - C_true|max %.5f, heading RMS %.3f deg (noise-free %.4f), dip %.2f deg +- %.2f\n",
              (aligned->result.C - run.C_true).cwiseAbs().maxCoeff(), heading,
              headingRms(run, aligned->result.C, aligned->result.B, true), aligned->dip_deg, aligned->dip_residual_deg);
}

TEST(MagCalibrationSim, HoldsAloneAreNotEnoughOrientations) {
  // The first 100 s are the 14 static holds only: few distinct directions.
  const SimRun run = runCalibrationScenario(
      "{noise: 0.0015, hard_iron: [0.3, -0.2, 0.1], soft_iron: [1.2, 0.1, 0, 0.1, 0.8, 0, 0, 0, 1.0]}", 100.0);
  MagCalibrationOptions o;
  o.reference_norm = run.field;
  auto cal = calibrateMagnetometer(run.mag, o);
  ASSERT_TRUE(cal.ok()) << cal.message();
  EXPECT_NE(cal->result.verdict, Verdict::kAccept) << cal->result.reason;
}

}  // namespace
}  // namespace vn::calib
