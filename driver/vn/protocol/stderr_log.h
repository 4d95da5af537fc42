// Sends spdlog's default logger to stderr.  spdlog's own default writes to
// stdout, where the programs' data go: `vn-driver --decode --text > lines.txt`
// or `vn-calib mag ... > result.txt` got the errors and warnings mixed into
// the data, and a user piping stdout saw no error at all.  Each program's
// main() calls it first.
//
// Header-only (spdlog); in the protocol library's folder because that is the
// one every program includes (as file_replacement.h says of itself).
#pragma once
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <memory>

namespace vn::cli {

inline void logToStderr() {
  // The same unnamed logger and pattern as spdlog's default, on stderr
  // (colours only on a terminal).
  spdlog::set_default_logger(
      std::make_shared<spdlog::logger>("", std::make_shared<spdlog::sinks::stderr_color_sink_mt>()));
}

}  // namespace vn::cli
