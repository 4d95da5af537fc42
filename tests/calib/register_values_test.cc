// Register 23/26 values as text (register_client.h): what --apply writes and
// compares after reading back.
#include <gtest/gtest.h>

#include <charconv>

#include "vn/calib/register_client.h"

namespace vn::calib {
namespace {

TEST(RegisterValues, CompensationValuesAreTwelveFieldsInRegisterOrder) {
  Eigen::Matrix3d C;
  C << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  const Eigen::Vector3d B(0.1, -0.2, 0.3);
  const auto v = compensationValues(C, B);
  // Manual 6.2.1: C[0,0] C[0,1] C[0,2] C[1,0] ... C[2,2], then B[0] B[1] B[2].
  const std::vector<std::string> expected = {"1", "2", "3", "4", "5", "6", "7", "8", "9", "0.1", "-0.2", "0.3"};
  EXPECT_EQ(v, expected);
}

TEST(RegisterValues, ShortestTextRoundTripsTheDevicesFloat) {
  Eigen::Matrix3d C;
  C << 0.8445519123, -0.110581, 0.048642665, -0.11058114, 1.2736857, -0.1021105, 0.0486, -0.10211, 0.9624629;
  const Eigen::Vector3d B(0.29995203, -0.2000479, 0.14994034);
  const auto v = compensationValues(C, B);
  auto back = parseCompensationValues(v);
  ASSERT_TRUE(back.ok()) << back.message();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(static_cast<float>(back->first(r, c)), static_cast<float>(C(r, c)));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(static_cast<float>(back->second(i)), static_cast<float>(B(i)));
}

TEST(RegisterValues, ParseRefusesWrongCountsAndNonNumbers) {
  std::vector<std::string> eleven(11, "1");
  auto a = parseCompensationValues(eleven);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.message().find("12 fields"), std::string::npos);
  std::vector<std::string> word(12, "0");
  word[4] = "one";
  auto b = parseCompensationValues(word);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.message().find("field 4"), std::string::npos) << b.message();
  std::vector<std::string> signed_values(12, "+1.5");
  EXPECT_TRUE(parseCompensationValues(signed_values).ok()) << "a leading + as the device may print";
  auto r = parseRotationValues({"1", "0", "0", "0", "1", "0", "0", "0"});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("9 fields"), std::string::npos);
  auto id = parseRotationValues({"1", "0", "0", "0", "1", "0", "0", "0", "1"});
  ASSERT_TRUE(id.ok());
  EXPECT_EQ(*id, Eigen::Matrix3d::Identity());
}

}  // namespace
}  // namespace vn::calib
