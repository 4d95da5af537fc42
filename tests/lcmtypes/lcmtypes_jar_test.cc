// build/lcmtypes.jar, the Java side that lcm-spy decodes with: it holds a
// class for every .lcm type, those classes decode what the C++ side encodes,
// and scripts/lcm-spy finds every type on its class path.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "lcm_source.h"
#include "message_fill.h"

namespace {

using vn::test::AllTypes;

const std::string kJar = std::string(VN_BINARY_DIR) + "/lcmtypes.jar";

// Runs a shell command; its stdout and stderr, and its exit status.
std::string run(const std::string& command, int* status = nullptr) {
  std::string out;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return "popen failed";
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  int rc = pclose(pipe);
  if (status) *status = rc;
  return out;
}

std::set<std::string> lcmTypeNames() {
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(vn::test::lcmDir()))
    if (entry.path().extension() == ".lcm") names.insert(entry.path().stem().string());
  return names;
}

TEST(LcmTypesJar, HasEveryTypesClass) {
  ASSERT_TRUE(std::filesystem::exists(kJar)) << kJar;
  int status = 0;
  std::string listing = run(std::string(VN_JAR_EXECUTABLE) + " tf '" + kJar + "'", &status);
  ASSERT_EQ(status, 0) << listing;
  std::set<std::string> entries;
  std::stringstream ss(listing);
  for (std::string line; std::getline(ss, line);) entries.insert(vn::test::trim(line));
  std::set<std::string> types = lcmTypeNames();
  ASSERT_GE(types.size(), 17u);
  for (const std::string& type : types) EXPECT_TRUE(entries.count("vn/" + type + ".class")) << type;
}

template <class T>
void writeFilled(const std::filesystem::path& dir, std::string& args) {
  T m = vn::test::filled<T>();
  std::vector<std::uint8_t> bytes = vn::test::encode(m);
  std::filesystem::path file = dir / (std::string(T::getTypeName()) + ".bin");
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                              static_cast<std::streamsize>(bytes.size()));
  args += " '" + file.string() + "'";
}

template <class... T>
void writeAll(::testing::Types<T...>, const std::filesystem::path& dir, std::string& args) {
  (writeFilled<T>(dir, args), ...);
}

TEST(LcmTypesJar, JavaDecodesWhatCppEncodes) {
  std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "vn_lcmtypes_java";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string args;
  writeAll(AllTypes{}, dir, args);

  int status = 0;
  std::string out = run(std::string(VN_JAVA_EXECUTABLE) + " -cp '" + VN_LCM_JAR + ":" + kJar + "' '" +
                            VN_SOURCE_DIR + "/tests/lcmtypes/JavaDecode.java'" + args,
                        &status);
  ASSERT_EQ(status, 0) << out;
  for (const std::string& type : lcmTypeNames())
    EXPECT_NE(out.find("OK " + type + "\n"), std::string::npos) << type << ":\n" << out;
  EXPECT_EQ(out.find("BAD"), std::string::npos) << out;
}

TEST(LcmSpyScript, FindsEveryType) {
  // Without a display lcm-spy stops at its window, after loading the types.
  std::string command = "env -u DISPLAY VN_BUILD_DIR='" + std::string(VN_BINARY_DIR) + "' timeout 60 '" +
                        VN_SOURCE_DIR + "/scripts/lcm-spy'";
  std::string out = run(command);
  EXPECT_EQ(out.find("Unrecognized option"), std::string::npos) << out;
  std::string expected = "Found " + std::to_string(lcmTypeNames().size()) + " LCM types";
  EXPECT_NE(out.find(expected), std::string::npos) << "expected \"" << expected << "\" in:\n" << out;
}

TEST(LcmSpyScript, HelpRuns) {
  // lcm-spy's own --help exits 1, so only its text tells it started; the
  // script prints its usage before it and exits 0 (session 9).
  int status = -1;
  std::string out = run("VN_BUILD_DIR='" + std::string(VN_BINARY_DIR) + "' '" + VN_SOURCE_DIR +
                            "/scripts/lcm-spy' --help",
                        &status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("Runs lcm-spy with vnstack's message types"), std::string::npos) << out;
  EXPECT_NE(out.find("usage: lcm-spy"), std::string::npos) << out;
  EXPECT_NE(out.find("--lcm-url"), std::string::npos) << out;
}

}  // namespace
