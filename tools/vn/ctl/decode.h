// `vnctl decode`: a raw serial capture (vn-driver --raw-log) read with the
// driver's own parser and message builder (vn/driver/capture_decoder.h).
#pragma once
#include <cstdio>
#include <string>

#include "vn/ctl/outcome.h"

namespace vn::ctl {

struct DecodeOptions {
  // Only the counts (per message kind and channel, CRC/checksum failures,
  // bytes discarded) and the decode speed; no line per message.  Default false.
  bool stats_only = false;
  // Also write the driver's LCM messages to this new LCM log; "" none.
  std::string lcm_log;
  // Channel prefix of those messages.  Default "VN200".
  std::string prefix = "VN200";
};

// One line per message to `text` (not owned; ignored when stats_only).  The
// outcome's text is the counts, after the lines.  A missing or unreadable
// capture is kUsage.
Outcome decodeCapture(const std::string& path, std::FILE* text, const DecodeOptions& options = {});

}  // namespace vn::ctl
