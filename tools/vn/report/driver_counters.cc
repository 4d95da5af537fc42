#include "vn/report/driver_counters.h"

#include <cstdio>

#include "vn/status_t.hpp"

namespace vn::report {

namespace {

const char* linkName(int state) {
  switch (state) {
    case vn::status_t::LINK_DISCONNECTED: return "DISCONNECTED";
    case vn::status_t::LINK_CONNECTING: return "CONNECTING";
    case vn::status_t::LINK_CONFIGURING: return "CONFIGURING";
    case vn::status_t::LINK_STREAMING: return "STREAMING";
    case vn::status_t::LINK_STALLED: return "STALLED";
    default: return "UNKNOWN";
  }
}

}  // namespace

std::string formatDriverCounters(const StatusSample& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "driver: link %s, %lld bytes, CRC failures %lld, checksum failures %lld, resyncs %lld, reconnects "
                "%lld, device errors %lld; not published: unexpected %lld implausible %lld unframed %lld "
                "undecodable %lld",
                linkName(s.link_state), static_cast<long long>(s.bytes_received),
                static_cast<long long>(s.crc_failures), static_cast<long long>(s.checksum_failures),
                static_cast<long long>(s.resyncs), static_cast<long long>(s.reconnects),
                static_cast<long long>(s.device_errors), static_cast<long long>(s.packets_unexpected),
                static_cast<long long>(s.packets_implausible), static_cast<long long>(s.packets_unframed),
                static_cast<long long>(s.packets_undecodable));
  return buf;
}

}  // namespace vn::report
