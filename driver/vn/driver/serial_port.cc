#include "vn/driver/serial_port.h"

#include "vn/driver/custom_baud.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <cstring>
#include <utility>

namespace vn::driver {
namespace {

speed_t speedConstant(std::uint32_t baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return B0;
  }
}

// Errors after which the device file is gone rather than busy.
bool meansLost(int err) { return err == EIO || err == ENODEV || err == ENXIO || err == EBADF; }

}  // namespace

bool termiosSupportsBaud(std::uint32_t baud) {
  if (speedConstant(baud) != B0) return true;
  // Register 5's one rate without a B* constant: termios2 (custom_baud.h).
  return baud == 128000 && customBaudAvailable();
}

Result<SerialPort> SerialPort::open(const std::string& path, std::uint32_t baud) {
  if (!termiosSupportsBaud(baud))
    return Status::Error(path + ": baud " + std::to_string(baud) +
                         " cannot be set on this host; use 9600, 19200, 38400, 57600, 115200, 128000, 230400, "
                         "460800 or 921600");
  int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Status::Error("cannot open " + path + ": " + std::strerror(errno));
  SerialPort port(fd, path);
  if (::ioctl(fd, TIOCEXCL) != 0) return port.fail("cannot make it exclusive (TIOCEXCL)", errno);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    int err = errno;
    if (err == EWOULDBLOCK) return Status::Error(path + " is in use by another process (flock); stop it first");
    return port.fail("cannot lock it (flock)", err);
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) return port.fail("is not a serial port (tcgetattr)", errno);
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) return port.fail("cannot set raw mode (tcsetattr)", errno);
  if (Status s = port.setBaud(baud); !s) return s;
  port.discardInput();
  return port;
}

SerialPort::SerialPort(SerialPort&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      path_(std::move(other.path_)),
      baud_(other.baud_),
      lost_(other.lost_.load()),
      blocking_(other.blocking_) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
    baud_ = other.baud_;
    lost_ = other.lost_.load();
    blocking_ = other.blocking_;
  }
  return *this;
}

SerialPort::~SerialPort() { close(); }

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);  // also releases the flock
  fd_ = -1;
}

Status SerialPort::fail(const char* what, int err) {
  if (meansLost(err)) lost_ = true;
  return Status::Error(path_ + ": " + what + ": " + std::strerror(err));
}

Status SerialPort::setBaud(std::uint32_t baud) {
  if (!termiosSupportsBaud(baud))
    return Status::Error(path_ + ": baud " + std::to_string(baud) +
                         " cannot be set on this host; use one of register 5's rates (9600-921600)");
  const speed_t speed = speedConstant(baud);
  if (speed == B0) {
    if (int err = setCustomBaud(fd_, baud); err != 0) return fail("cannot set the baud rate (TCSETSW2)", err);
    baud_ = baud;
    return Status::Ok();
  }
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) return fail("tcgetattr", errno);
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  if (::tcsetattr(fd_, TCSADRAIN, &tio) != 0) return fail("cannot set the baud rate (tcsetattr)", errno);
  baud_ = baud;
  return Status::Ok();
}

Result<std::size_t> SerialPort::read(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) {
  if (fd_ < 0) return Status::Error(path_ + ": port is closed");
  pollfd p{fd_, POLLIN, 0};
  int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready < 0) {
    if (errno == EINTR) return std::size_t{0};
    return fail("poll", errno);
  }
  if (ready == 0) return std::size_t{0};
  return readReady(out, p.revents);
}

Result<std::size_t> SerialPort::readReady(std::span<std::uint8_t> out, short revents) {
  if (fd_ < 0) return Status::Error(path_ + ": port is closed");
  if (revents == 0) return std::size_t{0};
  if ((revents & (POLLERR | POLLNVAL)) != 0 || ((revents & POLLHUP) != 0 && (revents & POLLIN) == 0)) {
    lost_ = true;
    return Status::Error(path_ + ": the port hung up (device unplugged or its other end closed)");
  }
  ssize_t n = ::read(fd_, out.data(), out.size());
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return std::size_t{0};
    return fail("read", errno);
  }
  if (n == 0) {  // readable yet nothing: end of file, the other end is gone
    lost_ = true;
    return Status::Error(path_ + ": end of file (device unplugged or its other end closed)");
  }
  return static_cast<std::size_t>(n);
}

