// Property tests of binary output packets: random valid selections (every
// group, extension words, SatInfo/RawMeas with random counts) with random
// values survive encode -> decode; truncated, extended, bit-flipped and
// random packets are refused without reading out of bounds (CI runs this
// under ASan/UBSan).
#include <gtest/gtest.h>

#include <bit>
#include <memory>
#include <random>
#include <vector>

#include "binary_test_util.h"
#include "vn/protocol/binary_output.h"

namespace vn::protocol::binary {
namespace {

OutputSelection randomSelection(std::mt19937_64& rng) {
  OutputSelection s;
  while (s.empty()) {
    for (int g = 0; g < kGroupCount; ++g) {
      if (rng() % 2) continue;
      for (int bit = 0; bit < 16; ++bit)
        if (fieldInfo(Group(g), bit) != nullptr && rng() % 3 == 0) s.set(Group(g), bit);
    }
  }
  return s;
}

// Copies exactly the packet bytes into their own heap block so that ASan
// flags any read past the end.
std::unique_ptr<std::uint8_t[]> exactCopy(std::span<const std::uint8_t> bytes) {
  auto copy = std::make_unique<std::uint8_t[]>(bytes.size() == 0 ? 1 : bytes.size());
  std::copy(bytes.begin(), bytes.end(), copy.get());
  return copy;
}

Status decodeExact(std::span<const std::uint8_t> bytes, BinaryOutput& out) {
  auto copy = exactCopy(bytes);
  return decodePacket(std::span<const std::uint8_t>(copy.get(), bytes.size()), out);
}

struct Fixture : ::testing::Test {
  std::mt19937_64 rng{20240611};
  std::unique_ptr<BinaryOutput> in = std::make_unique<BinaryOutput>();
  std::unique_ptr<BinaryOutput> out = std::make_unique<BinaryOutput>();
  std::vector<std::uint8_t> buf = std::vector<std::uint8_t>(kMaxPacketSize);

