// ReportFolder (report_folder.h): a report folder that takes its name only
// when complete, and the folders it refuses to replace.
#include "vn/report/report_folder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace vn::report {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& tag) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("vn_report_folder_" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

int entries(const fs::path& dir) {
  return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}));
}

TEST(ReportFolder, UncommittedLeavesNothingCommittedTakesTheName) {
  const fs::path dir = freshDir("new");
  const std::string out = (dir / "rep").string();
  {
    auto folder = ReportFolder::create(out + "/");  // a trailing slash names the same folder
    ASSERT_TRUE(folder) << folder.message();
    EXPECT_EQ(folder->path(), out);
    EXPECT_EQ(folder->partialPath().rfind(out + ".partial-", 0), 0u) << folder->partialPath();
    EXPECT_TRUE(fs::is_directory(folder->partialPath()));
    std::ofstream(fs::path(folder->partialPath()) / "index.html") << "half";
  }
  EXPECT_EQ(entries(dir), 0) << "an uncommitted report left something";

  auto folder = ReportFolder::create(out);
  ASSERT_TRUE(folder) << folder.message();
  std::ofstream(fs::path(folder->partialPath()) / "index.html") << "new";
  ASSERT_TRUE(folder->commit());
  EXPECT_EQ(slurp(dir / "rep" / "index.html"), "new");
  EXPECT_EQ(entries(dir), 1);
}

TEST(ReportFolder, APreviousReportIsReplacedWhole) {
  const fs::path dir = freshDir("previous");
  fs::create_directories(dir / "rep");
  std::ofstream(dir / "rep" / "index.html") << "old";
  std::ofstream(dir / "rep" / "magnetometer.png") << "old plot";
  std::ofstream(dir / "rep" / "gnuplot.log") << "";
  auto folder = ReportFolder::create((dir / "rep").string());
  ASSERT_TRUE(folder) << folder.message();
  std::ofstream(fs::path(folder->partialPath()) / "index.html") << "new";
  ASSERT_TRUE(folder->commit());
  EXPECT_EQ(slurp(dir / "rep" / "index.html"), "new");
  EXPECT_FALSE(fs::exists(dir / "rep" / "magnetometer.png")) << "the previous report's files are gone with it";
  EXPECT_EQ(entries(dir), 1) << "the previous report was left beside";
  // An empty folder is taken too.
  fs::create_directories(dir / "empty");
  auto into_empty = ReportFolder::create((dir / "empty").string());
  ASSERT_TRUE(into_empty) << into_empty.message();
  ASSERT_TRUE(into_empty->commit());
}

TEST(ReportFolder, RefusesWhatIsNotAReportNamingItAndWhy) {
  const fs::path dir = freshDir("refused");
  auto dot = ReportFolder::create(".");
  ASSERT_FALSE(dot);
  EXPECT_NE(dot.message().find("give the report folder a name of its own"), std::string::npos) << dot.message();

  std::ofstream(dir / "file") << "x";
  auto file = ReportFolder::create((dir / "file").string());
  ASSERT_FALSE(file);
  EXPECT_NE(file.message().find((dir / "file").string() + " exists and is not a folder"), std::string::npos)
      << file.message();

  fs::create_directories(dir / "mine" / "data");
  std::ofstream(dir / "mine" / "index.html") << "my own page";
  auto mine = ReportFolder::create((dir / "mine").string());
  ASSERT_FALSE(mine);
  EXPECT_NE(mine.message().find("is not a vn-report folder: it holds data/, which a report does not"),
            std::string::npos)
      << mine.message();

  fs::create_directories(dir / "plots");
  std::ofstream(dir / "plots" / "a.png") << "png";
  auto plots = ReportFolder::create((dir / "plots").string());
  ASSERT_FALSE(plots);
  EXPECT_NE(plots.message().find("(no index.html)"), std::string::npos) << plots.message();
  EXPECT_EQ(entries(dir), 3) << "a refusal created something";
}

}  // namespace
}  // namespace vn::report
