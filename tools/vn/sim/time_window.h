// A scheduled stretch of simulated time, written "start:duration" in seconds
// (e.g. "120:30"): a GNSS outage (--gnss-outage, YAML gnss.outages) and a
// pulled cable (--unplug) share the form, so they share the parser and its
// error messages.
#pragma once

#include <string>

#include "vn/protocol/status.h"

namespace vn::sim {

struct TimeWindow {
  double start = 0.0;     // s since the scenario started
  double duration = 0.0;  // s

  bool contains(double t) const { return t >= start && t < start + duration; }
};

// The whole text must be "start:duration", two finite numbers with start >= 0
// and duration > 0; the error names the text and what was expected.
vn::protocol::Result<TimeWindow> parseTimeWindow(const std::string& text);

}  // namespace vn::sim
