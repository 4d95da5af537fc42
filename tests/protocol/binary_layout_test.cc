// The group/field tables and header handling of binary_layout.h against the
// manual (4.2.2 bit table, 4.3.6 payload-size table, 4.3.7 headers).
#include "vn/protocol/binary_layout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <vector>

namespace vn::protocol::binary {
namespace {

// Manual 4.3.6, column by column ("Field N" is bit N-1); 0 = reserved.  The
// group-5 column is printed shifted (Heave at field 12 though 4.8 puts it at
// bit 12, field 1 = reserved bit 0 printed as 2 bytes): here it follows 4.8
// (docs/manual-errata.md).  SatInfo and RawMeas are the fixed part of 2+N*8
// and 12+N*28.
constexpr int kSizes[kGroupCount][16] = {
    {8, 8, 8, 12, 16, 12, 24, 12, 12, 24, 20, 28, 2, 4, 8, 0},
    {8, 8, 8, 2, 8, 8, 8, 4, 4, 1, 0, 0, 0, 0, 0, 0},
    {2, 12, 12, 12, 4, 4, 16, 12, 12, 12, 12, 0, 0, 0, 0, 0},
    {8, 8, 2, 1, 1, 24, 24, 12, 12, 12, 4, 4, 2, 28, 2, 12},
    {0, 12, 16, 36, 12, 12, 12, 12, 12, 0, 0, 0, 12, 0, 0, 0},
    {2, 24, 24, 12, 12, 12, 12, 12, 12, 4, 4, 0, 0, 0, 0, 0},
};

TEST(BinaryLayout, PayloadSizesMatchManualTable) {
  for (int g = 0; g < kGroupCount; ++g) {
    for (int bit = 0; bit < 16; ++bit) {
      const FieldInfo* info = fieldInfo(static_cast<Group>(g), bit);
      if (kSizes[g][bit] == 0) {
        EXPECT_EQ(info, nullptr) << "group " << g + 1 << " bit " << bit << " should be reserved";
      } else {
        ASSERT_NE(info, nullptr) << "group " << g + 1 << " bit " << bit;
        EXPECT_EQ(info->size, kSizes[g][bit]) << "group " << g + 1 << " bit " << bit << " " << info->name;
      }
    }
  }
}

TEST(BinaryLayout, VariableFieldsFromManualFieldSections) {
  // 4.7.15: 2 + N*8, numSats at byte 0; 4.7.16: 12 + N*28, numSats at byte 10.
  const FieldInfo* sat = fieldInfo(Group::kGnss, gnss::kSatInfo);
  ASSERT_NE(sat, nullptr);
  EXPECT_TRUE(sat->variable());
  EXPECT_EQ(sat->element_size, 8);
  EXPECT_EQ(sat->count_offset, 0);
  const FieldInfo* raw = fieldInfo(Group::kGnss, gnss::kRawMeas);
  ASSERT_NE(raw, nullptr);
  EXPECT_EQ(raw->element_size, 28);
  EXPECT_EQ(raw->count_offset, 10);
  EXPECT_FALSE(fieldInfo(Group::kGnss, gnss::kDop)->variable());
}

TEST(BinaryLayout, NamesFollowManualBitTable) {
  EXPECT_EQ(fieldInfo(Group::kCommon, common::kYawPitchRoll)->name, "YawPitchRoll");
  EXPECT_EQ(fieldInfo(Group::kImu, imu::kUncompGyro)->name, "UncompGyro");
  EXPECT_EQ(fieldInfo(Group::kAttitude, attitude::kHeave)->name, "Heave");
  EXPECT_EQ(fieldInfo(Group::kIns, ins::kLinearAccelEcef)->name, "LinearAccelEcef");
  EXPECT_EQ(fieldInfo(Group::kGnss, 16), nullptr);
  EXPECT_EQ(fieldInfo(Group::kCommon, -1), nullptr);
  EXPECT_EQ(groupName(Group::kGnss), "GNSS1");
}

TEST(BinaryLayout, HeaderOfManualExample1) {
  // 4.3.7 case 1: FA 01 08 00 (group 1, YawPitchRoll), 12-byte payload, 18 bytes.
  std::vector<std::uint8_t> bytes = {0xFA, 0x01, 0x08, 0x00};
  HeaderInfo header;
  ASSERT_EQ(parseHeader(bytes, header), Scan::kComplete);
  EXPECT_EQ(header.header_size, 4u);
  EXPECT_EQ(header.selection.fields[0], 0x0008u);
  EXPECT_EQ(header.selection.payloadSize(), 12u);
  std::uint8_t out[32];
  ASSERT_EQ(writeHeader(header.selection, out), 3u);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + 3), std::vector<std::uint8_t>(bytes.begin() + 1, bytes.end()));
}

