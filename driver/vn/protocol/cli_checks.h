// Command-line checks shared by the programs (vn-sim, vn-driver, vnctl,
// vn-calib, vn-estimator, vn-report): header-only, on CLI11.
//
// CLI11 2.1's PositiveNumber and NonNegativeNumber are ranges up to DBL_MAX,
// and a refused value prints that bound in full ("--speed: Value -1 not in
// range 0.000000 to 1797693134862315708...", 300 digits); these say what was
// wrong and what is accepted in one short line:
//
//   app.add_option("--speed", speed)->check(vn::cli::NonNegative());
//   // --speed -1  ->  "--speed: -1 is negative; give a number >= 0"
//
// OutputFile() refuses, before a program starts its work, an output path it
// could only fail to write at the end (after a whole simulation, recording
// or solve): a folder, or a file in a folder that does not exist or is not
// writable.  Devices and FIFOs (/dev/stdout) pass.
//
// It lives in the protocol library's folder because that is the one every
// program includes and links (as file_replacement.h does).
#pragma once
#include <CLI/CLI.hpp>
#include <sys/stat.h>

#include <cmath>
#include <string>

#include "vn/protocol/file_replacement.h"

namespace vn::cli {

namespace detail {
// The option's text as a finite number, or why it is not one.
inline std::string parseFinite(const std::string& text, double& value) {
  if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value))
    return "'" + text + "' is not a number";
  return {};
}
}  // namespace detail

// A number > 0.
inline CLI::Validator Positive() {
  return CLI::Validator(
      [](std::string& text) {
        double value = 0;
        if (auto bad = detail::parseFinite(text, value); !bad.empty()) return bad + "; give a number > 0";
        return value > 0 ? std::string() : text + " is not positive; give a number > 0";
      },
      "POSITIVE");
}

// A number >= 0.
inline CLI::Validator NonNegative() {
  return CLI::Validator(
      [](std::string& text) {
        double value = 0;
        if (auto bad = detail::parseFinite(text, value); !bad.empty()) return bad + "; give a number >= 0";
        return value >= 0 ? std::string() : text + " is negative; give a number >= 0";
      },
      "NONNEGATIVE");
}

// Why no file can be created or replaced at `path`, or empty when one can.
inline std::string outputFileProblem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    return path + " is a folder; give a file name (e.g. " + path + "/out)";
  const auto folder = protocol::FileReplacement(path).checkFolder();
  return folder.ok() ? std::string() : folder.message();
}

// The same as a check of an option (a bad flag: the programs' exit 1).
inline CLI::Validator OutputFile() {
  return CLI::Validator([](std::string& path) { return outputFileProblem(path); }, "FILE");
}

// Why `path` cannot be a serial port, or empty: it exists and is not a
// character device (a folder, a regular file).  A path that does not exist
// yet passes: a USB adapter may be plugged in later, or vn-sim started later.
inline std::string notASerialPort(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISCHR(st.st_mode)) return {};
  return path + " is " + (S_ISDIR(st.st_mode) ? "a folder" : "not a character device") +
         ", not a serial port: give the device (e.g. /dev/ttyUSB0) or a vn-sim --port path";
}

// What an LCM URL looks like, for the error when LCM refuses one (LCM itself
// prints only "invalid URL" on stderr).
inline constexpr const char* kLcmUrlHint =
    "an LCM URL is udpm://GROUP:PORT?ttl=N, e.g. udpm://239.255.76.67:7667?ttl=0 (the default; "
    "--lcm-url or $LCM_DEFAULT_URL)";

}  // namespace vn::cli
