// Linux termios2 (TCGETS2/TCSETS2) for PtyPort: a translation unit of its own
// because <asm/termbits.h> and <termios.h> both define struct termios.
#include <cerrno>

#include "vn/sim/pty_port.h"

#if defined(__linux__)
#include <asm/termbits.h>
#include <sys/ioctl.h>
#endif

namespace vn::sim {

#if defined(__linux__)
int termios2OutputBaud(int fd) {
  termios2 tio{};
  if (::ioctl(fd, TCGETS2, &tio) != 0) return -1;
  return static_cast<int>(tio.c_ospeed);
}

int termios2SetBaud(int fd, int baud) {
  termios2 tio{};
  if (::ioctl(fd, TCGETS2, &tio) != 0) return errno;
  tio.c_cflag &= ~static_cast<tcflag_t>(CBAUD | (CBAUD << IBSHIFT));
  tio.c_cflag |= BOTHER | (BOTHER << IBSHIFT);
  tio.c_ispeed = static_cast<speed_t>(baud);
  tio.c_ospeed = static_cast<speed_t>(baud);
  if (::ioctl(fd, TCSETS2, &tio) != 0) return errno;
  return 0;
}
#else
int termios2OutputBaud(int) { return -1; }
int termios2SetBaud(int, int) { return ENOTSUP; }
#endif

}  // namespace vn::sim
