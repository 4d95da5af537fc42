#include "vn/sim/pty_port.h"

#include <fcntl.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace vn::sim {
namespace {

struct SpeedEntry {
  speed_t speed;
  int baud;
};
constexpr SpeedEntry kSpeeds[] = {
    {B1200, 1200},     {B2400, 2400},     {B4800, 4800},     {B9600, 9600},     {B19200, 19200},
    {B38400, 38400},   {B57600, 57600},   {B115200, 115200}, {B230400, 230400}, {B460800, 460800},
    {B500000, 500000}, {B576000, 576000}, {B921600, 921600}, {B1000000, 1000000},
};

protocol::Status errnoError(const std::string& what) {
  return protocol::Status::Error(what + ": " + std::strerror(errno));
}

}  // namespace

int baudFromSpeed(unsigned speed) {
  for (const auto& e : kSpeeds)
    if (e.speed == speed) return e.baud;
  return 0;
}

unsigned speedFromBaud(int baud) {
  for (const auto& e : kSpeeds)
    if (e.baud == baud) return e.speed;
  return B0;
}

protocol::Result<PtyPort> PtyPort::open(const std::string& link_path) {
  if (link_path.empty()) return protocol::Status::Error("pty link path is empty; give a path such as /tmp/vn200");
  struct stat st {};
  if (::lstat(link_path.c_str(), &st) == 0) {
    if (!S_ISLNK(st.st_mode))
      return protocol::Status::Error(link_path + " exists and is not a symlink; refusing to replace it");
    if (::unlink(link_path.c_str()) != 0) return errnoError("cannot remove old link " + link_path);
  }

  PtyPort port;
  port.master_fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (port.master_fd_ < 0) return errnoError("posix_openpt");
  if (::grantpt(port.master_fd_) != 0 || ::unlockpt(port.master_fd_) != 0) return errnoError("grantpt/unlockpt");
  char name[128];
  if (::ptsname_r(port.master_fd_, name, sizeof name) != 0) return errnoError("ptsname");
  port.slave_path_ = name;
  port.slave_fd_ = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (port.slave_fd_ < 0) return errnoError(std::string("open ") + name);

  termios tio{};
  if (::tcgetattr(port.slave_fd_, &tio) != 0) return errnoError("tcgetattr");
  ::cfmakeraw(&tio);
  ::cfsetspeed(&tio, B115200);
  if (::tcsetattr(port.slave_fd_, TCSANOW, &tio) != 0) return errnoError("tcsetattr");

  // Watched only after our own open of the slave, so that one is not counted.
  // Without inotify (the per-user instance limit reached) the port behaves
  // as if a host always had it open: output waits for the next reader.
  port.notify_fd_ = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (port.notify_fd_ >= 0 && ::inotify_add_watch(port.notify_fd_, name, IN_OPEN | IN_CLOSE) < 0)
    ::close(std::exchange(port.notify_fd_, -1));

  if (::symlink(name, link_path.c_str()) != 0) return errnoError("cannot create link " + link_path);
  port.link_path_ = link_path;
  return port;
}

PtyPort::PtyPort(PtyPort&& other) noexcept { *this = std::move(other); }

PtyPort& PtyPort::operator=(PtyPort&& other) noexcept {
  if (this != &other) {
    close();
    master_fd_ = std::exchange(other.master_fd_, -1);
    slave_fd_ = std::exchange(other.slave_fd_, -1);
    notify_fd_ = std::exchange(other.notify_fd_, -1);
    host_opens_ = std::exchange(other.host_opens_, 0);
    link_path_ = std::move(other.link_path_);
    slave_path_ = std::move(other.slave_path_);
    other.link_path_.clear();
  }
  return *this;
}

PtyPort::~PtyPort() { close(); }

void PtyPort::close() {
  if (!link_path_.empty()) {
    // Only remove the link if it still points at our pty: another process
    // may have taken the path over since.
    char target[256];
    ssize_t n = ::readlink(link_path_.c_str(), target, sizeof target - 1);
    if (n > 0) {
      target[n] = '\0';
      if (slave_path_ == target) ::unlink(link_path_.c_str());
    }
    link_path_.clear();
  }
  if (notify_fd_ >= 0) ::close(std::exchange(notify_fd_, -1));
  host_opens_ = 0;
  if (slave_fd_ >= 0) ::close(std::exchange(slave_fd_, -1));
  if (master_fd_ >= 0) ::close(std::exchange(master_fd_, -1));
}

std::size_t PtyPort::read(std::span<std::uint8_t> out) {
  if (master_fd_ < 0 || out.empty()) return 0;
  ssize_t n = ::read(master_fd_, out.data(), out.size());
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

std::size_t PtyPort::write(std::span<const std::uint8_t> bytes) {
  if (master_fd_ < 0 || bytes.empty()) return 0;
  ssize_t n = ::write(master_fd_, bytes.data(), bytes.size());
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

bool PtyPort::hostOpen() {
  if (notify_fd_ < 0) return master_fd_ >= 0;
  alignas(inotify_event) char buf[4096];
  for (;;) {
    const ssize_t n = ::read(notify_fd_, buf, sizeof buf);
    if (n <= 0) break;
    for (ssize_t at = 0; at < n;) {
      const auto* e = reinterpret_cast<const inotify_event*>(buf + at);
      const int before = host_opens_;
      if (e->mask & IN_Q_OVERFLOW) {
        host_opens_ = std::max(host_opens_, 1);  // events lost: keep delivering
      } else if (e->mask & IN_OPEN) {
        ++host_opens_;
      } else if (e->mask & IN_CLOSE) {
        host_opens_ = std::max(0, host_opens_ - 1);
      }
      // The last host closed: what it left unread is gone, as on a real port.
      if (before > 0 && host_opens_ == 0 && slave_fd_ >= 0) ::tcflush(slave_fd_, TCIFLUSH);
      at += static_cast<ssize_t>(sizeof(inotify_event) + e->len);
    }
  }
  return host_opens_ > 0;
}

int PtyPort::hostBaud() const {
  if (slave_fd_ < 0) return 0;
  if (const int baud = termios2OutputBaud(slave_fd_); baud >= 0) return baud;
  termios tio{};
  if (::tcgetattr(slave_fd_, &tio) != 0) return 0;
  return baudFromSpeed(::cfgetospeed(&tio));
}

}  // namespace vn::sim
