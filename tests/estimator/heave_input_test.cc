// The pipeline feeds the heave filter at the IMU rate from
// Navigator::linearAccelerationDown, which skips assembling the full solution
// (issue 5: only published samples build it).  It must be the solution's own
// value bit for bit, in the AHRS phase and in the INS, or HEAVE would differ
// with the output divisor.
#include <gtest/gtest.h>

#include <cstring>

#include "../support/estimator_inputs.h"
#include "vn/estimator/message_conversion.h"
#include "vn/nav/navigator.h"
#include "vn/nav/wmm.h"

namespace {

TEST(HeaveInput, LinearAccelerationDownIsTheSolutionsValueBitForBit) {
  auto sim = vn::sim::PhysicsSimulation::create(vn::estimator::testing::issueConfig("drive", 90.0, 3), VN_DATA_DIR);
  ASSERT_TRUE(sim.ok()) << sim.message();
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm.ok()) << wmm.message();
  auto nav = vn::nav::Navigator::create({}, &*wmm);
  ASSERT_TRUE(nav.ok()) << nav.message();
  std::int64_t gps_minus_startup = 0;
  std::size_t ahrs = 0, ins = 0, invalid = 0, differ = 0;
  while (!sim->done()) {
    const auto& s = sim->step();
    vn::imu_t m;
    if (s.imu.dt > 0.0) {
      vn::estimator::testing::toImuMessage(s, m);
      gps_minus_startup = m.time.time_gps_ns - m.time.time_startup_ns;
      auto sample = vn::estimator::imuSampleFromMessage(m, 0.00125);
      ASSERT_TRUE(sample.ok()) << sample.message();
      (*nav)->addImu(*sample);
      double down = 0.0;
      const bool valid = (*nav)->linearAccelerationDown(down);  // first: the solution is not assembled yet
      const vn::nav::NavSolution& solution = (*nav)->solution();
      ASSERT_EQ(valid, solution.valid);
      if (!valid) {
        ++invalid;
      } else {
        (solution.ahrs ? ahrs : ins) += 1;
        const double expected = solution.linear_accel_ned.z();
        differ += std::memcmp(&down, &expected, sizeof down) != 0;
        double again = 0.0;  // and from the assembled solution
        ASSERT_TRUE((*nav)->linearAccelerationDown(again));
        differ += std::memcmp(&again, &expected, sizeof again) != 0;
      }
    }
    // No GNSS for the first 20 s; the AHRS solution shows while the INS aligns
    // on the first fixes (~560 samples), then the INS.
    if (s.gnss && s.truth.truth.time > 20.0) {
      vn::gnss_t g;
      vn::estimator::testing::toGnssMessage(s, *s.gnss, g);
      auto fix = vn::estimator::gnssSampleFromMessage(g, gps_minus_startup);
      ASSERT_TRUE(fix.ok()) << fix.message();
      (*nav)->addGnss(*fix);
    }
  }
  std::printf("samples: %zu AHRS, %zu INS, %zu without a solution\n", ahrs, ins, invalid);
  EXPECT_GT(ahrs, 300u) << "the AHRS branch must be compared too";
  EXPECT_GT(ins, 40000u);
  EXPECT_EQ(differ, 0u);
}

}  // namespace