  std::span<const std::uint8_t> makePacket(const OutputSelection& s) {
    testing::randomFill(*in, rng);
    auto n = encodePacket(s, *in, buf);
    EXPECT_TRUE(n.ok()) << n.message();
    return std::span<const std::uint8_t>(buf.data(), n.ok() ? *n : 0);
  }
};

using BinaryProperty = Fixture;

TEST_F(BinaryProperty, RandomSelectionsRoundTrip) {
  int with_extension = 0, with_sats = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    OutputSelection s = randomSelection(rng);
    auto packet = makePacket(s);
    ASSERT_FALSE(packet.empty());
    int sats = (s.has(Group::kGnss, gnss::kSatInfo) ? in->gnss.sat_info.num_sats * 8 : 0) +
               (s.has(Group::kGnss, gnss::kRawMeas) ? in->gnss.raw_meas.num_sats * 28 : 0);
    ASSERT_EQ(packet.size(), packetSize(s) + static_cast<std::size_t>(sats));
    with_extension += s.has(Group::kGnss, gnss::kRawMeas);
    with_sats += sats > 0;

    // The frame as the manual defines it, checked independently: sync,
    // group byte, CRC residue of the reference algorithm.
    ASSERT_EQ(packet[0], 0xFA);
    ASSERT_EQ(packet[1], s.groupMask());
    ASSERT_EQ(testing::referenceCrc(packet.data() + 1, packet.size() - 1), 0);

    Status st = decodeExact(packet, *out);
    ASSERT_TRUE(st.ok()) << st.message();
    ASSERT_EQ(out->present, s);
    for (int g = 0; g < kGroupCount; ++g) {
      for (int bit = 0; bit < 16; ++bit) {
        if (s.has(Group(g), bit)) {
          ASSERT_TRUE(testing::sameField(Group(g), bit, *in, *out))
              << "group " << g + 1 << " bit " << bit << " trial " << trial;
        }
      }
    }
  }
  // The generator did reach the extension word and the satellite arrays.
  EXPECT_GT(with_extension, 100);
  EXPECT_GT(with_sats, 100);
}

TEST_F(BinaryProperty, FullCapacitySatellitesRoundTrip) {
  OutputSelection s;
  s.fields[3] = 0xFFFF;
  testing::randomFill(*in, rng);
  in->gnss.sat_info.num_sats = 255;
  in->gnss.raw_meas.num_sats = 255;
  auto n = encodePacket(s, *in, buf);
  ASSERT_TRUE(n.ok()) << n.message();
  EXPECT_EQ(*n, packetSize(s, 255));
  ASSERT_TRUE(decodeExact(std::span(buf).first(*n), *out).ok());
  EXPECT_TRUE(testing::sameField(Group::kGnss, gnss::kSatInfo, *in, *out));
  EXPECT_TRUE(testing::sameField(Group::kGnss, gnss::kRawMeas, *in, *out));
}

TEST_F(BinaryProperty, TruncatedAndExtendedPacketsAreRefused) {
  for (int trial = 0; trial < 300; ++trial) {
    auto packet = makePacket(randomSelection(rng));
    std::vector<std::uint8_t> bytes(packet.begin(), packet.end());
    // Proper prefixes: all of the first 300 (header and counts), then a
    // sample, and always the one a single byte short.
    std::vector<std::size_t> lengths;
    for (std::size_t len = 0; len < bytes.size() && len < 300; ++len) lengths.push_back(len);
    for (int k = 0; k < 100 && bytes.size() > 300; ++k) lengths.push_back(300 + rng() % (bytes.size() - 300));
    lengths.push_back(bytes.size() - 1);
    for (std::size_t len : lengths) {
      Status st = decodeExact(std::span(bytes).first(len), *out);
      ASSERT_FALSE(st.ok()) << "prefix " << len << " of " << bytes.size();
      ASSERT_FALSE(st.message().empty());
    }
    bytes.push_back(static_cast<std::uint8_t>(rng()));
    ASSERT_FALSE(decodeExact(bytes, *out).ok());
  }
}

TEST_F(BinaryProperty, EveryFlippedBitIsRefused) {
  // CRC16-CCITT detects every single-bit error; a flip in the header may
  // instead change the length or hit a reserved bit.  Either way: refused.
  for (int trial = 0; trial < 60; ++trial) {
    auto packet = makePacket(randomSelection(rng));
    std::vector<std::uint8_t> bytes(packet.begin(), packet.end());
    std::size_t positions = std::min<std::size_t>(bytes.size(), 200);
    for (std::size_t i = 0; i < positions; ++i) {
      std::size_t pos = positions == bytes.size() ? i : rng() % bytes.size();
      for (int bit = 0; bit < 8; ++bit) {
        bytes[pos] ^= static_cast<std::uint8_t>(1u << bit);
        ASSERT_FALSE(decodeExact(bytes, *out).ok()) << "byte " << pos << " bit " << bit;
        bytes[pos] ^= static_cast<std::uint8_t>(1u << bit);
      }
    }
    ASSERT_TRUE(decodeExact(bytes, *out).ok());
  }
}

TEST_F(BinaryProperty, ReplacedBytesAreRefused) {
  // A changed byte is a burst of at most 8 bits: always caught by the CRC.
  for (int trial = 0; trial < 2000; ++trial) {
    auto packet = makePacket(randomSelection(rng));
    std::vector<std::uint8_t> bytes(packet.begin(), packet.end());
    std::size_t pos = rng() % bytes.size();
    std::uint8_t delta = static_cast<std::uint8_t>(1 + rng() % 255);
    bytes[pos] ^= delta;
    ASSERT_FALSE(decodeExact(bytes, *out).ok()) << "byte " << pos;
  }
}

TEST_F(BinaryProperty, RandomBytesNeverReadOutOfBounds) {
  // Random headers and bodies: most are refused; whatever is accepted must
  // be a packet the encoder reproduces byte for byte.
  int accepted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<std::uint8_t> bytes(1 + rng() % 120);
    for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
    bytes[0] = 0xFA;
    if (trial % 2 && bytes.size() > 1) bytes[1] &= 0x3F;  // plausible group byte
    if (!decodeExact(bytes, *out).ok()) continue;
    ++accepted;
    auto n = encodePacket(out->present, *out, buf);
    ASSERT_TRUE(n.ok());
    ASSERT_EQ(std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(*n)), bytes);
  }
  // Random data passes the CRC about once in 65536 tries at the right length.
  EXPECT_LT(accepted, 20);
}

}  // namespace
}  // namespace vn::protocol::binary
