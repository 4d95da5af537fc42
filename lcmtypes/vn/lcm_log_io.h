// A buffered reader and writer of the LCM log format: the one log reader of
// vnstack (vn-estimator --log, vn-report).
//
// lcm::LogFile reads every event with single-byte fgetc calls for the sync
// word, three callocs and a copy of the channel into a std::string; at 800 Hz
// IMU that alone cost more than the navigator (issue 5).  These read and
// write the same bytes in blocks and keep one buffer for the whole log.  The
// default block (128 KiB) is meant to stay in the L2 cache between the
// kernel's copy and the decoding / encoding (1 MiB did not fit); the
// difference was below what the loaded test machine could resolve.
//
// The format (lcm-logger's, LCM's eventlog.c): per event, big-endian
//   uint32 sync 0xEDA1DA01, int64 event number, int64 timestamp [us],
//   int32 channel length, int32 data length, the channel, the data.
// The reader behaves as the installed LCM's (1.3): bytes before a sync word
// are skipped, the log ends at a truncated event, at an invalid length
// (channel length outside 1..999, a negative data length) and at an event
// followed by neither a sync word nor the end of the file (that event is not
// returned; LCM reads the 4 bytes and seeks back, an lseek per event).  The writer numbers events from 0, as
// LCM's writer does, so both produce identical files.
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "vn/big_endian.h"
#include "vn/protocol/status.h"

namespace vn::lcmlog {

using vn::protocol::Result;
using vn::protocol::Status;

inline constexpr std::size_t kDefaultBufferBytes = 128 * 1024;
inline constexpr std::uint32_t kEventSync = 0xEDA1DA01u;
inline constexpr std::size_t kEventHeaderBytes = 4 + 8 + 8 + 4 + 4;
inline constexpr std::int32_t kMaxChannelLength = 999;  // LCM's reader refuses >= 1000
// The writer reserves the file's blocks this far ahead (fallocate, size kept).
inline constexpr std::int64_t kPreallocateBytes = 8 * 1024 * 1024;

struct LcmLogEvent {
  std::int64_t eventnum = 0;
  std::int64_t timestamp = 0;    // us (lcm-logger: receive time)
  std::string_view channel;      // valid until the next call of next()
  const std::uint8_t* data = nullptr;
  std::int32_t datalen = 0;
};

class LcmLogReader {
 public:
  // Errors: the file cannot be opened.
  static Result<std::unique_ptr<LcmLogReader>> open(const std::string& path, std::size_t buffer_bytes = kDefaultBufferBytes);
  ~LcmLogReader();
  LcmLogReader(const LcmLogReader&) = delete;
  LcmLogReader& operator=(const LcmLogReader&) = delete;

  // The next event, or nullptr at the end of the log.  The pointer and what it
  // refers to stay valid until the next call.
  const LcmLogEvent* next();
  // True when reading stopped on a read error (not the end of the file).
  bool failed() const { return failed_; }

 private:
  LcmLogReader(int fd, std::size_t buffer_bytes);
  // Makes at least `n` bytes available from begin_; false at the end of the
  // file.  Inline when they are there already (four calls per event).
  bool fill(std::size_t n) { return end_ - begin_ >= n || refill(n); }
  bool refill(std::size_t n);

  int fd_ = -1;
  std::vector<std::uint8_t> buffer_;
  std::size_t begin_ = 0, end_ = 0;
  bool eof_ = false, failed_ = false;
  LcmLogEvent event_;
};

class LcmLogWriter {
 public:
  // Creates or truncates `path`.  Errors: it cannot be opened for writing.
  static Result<std::unique_ptr<LcmLogWriter>> create(const std::string& path, std::size_t buffer_bytes = kDefaultBufferBytes);
  ~LcmLogWriter();  // flushes (a failure then is lost: call close() to see it)
  LcmLogWriter(const LcmLogWriter&) = delete;
  LcmLogWriter& operator=(const LcmLogWriter&) = delete;

  // Appends one event (event number: the count written so far).  False when
  // the channel length is outside 1..999 or a write failed.
  bool write(std::string_view channel, std::int64_t timestamp, const void* data, std::int32_t datalen) {
    std::uint8_t* p = reserve(channel, timestamp, datalen);
    if (p == nullptr) return false;
    if (datalen > 0) std::memcpy(p, data, static_cast<std::size_t>(datalen));
    commit();
    return true;
  }
  // The same without a copy: room for `datalen` bytes of data right after the
  // event's header in the buffer (encode the message there), or nullptr when
  // write() would fail.  Nothing is written until commit(); another reserve()
  // or write() drops an uncommitted event.
  //
  // The common case (room in the buffer) is inline: vn-estimator --log --out
  // writes three events per IMU sample, and the call cost a third of it.
  std::uint8_t* reserve(std::string_view channel, std::int64_t timestamp, std::int32_t datalen) {
    reserved_ = 0;
    const std::size_t total = kEventHeaderBytes + channel.size() + static_cast<std::size_t>(datalen);
    if (fd_ < 0 || failed_ || channel.empty() || channel.size() > static_cast<std::size_t>(kMaxChannelLength) ||
        datalen < 0 || buffer_.size() - used_ < total) {
      return reserveSlow(channel, timestamp, datalen);
    }
    return putHeader(channel, timestamp, datalen, total);
  }
  void commit() {
    if (reserved_ == 0) return;
    used_ += reserved_;
    reserved_ = 0;
    ++count_;
  }
  // Writes what is buffered now and keeps the file open, so a reader (or a
  // crash) sees every event committed so far; a live recorder calls it
  // periodically (vn-estimator --record: once a second).  Drops an
  // uncommitted reserve().  False when any write failed.
  bool flushNow();
  // Writes what is buffered and closes; false when any write failed.
  bool close();

 private:
  LcmLogWriter(int fd, std::size_t buffer_bytes);
  // reserve() when it may fail or must flush first.
  std::uint8_t* reserveSlow(std::string_view channel, std::int64_t timestamp, std::int32_t datalen);
  // The event's header and channel at used_ (room for `total` bytes known).
  std::uint8_t* putHeader(std::string_view channel, std::int64_t timestamp, std::int32_t datalen, std::size_t total) {
    std::uint8_t* p = buffer_.data() + used_;
    p = putBigEndian(p, kEventSync);
    p = putBigEndian(p, static_cast<std::uint64_t>(count_));
    p = putBigEndian(p, static_cast<std::uint64_t>(timestamp));
    p = putBigEndian(p, static_cast<std::uint32_t>(channel.size()));
    p = putBigEndian(p, static_cast<std::uint32_t>(datalen));
    std::memcpy(p, channel.data(), channel.size());
    reserved_ = total;
    return p + channel.size();
  }
  template <typename U>
  static std::uint8_t* putBigEndian(std::uint8_t* p, U v) {
    v = swapBigEndian(v);
    std::memcpy(p, &v, sizeof v);
    return p + sizeof v;
  }
  bool flush();
  void preallocate(std::int64_t end);

  int fd_ = -1;
  std::vector<std::uint8_t> buffer_;
  std::size_t used_ = 0;
  std::size_t reserved_ = 0;  // bytes of the reserved, uncommitted event (0: none)
  std::int64_t count_ = 0;
  std::int64_t written_ = 0;       // bytes handed to the kernel: the file's size
  std::int64_t preallocated_ = 0;  // the file's blocks reach this far (>= written_ when preallocating)
  bool preallocating_ = true;      // until fallocate fails (a pipe, a file system without it)
  bool failed_ = false;
};

}  // namespace vn::lcmlog
