// The buffered LCM log reader/writer against LCM's own lcm::LogFile: the
// same events read from what LCM writes (also across garbage and a truncated
// tail), and byte-identical files written.
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <fcntl.h>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include "vn/lcm_log_io.h"

namespace {

struct Ev {
  std::string channel;
  std::int64_t timestamp = 0;
  std::vector<std::uint8_t> data;
};

std::string tempPath(const std::string& name) {
  return "/tmp/vn_lcm_log_io_" + std::to_string(::getpid()) + "_" + name + ".lcm";
}

std::vector<Ev> sampleEvents() {
  std::vector<Ev> evs;
  for (int i = 0; i < 3000; ++i) {
    Ev e;
    e.channel = i % 7 == 0 ? "VN200_GNSS" : (i % 13 == 0 ? std::string(999, 'C') : "VN200_IMU");
    e.timestamp = 1'700'000'000'000'000 + i * 1250;
    // Sizes from empty to beyond a small reader buffer; bytes that contain the sync word too.
    e.data.resize(static_cast<std::size_t>(i % 5 == 0 ? 0 : (i * 37) % 9000));
    for (std::size_t k = 0; k < e.data.size(); ++k) e.data[k] = static_cast<std::uint8_t>((k * 31 + i) & 0xFF);
    if (e.data.size() > 8) {
      const std::uint8_t sync[4] = {0xED, 0xA1, 0xDA, 0x01};
      std::copy(sync, sync + 4, e.data.begin() + 4);
    }
    evs.push_back(std::move(e));
  }
  return evs;
}

void writeWithLcm(const std::string& path, const std::vector<Ev>& evs) {
  lcm::LogFile log(path, "w");
  ASSERT_TRUE(log.good());
  for (const Ev& e : evs) {
    lcm::LogEvent le;
    le.eventnum = 12345;  // LCM renumbers
    le.timestamp = e.timestamp;
    le.channel = e.channel;
    le.datalen = static_cast<std::int32_t>(e.data.size());
    le.data = const_cast<std::uint8_t*>(e.data.data());
    ASSERT_EQ(log.writeEvent(&le), 0);
  }
}

std::vector<Ev> readWithLcm(const std::string& path) {
  std::vector<Ev> evs;
  lcm::LogFile log(path, "r");
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    const auto* d = static_cast<const std::uint8_t*>(e->data);
    evs.push_back(Ev{e->channel, e->timestamp, std::vector<std::uint8_t>(d, d + e->datalen)});
  }
  return evs;
}

std::vector<Ev> readWithReader(const std::string& path, std::size_t buffer) {
  std::vector<Ev> evs;
  auto reader = vn::lcmlog::LcmLogReader::open(path, buffer);
  EXPECT_TRUE(reader.ok()) << reader.message();
  if (!reader.ok()) return evs;
  while (const vn::lcmlog::LcmLogEvent* e = (*reader)->next()) {
    evs.push_back(Ev{std::string(e->channel), e->timestamp, std::vector<std::uint8_t>(e->data, e->data + e->datalen)});
  }
  EXPECT_FALSE((*reader)->failed());
  return evs;
}

std::vector<char> bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(f), {});
}

void expectSame(const std::vector<Ev>& a, const std::vector<Ev>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].channel, b[i].channel) << i;
    ASSERT_EQ(a[i].timestamp, b[i].timestamp) << i;
    ASSERT_EQ(a[i].data, b[i].data) << i;
  }
}

TEST(LcmLogIo, ReadsWhatLcmWritesAsLcmReadsIt) {
  const auto evs = sampleEvents();
  const std::string path = tempPath("read");
  writeWithLcm(path, evs);
  const auto by_lcm = readWithLcm(path);
  expectSame(by_lcm, evs);
  expectSame(readWithReader(path, 1 << 20), by_lcm);
  expectSame(readWithReader(path, 4096), by_lcm);  // events larger than the buffer
  std::remove(path.c_str());
}

TEST(LcmLogIo, WritesTheBytesLcmWrites) {
  const auto evs = sampleEvents();
  const std::string by_lcm = tempPath("lcm"), by_writer = tempPath("writer");
  writeWithLcm(by_lcm, evs);
  {
    auto w = vn::lcmlog::LcmLogWriter::create(by_writer, 8192);
    ASSERT_TRUE(w.ok()) << w.message();
    for (const Ev& e : evs) {
      ASSERT_TRUE((*w)->write(e.channel, e.timestamp, e.data.data(), static_cast<std::int32_t>(e.data.size())));
    }
    EXPECT_TRUE((*w)->close());
  }
  const auto a = bytes(by_lcm), b = bytes(by_writer);
  EXPECT_GT(a.size(), 1000000u);
  EXPECT_TRUE(a == b) << "sizes " << a.size() << " / " << b.size();
  std::remove(by_lcm.c_str());
  std::remove(by_writer.c_str());
}

void writeBytes(const std::string& path, const std::vector<char>& d) {
  std::ofstream f(path, std::ios::binary);
  f.write(d.data(), static_cast<std::streamsize>(d.size()));
}

