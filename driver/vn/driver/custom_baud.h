// Baud rates without a termios B* constant (the VN-200's 128000) through
// Linux's termios2 with BOTHER (TCGETS2/TCSETS2).  A separate translation
// unit because <asm/termbits.h> and <termios.h> both define struct termios.
#pragma once
#include <cstdint>

namespace vn::driver {

// True when this host can set any rate (Linux: termios2).
bool customBaudAvailable();
// Sets both directions of `fd` to `baud` (BOTHER), waiting for pending
// output first; 0 or the errno.
int setCustomBaud(int fd, std::uint32_t baud);
// The output rate `fd` is set to, as termios2 reports it; 0 or the errno.
int readCustomBaud(int fd, std::uint32_t& baud);

}  // namespace vn::driver
