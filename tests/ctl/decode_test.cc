// `vnctl decode`: a capture built here from known packets (the protocol
// library's encoder), junk bytes, a packet with a broken CRC and an ASCII
// reply, so every count is known before decoding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "run_program.h"
#include "vn/ctl/decode.h"
#include "vn/protocol/binary_output.h"
#include "vn/protocol/binary_output_config.h"
#include "vn/protocol/checksum.h"

namespace vn::ctl {
namespace {

namespace binary = protocol::binary;

struct Capture {
  std::string path;
  std::size_t bytes = 0;
};

constexpr int kPackets = 10;

Capture writeCapture(const std::string& name) {
  Capture c{(std::filesystem::temp_directory_path() / ("vn_ctl_decode_" + std::to_string(::getpid()) + name)).string()};
  auto selection = binary::selectionFromNames("Time.TimeStartup, Imu.UncompAccel, Imu.UncompGyro");
  EXPECT_TRUE(selection.ok()) << selection.message();
  std::vector<std::uint8_t> bytes;
  binary::BinaryOutput values{};
  std::array<std::uint8_t, 512> packet{};
  std::size_t size = 0;
  for (int i = 0; i < kPackets; ++i) {
    values.time.startup_ns = 1'000'000'000ull + static_cast<std::uint64_t>(i) * 2'500'000ull;
    auto n = binary::encodePacket(*selection, values, packet);
    EXPECT_TRUE(n.ok()) << n.message();
    size = *n;
    bytes.insert(bytes.end(), packet.begin(), packet.begin() + static_cast<std::ptrdiff_t>(size));
  }
  const std::string junk = "junk";
  bytes.insert(bytes.end(), junk.begin(), junk.end());
  packet[size / 2] ^= 0x40;  // one payload bit: the CRC no longer verifies
  bytes.insert(bytes.end(), packet.begin(), packet.begin() + static_cast<std::ptrdiff_t>(size));
  const std::string body = "VNRRG,01,VN-200T-CR";
  char line[64];
  std::snprintf(line, sizeof line, "$%s*%02X\r\n", body.c_str(), protocol::checksum8(body));
  bytes.insert(bytes.end(), line, line + std::strlen(line));
  std::ofstream(c.path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                static_cast<std::streamsize>(bytes.size()));
  c.bytes = bytes.size();
  return c;
}

TEST(Decode, StatsCountEveryMessageFailureAndDiscardedByte) {
  Capture c = writeCapture("stats.bin");
  DecodeOptions options;
  options.stats_only = true;
  Outcome o = decodeCapture(c.path, nullptr, options);
  ASSERT_EQ(o.exit, Exit::kOk) << o.message;
  EXPECT_NE(o.text.find("bytes: " + std::to_string(c.bytes) + "\n"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("binary messages: " + std::to_string(kPackets) + "\n"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("ascii messages: 1\n"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("binary CRC failures: 1\n"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("VN200_IMU messages: " + std::to_string(kPackets) + "\n"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("decode time:"), std::string::npos);
  EXPECT_EQ(o.text.find("bytes discarded: 0\n"), std::string::npos) << "the junk and the broken packet are discarded";
  std::filesystem::remove(c.path);
}

TEST(Decode, ProgramPrintsALinePerMessageAndRefusesAMissingFile) {
  Capture c = writeCapture("lines.bin");
  auto run = testing::runProgram(VN_BINARY_DIR "/tools/vnctl", {"decode", c.path});
  ASSERT_EQ(run.exit, 0) << run.err;
  std::size_t lines = static_cast<std::size_t>(std::count(run.out.begin(), run.out.end(), '\n'));
  // A line per intact message (10 binary + 1 ASCII), then the counts.
  EXPECT_GE(lines, static_cast<std::size_t>(kPackets + 1)) << run.out;
  EXPECT_NE(run.out.find("VN-200T-CR"), std::string::npos) << run.out;
  auto stats = testing::runProgram(VN_BINARY_DIR "/tools/vnctl", {"decode", c.path, "--stats"});
  ASSERT_EQ(stats.exit, 0) << stats.err;
  EXPECT_EQ(stats.out.find("VN-200T-CR"), std::string::npos) << "--stats prints only the counts";
  EXPECT_NE(stats.out.find("binary CRC failures: 1"), std::string::npos) << stats.out;
  std::filesystem::remove(c.path);
  auto missing = testing::runProgram(VN_BINARY_DIR "/tools/vnctl", {"decode", c.path});
  EXPECT_EQ(missing.exit, 1);
  EXPECT_NE(missing.err.find(c.path), std::string::npos) << missing.err;
}

// --out takes its name only when the capture is decoded: a capture that
// cannot be read left an empty LCM log at --out before.
TEST(Decode, OutIsWrittenWholeOrNotAtAll) {
  Capture c = writeCapture("out.bin");
  const std::string out = c.path + ".lcm";
  auto run = testing::runProgram(VN_BINARY_DIR "/tools/vnctl", {"decode", c.path, "--stats", "--out", out});
  ASSERT_EQ(run.exit, 0) << run.err;
  EXPECT_GT(std::filesystem::file_size(out), 0u);
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  std::filesystem::remove(out);
  auto missing = testing::runProgram(VN_BINARY_DIR "/tools/vnctl", {"decode", c.path + ".none", "--out", out});
  EXPECT_EQ(missing.exit, 1) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << "an empty log was left";
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  std::filesystem::remove(c.path);
}

}  // namespace
}  // namespace vn::ctl
