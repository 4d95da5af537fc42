// The `vn-calib imu` subcommand: accelerometer and gyro compensation from a
// multi-position recording.  main.cc registers it; the callback sets exit_code.
#pragma once
#include <CLI/CLI.hpp>

namespace vn::calib_app {
void addImuCommand(CLI::App& app, int& exit_code);
}  // namespace vn::calib_app
