#include "vn/driver/channel_filter.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

namespace vn::driver {
namespace {

using protocol::Result;
using protocol::Status;

constexpr std::uint16_t kLcmDefaultPort = 7667;
constexpr std::uint32_t kSmallMessageMagic = 0x4c433032;  // "LC02"
constexpr std::uint32_t kUdpHeader = 8;
constexpr std::uint32_t kChannelOffset = kUdpHeader + 8;  // after magic and sequence number
constexpr std::size_t kMaxChannel = 200;

sock_filter statement(std::uint16_t code, std::uint32_t k) { return sock_filter{code, 0, 0, k}; }

}  // namespace

std::optional<std::uint16_t> lcmUdpPort(std::string_view url) {
  if (url.empty()) {
    const char* env = std::getenv("LCM_DEFAULT_URL");
    if (env == nullptr || *env == '\0') return kLcmDefaultPort;
    url = env;
  }
  constexpr std::string_view kScheme = "udpm://";
  if (url.substr(0, kScheme.size()) != kScheme) return std::nullopt;
  std::string_view rest = url.substr(kScheme.size());
  rest = rest.substr(0, rest.find('?'));
  const auto colon = rest.rfind(':');
  if (colon == std::string_view::npos) return kLcmDefaultPort;
  const std::string digits(rest.substr(colon + 1));
  char* end = nullptr;
  const unsigned long port = std::strtoul(digits.c_str(), &end, 10);
  if (digits.empty() || *end != '\0' || port == 0 || port > 65535) return std::nullopt;
  return static_cast<std::uint16_t>(port);
}

Result<std::vector<sock_filter>> lcmChannelFilter(std::string_view channel) {
  if (channel.empty()) return Status::Error("cannot filter on an empty LCM channel name");
  if (channel.size() > kMaxChannel)
    return Status::Error("LCM channel name of " + std::to_string(channel.size()) + " bytes is too long to filter on; " +
                         "at most " + std::to_string(kMaxChannel));
  // The name and its NUL, compared in 4-, then 2-, then 1-byte loads; a load
  // past the end of a short datagram ends the program with 0 (drop).
  std::string name(channel);
  name.push_back('\0');
  std::vector<sock_filter> checks;
  auto compare = [&](std::uint16_t size, std::uint32_t offset, std::uint32_t value) {
    checks.push_back(statement(BPF_LD | size | BPF_ABS, offset));
    checks.push_back(sock_filter{BPF_JMP | BPF_JEQ | BPF_K, 0, 0, value});  // jf patched below
  };
  compare(BPF_W, kUdpHeader, kSmallMessageMagic);
  std::size_t i = 0;
  auto byteAt = [&](std::size_t k) { return static_cast<std::uint32_t>(static_cast<unsigned char>(name[k])); };
  for (; i + 4 <= name.size(); i += 4)
    compare(BPF_W, kChannelOffset + static_cast<std::uint32_t>(i),
            byteAt(i) << 24 | byteAt(i + 1) << 16 | byteAt(i + 2) << 8 | byteAt(i + 3));
  if (i + 2 <= name.size()) {
    compare(BPF_H, kChannelOffset + static_cast<std::uint32_t>(i), byteAt(i) << 8 | byteAt(i + 1));
    i += 2;
  }
  if (i < name.size()) compare(BPF_B, kChannelOffset + static_cast<std::uint32_t>(i), byteAt(i));
  // Every failed comparison jumps to the final "drop".
  const std::size_t accept = checks.size(), drop = accept + 1;
  for (std::size_t k = 1; k < checks.size(); k += 2) checks[k].jf = static_cast<std::uint8_t>(drop - (k + 1));
  checks.push_back(statement(BPF_RET | BPF_K, 0xffffffffu));
  checks.push_back(statement(BPF_RET | BPF_K, 0));
  return checks;
}

namespace {

// Calls visit(fd, inode) for every UDP/IPv4 socket of this process bound to
// `port`; false when /proc/self/fd cannot be listed.
template <class Visit>
bool forEachUdpSocket(std::uint16_t port, Visit visit) {
  DIR* dir = ::opendir("/proc/self/fd");
  if (dir == nullptr) return false;
  const int dir_fd = ::dirfd(dir);
  while (dirent* e = ::readdir(dir)) {
    char* end = nullptr;
    const long fd_long = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end != '\0' || fd_long == dir_fd) continue;
    const int fd = static_cast<int>(fd_long);
    struct stat st{};
    if (::fstat(fd, &st) != 0 || !S_ISSOCK(st.st_mode)) continue;
    int type = 0;
    socklen_t len = sizeof(type);
    if (::getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM) continue;
    sockaddr_in addr{};
    len = sizeof(addr);
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0 || addr.sin_family != AF_INET ||
        ntohs(addr.sin_port) != port)
      continue;
    visit(fd, static_cast<std::uint64_t>(st.st_ino));
  }
  ::closedir(dir);
  return true;
}

}  // namespace

std::vector<std::uint64_t> udpSocketsBoundTo(std::uint16_t port) {
  std::vector<std::uint64_t> inodes;
  forEachUdpSocket(port, [&](int, std::uint64_t inode) { inodes.push_back(inode); });
  return inodes;
}

Result<int> keepOnlyLcmChannel(std::uint16_t port, std::string_view channel, const std::vector<std::uint64_t>& existing) {
  auto program = lcmChannelFilter(channel);
  if (!program) return program.status();
  sock_fprog fprog{static_cast<unsigned short>(program->size()), program->data()};
  int filtered = 0, skipped = 0;
  std::string refused;
  const bool listed = forEachUdpSocket(port, [&](int fd, std::uint64_t inode) {
    if (std::find(existing.begin(), existing.end(), inode) != existing.end()) {
      ++skipped;
      return;
    }
    if (::setsockopt(fd, SOL_SOCKET, SO_ATTACH_FILTER, &fprog, sizeof(fprog)) == 0) ++filtered;
    else refused = std::strerror(errno);
  });
  if (!listed) return Status::Error(std::string("cannot list /proc/self/fd: ") + std::strerror(errno));
  if (filtered == 0) {
    if (!refused.empty()) return Status::Error("the kernel refused the LCM channel filter (SO_ATTACH_FILTER): " + refused);
    return Status::Error("no UDP socket of this process is bound to port " + std::to_string(port) +
                         (skipped > 0 ? " but the " + std::to_string(skipped) + " it had before LCM started" : "") +
                         "; subscribe to an LCM channel first");
  }
  return filtered;
}

}  // namespace vn::driver
