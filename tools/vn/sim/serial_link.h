// One serial port of the virtual device as the host sees it: the pty, the
// line rate of the port's baud register, and the device's output buffer.
// Bytes leave no faster than baud/10 per simulated second; a baud change
// takes effect only after the bytes queued before it (the reply to the
// $VNWRG,05) have left, as the manual says.  When the host's termios speed
// differs from the device's baud, every byte in both directions arrives as
// garbage, as on a real line, so a host must find the rate by itself.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vn/sim/baud_pacer.h"
#include "vn/sim/pty_port.h"

namespace vn::sim {

class SerialLink {
 public:
  // The device's 2048-character output buffer (manual 3.7, Output Buffer
  // Overflow): a message that does not fit behind what is waiting is
  // dropped.  A message longer than the buffer (a RawMeas packet with many
  // satellites) still goes out when the buffer is empty.
  static constexpr std::size_t kQueueCapacity = 2048;

  SerialLink(PtyPort port, int baud);

  PtyPort& pty() { return port_; }
  int baud() const { return baud_; }

  // Queues a whole message, or drops it (returns false) when it does not fit.
  // Ports whose configured outputs exceed their baud therefore lose whole
  // messages, never parts of them.
  bool send(std::span<const std::uint8_t> bytes);
  bool send(std::string_view text);
  // Switch to `baud` once everything queued so far has been sent.
  void switchBaudAfterQueued(int baud);
  // Drops queued output (reset: the device's buffers do not survive it).
  void clearOutput();

  // Moves bytes to the pty as the line rate allows at simulated time `now`.
  void flush(double now);
  // Host bytes that arrived, garbled if the host's baud is wrong.
  std::size_t receive(std::span<std::uint8_t> out);

  // Line faults for robustness tests: each byte sent is, with probability
  // `rate` each, flipped in one bit, dropped, or sent twice.
  void setCorruption(double rate, std::uint64_t seed);

  std::uint64_t bytesSent() const { return bytes_sent_; }
  std::uint64_t bytesCorrupted() const { return corrupted_; }
  std::uint64_t messagesDropped() const { return dropped_; }
  bool hostBaudMatches() const;

 private:
  std::uint8_t garble(std::uint8_t byte);
  // Switches the baud once the bytes queued before the request have left.
  bool applyPendingBaud();

  PtyPort port_;
  int baud_;
  BaudPacer pacer_;
  std::deque<std::uint8_t> queue_;
  std::optional<std::pair<std::uint64_t, int>> pending_baud_;  // (sent-byte count to reach, new baud)
  std::uint64_t bytes_queued_ = 0;
  std::uint64_t bytes_sent_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint32_t noise_ = 0x9E3779B9u;
  double corrupt_rate_ = 0.0;
  std::uint64_t fault_state_ = 0;
  std::uint64_t corrupted_ = 0;
  std::vector<std::uint8_t> faulty_;
  std::vector<std::uint8_t> chunk_;
};

}  // namespace vn::sim
