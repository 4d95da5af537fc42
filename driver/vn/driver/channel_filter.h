// Keeps this process's LCM receive socket to one channel, in the kernel.
//
// An LCM udpm subscriber receives every datagram sent to its group and port
// and drops, in user space, the channels it has no handler for.  vn-driver
// subscribes only to <prefix>_REG_REQ, yet without a filter LCM's receive
// thread woke for every message on the bus, its own 800 Hz IMU first
// (measured with driver_latency_bench VN_LATENCY_PERF=1: 1.2 select + 1.2
// recvmsg per IMU packet, half the driver's system calls).  A classic BPF
// socket filter (SO_ATTACH_FILTER) that passes only small-message datagrams
// of that channel drops the rest before they are queued or wake anyone.
//
// The datagram layout is LCM's documented UDP multicast protocol: a small
// message is the magic "LC02" (big-endian 0x4c433032), a 4-byte sequence
// number, the channel name and a NUL, then the payload.  Fragmented messages
// ("LC03", over 64 kB) are dropped: a register request is a few hundred bytes.
#pragma once

#include <linux/filter.h>

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "vn/protocol/status.h"

namespace vn::driver {

// The UDP port of an LCM URL: "udpm://239.255.76.67:7667?ttl=0" -> 7667,
// "udpm://239.255.76.67" -> LCM's default 7667; empty `url`: the one
// $LCM_DEFAULT_URL names, else LCM's default.  Empty for other providers
// (memq://, file://, tcpq://), which have no such socket.
std::optional<std::uint16_t> lcmUdpPort(std::string_view url);

// The filter: accepts a datagram (offset 0 = its UDP header, as a socket
// filter on a UDP socket sees it) that is an LCM small message on exactly
// `channel`; drops everything else.  Error when the channel is empty or too
// long for one program (over 200 bytes).
protocol::Result<std::vector<sock_filter>> lcmChannelFilter(std::string_view channel);

// The sockets (inode numbers) of this process bound to UDP `port` now.
// Taken before creating the lcm::LCM, they are the ones keepOnlyLcmChannel
// must leave alone: a socket inherited from a parent (a test harness that
// forks without closing its LCM) is the parent's socket too.
std::vector<std::uint64_t> udpSocketsBoundTo(std::uint16_t port);

// Attaches lcmChannelFilter(channel) to every UDP socket of this process
// bound to `port` except those in `existing` (LCM opens its receive socket
// at the first subscribe, so call this after subscribing).  Error when there
// is none or the kernel refuses; the caller then runs unfiltered, which is
// correct, only costlier.  Returns how many sockets were filtered.
protocol::Result<int> keepOnlyLcmChannel(std::uint16_t port, std::string_view channel,
                                         const std::vector<std::uint64_t>& existing = {});

}  // namespace vn::driver
