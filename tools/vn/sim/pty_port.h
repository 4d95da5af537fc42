// The device end of a pseudo-terminal, published at a stable path (a
// symlink such as /tmp/vn200) so any serial program opens it like a real
// /dev/ttyUSB0 and configures it with termios.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "vn/protocol/status.h"

namespace vn::sim {

class PtyPort {
 public:
  // Creates the pty, puts the line discipline in raw mode (so the device
  // never reads its own output back as echo) and links `link_path` to the
  // slave device.  An existing symlink at the path is replaced; any other
  // file there is an error.
  static protocol::Result<PtyPort> open(const std::string& link_path);

  PtyPort(PtyPort&& other) noexcept;
  PtyPort& operator=(PtyPort&& other) noexcept;
  PtyPort(const PtyPort&) = delete;
  PtyPort& operator=(const PtyPort&) = delete;
  ~PtyPort();  // removes the link and closes both ends

  int fd() const { return master_fd_; }                      // for poll()
  const std::string& linkPath() const { return link_path_; }
  const std::string& slavePath() const { return slave_path_; }

  // Non-blocking.  Returns bytes read (0 if none are waiting).
  std::size_t read(std::span<std::uint8_t> out);
  // Non-blocking.  Returns bytes accepted; bytes the host side has no room
  // for are the caller's to drop, as on a real UART nobody is reading.
  std::size_t write(std::span<const std::uint8_t> bytes);

  // The baud rate the host configured on its end, in bits per second: the
  // output speed termios2 reports (so a BOTHER rate such as the VN-200's
  // 128000 reads as itself, where cfgetospeed says only BOTHER), or without
  // termios2 the cfgetospeed constant's rate (0 if it has none).  A pty carries
  // bytes at any speed; the simulator uses this to behave like a real line
  // whose two ends disagree about the baud rate.
  int hostBaud() const;

  // Whether a host program has the port open now.  A real serial port that
  // no program has open receives nothing: the bytes the device sends then
  // are lost, and a program that opens it later sees only what comes after.
  // The simulator holds the slave end open itself (so the master never sees
  // a hang-up), so it learns of the host's opens and closes from inotify on
  // the slave device; when the last host closes, what it left unread is
  // discarded.  Cheap (one non-blocking read); call it before each write.
  // Without inotify (its per-user instance limit reached) it says true.
  bool hostOpen();

  // Removes the link and the pty, as an unplugged cable does to /dev/ttyUSB0.
  void close();

 private:
  PtyPort() = default;
  int master_fd_ = -1;
  int slave_fd_ = -1;  // held open so the master never sees a hang-up between clients
  int notify_fd_ = -1;  // inotify on the slave device: the host's opens and closes
  int host_opens_ = 0;  // host file descriptors open on the slave now
  std::string link_path_;
  std::string slave_path_;
};

// Linux termios2 on `fd`: the output speed in bits per second (-1 when
// TCGETS2 fails or the host has no termios2), and setting both directions to
// any rate with BOTHER (0 or the errno), as a host does for 128000 baud.
int termios2OutputBaud(int fd);
int termios2SetBaud(int fd, int baud);

// termios speed constant <-> bits per second; 0 / B0 when not expressible.
int baudFromSpeed(unsigned speed);
unsigned speedFromBaud(int baud);

}  // namespace vn::sim
