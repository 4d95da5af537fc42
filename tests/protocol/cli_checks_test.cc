// The programs' shared command-line checks (vn/protocol/cli_checks.h): a
// refused value is one short line naming what was wrong and what is
// accepted, not CLI11's range up to DBL_MAX written out in 300 digits.
#include "vn/protocol/cli_checks.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

// Parses `args` with one option checked by `check`; the error text, or empty when accepted.
std::string parseError(const CLI::Validator& check, std::vector<std::string> args) {
  CLI::App app{"test"};
  std::string value;
  app.add_option("--value", value)->check(check);
  std::vector<const char*> argv{"test"};
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return {};
}

TEST(CliChecks, PositiveAcceptsNumbersAboveZeroAndSaysWhatIsWrongInOneShortLine) {
  EXPECT_EQ(parseError(vn::cli::Positive(), {"--value", "0.5"}), "");
  EXPECT_EQ(parseError(vn::cli::Positive(), {"--value", "1e3"}), "");
  EXPECT_EQ(parseError(vn::cli::Positive(), {"--value", "0"}), "--value: 0 is not positive; give a number > 0");
  EXPECT_EQ(parseError(vn::cli::Positive(), {"--value", "-2"}), "--value: -2 is not positive; give a number > 0");
  EXPECT_EQ(parseError(vn::cli::Positive(), {"--value", "abc"}), "--value: 'abc' is not a number; give a number > 0");
  EXPECT_EQ(parseError(vn::cli::Positive(), {"--value", "inf"}), "--value: 'inf' is not a number; give a number > 0");
}

TEST(CliChecks, NonNegativeAcceptsZero) {
  EXPECT_EQ(parseError(vn::cli::NonNegative(), {"--value", "0"}), "");
  EXPECT_EQ(parseError(vn::cli::NonNegative(), {"--value", "10"}), "");
  EXPECT_EQ(parseError(vn::cli::NonNegative(), {"--value", "-1"}), "--value: -1 is negative; give a number >= 0");
  EXPECT_EQ(parseError(vn::cli::NonNegative(), {"--value", "x1"}),
            "--value: 'x1' is not a number; give a number >= 0");
  // What CLI11's own NonNegativeNumber says instead (the bound DBL_MAX in full).
  const std::string cli11 = parseError(CLI::NonNegativeNumber, {"--value", "-1"});
  EXPECT_GT(cli11.size(), 300u) << cli11;
}

TEST(CliChecks, OutputFileRefusesAFolderAndAMissingFolderButNotANewFileOrADevice) {
  const std::string dir = "/tmp/vn_cli_checks_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  EXPECT_EQ(vn::cli::outputFileProblem(dir + "/new.yaml"), "");
  std::ofstream(dir + "/old.yaml") << "x: 1\n";
  EXPECT_EQ(vn::cli::outputFileProblem(dir + "/old.yaml"), "") << "an existing file is replaced";
  EXPECT_EQ(vn::cli::outputFileProblem("/dev/null"), "");
  EXPECT_EQ(vn::cli::outputFileProblem(dir), dir + " is a folder; give a file name (e.g. " + dir + "/out)");
  const std::string missing = vn::cli::outputFileProblem(dir + "/no/such/out.yaml");
  EXPECT_NE(missing.find("its folder " + dir + "/no/such does not exist"), std::string::npos) << missing;
  EXPECT_EQ(parseError(vn::cli::OutputFile(), {"--value", dir}),
            "--value: " + dir + " is a folder; give a file name (e.g. " + dir + "/out)");
  std::filesystem::remove_all(dir);
}

TEST(CliChecks, NotASerialPortNamesFoldersAndFilesButLetsAMissingPortWait) {
  const std::string dir = "/tmp/vn_cli_port_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/capture.bin") << "x";
  EXPECT_EQ(vn::cli::notASerialPort("/dev/null"), "") << "a character device";
  EXPECT_EQ(vn::cli::notASerialPort(dir + "/ttyUSB9"), "") << "not there yet: the driver waits for it";
  EXPECT_EQ(vn::cli::notASerialPort(dir),
            dir + " is a folder, not a serial port: give the device (e.g. /dev/ttyUSB0) or a vn-sim --port path");
  EXPECT_EQ(vn::cli::notASerialPort(dir + "/capture.bin"),
            dir + "/capture.bin is not a character device, not a serial port: give the device (e.g. /dev/ttyUSB0) "
                  "or a vn-sim --port path");
  std::filesystem::remove_all(dir);
}

}  // namespace
