// vn-estimator's outputs replace their path only when complete: a run that
// fails half way leaves the previous file as it was and no partial file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "vn/estimator/file_replacement.h"
#include "vn/estimator/log_processing.h"
#include "vn/nav/wmm.h"

namespace {

using vn::estimator::FileReplacement;

std::string uniqueFile(const char* name) {
  return "/tmp/vn_file_replacement_" + std::string(name) + "_" + std::to_string(::getpid());
}

std::string contentOf(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeFile(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(FileReplacement, CommitReplacesThePathWithTheCompleteFile) {
  const std::string path = uniqueFile("commit");
  writeFile(path, "previous run\n");
  {
    FileReplacement file(path);
    ASSERT_NE(file.partialPath(), path);
    writeFile(file.partialPath(), "this run\n");
    EXPECT_EQ(contentOf(path), "previous run\n") << "the path changes only at commit()";
    const auto committed = file.commit();
    ASSERT_TRUE(committed.ok()) << committed.message();
    EXPECT_FALSE(std::filesystem::exists(file.partialPath()));
  }
  EXPECT_EQ(contentOf(path), "this run\n");
  std::filesystem::remove(path);
}

TEST(FileReplacement, UncommittedLeavesThePreviousFileAndRemovesThePartialOne) {
  const std::string path = uniqueFile("abandon");
  writeFile(path, "previous run\n");
  std::string partial;
  {
    FileReplacement file(path);
    partial = file.partialPath();
    writeFile(partial, "half of a run");
  }
  EXPECT_EQ(contentOf(path), "previous run\n");
  EXPECT_FALSE(std::filesystem::exists(partial));
  std::filesystem::remove(path);
}

TEST(FileReplacement, ADeviceIsWrittenInPlace) {
  FileReplacement file("/dev/null");
  EXPECT_EQ(file.partialPath(), "/dev/null");
  EXPECT_TRUE(file.commit().ok());
  EXPECT_TRUE(std::filesystem::exists("/dev/null"));
}

TEST(FileReplacement, CommitIntoAMissingFolderNamesBothPaths) {
  FileReplacement file("/nonexistent_vn_folder/out.lcm");
  const auto committed = file.commit();
  ASSERT_FALSE(committed.ok());
  EXPECT_NE(committed.message().find("/nonexistent_vn_folder/out.lcm.partial"), std::string::npos)
      << committed.message();
}

// `vn-estimator --log IN --out OUT` whose input fails to read after the output
// was opened (a folder: open() succeeds, read() fails): an error, and OUT is
// still the previous run's.
TEST(FileReplacement, FailedLogRunLeavesThePreviousOutput) {
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  ASSERT_TRUE(wmm.ok()) << wmm.message();
  auto pipeline = vn::estimator::EstimatorPipeline::create({}, &*wmm);
  ASSERT_TRUE(pipeline.ok()) << pipeline.message();
  const std::string out = uniqueFile("log_out");
  writeFile(out, "previous run\n");
  const auto stats =
      vn::estimator::processLog("/tmp", out, vn::estimator::channelNames("VN200", ""), **pipeline);
  ASSERT_FALSE(stats.ok()) << "a folder is no LCM log";
  EXPECT_NE(stats.message().find("/tmp"), std::string::npos) << stats.message();
  EXPECT_EQ(contentOf(out), "previous run\n");
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  std::filesystem::remove(out);
}

}  // namespace
