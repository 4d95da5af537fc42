// Binary output registers 75-77: the manual's configuration examples
// (4.2.3-4.2.6) parsed and re-formatted, the write checks, bandwidth and
// minimum baud, and field names.
#include "vn/protocol/binary_output_config.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vn/protocol/binary_output.h"

namespace vn::protocol::binary {
namespace {

// The register's field list from a command as the manual prints it:
// "\$VNWRG,75,2,16,01,0029*XX" -> "2,16,01,0029".  The manual's text escapes
// '$' as "\$" and puts spaces after commas in example 2.
std::string registerFields(std::string_view sentence) {
  if (sentence.starts_with("\\")) sentence.remove_prefix(1);
  EXPECT_TRUE(sentence.starts_with("$VNWRG,")) << sentence;
  sentence.remove_prefix(7);
  sentence.remove_prefix(sentence.find(',') + 1);  // register id
  sentence = sentence.substr(0, sentence.find('*'));
  return std::string(sentence);
}

Result<BinaryOutputConfig> parseSentence(std::string_view sentence) {
  return parseBinaryOutputConfig(registerFields(sentence));
}

TEST(BinaryOutputConfig, ManualExample1CommonGroup) {
  // 4.2.4: port 2, 50 Hz, group 1 fields TimeStartup, YawPitchRoll, AngularRate.
  auto c = parseSentence("\\$VNWRG,75,2,16,01,0029*XX");
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->async_mode, 2);
  EXPECT_EQ(c->rate_divisor, 16);
  OutputSelection s;
  s.set(Group::kCommon, common::kTimeStartup)
      .set(Group::kCommon, common::kYawPitchRoll)
      .set(Group::kCommon, common::kAngularRate);
  EXPECT_EQ(c->selection, s);
  EXPECT_EQ(formatBinaryOutputConfig(*c), "2,16,01,0029");
  EXPECT_EQ(outputRateHz(*c), 50.0);
}

TEST(BinaryOutputConfig, ManualExample2MultipleGroupsWithSpaces) {
  // 4.2.5: groups 0x15 = Common, IMU, Attitude.
  auto c = parseSentence("\\$VNWRG, 75, 1, 16, 15, 0001, 000C, 0014*XX");
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->async_mode, 1);
  EXPECT_EQ(c->rate_divisor, 16);
  OutputSelection s;
  s.set(Group::kCommon, common::kTimeStartup)
      .set(Group::kImu, imu::kUncompAccel)
      .set(Group::kImu, imu::kUncompGyro)
      .set(Group::kAttitude, attitude::kQuaternion)
      .set(Group::kAttitude, attitude::kMagNed);
  EXPECT_EQ(c->selection, s);
  EXPECT_EQ(formatBinaryOutputConfig(*c), "1,16,15,0001,000C,0014");
}

TEST(BinaryOutputConfig, ManualExample3ExtensionWords) {
  // 4.2.6: five words for four groups; GNSS 8006,0001 = Tow, Week, RawMeas.
  auto c = parseSentence("$VNWRG,75,1,160,1D,0001,000C,8006,0001,0014*XX");
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->rate_divisor, 160);
  EXPECT_EQ(c->selection.fields[3], (1u << gnss::kTow) | (1u << gnss::kWeek) | (1u << gnss::kRawMeas));
  EXPECT_EQ(c->selection.fields[0], 0x0001u);
  EXPECT_EQ(c->selection.fields[2], 0x000Cu);
  EXPECT_EQ(c->selection.fields[4], 0x0014u);
  EXPECT_EQ(formatBinaryOutputConfig(*c), "1,160,1D,0001,000C,8006,0001,0014");
  EXPECT_EQ(outputRateHz(*c), 5.0);
}

