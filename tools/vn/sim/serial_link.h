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

  // The host end: a real host's UART and tty buffers keep what the line
  // delivered until the program reads it, and lose bytes only when they
  // overflow (an overrun).  The pty's own kernel buffer is smaller (about
  // 18 KB) than a serial tty's (64 KiB flip buffer), and at --speed N the
  // line delivers N times as many bytes per wall second, so the link holds
  // what the pty refuses in a host buffer of this many bytes, sized by
  // hostBufferFor(speed), and counts what overflows it as undelivered.
  // While no host program has the port open (PtyPort::hostOpen) nothing is
  // delivered at all, as on a closed serial port: those bytes count as
  // undelivered too, and the buffer is emptied.
  static constexpr std::size_t kHostTtyBuffer = 65536;
  // kHostTtyBuffer scaled by the speed-up, so the host survives the same
  // wall-clock stall it would at real time (0.7 s at 921600 baud); as fast
  // as possible (speed 0) holds 64 times that.
  static std::size_t hostBufferFor(double speed);
  void setHostBuffer(std::size_t bytes) { host_capacity_ = bytes; }
  std::size_t hostBuffer() const { return host_capacity_; }

  std::uint64_t bytesSent() const { return bytes_sent_; }
  // Bytes the line carried that never reached the host program: its buffers
  // were full (the reader did not read in time).  A driver cannot be blamed
  // for packets these bytes belonged to.
  std::uint64_t bytesUndelivered() const { return undelivered_; }
  // Runs of undelivered bytes (each one stall of the reader).
  std::uint64_t overruns() const { return overruns_; }
  // Most bytes ever waiting in the host buffer beyond the pty's own.
  std::size_t hostBufferPeak() const { return host_peak_; }
  // The overruns so far (the first kMaxOverrunLog): when each began, in
  // simulated seconds, and the bytes it lost, so a test can tell the losses
  // inside its window from those before (nobody reading before a host opens
  // the port is an overrun too).
  struct Overrun {
    double start_s = 0;
    std::uint64_t bytes = 0;
  };
  static constexpr std::size_t kMaxOverrunLog = 4096;
  const std::vector<Overrun>& overrunLog() const { return overrun_log_; }
  std::uint64_t bytesCorrupted() const { return corrupted_; }
  std::uint64_t messagesDropped() const { return dropped_; }
  bool hostBaudMatches() const;

 private:
  std::uint8_t garble(std::uint8_t byte);
  // Hands line bytes to the host end: the pty, or the host buffer behind it.
  void deliver(std::span<const std::uint8_t> bytes, double now);
  // Moves what waits in the host buffer into the pty, as far as it takes it
  // (drops it when the host has closed the port).
  void drainHost(double now);
  // Counts `lost` bytes as undelivered, in the current overrun or a new one.
  void undeliver(std::uint64_t lost, double now);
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
  std::deque<std::uint8_t> host_;
  std::size_t host_capacity_ = kHostTtyBuffer;
  std::size_t host_peak_ = 0;
  std::uint64_t undelivered_ = 0;
  std::uint64_t overruns_ = 0;
  bool overrunning_ = false;
  std::vector<Overrun> overrun_log_;
  std::vector<std::uint8_t> drain_;
};

}  // namespace vn::sim