// LCM 1.3 (eventlog.c): bytes before a sync word are skipped; an event must be
// followed by a sync word or the end of the file, else it and the rest are
// dropped; a truncated event ends the log.
TEST(LcmLogIo, GarbageAndTruncationEndTheLogWhereLcmEndsIt) {
  auto evs = sampleEvents();
  evs.resize(50);
  const std::string clean = tempPath("clean"), front = tempPath("front"), middle = tempPath("middle");
  writeWithLcm(clean, evs);
  const auto b = bytes(clean);
  const char junk[] = {'\x12', '\xED', '\xA1', '\x00', '\x55'};
  // Garbage in front, the last event cut short.
  std::vector<char> d(junk, junk + 5);
  d.insert(d.end(), b.begin(), b.end() - 3);
  writeBytes(front, d);
  const auto lcm_front = readWithLcm(front);
  EXPECT_EQ(lcm_front.size(), evs.size() - 1);
  expectSame(readWithReader(front, 4096), lcm_front);
  // Garbage right after the first event.
  const auto first_len = static_cast<std::ptrdiff_t>(4 + 8 + 8 + 4 + 4 + evs[0].channel.size() + evs[0].data.size());
  std::vector<char> m(b.begin(), b.begin() + first_len);
  m.insert(m.end(), junk, junk + 5);
  m.insert(m.end(), b.begin() + first_len, b.end());
  writeBytes(middle, m);
  const auto lcm_middle = readWithLcm(middle);
  EXPECT_EQ(lcm_middle.size(), 0u);
  expectSame(readWithReader(middle, 4096), lcm_middle);
  for (const auto& p : {clean, front, middle}) std::remove(p.c_str());
}

// A record damaged as a full disk or a killed writer damages it -- a stdio
// block (4 KiB) lost, the file cut anywhere, bytes changed, a span missing --
// read by both readers with reader buffers from 4 KiB to 100 KiB: the same
// events every time.  (Searching the disagreement seen once in
// EstimatorProcess.LiveBehindDriver...: none of these finds one.)
TEST(LcmLogIo, DamagedRecordsEndWhereLcmEndsThem) {
  std::mt19937 rng(7);
  std::vector<Ev> evs;
  for (int i = 0; i < 800; ++i) {
    Ev e;
    e.channel = i % 2 ? "INS_STATE" : "VN200_IMU";  // the record's two sizes
    e.timestamp = i;
    e.data.resize(i % 2 ? 606 : 180 + static_cast<std::size_t>(i % 3));
    for (auto& x : e.data) x = static_cast<std::uint8_t>(rng());
    evs.push_back(std::move(e));
  }
  const std::string clean = tempPath("damage_clean"), bad = tempPath("damage");
  writeWithLcm(clean, evs);
  const auto b = bytes(clean);
  int compared = 0, shorter = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<char> d = b;
    switch (trial % 4) {
      case 0: {  // a lost 4 KiB stdio block
        const std::size_t at = (rng() % (d.size() / 4096)) * 4096;
        d.erase(d.begin() + static_cast<std::ptrdiff_t>(at),
                d.begin() + static_cast<std::ptrdiff_t>(std::min(d.size(), at + 4096)));
        break;
      }
      case 1:  // cut anywhere
        d.resize(rng() % d.size());
        break;
      case 2:  // three bytes changed
        for (int k = 0; k < 3; ++k) d[rng() % d.size()] = static_cast<char>(rng());
        break;
      default: {  // a span of up to 5000 bytes missing
        const std::size_t at = rng() % d.size(), len = rng() % 5000;
        d.erase(d.begin() + static_cast<std::ptrdiff_t>(at),
                d.begin() + static_cast<std::ptrdiff_t>(std::min(d.size(), at + len)));
      }
    }
    writeBytes(bad, d);
    const auto by_lcm = readWithLcm(bad);
    shorter += by_lcm.size() < evs.size();
    expectSame(readWithReader(bad, 4096 + rng() % 100000), by_lcm);
    if (HasFatalFailure()) {
      ADD_FAILURE() << "trial " << trial;
      break;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 300);
  EXPECT_GT(shorter, 190) << "the damage must end most logs early, or the comparison shows little";
  std::remove(clean.c_str());
  std::remove(bad.c_str());
}

// A log that arrives in pieces (a pipe: every read() returns what is there,
// 1-7 bytes at a time here): a short read is not the end; the end is the
// writer closing.  Every event arrives intact.
TEST(LcmLogIo, ShortReadsAreNotTheEndOfTheLog) {
  auto evs = sampleEvents();
  evs.resize(200);
  const std::string clean = tempPath("pieces_clean"), fifo = tempPath("pieces_fifo");
  writeWithLcm(clean, evs);
  const auto b = bytes(clean);
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] {
    const int fd = ::open(fifo.c_str(), O_WRONLY);
    if (fd < 0) return;
    std::mt19937 rng(3);
    std::size_t done = 0;
    int pieces = 0;
    while (done < b.size()) {
      const std::size_t n = std::min<std::size_t>(b.size() - done, 1 + rng() % 7);
      const ssize_t w = ::write(fd, b.data() + done, n);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
      // Let the reader drain the pipe now and then, so it sees it empty.
      if (++pieces % 5000 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ::close(fd);
  });
  const auto got = readWithReader(fifo, 4096);
  writer.join();
  expectSame(got, evs);
  std::remove(clean.c_str());
  ::unlink(fifo.c_str());
}

