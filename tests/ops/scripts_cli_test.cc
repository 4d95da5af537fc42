// The helper scripts' command lines (scripts/build, setup, lcm-spy, fuzz):
// --help prints the usage and nothing else, exits 0 and does no work; a
// wrong argument is one line and exit 1.  scripts/demo and scripts/test are
// the lead's (tested by running them).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "ops_support.h"

namespace {
using namespace vn::ops::testing;
namespace fs = std::filesystem;

TEST(Scripts, HelpPrintsTheUsageOnlyAndExitsZero) {
  for (const char* script : {"build", "setup", "lcm-spy", "fuzz"}) {
    int code = -1;
    // From an empty folder: a --help taken for a build directory would make ./--help there.
    const fs::path dir = tempDir(std::string("scripts_help_") + script);
    const std::string out = run("cd " + quote(dir.string()) + " && " + quote(kSrc + "/scripts/" + script) + " --help", &code);
    EXPECT_EQ(code, 0) << script << ": " << out;
    EXPECT_FALSE(out.empty()) << script;
    EXPECT_EQ(out.find('#'), std::string::npos) << script << " printed its comment marks: " << out;
    EXPECT_EQ(out.find("set -euo pipefail"), std::string::npos) << script << " printed code: " << out;
    EXPECT_TRUE(fs::is_empty(dir)) << script << " --help made files in the current folder";
    fs::remove_all(dir);
  }
}

// scripts/build's BUILD_DIR is optional, but `scripts/build --target X`
// configured a build directory named "--target" in the current folder.
TEST(Scripts, BuildTakesAnOptionFirstAsAnOptionNotAsTheBuildDirectory) {
  const fs::path dir = tempDir("scripts_build");
  int code = -1;
  std::string out = run("cd " + quote(dir.string()) + " && " + quote(kSrc + "/scripts/build") + " --target", &code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("build: --target needs a target name"), std::string::npos) << out;
  EXPECT_TRUE(fs::is_empty(dir)) << "a build directory was made in the current folder";
  out = run(quote(kSrc + "/scripts/setup") + " --yes", &code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("setup: takes no arguments, got '--yes'"), std::string::npos) << out;
  fs::remove_all(dir);
}

}  // namespace