TEST(BinaryLayout, HeaderOfManualExample2) {
  // 4.3.7 case 2: FA 05 08 00 10 00; the table's "Value" row says 0x01 for the
  // group-3 word but the bytes are 0x0010 (bit 4 Temp), which makes the
  // printed 24-byte packet and its CRC work (manual-errata.md).
  std::vector<std::uint8_t> bytes = {0xFA, 0x05, 0x08, 0x00, 0x10, 0x00};
  HeaderInfo header;
  ASSERT_EQ(parseHeader(bytes, header), Scan::kComplete);
  EXPECT_EQ(header.header_size, 6u);
  EXPECT_TRUE(header.selection.has(Group::kCommon, common::kYawPitchRoll));
  EXPECT_TRUE(header.selection.has(Group::kImu, imu::kTemp));
  EXPECT_EQ(header.selection.payloadSize(), 16u);
}

TEST(BinaryLayout, ExtensionWordOfManualConfigExample3) {
  // 4.2.6: group 4 words 8006,0001 select Tow, Week and RawMeas (bit 15).
  OutputSelection s;
  s.set(Group::kCommon, common::kTimeStartup)
      .set(Group::kImu, imu::kUncompAccel)
      .set(Group::kImu, imu::kUncompGyro)
      .set(Group::kGnss, gnss::kTow)
      .set(Group::kGnss, gnss::kWeek)
      .set(Group::kGnss, gnss::kRawMeas)
      .set(Group::kAttitude, attitude::kQuaternion)
      .set(Group::kAttitude, attitude::kMagNed);
  std::uint8_t out[32];
  std::size_t n = writeHeader(s, out);
  std::vector<std::uint8_t> expected = {0x1D, 0x01, 0x00, 0x0C, 0x00, 0x06, 0x80, 0x01, 0x00, 0x14, 0x00};
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + n), expected);

  std::vector<std::uint8_t> packet = {0xFA};
  packet.insert(packet.end(), expected.begin(), expected.end());
  HeaderInfo header;
  ASSERT_EQ(parseHeader(packet, header), Scan::kComplete);
  EXPECT_EQ(header.selection, s);
  EXPECT_EQ(header.header_size, 12u);
}

TEST(BinaryLayout, WriteHeaderNeverExceedsItsMaximum) {
  // Found while building registers 75-77: an all-ones mask (bits 30-31 set)
  // made writeHeader emit three words per group, 37 bytes where the header
  // documents at most 1 + 6 * 4.
  OutputSelection all;
  all.fields.fill(0xFFFFFFFFu);
  std::uint8_t out[64];
  std::fill(std::begin(out), std::end(out), 0xEE);
  EXPECT_EQ(writeHeader(all, out), 25u);
  EXPECT_EQ(out[25], 0xEE);
  // Each group: 0xFFFF (bits 0-14 and extension) then 0x7FFF (bits 15-29).
  EXPECT_EQ(out[0], 0x3F);
  EXPECT_EQ(out[1], 0xFF);
  EXPECT_EQ(out[2], 0xFF);
  EXPECT_EQ(out[3], 0xFF);
  EXPECT_EQ(out[4], 0x7F);
}

