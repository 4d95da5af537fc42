// vn-calib: a local stand-in main for the imu subcommand (wip/calmag owns the
// real main.cc, which registers every subcommand; keep theirs on merge).
#include <CLI/CLI.hpp>

#include "imu_command.h"

int main(int argc, char** argv) {
  CLI::App app{"vn-calib: sensor compensation solved with Ceres"};
  int exit_code = 0;
  vn::calib_app::addImuCommand(app, exit_code);
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return exit_code;
}
