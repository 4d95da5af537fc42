// A serial port (a real tty or a vn-sim pty) opened raw, exclusive and
// non-blocking (or, for a reader thread, blocking: setBlockingReads).  Every error names the path and the errno text; lost() says
// whether the port itself went away (unplugged adapter, vn-sim gone), after
// which the port must be closed and opened again.
#pragma once
#include <chrono>
#include <cstddef>
#include <atomic>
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

  // Reader-thread mode.  `wake` > 0: clears O_NONBLOCK and sets VMIN 0 and
  // VTIME to `wake` (in the tty's 0.1 s steps, rounded up, at most 25.5 s),
  // so readBlocking() sleeps inside read() itself - one system call per
  // wake-up, no poll - and returns with nothing after `wake` of silence
  // (which is how the reader notices a stop request).  `wake` 0: back to
  // non-blocking with VMIN = VTIME = 0.  The termios speed is kept.
  Status setBlockingReads(std::chrono::milliseconds wake);
  bool blockingReads() const { return blocking_; }
  // One blocking read (setBlockingReads first): what arrived, 0 after the
  // VTIME of silence.  A read that returns nothing early is looked at with a
  // zero-timeout poll: a hang-up or end of file sets lost() as read() does.
  Result<std::size_t> readBlocking(std::span<std::uint8_t> out);

  // Writes every byte, waiting (bounded by `timeout` in total) while the
  // output buffer is full.  May run on another thread than the reads (the
  // register service's commands while the reader thread reads); with
  // blocking reads each write first waits for POLLOUT, so the bound holds.
  Status write(std::span<const std::uint8_t> bytes, std::chrono::milliseconds timeout = std::chrono::milliseconds(1000));
  Status write(std::string_view text, std::chrono::milliseconds timeout = std::chrono::milliseconds(1000));

  // Drops bytes received but not yet read.
  void discardInput();

  bool isOpen() const { return fd_ >= 0; }
  bool lost() const { return lost_.load(std::memory_order_relaxed); }
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  void close();

 private:
  SerialPort(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  Status fail(const char* what, int err);
  int fd_ = -1;
  std::string path_;
  std::uint32_t baud_ = 0;
  // Set by the reader thread or the writing one: atomic.
  std::atomic<bool> lost_{false};
  bool blocking_ = false;
};

}  // namespace vn::driver
