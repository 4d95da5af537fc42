#include "vn/protocol/checksum.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace vn::protocol {
namespace {

// The manual's reference code (3.8.3), kept bit-for-bit as the oracle for
// the table-driven implementation.
std::uint16_t manualCrc(const std::vector<std::uint8_t>& data) {
  unsigned short crc = 0;
  for (std::uint8_t byte : data) {
    crc = static_cast<unsigned short>(static_cast<unsigned char>(crc >> 8) | (crc << 8));
    crc = static_cast<unsigned short>(crc ^ byte);
    crc = static_cast<unsigned short>(crc ^ (static_cast<unsigned char>(crc & 0xff) >> 4));
    crc = static_cast<unsigned short>(crc ^ (crc << 12));
    crc = static_cast<unsigned short>(crc ^ ((crc & 0x00ff) << 5));
  }
  return crc;
}

TEST(Checksum8, ManualExamples) {
  EXPECT_EQ(checksum8("VNRRG,8"), 0x4B);                               // 3.5.1 request
  EXPECT_EQ(checksum8("VNRRG,08,-114.314,+000.058,-001.773"), 0x5F);   // 3.5.1 response
  EXPECT_EQ(checksum8("VNRRG,00,SENSOR_A14"), 0x52);                   // register 0
  EXPECT_EQ(checksum8("VNRRG,03,0100011981"), 0x5D);                   // register 3
  EXPECT_EQ(checksum8("VNWRG,05,115200"), 0x58);                       // register 5
  EXPECT_EQ(checksum8("VNWRG,06,0"), 0x6C);                            // register 6
  EXPECT_EQ(checksum8("VNWRG,07,40"), 0x59);                           // register 7
}

TEST(Checksum8, ManualTypoSfb) {
  // The manual prints $VNSFB*4D; the XOR of "VNSFB" is 0x4F (manual-errata.md).
  EXPECT_EQ(checksum8("VNSFB"), 0x4F);
  EXPECT_NE(checksum8("VNSFB"), 0x4D);
}

TEST(Crc16, ManualAsciiExamples) {
  EXPECT_EQ(crc16("VNRRG,02,3"), 0x9472);         // register 2 example response
  // Register 4's example prints "0.2.0.0.1" (five numbers for four fields);
  // only "2.0.0.1" gives the printed CRC 9986 (manual-errata.md).
  EXPECT_EQ(crc16("VNRRG,04,2.0.0.1"), 0x9986);
  EXPECT_NE(crc16("VNRRG,04,0.2.0.0.1"), 0x9986);
}

TEST(Crc16, BinaryExample1ResidueIsZero) {
  // Manual 4.3.7 example case 1, bytes after the sync byte including the CRC.
  std::vector<std::uint8_t> packet = {0x01, 0x08, 0x00, 0x93, 0x50, 0x2E, 0x42, 0x83, 0x3E,
                                      0xF1, 0x3F, 0x48, 0xB5, 0x04, 0xBB, 0x92, 0x88};
  EXPECT_EQ(crc16(packet), 0x0000);
  EXPECT_EQ(crc16(std::span(packet).first(packet.size() - 2)), 0x9288);
}

TEST(Crc16, MatchesManualReferenceOnRandomData) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<std::uint8_t> data(rng() % 300);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    ASSERT_EQ(crc16(data), manualCrc(data)) << "length " << data.size();
  }
}

TEST(Crc16, ContinuesFromAnyStateOnLongData) {
  // Eight bytes at a time fold the running state into the first two bytes:
  // check that against the manual's code, which simply continues.
  std::mt19937 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<std::uint8_t> data(rng() % 100);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    std::size_t split = data.empty() ? 0 : rng() % data.size();
    std::vector<std::uint8_t> head(data.begin(), data.begin() + static_cast<std::ptrdiff_t>(split));
    ASSERT_EQ(crc16(std::span(data).subspan(split), manualCrc(head)), manualCrc(data)) << "split " << split;
  }
}

TEST(Crc16, ContinuesARunningComputation) {
  std::vector<std::uint8_t> data = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  std::uint16_t head = crc16(std::span(data).first(4));
  EXPECT_EQ(crc16(std::span(data).subspan(4), head), crc16(data));
}

}  // namespace
}  // namespace vn::protocol