Status SerialPort::setBlockingReads(std::chrono::milliseconds wake) {
  if (fd_ < 0) return Status::Error(path_ + ": port is closed");
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) return fail("tcgetattr", errno);
  const long tenths = wake.count() <= 0 ? 0 : std::min<long>(255, (static_cast<long>(wake.count()) + 99) / 100);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = static_cast<cc_t>(tenths);
  // TCSANOW: no output to wait for; the speed fields are what tcgetattr read.
  if (::tcsetattr(fd_, TCSANOW, &tio) != 0) return fail("cannot set VMIN/VTIME (tcsetattr)", errno);
  const int flags = ::fcntl(fd_, F_GETFL);
  if (flags < 0) return fail("fcntl(F_GETFL)", errno);
  const int wanted = tenths > 0 ? (flags & ~O_NONBLOCK) : (flags | O_NONBLOCK);
  if (wanted != flags && ::fcntl(fd_, F_SETFL, wanted) != 0) return fail("fcntl(F_SETFL)", errno);
  blocking_ = tenths > 0;
  return Status::Ok();
}

Result<std::size_t> SerialPort::readBlocking(std::span<std::uint8_t> out) {
  if (fd_ < 0) return Status::Error(path_ + ": port is closed");
  const ssize_t n = ::read(fd_, out.data(), out.size());
  if (n > 0) return static_cast<std::size_t>(n);
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return std::size_t{0};
    return fail("read", errno);
  }
  // Nothing: VTIME passed in silence, or the line hung up (a hung-up tty
  // reads 0 at once, every time).  Only here, never per packet, one poll
  // tells them apart.
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, 0) < 0) return errno == EINTR ? Result<std::size_t>(std::size_t{0}) : fail("poll", errno);
  if ((p.revents & (POLLERR | POLLNVAL | POLLHUP)) != 0) {
    lost_ = true;
    return Status::Error(path_ + ": the port hung up (device unplugged or its other end closed)");
  }
  return std::size_t{0};
}

Status SerialPort::write(std::span<const std::uint8_t> bytes, std::chrono::milliseconds timeout) {
  if (fd_ < 0) return Status::Error(path_ + ": port is closed");
  auto deadline = std::chrono::steady_clock::now() + timeout;
  std::size_t done = 0;
  while (done < bytes.size()) {
    if (blocking_) {
      // The descriptor blocks (reader-thread mode): write only once there is
      // room, so a device that stops reading cannot hold this thread past the deadline.
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      pollfd p{fd_, POLLOUT, 0};
      const int ready = ::poll(&p, 1, static_cast<int>(std::max<long>(0, left.count())));
      if (ready < 0 && errno != EINTR) return fail("poll", errno);
      if ((p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
        lost_ = true;
        return Status::Error(path_ + ": the port hung up while writing");
      }
      if (ready <= 0) {
        if (left.count() <= 0)
          return Status::Error(path_ + ": write timed out with " + std::to_string(bytes.size() - done) +
                               " bytes unsent (output buffer full; is the device reading?)");
        continue;
      }
    }
    ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) return fail("write", errno);
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0)
      return Status::Error(path_ + ": write timed out with " + std::to_string(bytes.size() - done) +
                           " bytes unsent (output buffer full; is the device reading?)");
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) < 0 && errno != EINTR) return fail("poll", errno);
    if ((p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
      lost_ = true;
      return Status::Error(path_ + ": the port hung up while writing");
    }
  }
  return Status::Ok();
}

Status SerialPort::write(std::string_view text, std::chrono::milliseconds timeout) {
  return write(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), timeout);
}

void SerialPort::discardInput() {
  if (fd_ >= 0) ::tcflush(fd_, TCIFLUSH);
}

}  // namespace vn::driver
