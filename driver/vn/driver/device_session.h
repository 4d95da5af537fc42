// The ASCII conversation with a VN-200 over a SerialPort: one command at a
// time, each answered (bounded wait, retries) by its echo or $VNERR while
// async output keeps flowing past; autobaud; baud switch; identity; writing
// and verifying the binary output registers 75-77.
//
// Messages that are not the awaited response (binary packets, async ASCII,
// NMEA) are handed to the on_message callback, so streaming data is never
// lost while a register request is in flight.
//
// Two ways to run it.  One thread (start-up): a command reads the port
// itself until its response.  Reader mode (streaming, startReaderMode): one
// thread, the reader, sleeps in readBlocking() inside pumpBlocking() and
// parses; commands sent from another thread write their line and wait on a
// condition variable until the reader has parsed the response and handed it
// over, while every other message keeps going to the handler - a waiting
// request never stalls the stream.  In reader mode the handlers run with
// mutex() held; whoever shares state with them takes mutex() too.
#pragma once
#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vn/driver/serial_port.h"
#include "vn/protocol/ascii_command.h"
#include "vn/protocol/binary_output_config.h"
#include "vn/protocol/stream_parser.h"

namespace vn::driver {

struct SessionOptions {
  // How long one attempt waits for the response.  The VN-200 answers within
  // a few ms; a Write Settings takes ~500 ms (manual 5.1.3).  Default 300 ms.
  std::chrono::milliseconds response_timeout{300};
  // Further attempts after a timeout (not after $VNERR).  Default 2.
  int retries = 2;
  // How long each baud rate is tried during autobaud.  Default 250 ms.
  std::chrono::milliseconds autobaud_timeout{250};
  // Serial port of the device the host is wired to (1 or 2): the AsyncMode
  // written to registers 75-77 and the port whose bandwidth is checked.
  int device_port = 1;
};

// The outcome of one command.
struct Exchange {
  enum class Outcome : std::uint8_t { kOk, kDeviceError, kTimeout, kLinkLost, kBadResponse, kInvalid };
  Outcome outcome = Outcome::kTimeout;
  std::uint8_t error_number = 0;        // kDeviceError: the $VNERR code
  std::string response;                 // between '$' and '*', e.g. "VNRRG,05,115200"
  std::vector<std::string> values;      // RRG/WRG: the register's fields as text
  std::int64_t sent_utime = 0;          // host time of the last attempt's write [us], 0 if never sent
  int attempts = 0;
  std::string message;                  // what happened, for logs and replies
  bool ok() const { return outcome == Outcome::kOk; }
};

struct DeviceIdentity {
  std::string model;              // register 1
  std::int32_t hardware_revision = 0;  // register 2
  std::string serial_number;      // register 3
  std::string firmware;           // register 4, "2.0.0.1"
};

// One Binary Output Register to write: which of 75-77 and what.
struct OutputRequest {
  std::uint8_t register_id = 75;
  protocol::binary::BinaryOutputConfig config;
};

std::int64_t hostMicros();

class DeviceSession {
 public:
  using MessageHandler = std::function<void(const protocol::Message&)>;

  DeviceSession(SerialPort port, SessionOptions options = {});

  void setMessageHandler(MessageHandler handler) { on_message_ = std::move(handler); }
  // Every chunk of bytes read from the port, before parsing (raw captures).
  using RawHandler = std::function<void(std::span<const std::uint8_t>)>;
  void setRawHandler(RawHandler handler) { on_raw_ = std::move(handler); }

  // Sends `command` and waits for its response, retrying after a timeout.
  // `timeout` 0 uses options().response_timeout.
  Exchange command(const protocol::ascii::Command& command, std::chrono::milliseconds timeout = {},
                   int retries = -1);
  // `body` is the text between '$' and '*' ("VNRRG,5"); the checksum is added.
  Exchange raw(std::string_view body, std::chrono::milliseconds timeout = {}, int retries = -1);

  Exchange readRegister(std::uint8_t id);
  Exchange writeRegister(std::uint8_t id, const std::vector<std::string>& values);

