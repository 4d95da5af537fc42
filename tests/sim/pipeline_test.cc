// The whole physical simulation, scenario -> truth -> sensor models ->
// SIM_TRUTH record, with the shipped WMM and EGM96 data.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "vn/nav/geoid.h"
#include "vn/nav/rotations.h"
#include "vn/nav/wmm.h"
#include "vn/sim/baro_model.h"
#include "vn/sim/environment.h"
#include "vn/sim/gnss_model.h"
#include "vn/sim/imu_error_model.h"
#include "vn/sim/mag_model.h"
#include "vn/sim/sim_config.h"
#include "vn/sim/sim_truth.h"

namespace vn::sim {
namespace {

struct Output {
  std::vector<double> bytes;  // every measurement value in order
  SimTruthRecord last;
};

Output simulate(const std::string& scenario, std::uint64_t seed, double duration) {
  SimConfig c;
  c.scenario = scenario;
  c.scenario_options.seed = seed;
  c.scenario_options.duration = duration;
  auto env = loadEnvironment(VN_DATA_DIR, c.scenario_options.decimal_year);
  EXPECT_TRUE(env.ok()) << env.message();
  auto motion = makeMotion(c);
  auto gen = TruthGenerator::create(*motion, c.scenario_options, *env);
  auto imu = ImuErrorModel::create(c.imu, seed);
  auto mag = MagModel::create(c.mag, seed);
  auto baro = BaroModel::create(c.baro, seed);
  auto gnss = GnssModel::create(c.gnss, seed);
  EXPECT_TRUE(gen.ok() && imu.ok() && mag.ok() && baro.ok() && gnss.ok());
  Output out;
  GnssFix last_fix;
  while (!gen->done()) {
    const TruthSample& s = gen->step();
    ImuTruthSample it{s.truth.w_ib_b, s.truth.f_b, s.increment.delta_theta, s.increment.delta_v,
                      s.increment.dt, s.truth.temperature};
    const ImuMeasurement m = imu->apply(it);
    const Eigen::Vector3d b = mag->measure(s.truth.mag_body);
    const BaroMeasurement p = baro->measure(s.truth.pressure, s.truth.temperature);
    out.bytes.insert(out.bytes.end(), {m.gyro.x(), m.gyro.y(), m.gyro.z(), m.accel.x(), m.accel.y(),
                                       m.accel.z(), m.delta_theta.z(), m.delta_v.x(), b.x(), b.y(), b.z(),
                                       p.pressure, p.temperature});
    if (auto f = gnss->update(s.truth)) {
      last_fix = *f;
      out.bytes.insert(out.bytes.end(), {f->latitude, f->longitude, f->height, f->velocity_ned.x()});
    }
  }
  fillSimTruth(gen->current().truth, &*imu, &*mag, &*baro, &*gnss, &last_fix, out.last);
  return out;
}

TEST(Pipeline, SameSeedIdenticalBytesDifferentSeedDifferent) {
  const Output a = simulate("drive", 21, 10.0), b = simulate("drive", 21, 10.0), c = simulate("drive", 22, 10.0);
  ASSERT_EQ(a.bytes.size(), b.bytes.size());
  EXPECT_EQ(std::memcmp(a.bytes.data(), b.bytes.data(), a.bytes.size() * sizeof(double)), 0);
  ASSERT_EQ(a.bytes.size(), c.bytes.size());
  EXPECT_NE(std::memcmp(a.bytes.data(), c.bytes.data(), a.bytes.size() * sizeof(double)), 0);
}

TEST(Pipeline, TruthFieldsComeFromWmmAndEgm96) {
  const Output o = simulate("calibration", 3, 5.0);
  const SimTruthRecord& r = o.last;
  ASSERT_TRUE(r.valid);
  // The field against the WMM evaluated here at the same place and (almost) time.
  auto wmm = nav::MagneticModel::load(std::string(VN_DATA_DIR) + "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm.ok());
  const double lat = r.latitude_deg * 0.017453292519943295, lon = r.longitude_deg * 0.017453292519943295;
  const Eigen::Vector3d ned = wmm->field(lat, lon, r.height, 2026.0).ned_nT * 1e-5;
  EXPECT_NEAR(r.mag_ned[0], ned.x(), 1e-5);  // Gauss; field held for <= 0.1 s
  EXPECT_NEAR(r.mag_ned[2], ned.z(), 1e-5);
  // Body field = C_bn * NED field, with the DCM in the record (row-major C_bn).
  Eigen::Matrix3d c_bn = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.dcm.data());
  const Eigen::Vector3d body = c_bn * Eigen::Vector3d(r.mag_ned[0], r.mag_ned[1], r.mag_ned[2]);
  EXPECT_NEAR(body.x(), r.mag_body[0], 1e-12);
  EXPECT_NEAR(body.z(), r.mag_body[2], 1e-12);
  auto geoid = nav::Geoid::load(std::string(VN_DATA_DIR) + "/egm96/WW15MGH_721x1440_int16be_cm.bin");
  ASSERT_TRUE(geoid.ok());
  EXPECT_NEAR(r.msl_height, r.height - geoid->undulation(lat, lon), 1e-3);
  EXPECT_NEAR(r.pressure, standardAtmospherePressure(r.msl_height), 1e-9);
  // Quaternion scalar last and consistent with the DCM and YPR.
  const Eigen::Quaterniond q(r.quaternion[3], r.quaternion[0], r.quaternion[1], r.quaternion[2]);
  EXPECT_LT((nav::dcmFromQuaternion(q) - c_bn).norm(), 1e-12);
  const Eigen::Vector3d ypr = nav::yprFromDegrees(Eigen::Vector3d(r.ypr_deg[0], r.ypr_deg[1], r.ypr_deg[2]));
  EXPECT_LT((nav::dcmFromYpr(ypr) - c_bn).norm(), 1e-9);
  // Errors in effect: the magnetometer's compensation is the inverse soft iron.
  Eigen::Matrix3d s = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.mag_soft_iron.data());
  Eigen::Matrix3d cm = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.mag_compensation.data());
  EXPECT_LT((cm * s - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_GT(std::abs(r.gyro_bias[0]) + std::abs(r.gyro_bias[1]), 0.0);
  EXPECT_DOUBLE_EQ(r.baro_bias, BaroOptions{}.bias);
}

TEST(Pipeline, EnvironmentRefusesDatesOutsideTheWmmWindow) {
  auto env = loadEnvironment(VN_DATA_DIR, 2031.0);
  ASSERT_FALSE(env.ok());
  EXPECT_NE(env.message().find("decimal_year"), std::string::npos) << env.message();
  auto missing = loadEnvironment("/nonexistent", 2026.0);
  EXPECT_FALSE(missing.ok());
}

}  // namespace
}  // namespace vn::sim
