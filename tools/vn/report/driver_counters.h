// The driver's health counters of one VN200_STATUS as a line of text, for
// vn-report's stdout summary and its page: the same counters and names as
// `vnctl monitor` (docs/channels.md, the VN200_STATUS counter table).
#pragma once
#include <string>

#include "vn/report/log_data.h"

namespace vn::report {

// "driver: link STREAMING, 1234 bytes, CRC failures 0, checksum failures 0,
// resyncs 0, reconnects 0, device errors 0; not published: unexpected 0
// implausible 0 unframed 0 undecodable 0".  The counters are cumulative, so
// the last status of a log sums the whole run.
std::string formatDriverCounters(const StatusSample& status);

}  // namespace vn::report
