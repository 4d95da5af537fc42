#include "vn/protocol/binary_layout.h"

#include <gtest/gtest.h>

#include <vector>

namespace vn::protocol::binary {
namespace {

// Payload sizes from the manual's table 4.3.6 (read with the group-5 shift,
// docs/manual-errata.md), indexed [group][bit]; 0 = reserved.
constexpr int kManualSizes[6][16] = {
    {8, 8, 8, 12, 16, 12, 24, 12, 12, 24, 20, 28, 2, 4, 8, 0},
    {8, 8, 8, 2, 8, 8, 8, 4, 4, 1, 0, 0, 0, 0, 0, 0},
    {2, 12, 12, 12, 4, 4, 16, 12, 12, 12, 12, 0, 0, 0, 0, 0},
    {8, 8, 2, 1, 1, 24, 24, 12, 12, 12, 4, 4, 2, 28, 2, 12},
    {0, 12, 16, 36, 12, 12, 12, 12, 12, 0, 0, 0, 12, 0, 0, 0},
    {2, 24, 24, 12, 12, 12, 12, 12, 12, 4, 4, 0, 0, 0, 0, 0},
};

TEST(BinaryLayout, FieldSizesMatchManualTable) {
  for (int g = 0; g < kGroupCount; ++g) {
    for (int bit = 0; bit < 16; ++bit) {
      const FieldInfo* f = fieldInfo(static_cast<Group>(g), bit);
      if (kManualSizes[g][bit] == 0) {
        EXPECT_EQ(f, nullptr) << "group " << g + 1 << " bit " << bit;
      } else {
        ASSERT_NE(f, nullptr) << "group " << g + 1 << " bit " << bit;
        EXPECT_EQ(f->size, kManualSizes[g][bit]) << f->name;
      }
    }
  }
  EXPECT_EQ(fieldInfo(Group::kAttitude, attitude::kHeave)->name, "Heave");
  EXPECT_EQ(fieldInfo(Group::kGnss, gnss::kSatInfo)->element_size, 8);
  EXPECT_EQ(fieldInfo(Group::kGnss, gnss::kRawMeas)->element_size, 28);
}

TEST(BinaryLayout, ManualExample1Header) {
  // 4.3.7 example 1: FA 01 08 00, YawPitchRoll (12 bytes), CRC.
  const std::vector<std::uint8_t> packet = {0xFA, 0x01, 0x08, 0x00, 0x93, 0x50, 0x2E, 0x42, 0x83,
                                            0x3E, 0xF1, 0x3F, 0x48, 0xB5, 0x04, 0xBB, 0x92, 0x88};
  PacketScan scan = scanPacket(packet);
  ASSERT_EQ(scan.state, Scan::kComplete);
  EXPECT_EQ(scan.length, packet.size());
  EXPECT_EQ(scan.header.header_size, 4u);
  EXPECT_TRUE(scan.header.selection.has(Group::kCommon, common::kYawPitchRoll));
  for (std::size_t cut = 0; cut < packet.size(); ++cut) {
    EXPECT_EQ(scanPacket(std::span(packet).first(cut)).state, Scan::kNeedMore) << cut;
  }
}

TEST(BinaryLayout, ManualExample2Header) {
  // 4.3.7 example 2: groups 1 and 3, Ypr + Temp: 6 header bytes + 16 payload + 2 CRC.
  const std::vector<std::uint8_t> header = {0xFA, 0x05, 0x08, 0x00, 0x10, 0x00};
  std::vector<std::uint8_t> packet = header;
  packet.resize(24);
  PacketScan scan = scanPacket(packet);
  ASSERT_EQ(scan.state, Scan::kComplete);
  EXPECT_EQ(scan.length, 24u);
}

TEST(BinaryLayout, WriteHeaderReproducesManualConfigExample3) {
  // 4.2.6: groups 0x1D; fields 0001, 000C, 8006 0001, 0014.
  OutputSelection sel;
  sel.set(Group::kCommon, common::kTimeStartup)
      .set(Group::kImu, imu::kUncompAccel)
      .set(Group::kImu, imu::kUncompGyro)
      .set(Group::kGnss, gnss::kTow)
      .set(Group::kGnss, gnss::kWeek)
      .set(Group::kGnss, gnss::kRawMeas)
      .set(Group::kAttitude, attitude::kQuaternion)
      .set(Group::kAttitude, attitude::kMagNed);
  std::uint8_t out[32];
  std::size_t n = writeHeader(sel, out);
  const std::vector<std::uint8_t> expected = {0x1D, 0x01, 0x00, 0x0C, 0x00, 0x06, 0x80,
                                              0x01, 0x00, 0x14, 0x00};
  ASSERT_EQ(std::vector<std::uint8_t>(out, out + n), expected);

  std::vector<std::uint8_t> packet = {kSyncByte};
  packet.insert(packet.end(), out, out + n);
  HeaderInfo info;
  ASSERT_EQ(parseHeader(packet, info), Scan::kComplete);
  EXPECT_EQ(info.selection, sel);
  EXPECT_EQ(info.header_size, 12u);
}

TEST(BinaryLayout, VariableLengthRawMeasUsesItsCount) {
  OutputSelection sel;
  sel.set(Group::kGnss, gnss::kRawMeas);
  std::vector<std::uint8_t> packet = {kSyncByte};
  std::uint8_t hdr[32];
  std::size_t n = writeHeader(sel, hdr);
  packet.insert(packet.end(), hdr, hdr + n);
  std::size_t payload_start = packet.size();
  packet.resize(payload_start + 12 + 3 * 28 + 2);
  packet[payload_start + 10] = 3;  // numSats
  PacketScan scan = scanPacket(packet);
  ASSERT_EQ(scan.state, Scan::kComplete);
  EXPECT_EQ(scan.length, packet.size());
  // Without the count byte the length is unknown yet.
  EXPECT_EQ(scanPacket(std::span(packet).first(payload_start + 10)).state, Scan::kNeedMore);
}

TEST(BinaryLayout, ReservedSelectionsAreInvalid) {
  const std::vector<std::vector<std::uint8_t>> bad = {
      {0xFA, 0x00},                    // no group
      {0xFA, 0x40, 0x01, 0x00},        // group 7
      {0xFA, 0x80, 0x01},              // groups 8-14 extension byte
      {0xFA, 0x10, 0x01, 0x00},        // group 5 bit 0 reserved
      {0xFA, 0x10, 0x00, 0x02},        // group 5 bit 9 reserved
      {0xFA, 0x01, 0x00, 0x80, 0x01, 0x00},  // group 1 field 15 (extension word)
      {0xFA, 0x01, 0x00, 0x00},        // group selected with no field
      {0xFA, 0x01, 0x00, 0x80, 0x00, 0x80, 0x00, 0x00},  // three field words
  };
  for (const auto& bytes : bad) {
    EXPECT_EQ(scanPacket(bytes).state, Scan::kInvalid) << "second byte " << int(bytes[1]);
  }
}

TEST(BinaryLayout, PayloadSizeOfSelection) {
  OutputSelection sel;
  sel.set(Group::kCommon, common::kTimeStartup).set(Group::kCommon, common::kYawPitchRoll);
  sel.set(Group::kGnss, gnss::kSatInfo);
  EXPECT_EQ(sel.payloadSize(), 8u + 12u + 2u);
  EXPECT_EQ(sel.payloadSize(10), 8u + 12u + 2u + 80u);
  EXPECT_TRUE(sel.valid());
  EXPECT_EQ(sel.groupMask(), 0x09);
}

}  // namespace
}  // namespace vn::protocol::binary
