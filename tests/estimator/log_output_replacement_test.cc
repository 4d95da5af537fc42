// `vn-estimator --log IN --out OUT` replaces OUT only with a complete run
// (vn/protocol/file_replacement.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "vn/estimator/log_processing.h"
#include "vn/nav/wmm.h"

namespace {

std::string uniqueFile(const char* name) {
  return "/tmp/vn_log_output_replacement_" + std::string(name) + "_" + std::to_string(::getpid());
}

std::string contentOf(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::unique_ptr<vn::estimator::EstimatorPipeline> makePipeline(const vn::nav::MagneticModel& wmm) {
  auto pipeline = vn::estimator::EstimatorPipeline::create({}, &wmm);
  EXPECT_TRUE(pipeline.ok()) << pipeline.message();
  return pipeline.ok() ? std::move(*pipeline) : nullptr;
}

// An input that fails to read after the output was opened (a folder: open()
// succeeds, read() fails): an error, and OUT is still the previous run's.
TEST(LogOutputReplacement, FailedLogRunLeavesThePreviousOutput) {
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm.ok()) << wmm.message();
  auto pipeline = makePipeline(*wmm);
  ASSERT_TRUE(pipeline);
  const std::string out = uniqueFile("log_out");
  std::ofstream(out) << "previous run\n";
  const auto stats = vn::estimator::processLog("/tmp", out, vn::estimator::channelNames("VN200", ""), *pipeline);
  ASSERT_FALSE(stats.ok()) << "a folder is no LCM log";
  EXPECT_NE(stats.message().find("/tmp"), std::string::npos) << stats.message();
  EXPECT_EQ(contentOf(out), "previous run\n");
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  std::filesystem::remove(out);
}

// --out into a folder that does not exist: the error names the folder and
// the path the user gave, not the partial file.
TEST(LogOutputReplacement, OutputIntoAMissingFolderNamesTheFolder) {
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm.ok()) << wmm.message();
  auto pipeline = makePipeline(*wmm);
  ASSERT_TRUE(pipeline);
  const std::string in = uniqueFile("empty_in");
  std::ofstream(in).flush();  // an empty log: readable, no events
  const auto stats = vn::estimator::processLog(in, "/nonexistent_vn_folder/out.lcm",
                                               vn::estimator::channelNames("VN200", ""), *pipeline);
  ASSERT_FALSE(stats.ok());
  EXPECT_NE(stats.message().find("folder /nonexistent_vn_folder does not exist"), std::string::npos)
      << stats.message();
  EXPECT_EQ(stats.message().find(".partial"), std::string::npos) << stats.message();
  std::filesystem::remove(in);
}

}  // namespace