TEST(BinaryLayout, RefusesReservedGroupsAndFields) {
  HeaderInfo header;
  std::vector<std::uint8_t> group7 = {0xFA, 0x40, 0x01, 0x00};
  EXPECT_EQ(parseHeader(group7, header), Scan::kInvalid);
  std::vector<std::uint8_t> ext_group = {0xFA, 0x81, 0x01, 0x01, 0x00};
  EXPECT_EQ(parseHeader(ext_group, header), Scan::kInvalid);
  std::vector<std::uint8_t> no_group = {0xFA, 0x00};
  EXPECT_EQ(parseHeader(no_group, header), Scan::kInvalid);
  std::vector<std::uint8_t> att_bit0 = {0xFA, 0x10, 0x01, 0x00};  // group 5 bit 0 reserved
  EXPECT_EQ(parseHeader(att_bit0, header), Scan::kInvalid);
  std::vector<std::uint8_t> common_bit15 = {0xFA, 0x01, 0x00, 0x80, 0x01, 0x00};
  EXPECT_EQ(parseHeader(common_bit15, header), Scan::kInvalid);
  std::vector<std::uint8_t> zero_word = {0xFA, 0x01, 0x00, 0x00};
  EXPECT_EQ(parseHeader(zero_word, header), Scan::kInvalid);
  std::vector<std::uint8_t> three_words = {0xFA, 0x08, 0x01, 0x80, 0x00, 0x80, 0x00, 0x00};
  EXPECT_EQ(parseHeader(three_words, header), Scan::kInvalid);
  std::vector<std::uint8_t> not_sync = {0xFB, 0x01, 0x08, 0x00};
  EXPECT_EQ(parseHeader(not_sync, header), Scan::kInvalid);
}

TEST(BinaryLayout, ScanNeedsMoreUntilComplete) {
  // Example 1 packet: every proper prefix is kNeedMore, the whole is 18 bytes.
  std::vector<std::uint8_t> packet = {0xFA, 0x01, 0x08, 0x00, 0x93, 0x50, 0x2E, 0x42, 0x83,
                                      0x3E, 0xF1, 0x3F, 0x48, 0xB5, 0x04, 0xBB, 0x92, 0x88};
  for (std::size_t n = 0; n < packet.size(); ++n)
    EXPECT_EQ(scanPacket(std::span(packet).first(n)).state, Scan::kNeedMore) << n;
  PacketScan scan = scanPacket(packet);
  EXPECT_EQ(scan.state, Scan::kComplete);
  EXPECT_EQ(scan.length, 18u);
}

TEST(BinaryLayout, ScanReadsVariableCounts) {
  // GNSS SatInfo (bit 14) and RawMeas (bit 15): header FA 08 00 C0 01 00.
  // SatInfo with 3 sats: 2 + 24 bytes; RawMeas with 2 sats: 12 + 56 bytes.
  std::vector<std::uint8_t> packet = {0xFA, 0x08, 0x00, 0xC0, 0x01, 0x00};
  packet.push_back(3);  // SatInfo numSats
  packet.resize(packet.size() + 1 + 24, 0);
  std::size_t raw = packet.size();
  packet.resize(raw + 12 + 56 + 2, 0);
  packet[raw + 10] = 2;  // RawMeas numSats
  PacketScan scan = scanPacket(packet);
  EXPECT_EQ(scan.state, Scan::kComplete);
  EXPECT_EQ(scan.length, 6u + 26u + 68u + 2u);
  // Cut just before the RawMeas count: the length is unknown yet.
  EXPECT_EQ(scanPacket(std::span(packet).first(raw + 10)).state, Scan::kNeedMore);
  EXPECT_EQ(scanPacket(std::span(packet).first(raw + 10)).length, 0u);
  OutputSelection s;
  s.set(Group::kGnss, gnss::kSatInfo).set(Group::kGnss, gnss::kRawMeas);
  EXPECT_EQ(s.payloadSize(0), 14u);
  EXPECT_EQ(s.payloadSize(255), 14u + 255u * 36u);
}

TEST(BinaryLayout, ValidAndGroupMask) {
  OutputSelection s;
  EXPECT_FALSE(s.valid());
  s.set(Group::kTime, time::kTimeStatus).set(Group::kIns, ins::kVelU);
  EXPECT_TRUE(s.valid());
  EXPECT_EQ(s.groupMask(), 0x22);
  s.set(Group::kTime, 10);  // reserved
  EXPECT_FALSE(s.valid());
}

}  // namespace
}  // namespace vn::protocol::binary
