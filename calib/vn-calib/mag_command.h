// The `vn-calib mag` subcommand: hard/soft-iron calibration from live
// VN200_IMU, an LCM log or a text file; prints, publishes CALIBRATION,
// writes the result file and plots, and optionally applies it (register 23).
#pragma once
#include <CLI/CLI.hpp>

namespace vn::calib_app {

// Exit codes of every vn-calib subcommand (--help prints them).
inline constexpr int kExitOk = 0;        // solved with verdict accept (and applied, when asked)
inline constexpr int kExitUsage = 1;     // bad flags
inline constexpr int kExitInput = 2;     // input unreadable, LCM unusable, result file not written
inline constexpr int kExitVerdict = 3;   // solved, result written, but the verdict is not accept (not applied unless --force)
inline constexpr int kExitApply = 4;     // --apply failed: no driver reply, write refused, read-back differs

void addMagCommand(CLI::App& app, int& exit_code);

}  // namespace vn::calib_app
