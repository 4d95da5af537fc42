// vn-calib: sensor calibration for the VN-200 (magnetometer hard/soft iron;
// accelerometer and gyro compensation).  Subcommands only; the solving is
// libvn_calib's.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "imu_command.h"
#include "mag_command.h"
#include "vn/protocol/stderr_log.h"

int main(int argc, char** argv) {
  vn::cli::logToStderr();  // errors and logs apart from the data on stdout
  CLI::App app{
      "vn-calib: VN-200 sensor calibration in the device's compensation model X = C (raw - B).\n"
      "  vn-calib mag ...   magnetometer hard/soft iron -> register 23\n"
      "  vn-calib imu ...   accelerometer (register 25) and gyro (register 84)\n"
      "Run `vn-calib <subcommand> --help` for its flags.\n\n"
      "Exit codes: 0 solved with verdict accept (and applied when asked); 1 bad flags;\n"
      "2 input unreadable, LCM unusable or result not written; 3 solved and written but the verdict\n"
      "is not accept (not applied unless --force); 4 --apply failed (no driver reply, write refused,\n"
      "read-back differs)."};
  app.require_subcommand(1);
  int exit_code = vn::calib_app::kExitOk;
  vn::calib_app::addMagCommand(app, exit_code);
  vn::calib_app::addImuCommand(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? vn::calib_app::kExitOk : vn::calib_app::kExitUsage;
  }
  return exit_code;
}
