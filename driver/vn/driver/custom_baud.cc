#include "vn/driver/custom_baud.h"

#include <cerrno>

#if defined(__linux__)
#include <asm/termbits.h>
#include <sys/ioctl.h>
#endif

namespace vn::driver {

#if defined(__linux__)
bool customBaudAvailable() { return true; }

int setCustomBaud(int fd, std::uint32_t baud) {
  termios2 tio{};
  if (::ioctl(fd, TCGETS2, &tio) != 0) return errno;
  tio.c_cflag &= ~static_cast<tcflag_t>(CBAUD | (CBAUD << IBSHIFT));
  tio.c_cflag |= BOTHER | (BOTHER << IBSHIFT);
  tio.c_ispeed = baud;
  tio.c_ospeed = baud;
  // TCSETSW2: like TCSADRAIN, a command written at the old rate is not cut.
  if (::ioctl(fd, TCSETSW2, &tio) != 0) return errno;
  return 0;
}

int readCustomBaud(int fd, std::uint32_t& baud) {
  termios2 tio{};
  if (::ioctl(fd, TCGETS2, &tio) != 0) return errno;
  baud = tio.c_ospeed;
  return 0;
}
#else
bool customBaudAvailable() { return false; }
int setCustomBaud(int, std::uint32_t) { return ENOTSUP; }
int readCustomBaud(int, std::uint32_t&) { return ENOTSUP; }
#endif

}  // namespace vn::driver
