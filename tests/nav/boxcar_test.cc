// The moving-window mean shared by vn-sim's register-85 filtering and the
// heave filter's sea detection.
#include <gtest/gtest.h>

#include "vn/nav/boxcar.h"

namespace vn::nav {
namespace {

TEST(Boxcar, AveragesTheLastNSamples) {
  Boxcar<1> b;
  b.configure(4);
  double expected[] = {1.0, 1.5, 2.0, 2.5, 3.5, 4.5, 5.5, 6.5};  // means of 1..k, then of the last 4
  for (int k = 1; k <= 8; ++k) {
    EXPECT_DOUBLE_EQ(b.add(Eigen::Matrix<double, 1, 1>(k))(0), expected[k - 1]) << k;
    EXPECT_EQ(b.full(), k >= 4) << k;
  }
  b.configure(0);  // 0 means no averaging
  EXPECT_FALSE(b.full());
  EXPECT_DOUBLE_EQ(b.add(Eigen::Matrix<double, 1, 1>(42.0))(0), 42.0);
  EXPECT_TRUE(b.full());
}

TEST(Boxcar, LongRunKeepsExactMean) {
  Boxcar<1> b;
  b.configure(7);
  double last = 0;
  for (int k = 0; k < 100000; ++k) last = b.add(Eigen::Matrix<double, 1, 1>(1e6 + (k % 7) * 0.1))(0);
  EXPECT_NEAR(last, 1e6 + 0.3, 1e-9);  // the mean of one full period 0..0.6
}

}  // namespace
}  // namespace vn::nav
