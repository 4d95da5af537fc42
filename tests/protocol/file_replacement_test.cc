// A result file replaces its path only when complete: a write
// that fails half way leaves the previous file as it was and no partial file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "vn/protocol/file_replacement.h"

namespace {

using vn::protocol::FileReplacement;
using vn::protocol::replaceFile;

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
    EXPECT_TRUE(file.checkFolder().ok()) << file.checkFolder().message();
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
  EXPECT_TRUE(file.checkFolder().ok());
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

TEST(FileReplacement, CheckFolderNamesTheMissingFolderAndThePath) {
  FileReplacement file("/nonexistent_vn_folder/sub/out.lcm");
  const auto checked = file.checkFolder();
  ASSERT_FALSE(checked.ok());
  EXPECT_NE(checked.message().find("/nonexistent_vn_folder/sub/out.lcm"), std::string::npos) << checked.message();
  EXPECT_NE(checked.message().find("folder /nonexistent_vn_folder/sub does not exist"), std::string::npos)
      << checked.message();
  EXPECT_EQ(checked.message().find(".partial"), std::string::npos) << "the user did not name the partial file";
}

TEST(FileReplacement, CheckFolderRefusesAFileAsTheFolder) {
  const std::string not_a_folder = uniqueFile("plain");
  writeFile(not_a_folder, "x");
  FileReplacement file(not_a_folder + "/out.lcm");
  const auto checked = file.checkFolder();
  ASSERT_FALSE(checked.ok());
  EXPECT_NE(checked.message().find(not_a_folder + " is not a folder"), std::string::npos) << checked.message();
  std::filesystem::remove(not_a_folder);
}

TEST(FileReplacement, ABarePathIsInTheWorkingFolder) {
  FileReplacement file("vn_file_replacement_bare.txt");
  EXPECT_EQ(file.partialPath(), "vn_file_replacement_bare.txt.partial");
  EXPECT_TRUE(file.checkFolder().ok()) << file.checkFolder().message();
}

TEST(FileReplacement, ReplaceFileWritesTheWholeTextOrNothing) {
  const std::string path = uniqueFile("replace");
  writeFile(path, "old\n");
  ASSERT_TRUE(replaceFile(path, "new\ncontent\n").ok());
  EXPECT_EQ(contentOf(path), "new\ncontent\n");
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));

  const auto failed = replaceFile("/nonexistent_vn_folder/settings.txt", "x");
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.message().find("/nonexistent_vn_folder/settings.txt"), std::string::npos) << failed.message();
  std::filesystem::remove(path);
}

}  // namespace
