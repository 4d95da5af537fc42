// The `time x y z` text reader (text_samples.h).
#include "vn/calib/text_samples.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace vn::calib {
namespace {

TEST(TextSamples, ReadsSpacesTabsCommasAndSkipsComments) {
  auto v = parseTimedVectors("# time x y z\n\n0.0 1 2 3\n0.01\t-1.5e-1\t2\t3\r\n% matlab comment\n0.02, 4, 5, 6\n");
  ASSERT_TRUE(v.ok()) << v.message();
  ASSERT_EQ(v->size(), 3u);
  EXPECT_EQ((*v)[1].time, 0.01);
  EXPECT_EQ((*v)[1].value, Eigen::Vector3d(-0.15, 2, 3));
  EXPECT_EQ((*v)[2].value, Eigen::Vector3d(4, 5, 6));
}

TEST(TextSamples, ErrorsNameTheLine) {
  auto three = parseTimedVectors("0 1 2 3\n0.1 1 2\n", "f.txt");
  ASSERT_FALSE(three.ok());
  EXPECT_NE(three.message().find("f.txt:2"), std::string::npos) << three.message();
  EXPECT_NE(three.message().find("4 numbers"), std::string::npos);
  auto five = parseTimedVectors("0 1 2 3 4\n", "f.txt");
  ASSERT_FALSE(five.ok());
  EXPECT_NE(five.message().find("f.txt:1"), std::string::npos);
  auto word = parseTimedVectors("0 1 two 3\n", "f.txt");
  EXPECT_FALSE(word.ok());
  auto inf = parseTimedVectors("0 1 inf 3\n", "f.txt");
  ASSERT_FALSE(inf.ok());
  EXPECT_NE(inf.message().find("not finite"), std::string::npos);
  auto empty = parseTimedVectors("# nothing\n", "f.txt");
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.message().find("no samples"), std::string::npos);
  EXPECT_FALSE(readTimedVectors("/nonexistent/x.txt").ok());
}

TEST(TextSamples, ReadsAFile) {
  const auto path = std::filesystem::temp_directory_path() / ("vn_text_samples_" + std::to_string(::getpid()));
  {
    std::ofstream f(path);
    for (int i = 0; i < 100; ++i) f << i * 0.01 << ' ' << i << ' ' << -i << ' ' << 2 * i << '\n';
  }
  auto v = readTimedVectors(path.string());
  ASSERT_TRUE(v.ok()) << v.message();
  ASSERT_EQ(v->size(), 100u);
  EXPECT_EQ(v->back().value, Eigen::Vector3d(99, -99, 198));
  std::filesystem::remove(path);
}

// Someone else's recording in this format: the imu_tk Xsens accelerometer
// file (../shared/data/imu_tk), its first line read by eye.
TEST(TextSamples, ReadsTheImuTkRecording) {
  const std::string path = VN_SOURCE_DIR "/../shared/data/imu_tk/xsens_acc.mat";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present";
  std::ifstream f(path);
  std::size_t lines = 0;
  for (std::string line; std::getline(f, line);) lines += line.find_first_not_of(" \t\r") != std::string::npos;
  auto v = readTimedVectors(path);
  ASSERT_TRUE(v.ok()) << v.message();
  EXPECT_EQ(v->size(), lines);
  EXPECT_DOUBLE_EQ(v->front().time, 2.984e-2);
  EXPECT_EQ(v->front().value, Eigen::Vector3d(33108, 33329, 36429));
}

}  // namespace
}  // namespace vn::calib
