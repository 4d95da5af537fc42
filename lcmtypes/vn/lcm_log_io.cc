#include "vn/lcm_log_io.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace vn::lcmlog {
namespace {

constexpr std::uint32_t kSync = kEventSync;
constexpr std::size_t kHeaderBytes = kEventHeaderBytes;

// Big-endian fields as one load / store and a byte swap each (the header of
// every event is written and read at 800 Hz three times over).
std::uint32_t readU32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, sizeof v);
  return swapBigEndian(v);
}
std::uint64_t readU64(const std::uint8_t* p) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return swapBigEndian(v);
}

}  // namespace

// ------------------------------------------------------------------ reader
Result<std::unique_ptr<LcmLogReader>> LcmLogReader::open(const std::string& path, std::size_t buffer_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Status::Error(path + ": cannot open the LCM log for reading (" + std::strerror(errno) + ")");
#ifdef POSIX_FADV_SEQUENTIAL
  (void)::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
#endif
  return std::unique_ptr<LcmLogReader>(new LcmLogReader(fd, buffer_bytes));
}

LcmLogReader::LcmLogReader(int fd, std::size_t buffer_bytes)
    : fd_(fd), buffer_(std::max<std::size_t>(buffer_bytes, 4096)) {}

LcmLogReader::~LcmLogReader() {
  if (fd_ >= 0) ::close(fd_);
}

bool LcmLogReader::refill(std::size_t n) {
  if (begin_ > 0) {  // keep the unread tail at the front
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (buffer_.size() < n) buffer_.resize(n);  // an event larger than the buffer
  while (end_ < n && !eof_) {
    const ssize_t got = ::read(fd_, buffer_.data() + end_, buffer_.size() - end_);
    if (got < 0) {
      if (errno == EINTR) continue;
      failed_ = true;
      eof_ = true;
    } else if (got == 0) {
      eof_ = true;
    } else {
      end_ += static_cast<std::size_t>(got);
    }
  }
  return end_ - begin_ >= n;
}

const LcmLogEvent* LcmLogReader::next() {
  // Resynchronise on the sync word as LCM does (byte by byte over garbage).
  for (;;) {
    if (!fill(4)) return nullptr;
    if (readU32(buffer_.data() + begin_) == kSync) break;
    ++begin_;
  }
  if (!fill(kHeaderBytes)) return nullptr;
  const std::uint8_t* h = buffer_.data() + begin_ + 4;
  const auto eventnum = static_cast<std::int64_t>(readU64(h));
  const auto timestamp = static_cast<std::int64_t>(readU64(h + 8));
  const auto channellen = static_cast<std::int32_t>(readU32(h + 16));
  const auto datalen = static_cast<std::int32_t>(readU32(h + 20));
  if (channellen <= 0 || channellen > kMaxChannelLength || datalen < 0) return nullptr;
  const std::size_t total = kHeaderBytes + static_cast<std::size_t>(channellen) + static_cast<std::size_t>(datalen);
  if (!fill(total)) return nullptr;
  // LCM 1.3's reader accepts an event only when a sync word or the end of
  // the file follows it; anything else ends the log there.
  if (fill(total + 4) && readU32(buffer_.data() + begin_ + total) != kSync) return nullptr;
  const std::uint8_t* body = buffer_.data() + begin_ + kHeaderBytes;
  event_.eventnum = eventnum;
  event_.timestamp = timestamp;
  event_.channel = std::string_view(reinterpret_cast<const char*>(body), static_cast<std::size_t>(channellen));
  event_.data = body + channellen;
  event_.datalen = datalen;
  begin_ += total;
  return &event_;
}

// ------------------------------------------------------------------ writer
Result<std::unique_ptr<LcmLogWriter>> LcmLogWriter::create(const std::string& path, std::size_t buffer_bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) return Status::Error(path + ": cannot open the output log for writing (" + std::strerror(errno) + ")");
  return std::unique_ptr<LcmLogWriter>(new LcmLogWriter(fd, buffer_bytes));
}

LcmLogWriter::LcmLogWriter(int fd, std::size_t buffer_bytes)
    : fd_(fd), buffer_(std::max<std::size_t>(buffer_bytes, 4096)) {}

LcmLogWriter::~LcmLogWriter() { (void)close(); }

// Appending to a file whose blocks are not yet allocated costs ext4 (delayed
// allocation) a block reservation per page written, and a rename over an
// existing file (FileReplacement::commit) then makes it allocate and start
// writing back the whole file in the renaming process (auto_da_alloc).
// Blocks reserved ahead in steps (FALLOC_FL_KEEP_SIZE: the size stays the
// bytes written, so a reader never sees a zero tail) take both away; close()
// gives back what was reserved past the end.  Only an optimisation: where
// fallocate fails, the writes go on as before and report their own errors.
void LcmLogWriter::preallocate(std::int64_t end) {
  if (!preallocating_ || end <= preallocated_) return;
  const std::int64_t len = std::max(kPreallocateBytes, end - preallocated_);
  if (::fallocate(fd_, FALLOC_FL_KEEP_SIZE, preallocated_, len) != 0) {
    preallocating_ = false;
    return;
  }
  preallocated_ += len;
}

bool LcmLogWriter::flush() {
  if (used_ > 0 && !failed_) preallocate(written_ + static_cast<std::int64_t>(used_));
  std::size_t done = 0;
  while (done < used_ && !failed_) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, used_ - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      failed_ = true;
    } else {
      done += static_cast<std::size_t>(n);
      written_ += n;
    }
  }
  used_ = 0;
  return !failed_;
}

std::uint8_t* LcmLogWriter::reserveSlow(std::string_view channel, std::int64_t timestamp, std::int32_t datalen) {
  reserved_ = 0;
  if (fd_ < 0 || failed_) return nullptr;
  if (channel.empty() || channel.size() > static_cast<std::size_t>(kMaxChannelLength) || datalen < 0) return nullptr;
  const std::size_t total = kHeaderBytes + channel.size() + static_cast<std::size_t>(datalen);
  if (buffer_.size() - used_ < total) {
    if (!flush()) return nullptr;
    if (buffer_.size() < total) buffer_.resize(total);
  }
  return putHeader(channel, timestamp, datalen, total);
}

bool LcmLogWriter::flushNow() {
  reserved_ = 0;
  if (fd_ < 0) return !failed_;
  return flush();
}

bool LcmLogWriter::close() {
  if (fd_ < 0) return !failed_;
  flush();
  // ftruncate to the size it has frees the blocks fallocate reserved past it.
  if (preallocated_ > written_ && ::ftruncate(fd_, written_) != 0) failed_ = true;
  if (::close(fd_) != 0) failed_ = true;
  fd_ = -1;
  return !failed_;
}

}  // namespace vn::lcmlog
