#include "vn/sim/time_window.h"

#include <string_view>

#include "vn/sim/yaml_options.h"

namespace vn::sim {

using vn::protocol::Result;
using vn::protocol::Status;

Result<TimeWindow> parseTimeWindow(const std::string& text) {
  const auto colon = text.find(':');
  TimeWindow w;
  if (colon == std::string::npos || !yaml::parseFiniteDouble(std::string_view(text).substr(0, colon), w.start) ||
      !yaml::parseFiniteDouble(std::string_view(text).substr(colon + 1), w.duration)) {
    return Status::Error("'" + text + "': expected start:duration in seconds, e.g. 120:30");
  }
  if (w.start < 0.0 || w.duration <= 0.0) {
    return Status::Error("'" + text + "': in start:duration the start must be >= 0 s and the duration > 0 s");
  }
  return w;
}

}  // namespace vn::sim