TEST(BinaryOutputConfig, RegisterExampleResponseWithoutPadding) {
  // 5.2.11 prints "\$VNWRG,75,2,4,1,8*XX": group 1, YawPitchRoll, 200 Hz.
  auto c = parseSentence("\\$VNWRG,75,2,4,1,8*XX");
  ASSERT_TRUE(c.ok()) << c.message();
  OutputSelection s;
  s.set(Group::kCommon, common::kYawPitchRoll);
  EXPECT_EQ(c->selection, s);
  EXPECT_EQ(outputRateHz(*c), 200.0);
  EXPECT_EQ(formatBinaryOutputConfig(*c), "2,4,01,0008");
}

TEST(BinaryOutputConfig, FactoryDefaultIsOff) {
  // 5.2 factory defaults: "0, 0, 0".
  auto c = parseBinaryOutputConfig("0, 0, 0");
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_TRUE(c->selection.empty());
  EXPECT_EQ(bytesPerSecond(*c), 0.0);
  EXPECT_EQ(formatBinaryOutputConfig(*c), "0,0,00");
  EXPECT_TRUE(parseBinaryOutputConfig(formatBinaryOutputConfig(*c)).ok());
}

TEST(BinaryOutputConfig, FormatParsesBack) {
  BinaryOutputConfig c;
  c.async_mode = 3;
  c.rate_divisor = 65535;
  c.selection.fields = {0x7FFF, 0x03FF, 0x07FF, 0xFFFF, 0x11FE, 0x07FF};
  std::string text = formatBinaryOutputConfig(c);
  EXPECT_EQ(text, "3,65535,3F,7FFF,03FF,07FF,FFFF,0001,11FE,07FF");
  auto back = parseBinaryOutputConfig(text);
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(*back, c);
  // Lower-case hex is accepted as well.
  EXPECT_EQ(*parseBinaryOutputConfig("3,65535,3f,7fff,03ff,07ff,ffff,0001,11fe,07ff"), c);
}

void expectError(std::string_view fields, ErrorCode code, std::string_view mentions) {
  auto c = parseBinaryOutputConfig(fields);
  ASSERT_FALSE(c.ok()) << fields;
  EXPECT_EQ(deviceError(c.status()), code) << fields << ": " << c.message();
  EXPECT_NE(c.message().find(mentions), std::string::npos) << fields << ": " << c.message();
}

TEST(BinaryOutputConfig, WriteChecks) {
  expectError("4,16,01,0008", ErrorCode::kInvalidParameter, "AsyncMode 4");
  expectError("1,16,40,0008", ErrorCode::kInvalidParameter, "bit 6 or 7");
  expectError("1,16,81,0008,0001", ErrorCode::kInvalidParameter, "bit 6 or 7");
  expectError("1,16,10,0001", ErrorCode::kInvalidParameter, "reserved field bit 0");
  expectError("1,16,01,8000,0001", ErrorCode::kInvalidParameter, "reserved field bit 15");
  expectError("1,16,02,0400", ErrorCode::kInvalidParameter, "reserved field bit 10");
  expectError("1,16,05,0008", ErrorCode::kInvalidParameter, "run out");
  expectError("1,16,01,0008,0010", ErrorCode::kInvalidParameter, "extra");
  expectError("1,16,08,8006", ErrorCode::kInvalidParameter, "run out");
  expectError("1,16,08,8001,8000,0001", ErrorCode::kInvalidParameter, "third field word");
  expectError("1,16,01,0000", ErrorCode::kInvalidParameter, "selects no field");
  expectError("1,16,01,00G8", ErrorCode::kInvalidParameter, "'00G8'");
  expectError("1,16,01,00008", ErrorCode::kInvalidParameter, "'00008'");
  expectError("1,16,100,0008", ErrorCode::kInvalidParameter, "OutputGroup '100'");
  expectError("1,-16,01,0008", ErrorCode::kInvalidParameter, "RateDivisor");
  expectError("1,65536,01,0008", ErrorCode::kInvalidParameter, "RateDivisor");
  expectError("1,,01,0008", ErrorCode::kInvalidParameter, "RateDivisor ''");
  expectError("1,16", ErrorCode::kNotEnoughParameters, "AsyncMode,RateDivisor,OutputGroup");
  expectError("", ErrorCode::kNotEnoughParameters, "AsyncMode");
  expectError("1,16,3F,1,1,1,1,1,1,1,1,1,1,1,1,1", ErrorCode::kTooManyParameters, "more than 15");

  BinaryOutputConfig c;
  c.async_mode = 2;
  EXPECT_TRUE(validate(c).ok());
  c.selection.set(Group::kTime, 12);
  EXPECT_EQ(deviceError(validate(c)), ErrorCode::kInvalidParameter);
  EXPECT_EQ(deviceError(Status::Ok()), std::nullopt);
}

