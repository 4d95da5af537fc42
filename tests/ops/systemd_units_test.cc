// The systemd unit templates: systemd-analyze verify accepts an instance of
// each, and each runs its program with the env file's settings.
#include <gtest/gtest.h>

#include <fstream>

#include "ops_support.h"

namespace {
using namespace vn::ops::testing;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(SystemdUnits, TemplatesVerifyAsInstances) {
  if (run("command -v systemd-analyze").empty()) GTEST_SKIP() << "systemd-analyze is not installed";
  const fs::path dir = tempDir("systemd");
  for (const char* unit : {"vn-driver", "vn-estimator"}) {
    const fs::path src = kSrc + "/scripts/systemd/" + unit + "@.service";
    ASSERT_TRUE(fs::exists(src)) << src;
    // verify wants a concrete instance; copying the template under an instance name is one.
    const fs::path inst = dir / (std::string(unit) + "@vn200.service");
    fs::copy_file(src, inst, fs::copy_options::overwrite_existing);
    int status = -1;
    const std::string out = run("systemd-analyze verify " + quote(inst.string()), &status);
    EXPECT_EQ(status, 0) << out;
    // Warnings are printed but do not fail verify; there must be none about our lines.
    EXPECT_EQ(out.find(inst.filename().string() + ":"), std::string::npos) << out;
  }
}

TEST(SystemdUnits, ReadTheInstanceEnvFileAndRunTheProgram) {
  const std::string driver = slurp(kSrc + "/scripts/systemd/vn-driver@.service");
  EXPECT_NE(driver.find("EnvironmentFile=/etc/vnstack/%i.env"), std::string::npos);
  EXPECT_NE(driver.find("\"$VN_BIN/vn-driver\" --port \"$VN_PORT\""), std::string::npos);
  EXPECT_NE(driver.find("RestartPreventExitStatus=1 3"), std::string::npos) << "bad flags/config do not heal";
  const std::string est = slurp(kSrc + "/scripts/systemd/vn-estimator@.service");
  EXPECT_NE(est.find("EnvironmentFile=/etc/vnstack/%i.env"), std::string::npos);
  EXPECT_NE(est.find("\"$VN_BIN/vn-estimator\" --prefix \"$VN_PREFIX\""), std::string::npos);
  // Every key the units read is in the example env file.
  const std::string env = slurp(kSrc + "/scripts/systemd/example.env");
  for (const char* key : {"VN_PORT=", "VN_PREFIX=", "LCM_DEFAULT_URL=", "VN_DRIVER_ARGS=", "VN_ESTIMATOR_ARGS="})
    EXPECT_NE(env.find(key), std::string::npos) << key;
}

// The ExecStart line, run by sh with an env file's values, starts vn-driver
// with those flags (its --help proves the command line parses).
TEST(SystemdUnits, ExecStartExpandsToAValidCommandLine) {
  const std::string unit = slurp(kSrc + "/scripts/systemd/vn-driver@.service");
  const auto at = unit.find("ExecStart=/bin/sh -c '");
  ASSERT_NE(at, std::string::npos);
  const auto begin = at + std::string("ExecStart=/bin/sh -c '").size();
  const std::string script = unit.substr(begin, unit.find("'\n", begin) - begin);
  int status = -1;
  const std::string out = run("env VN_BIN=" + quote(kBin + "/driver") +
                                  " VN_PORT=/dev/null VN_PREFIX=VN200 LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=1'"
                                  " VN_DRIVER_ARGS=--help sh -c " + quote(script),
                              &status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("vn-driver"), std::string::npos) << out;
}

}  // namespace
