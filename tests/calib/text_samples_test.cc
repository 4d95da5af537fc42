// The imu_tk text format: `time x y z` per line; errors name file:line.
#include <gtest/gtest.h>

#include <fstream>

#include "vn/calib/text_samples.h"

namespace vn::calib {
namespace {

TEST(TextSamples, ParsesLinesCommentsAndBlankLines) {
  auto s = parseTextSamples("% Octave header\n# comment\n\n  2.98e-02  3.3108e+04 3.3329e+04\t3.6429e+04\n"
                            "0.04 -1 +2.5 0\r\n   \n0.05 1 2 3",
                            "t.txt");
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(s->size(), 3u);
  EXPECT_DOUBLE_EQ(s->time[0], 0.0298);
  EXPECT_DOUBLE_EQ(s->value[0](0), 33108.0);
  EXPECT_DOUBLE_EQ(s->value[0](2), 36429.0);
  EXPECT_DOUBLE_EQ(s->value[1](0), -1.0);
  EXPECT_DOUBLE_EQ(s->value[1](1), 2.5);
  EXPECT_DOUBLE_EQ(s->time[2], 0.05);
  EXPECT_DOUBLE_EQ(s->value[2](2), 3.0);
}

TEST(TextSamples, BadLinesNameFileAndLine) {
  struct Case { const char* text; const char* expect; };
  const Case cases[] = {
      {"0 1 2 3\n0.1 1 2\n", "f.txt:2: expected 4 finite numbers"},
      {"0 1 2 3\n0.1 1 2 3 4\n", "f.txt:2: more than 4 columns"},
      {"# c\n0 1 2 x\n", "f.txt:2: expected 4 finite numbers 'time x y z', got '0 1 2 x'"},
      {"0 1 2 3abc\n", "f.txt:1: expected 4 finite numbers"},
      {"0 1 nan 3\n", "f.txt:1: expected 4 finite numbers"},
      {"0 1 2 inf\n", "f.txt:1: expected 4 finite numbers"},
      {"1 1 2 3\n0.5 1 2 3\n", "f.txt:2: time 0.500000 s is earlier than the line before"},
      {"# only comments\n\n", "f.txt: no samples"},
      {"", "f.txt: no samples"},
  };
  for (const Case& c : cases) {
    auto s = parseTextSamples(c.text, "f.txt");
    ASSERT_FALSE(s.ok()) << c.text;
    EXPECT_NE(s.message().find(c.expect), std::string::npos) << s.message();
  }
}

TEST(TextSamples, ReadsAFileAndReportsAMissingOne) {
  const std::string path = ::testing::TempDir() + "text_samples_test.txt";
  {
    std::ofstream f(path);
    f << "0.0 1 2 3\n0.01 4 5 6\n";
  }
  auto s = readTextSamples(path);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(s->size(), 2u);
  EXPECT_DOUBLE_EQ(s->value[1](1), 5.0);
  auto missing = readTextSamples(path + ".none");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("cannot open sample file"), std::string::npos);
}

}  // namespace
}  // namespace vn::calib