TEST(LcmLogIo, ReserveAndCommitWriteWhatWriteWrites) {
  const auto evs = sampleEvents();
  const std::string by_write = tempPath("by_write"), by_reserve = tempPath("by_reserve");
  {
    auto w = vn::lcmlog::LcmLogWriter::create(by_write, 8192);
    auto r = vn::lcmlog::LcmLogWriter::create(by_reserve, 8192);
    ASSERT_TRUE(w.ok() && r.ok());
    for (const Ev& e : evs) {
      const auto n = static_cast<std::int32_t>(e.data.size());
      ASSERT_TRUE((*w)->write(e.channel, e.timestamp, e.data.data(), n));
      // An event reserved and not committed is dropped by the next one.
      ASSERT_NE((*r)->reserve(e.channel, e.timestamp + 1, 3), nullptr);
      std::uint8_t* p = (*r)->reserve(e.channel, e.timestamp, n);
      ASSERT_NE(p, nullptr);
      std::copy(e.data.begin(), e.data.end(), p);
      (*r)->commit();
    }
    ASSERT_NE((*r)->reserve("TAIL", 0, 10), nullptr);  // never committed: not written
    EXPECT_TRUE((*w)->close());
    EXPECT_TRUE((*r)->close());
  }
  EXPECT_TRUE(bytes(by_write) == bytes(by_reserve));
  expectSame(readWithLcm(by_reserve), evs);
  std::remove(by_write.c_str());
  std::remove(by_reserve.c_str());
}

// The writer reserves blocks ahead (fallocate, FALLOC_FL_KEEP_SIZE): the
// file's size is always the bytes written (after flushNow too, so a reader
// never sees a zero tail), and close() gives back what was reserved past it.
TEST(LcmLogIo, PreallocationKeepsTheSizeAndIsGivenBackAtClose) {
  const std::string path = tempPath("prealloc");
  auto w = vn::lcmlog::LcmLogWriter::create(path);
  ASSERT_TRUE(w.ok());
  const std::vector<std::uint8_t> data(1000, 0x5A);
  const std::int64_t event_bytes = 28 + 9 + 1000;
  for (int i = 0; i < 3000; ++i) ASSERT_TRUE((*w)->write("VN200_IMU", i, data.data(), 1000));
  ASSERT_TRUE((*w)->flushNow());
  struct stat st{};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_size, 3000 * event_bytes);
  for (int i = 0; i < 3000; ++i) ASSERT_TRUE((*w)->write("VN200_IMU", i, data.data(), 1000));
  ASSERT_TRUE((*w)->close());
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_size, 6000 * event_bytes);
  // At most the last block partly used (4 KiB blocks; 64 KiB of slack for
  // a file system's own metadata blocks), not the 8 MiB step reserved ahead.
  EXPECT_LT(static_cast<std::int64_t>(st.st_blocks) * 512, st.st_size + 64 * 1024)
      << "blocks reserved past the end were not given back";
  std::remove(path.c_str());
}

// A failed write is reported, where fallocate is not there (a character
// device) as where it is.
TEST(LcmLogIo, AFailedWriteIsReported) {
  auto w = vn::lcmlog::LcmLogWriter::create("/dev/full", 4096);
  ASSERT_TRUE(w.ok()) << w.message();
  const std::vector<std::uint8_t> data(1000, 0x5A);
  bool all_written = true;
  for (int i = 0; i < 100 && all_written; ++i) all_written = (*w)->write("VN200_IMU", i, data.data(), 1000);
  EXPECT_FALSE(all_written) << "the buffer was flushed into /dev/full without an error";
  EXPECT_FALSE((*w)->close());
}

TEST(LcmLogIo, MissingFileAndBadChannelAreErrors) {
  auto r = vn::lcmlog::LcmLogReader::open("/nonexistent/dir/x.lcm");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("/nonexistent/dir/x.lcm"), std::string::npos) << r.message();
  auto w = vn::lcmlog::LcmLogWriter::create("/nonexistent/dir/y.lcm");
  EXPECT_FALSE(w.ok());
  const std::string path = tempPath("bad");
  auto ok = vn::lcmlog::LcmLogWriter::create(path);
  ASSERT_TRUE(ok.ok());
  EXPECT_FALSE((*ok)->write("", 0, nullptr, 0)) << "LCM's reader refuses an empty channel";
  EXPECT_FALSE((*ok)->write(std::string(1000, 'x'), 0, nullptr, 0)) << "and one of 1000 characters";
  EXPECT_TRUE((*ok)->close());
  std::remove(path.c_str());
}

}  // namespace