  // Finds the device's baud: the port's current rate first, then `first`,
  // then every other accepted rate, each probed with $VNRRG,01*XX.  Leaves
  // the port at the rate that answered.
  Result<std::uint32_t> autobaud(std::uint32_t first);
  // WRG 5 (the device answers at the old rate, then switches), then the
  // local termios, then RRG 5 at the new rate must read back `baud`.
  Status switchBaud(std::uint32_t baud);
  // After a successful WRG 5 sent by someone else: follow the device.
  Status followBaud(std::uint32_t baud);

  Result<DeviceIdentity> readIdentity();
  Status pauseAsync();   // $VNASY,0
  Status resumeAsync();  // $VNASY,1

  // Refuses (naming the minimum baud) a set of outputs the current baud
  // cannot carry, then writes each register and reads it back; the read-back
  // must equal what was written.
  Status writeOutputs(std::span<const OutputRequest> outputs);

  // Reads whatever arrived (up to `timeout`) and hands every message to the
  // handler (one thread; the streaming loop uses pumpBlocking).  Error when
  // the port was lost.
  Status pump(std::chrono::milliseconds timeout);

  // Reader mode: blocking reads that wake at least every `wake` with
  // nothing (SerialPort::setBlockingReads), command responses handed over
  // from the reader.  Call before the reader thread starts.
  Status startReaderMode(std::chrono::milliseconds wake);
  // After the reader thread was joined: back to one thread, non-blocking.
  void stopReaderMode();
  bool readerMode() const { return reader_mode_; }
  // The reader thread's step: one blocking read (returns after `wake` with
  // nothing), then every message to the handlers - or to a waiting command -
  // with mutex() held.  An error when the port was lost; a waiting command
  // then ends as kLinkLost.
  Status pumpBlocking();
  // Held by pumpBlocking while it parses and hands over one read; see above.
  std::mutex& mutex() { return sync_->mutex; }

  SerialPort& port() { return port_; }
  const protocol::StreamParser& parser() const { return parser_; }
  const SessionOptions& options() const { return options_; }
  std::uint64_t deviceErrors() const { return device_errors_; }
  // Host time of the newest intact message [us], 0 if none yet.  In reader
  // mode (like parser() and deviceErrors()) read it with mutex() held.
  std::int64_t lastMessageUtime() const { return last_message_utime_; }

 private:
  Exchange exchangeLine(std::string_view line, const protocol::ascii::Command* expect, std::string_view body,
                        std::chrono::milliseconds timeout, int retries);
  // Reads until a response matching `expect` (or any $VNERR) arrives, or the deadline.
  bool awaitResponse(const protocol::ascii::Command* expect, std::string_view expect_header,
                     std::chrono::steady_clock::time_point deadline, Exchange& out);
  // Hands the `n` bytes read into buffer_ to the raw and message handlers
  // (in reader mode: a response a command waits for to that command; true then).
  bool deliver(std::size_t n);
  // When `m` is the response to `expect` (or a $VNERR), fills `out` and
  // returns true: the message is consumed.
  bool takeResponse(const protocol::Message& m, const protocol::ascii::Command* expect,
                    std::string_view expect_header, Exchange& out);

  // What a command sent in reader mode waits for; guarded by sync_->mutex.
  struct Awaited {
    const protocol::ascii::Command* expect = nullptr;
    std::string_view header;
    Exchange* out = nullptr;
    bool done = false;
  };
  struct Sync {
    std::mutex mutex;
    std::condition_variable answered;
    std::optional<Awaited> awaited;
    bool lost = false;  // the reader's read failed
    std::string lost_message;
  };

  SerialPort port_;
  SessionOptions options_;
  protocol::StreamParser parser_;
  MessageHandler on_message_;
  RawHandler on_raw_;
  std::array<std::uint8_t, 4096> buffer_{};
  std::uint64_t device_errors_ = 0;
  std::int64_t last_message_utime_ = 0;
  bool reader_mode_ = false;
  // Behind a pointer: the session stays movable.
  std::unique_ptr<Sync> sync_ = std::make_unique<Sync>();
};

std::string_view outcomeName(Exchange::Outcome outcome);

}  // namespace vn::driver
