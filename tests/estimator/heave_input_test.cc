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
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm.ok()) << wmm.message();
  auto nav = vn::nav::Navigator::create({}, &*wmm);
  ASSERT_TRUE(nav.ok()) << nav.message();
  std::size_t ahrs = 0, ins = 0, invalid = 0, differ = 0;
  // No GNSS for the first 20 s; the AHRS solution shows while the INS aligns
  // on the first fixes (~560 samples), then the INS.
  const auto run = vn::estimator::testing::runThroughNavigator(**nav, "drive", 90.0, 3, 20.0, VN_DATA_DIR, [&] {
    double down = 0.0;
    const bool valid = (*nav)->linearAccelerationDown(down);  // first: the solution is not assembled yet
    const vn::nav::NavSolution& solution = (*nav)->solution();
    if (valid != solution.valid) {
      ++differ;
    } else if (!valid) {
      ++invalid;
    } else {
      (solution.ahrs ? ahrs : ins) += 1;
      const double expected = solution.linear_accel_ned.z();
      differ += std::memcmp(&down, &expected, sizeof down) != 0;
      double again = 0.0;  // and from the assembled solution
      differ += !(*nav)->linearAccelerationDown(again) || std::memcmp(&again, &expected, sizeof again) != 0;
    }
  });
  ASSERT_TRUE(run.ok()) << run.message();
  std::printf("samples: %zu AHRS, %zu INS, %zu without a solution\n", ahrs, ins, invalid);
  EXPECT_GT(ahrs, 300u) << "the AHRS branch must be compared too";
  EXPECT_GT(ins, 40000u);
  EXPECT_EQ(differ, 0u);
}

}  // namespace
