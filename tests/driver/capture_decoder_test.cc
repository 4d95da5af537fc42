// CaptureDecoder (capture_decoder.h) on a synthetic capture: intact packets,
// one packet with a flipped byte, garbage and an ASCII reply, cut into
// uneven chunks.  Counts, the LCM log read back with lcm::LogFile, the text
// lines, allocation-free feeding, and a missing file.
#include "vn/driver/capture_decoder.h"

#include <lcm/lcm-cpp.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <vector>

#include "../support/allocation_counter.h"
#include "vn/imu_t.hpp"
#include "vn/protocol/binary_output.h"

namespace vn::driver {
namespace {

namespace bin = protocol::binary;
using Bytes = std::vector<std::uint8_t>;

constexpr int kPackets = 100;
constexpr std::uint64_t kPeriodNs = 2'500'000;

Bytes imuPacket(int i) {
  bin::BinaryOutput v;
  v.time.startup_ns = 1'000'000'000 + static_cast<std::uint64_t>(i) * kPeriodNs;
  v.imu.accel = {0.25f * static_cast<float>(i), -1.0f, -9.81f};
  const auto sel = bin::OutputSelection{}.set(bin::Group::kTime, bin::time::kTimeStartup).set(bin::Group::kImu, bin::imu::kAccel);
  Bytes out(256);
  auto n = bin::encodePacket(sel, v, out);
  EXPECT_TRUE(n.ok()) << n.message();
  out.resize(n.ok() ? *n : 0);
  return out;
}

// Manual 3.8.2: XOR of the characters between '$' and '*'.
std::string asciiLine(const std::string& body) {
  unsigned char x = 0;
  for (char c : body) x = static_cast<unsigned char>(x ^ static_cast<unsigned char>(c));
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\r\n", x);
  return "$" + body + tail;
}

struct Capture {
  Bytes bytes;
  std::size_t corrupted_length = 0;
};

// Packet 40 has one payload byte flipped (its CRC fails); 5 garbage bytes
// after packet 10; an ASCII reply after packet 20.
Capture makeCapture() {
  Capture c;
  for (int i = 0; i < kPackets + 1; ++i) {
    Bytes p = imuPacket(i);
    if (i == 40) {
      p[p.size() / 2] ^= 0x10;
      c.corrupted_length = p.size();
    }
    c.bytes.insert(c.bytes.end(), p.begin(), p.end());
    if (i == 10) c.bytes.insert(c.bytes.end(), {0x01, 0x02, 0x03, 0x04, 0x05});
    if (i == 20) {
      std::string line = asciiLine("VNRRG,01,VN-200T-CR");
      c.bytes.insert(c.bytes.end(), line.begin(), line.end());
    }
  }
  return c;
}

void feedInChunks(CaptureDecoder& d, const Bytes& bytes) {
  std::size_t pos = 0, k = 0;
  const std::size_t sizes[] = {1, 7, 64, 3, 500, 29};
  while (pos < bytes.size()) {
    std::size_t n = std::min(sizes[k++ % 6], bytes.size() - pos);
    d.feed({bytes.data() + pos, n});
    pos += n;
  }
}

TEST(CaptureDecoder, CountsEveryMessageAndEveryFailure) {
  const Capture c = makeCapture();
  CaptureDecoder d;
  feedInChunks(d, c.bytes);
  ASSERT_TRUE(d.finish().ok());
  const CaptureStats& s = d.stats();
  EXPECT_EQ(s.parser.bytes_received, c.bytes.size());
  EXPECT_EQ(s.parser.binary_crc_failures, 1u);
  EXPECT_EQ(s.parser.messageCount(protocol::MessageKind::kBinary), static_cast<std::uint64_t>(kPackets));
  EXPECT_EQ(s.parser.messageCount(protocol::MessageKind::kAsciiVn), 1u);
  EXPECT_EQ(s.parser.bytes_discarded, 5u + c.corrupted_length);
  EXPECT_EQ(s.published[0], static_cast<std::uint64_t>(kPackets)) << "IMU";
  // VN200_TIME as the driver publishes it: only for packets that make no
  // other message (these all make VN200_IMU, whose time block it would repeat).
  EXPECT_EQ(s.published[5], 0u) << "TIME";
  EXPECT_EQ(s.published[1], 0u) << "no GNSS fields";
  EXPECT_EQ(s.binary_decode_failures, 0u);
  const std::string text = d.statsText();
  EXPECT_NE(text.find("binary CRC failures: 1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("VN200_IMU messages: 100\n"), std::string::npos) << text;
}

// Until session 9 a decode wrote VN200_TIME for every packet (the driver's
// rule before session 5), twice the messages the driver had published.
TEST(CaptureDecoder, TimeChannelFollowsTheDriversRule) {
  const Capture c = makeCapture();
  CaptureDecoderOptions every;
  every.time_for_every_packet = true;  // vn-driver --time-every-packet
  CaptureDecoder d(every);
  feedInChunks(d, c.bytes);
  ASSERT_TRUE(d.finish().ok());
  EXPECT_EQ(d.stats().published[5], static_cast<std::uint64_t>(kPackets));

  // A packet of time fields only makes VN200_TIME alone, with either setting.
  bin::BinaryOutput v;
  v.time.startup_ns = 5'000'000'000;
  v.time.gps_ns = 1'400'000'000'000'000'000;
  const auto sel = bin::OutputSelection{}.set(bin::Group::kTime, bin::time::kTimeStartup).set(bin::Group::kTime, bin::time::kTimeGps);
  Bytes packet(128);
  auto n = bin::encodePacket(sel, v, packet);
  ASSERT_TRUE(n.ok()) << n.message();
  packet.resize(*n);
  CaptureDecoder only_time;
  only_time.feed(packet);
  ASSERT_TRUE(only_time.finish().ok());
  EXPECT_EQ(only_time.stats().published[5], 1u);
  EXPECT_EQ(only_time.stats().published[0], 0u);
}

TEST(CaptureDecoder, WritesTheDriversMessagesToAnLcmLog) {
  const std::string path = "/tmp/vn_capture_test_" + std::to_string(::getpid()) + ".lcm";
  const Capture c = makeCapture();
  CaptureDecoder d(CaptureDecoderOptions{"BOAT", 1});
  ASSERT_TRUE(d.openLcmLog(path).ok());
  feedInChunks(d, c.bytes);
  ASSERT_TRUE(d.finish().ok());
  d = CaptureDecoder();  // closes the log

  lcm::LogFile log(path, "r");
  ASSERT_TRUE(log.good());
  std::map<std::string, int> per_channel;
  std::vector<imu_t> imu;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    ++per_channel[e->channel];
    if (e->channel == "BOAT_IMU") {
      imu_t m;
      ASSERT_EQ(m.decode(e->data, 0, e->datalen), e->datalen);
      EXPECT_EQ(e->timestamp, m.utime);
      imu.push_back(m);
    }
  }
  EXPECT_EQ(per_channel["BOAT_IMU"], kPackets);
  EXPECT_EQ(per_channel.count("BOAT_TIME"), 0u) << "the driver sends no TIME beside an IMU message";
  EXPECT_EQ(per_channel.size(), 1u);
  ASSERT_EQ(imu.size(), static_cast<std::size_t>(kPackets));
  // Packet 40 failed its CRC: the IMU messages skip exactly its time stamp.
  int expected = 0;
  for (const imu_t& m : imu) {
    if (expected == 40) ++expected;
    const std::int64_t startup = 1'000'000'000 + static_cast<std::int64_t>(expected) * 2'500'000;
    EXPECT_EQ(m.time.time_startup_ns, startup);
    EXPECT_EQ(m.utime, startup / 1000) << "a capture's utime is its TimeStartup in us";
    EXPECT_FALSE(m.time.has_host_time) << "a capture has no host times";
    EXPECT_EQ(m.time.binary_output, 1);
    EXPECT_TRUE(m.has_accel);
    EXPECT_FLOAT_EQ(m.accel_mps2[0], 0.25f * static_cast<float>(expected));
    EXPECT_FLOAT_EQ(m.accel_mps2[2], -9.81f);
    ++expected;
  }
  std::filesystem::remove(path);
}

TEST(CaptureDecoder, OneTextLinePerMessage) {
  const Capture c = makeCapture();
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  CaptureDecoder d;
  d.setText(out);
  feedInChunks(d, c.bytes);
  ASSERT_TRUE(d.finish().ok());
  std::rewind(out);
  int lines = 0, binary = 0, ascii = 0;
  char line[512];
  std::string ascii_line;
  while (std::fgets(line, sizeof line, out)) {
    ++lines;
    std::string l(line);
    if (l.rfind("binary ", 0) == 0) {
      ++binary;
      EXPECT_NE(l.find("VN200_IMU"), std::string::npos) << l;
    }
    if (l.rfind("ascii ", 0) == 0) {
      ++ascii;
      ascii_line = l;
    }
  }
  std::fclose(out);
  EXPECT_EQ(lines, kPackets + 1);
  EXPECT_EQ(binary, kPackets);
  EXPECT_EQ(ascii, 1);
  EXPECT_EQ(ascii_line, "ascii " + asciiLine("VNRRG,01,VN-200T-CR").substr(0, 23) + "\n");
}

TEST(CaptureDecoder, FeedingAllocatesNothingPerMessage) {
  const Capture c = makeCapture();
  CaptureDecoder d;
  d.feed(c.bytes);  // first pass: buffers reach their size
  const long before = vn::test::allocations();
  d.feed(c.bytes);
  d.feed(c.bytes);
  EXPECT_EQ(vn::test::allocations() - before, 0);
  EXPECT_EQ(d.stats().published[0], 3u * kPackets);
}

TEST(CaptureDecoder, MissingCaptureNamesThePath) {
  CaptureDecoder d;
  Status s = decodeCaptureFile("/nonexistent/capture.bin", d);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent/capture.bin"), std::string::npos) << s.message();
  Status log = d.openLcmLog("/nonexistent/dir/out.lcm");
  ASSERT_FALSE(log.ok());
  EXPECT_NE(log.message().find("/nonexistent/dir/out.lcm"), std::string::npos) << log.message();
}

}  // namespace
}  // namespace vn::driver