TEST(BinaryOutputConfig, Bandwidth) {
  // Example 1 (4.2.4): sync 1 + group byte 1 + one word 2 + TimeStartup 8 +
  // YawPitchRoll 12 + AngularRate 12 + CRC 2 = 38 bytes at 50 Hz.
  auto c = parseBinaryOutputConfig("2,16,01,0029");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(packetSize(c->selection), 38u);
  EXPECT_EQ(bytesPerSecond(*c), 1900.0);
  EXPECT_TRUE(sendsOnPort(*c, 2));
  EXPECT_FALSE(sendsOnPort(*c, 1));
  std::vector<BinaryOutputConfig> one = {*c};
  EXPECT_EQ(deviceError(checkBaudRate(one, 2, 9600)), ErrorCode::kInsufficientBaudRate);
  EXPECT_TRUE(checkBaudRate(one, 2, 19200).ok());
  EXPECT_TRUE(checkBaudRate(one, 1, 9600).ok());  // nothing on port 1
  EXPECT_EQ(*minimumBaudRate(one, 2), 19200u);

  // Example 3 (4.2.6): header 1 + 1 + five words 10; payload TimeStartup 8,
  // UncompAccel 12, UncompGyro 12, Tow 8, Week 2, RawMeas 12 + 28 N,
  // Quaternion 16, MagNed 12; CRC 2.  96 bytes, 5 Hz.
  auto c3 = parseBinaryOutputConfig("1,160,1D,0001,000C,8006,0001,0014");
  ASSERT_TRUE(c3.ok());
  EXPECT_EQ(packetSize(c3->selection), 96u);
  EXPECT_EQ(bytesPerSecond(*c3), 480.0);
  EXPECT_EQ(bytesPerSecond(*c3, 20), (96.0 + 20 * 28) * 5);  // 3280 B/s
  std::vector<BinaryOutputConfig> three = {*c3};
  EXPECT_EQ(*minimumBaudRate(three, 1, 20), 38400u);

  // Divisor 0 or AsyncMode 0: nothing at a fixed rate.
  BinaryOutputConfig polled = *c;
  polled.rate_divisor = 0;
  EXPECT_EQ(bytesPerSecond(polled), 0.0);
  BinaryOutputConfig off = *c;
  off.async_mode = 0;
  EXPECT_EQ(bytesPerSecond(off), 0.0);
  EXPECT_FALSE(sendsOnPort(off, 2));
}

TEST(BinaryOutputConfig, BaudLimitIsInclusive) {
  // 18-byte YawPitchRoll packets (example 4.3.7 case 1) at 800/15 Hz are
  // exactly 960 B/s = 9600 / 10.
  BinaryOutputConfig c;
  c.async_mode = 1;
  c.rate_divisor = 15;
  c.selection.set(Group::kCommon, common::kYawPitchRoll);
  std::vector<BinaryOutputConfig> v = {c};
  EXPECT_TRUE(checkBaudRate(v, 1, 9600).ok());
  EXPECT_EQ(*minimumBaudRate(v, 1), 9600u);
  v[0].rate_divisor = 14;  // 1028.6 B/s
  EXPECT_FALSE(checkBaudRate(v, 1, 9600).ok());
  EXPECT_EQ(*minimumBaudRate(v, 1), 19200u);
}

