// A serial port (a real tty or a vn-sim pty) opened raw, exclusive and
// non-blocking.  Every error names the path and the errno text; lost() says
// whether the port itself went away (unplugged adapter, vn-sim gone), after
// which the port must be closed and opened again.
#pragma once
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "vn/protocol/status.h"

namespace vn::driver {

using protocol::Result;
using protocol::Status;

// True when this host can set `baud`: a standard B* constant, or 128000
// (which the VN-200 accepts and termios has no constant for) through Linux's
// termios2/BOTHER.
bool termiosSupportsBaud(std::uint32_t baud);

class SerialPort {
 public:
  // Opens `path` read/write, without becoming its controlling terminal, raw
  // (8N1, no echo, no flow control) at `baud`, and exclusive: TIOCEXCL plus
  // flock(LOCK_EX | LOCK_NB), so a second driver on the same port fails at
  // once instead of stealing bytes.
  static Result<SerialPort> open(const std::string& path, std::uint32_t baud);

  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort();

  // Changes both directions' speed; pending output is sent first (TCSADRAIN)
  // so a command written at the old rate is not cut.
  Status setBaud(std::uint32_t baud);
  std::uint32_t baud() const { return baud_; }

  // Waits up to `timeout` for bytes and reads what is there (at most
  // out.size()).  0 means nothing arrived.  An error when the read failed;
  // lost() is then true if the port vanished (EIO, ENODEV, ENXIO, hang-up).
  Result<std::size_t> read(std::span<std::uint8_t> out, std::chrono::milliseconds timeout);
  // The second half of read(), for a caller that waits in its own poll()
  // on fd() together with other descriptors: `revents` is what that poll
  // reported for fd().  Reads at once (no second poll) when it says POLLIN;
  // the same errors and lost() as read().
  Result<std::size_t> readReady(std::span<std::uint8_t> out, short revents);

  // Writes every byte, waiting (bounded by `timeout` in total) while the
  // output buffer is full.
  Status write(std::span<const std::uint8_t> bytes, std::chrono::milliseconds timeout = std::chrono::milliseconds(1000));
  Status write(std::string_view text, std::chrono::milliseconds timeout = std::chrono::milliseconds(1000));

  // Drops bytes received but not yet read.
  void discardInput();

  bool isOpen() const { return fd_ >= 0; }
  bool lost() const { return lost_; }
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  void close();

 private:
  SerialPort(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  Status fail(const char* what, int err);
  int fd_ = -1;
  std::string path_;
  std::uint32_t baud_ = 0;
  bool lost_ = false;
};

}  // namespace vn::driver
