// The wire of a serial port: one start bit, eight data bits and one stop bit,
// so a line at `baud` carries baud/10 bytes a second and never more.
#pragma once

#include <cstddef>

namespace vn::sim {

class BaudPacer {
 public:
  // `lookahead_s` is how far ahead of the clock bytes may be handed to the OS
  // (its buffer); a real UART has a FIFO of a few bytes, a pty a few KiB.
  explicit BaudPacer(int baud, double lookahead_s = 0.002);

  void setBaud(int baud);
  int baud() const { return baud_; }
  double byteTime() const { return 10.0 / baud_; }

  // Bytes that may be sent at time `now` (seconds on any monotonic clock,
  // simulated or real) without exceeding the line rate.
  std::size_t allowance(double now) const;
  // Records `bytes` handed to the line at `now`; `backlog` says whether more
  // bytes were left waiting.  A waiting byte keeps the line busy, so the time
  // until the next call counts as sending time even if the caller wakes late;
  // an empty queue lets the line go idle.
  void consume(double now, std::size_t bytes, bool backlog = false);
  // When the line will have sent everything handed to it so far.
  double busyUntil() const { return free_at_; }

 private:
  int baud_;
  double lookahead_;
  double free_at_ = 0.0;
  bool backlog_ = false;
};

}  // namespace vn::sim
