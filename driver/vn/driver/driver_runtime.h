// vn-driver's connection state machine, in the library so it is tested
// without the program:
//
//   DISCONNECTED --open--> CONNECTING --startDevice--> CONFIGURING --> STREAMING
//        ^                     |  (autobaud, identity, outputs verified)   |
//        +---- back-off -------+---- port lost / stall / reset seen -------+
//
// - A port that cannot be opened, or a start-up that fails, waits a back-off
//   (250 ms doubling up to DriverConfig::max_backoff_ms) before the next try;
//   a start-up that keeps failing at the longest back-off gives the port back,
//   so a replaced device is found afresh.  Success resets the back-off.  The
//   log sees the first failure, a changed reason, one line per
//   retry_log_interval and the recovery, not every try (retry_log.h).
// - While streaming: every binary packet is decoded and published (one
//   message per channel, docs/channels.md) with time.host_time_us mapped
//   through the filtered clock offset (clock_offset.h); register requests are
//   served one at a time; STATUS goes out every status_period and on every
//   link-state change.  Two threads: a reader thread sleeps in read() on the
//   port (blocking, VTIME wake-up every reader_wake; no poll) and parses,
//   decodes, gates, builds and publishes every packet of a read before
//   sleeping again - one system call per wake-up, nothing allocated; the
//   thread that called run() waits in Transport::poll for register requests,
//   writes their commands and waits for the answers the reader hands over
//   (the stream goes on meanwhile), publishes STATUS and watches for loss,
//   stall and reset.  Publishing is serialised (the session's mutex), so a
//   Transport never sees two publish() calls at once.
// - Leaves STREAMING when the port is lost (-> reconnect), when no intact
//   message came for stall_timeout_ms (-> STALLED, reconfigure) and when
//   async ASCII output reappears (a device reset or factory restore: the
//   driver had turned it off) (-> reconfigure).
//
// The runtime never touches LCM: it encodes every message and hands the bytes
// to a Transport, which main() wires to LCM and tests to a recorder.
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <span>
#include <string>

#include "vn/driver/clock_offset.h"
#include "vn/driver/driver_config.h"
#include "vn/protocol/status.h"
#include "vn/reg_request_t.hpp"
#include "vn/status_t.hpp"

namespace vn::driver {

// Where the runtime's messages go and its requests come from.
class Transport {
 public:
  virtual ~Transport() = default;
  // Publishes one encoded LCM message; false when it could not.  Called
  // from the reader thread (data) and from run()'s thread (STATUS, replies),
  // never both at once.
  virtual bool publish(const std::string& channel, std::span<const std::uint8_t> bytes) = 0;
  // Waits at most `timeout` for incoming register requests and hands each to
  // DriverRuntime::submit (with LCM: lcm.handleTimeout).  0: only what is
  // there.  Only ever called from run()'s thread.
  virtual void poll(std::chrono::milliseconds timeout) = 0;
};

// Reconnect waits: `initial`, doubling each time up to `max`.
class Backoff {
 public:
  Backoff(std::chrono::milliseconds initial, std::chrono::milliseconds max);
  // The wait to use now; the following one is twice as long (up to max).
  std::chrono::milliseconds next();
  // The wait next() would return.
  std::chrono::milliseconds current() const { return current_; }
  bool atMax() const { return current_ >= max_; }
  void reset() { current_ = initial_; }

 private:
  std::chrono::milliseconds initial_, max_, current_;
};

enum class EventLevel { kInfo, kWarn };

struct DriverRuntimeOptions {
  // Port, baud, prefix, outputs and timeouts (driver_config.h).
  DriverConfig config;
  // Accept register writes and state-changing commands.  Default false.
  bool allow_writes = false;
  // Every byte read from the port, in order, is appended here (a raw
  // capture for `vn-driver --decode`).  Not owned; null: none.
  std::ostream* raw_log = nullptr;
  // STATUS period.  Default 1 s.
  std::chrono::milliseconds status_period{1000};
  // First reconnect wait (then doubled up to config.max_backoff_ms).  Default 250 ms.
  std::chrono::milliseconds initial_backoff{250};
  // Host<->device clock-offset filter for time.host_time_us.
  ClockOffsetOptions clock;
  // <prefix>_TIME for every packet with a time field (true), or only for a
  // packet that makes no IMU/GNSS/INS message (false): the same time block
  // is already in each data message, and at 800 Hz the extra message per
  // packet doubled the publishing cost.  Default false.
  bool time_for_every_packet = false;
  // While streaming the reader thread sleeps in read() at most this long
  // with nothing (the tty's VTIME, 0.1 s steps): how soon it sees a stop or
  // reconfiguration on a silent line.  Default 100 ms.
  std::chrono::milliseconds reader_wake{100};
  // What happened, for the caller's log: kWarn for errors (a lost link, a
  // stall, a reset seen; connection failures as RetryLog lets through:
  // retry_log.h), kInfo for the rest (configured, connected again).  The
  // last error is also in status().last_error, every time.  Empty: nothing.
  std::function<void(EventLevel, const std::string&)> on_event;
  // A connection failure that lasts is logged again once per this interval
  // (and whenever its reason changes).  Default 60 s.
  std::chrono::milliseconds retry_log_interval{60'000};
};

class DriverRuntime {
 public:
  // Checks the configuration first: outputs valid (outputRequests) and
  // carried by the baud - the error names the minimum baud that would.
  static Result<DriverRuntime> create(DriverRuntimeOptions options, Transport& transport);

  DriverRuntime(DriverRuntime&&) noexcept;
  DriverRuntime& operator=(DriverRuntime&&) noexcept;
  ~DriverRuntime();

  // <prefix>_REG_REQ: the channel main() subscribes to and feeds submit().
  const std::string& requestChannel() const;
  // <prefix>_STATUS, _REG_REPLY, and the data channel of each message.
  const std::string& statusChannel() const;
  const std::string& replyChannel() const;

  // A register request from the bus: queued and answered on REG_REPLY when
  // served (at once, refused, when the queue is full).  Call it from run()'s
  // thread, i.e. from Transport::poll, as LCM's handler does.
  void submit(const vn::reg_request_t& request);

  // Runs the state machine until `stop` reads true (checked at least every
  // 20 ms; the reader thread then ends within reader_wake), then publishes a
  // last DISCONNECTED status.
  void run(const std::atomic<bool>& stop);

  // The status as last published.
  const vn::status_t& status() const;

 private:
  struct State;
  explicit DriverRuntime(std::unique_ptr<State> state);
  std::unique_ptr<State> s_;
};

}  // namespace vn::driver