TEST(BinaryOutputConfig, MinimumBaudSumsTheConfigsOfAPort) {
  BinaryOutputConfig ypr800;  // 18 B x 800 Hz = 14400 B/s on port 1
  ypr800.async_mode = 1;
  ypr800.rate_divisor = 1;
  ypr800.selection.set(Group::kCommon, common::kYawPitchRoll);
  BinaryOutputConfig both = *parseBinaryOutputConfig("3,16,01,0029");  // 1900 B/s on both ports
  BinaryOutputConfig imu_all;  // 4 + 110 + 2 = 116 B x 800 Hz = 92800 B/s on port 2
  imu_all.async_mode = 2;
  imu_all.rate_divisor = 1;
  imu_all.selection.fields[2] = 0x07FF;
  EXPECT_EQ(packetSize(imu_all.selection), 116u);
  std::vector<BinaryOutputConfig> configs = {ypr800, both, imu_all};
  // Port 1: 16300 B/s needs 163000 baud.
  EXPECT_EQ(*minimumBaudRate(configs, 1), 230400u);
  // Port 2: 94700 B/s is more than 921600 carries.
  auto port2 = minimumBaudRate(configs, 2);
  ASSERT_FALSE(port2.ok());
  EXPECT_EQ(deviceError(port2.status()), ErrorCode::kInsufficientBaudRate);
  EXPECT_NE(port2.message().find("94700"), std::string::npos) << port2.message();
  // Without the port-1-only config, port 2 still needs 94700; without imu_all, 19200.
  std::vector<BinaryOutputConfig> light = {ypr800, both};
  EXPECT_EQ(*minimumBaudRate(light, 2), 19200u);
  EXPECT_FALSE(minimumBaudRate(light, 3).ok());
}

TEST(BinaryFieldNames, NamesEveryFieldAndParsesItBack) {
  EXPECT_EQ(fieldName(Group::kImu, imu::kUncompAccel), "Imu.UncompAccel");
  EXPECT_EQ(fieldName(Group::kCommon, common::kDeltaThetaVel), "Common.DeltaThetaVel");
  EXPECT_EQ(fieldName(Group::kGnss, gnss::kRawMeas), "Gnss.RawMeas");
  EXPECT_EQ(fieldName(Group::kAttitude, 0), "");
  int count = 0;
  for (int g = 0; g < kGroupCount; ++g) {
    for (int bit = 0; bit < 16; ++bit) {
      std::string name = fieldName(Group(g), bit);
      if (name.empty()) continue;
      ++count;
      auto s = selectionFromNames(std::string_view(name));
      ASSERT_TRUE(s.ok()) << name << ": " << s.message();
      OutputSelection one;
      one.set(Group(g), bit);
      EXPECT_EQ(*s, one) << name;
    }
  }
  // Manual 4.2.2: 15 + 10 + 11 + 16 + 9 + 11 defined fields.
  EXPECT_EQ(count, 72);
}

TEST(BinaryFieldNames, SelectionFromNamesAndList) {
  auto s = selectionFromNames("Common.YawPitchRoll, imu.TEMP");
  ASSERT_TRUE(s.ok()) << s.message();
  OutputSelection example2;  // manual 4.3.7 case 2
  example2.set(Group::kCommon, common::kYawPitchRoll).set(Group::kImu, imu::kTemp);
  EXPECT_EQ(*s, example2);
  EXPECT_EQ(fieldNames(example2), (std::vector<std::string>{"Common.YawPitchRoll", "Imu.Temp"}));
  auto alias = selectionFromNames("GNSS1.Fix,IMU.Pres");
  ASSERT_TRUE(alias.ok()) << alias.message();
  EXPECT_TRUE(alias->has(Group::kGnss, gnss::kFix));
  EXPECT_TRUE(alias->has(Group::kImu, imu::kPres));

  auto unknown = selectionFromNames("Imu.Foo");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.message().find("UncompAccel"), std::string::npos) << unknown.message();
  EXPECT_FALSE(selectionFromNames("Bogus.Temp").ok());
  EXPECT_FALSE(selectionFromNames("Temp").ok());
  EXPECT_FALSE(selectionFromNames("Imu.Temp,,Imu.Pres").ok());
}

}  // namespace
}  // namespace vn::protocol::binary
