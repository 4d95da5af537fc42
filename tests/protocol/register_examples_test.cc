// Every example response/command the manual prints for a register: its
// checksum or CRC is checked with checksum8/crc16, it is parsed into typed
// values and formatted back, and the result must equal the manual's text
// byte for byte.  Where the printed text does not verify, the test checks the
// corrected text that does and asserts that the printed one fails
// (docs/manual-errata.md, "Register catalogue").
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "vn/protocol/checksum.h"
#include "vn/protocol/register_catalogue.h"
#include "vn/protocol/register_value.h"

namespace vn::protocol {
namespace {

// A "$...*CC" message split into what the tests need.
struct Message {
  std::string_view body;      // between '$' and '*'
  std::string_view checksum;  // after '*': 2 hex digits, 4 hex digits, or "XX"
  std::string_view head;      // "VNRRG,08," or "VNYPR,": everything before the register's parameters
  std::string_view parameters;
};

Message split(std::string_view text, bool async_header) {
  Message m;
  EXPECT_EQ(text.front(), '$');
  std::size_t star = text.rfind('*');
  m.body = text.substr(1, star - 1);
  m.checksum = text.substr(star + 1);
  std::size_t first = m.body.find(',');
  std::size_t head_end = async_header ? first + 1 : m.body.find(',', first + 1) + 1;
  m.head = m.body.substr(0, head_end);
  m.parameters = m.body.substr(head_end);
  return m;
}

// What the printed checksum says about the body: true when it verifies.
bool verifies(const Message& m) {
  unsigned printed = static_cast<unsigned>(std::stoul(std::string(m.checksum), nullptr, 16));
  if (m.checksum.size() == 2) return checksum8(m.body) == printed;
  return crc16(m.body) == printed;
}

int registerIdOf(const Message& m) {
  std::string_view id = m.head.substr(6, m.head.size() - 7);
  return std::stoi(std::string(id));
}

// Parses the parameters with the register's spec and rebuilds the message
// with the formatted values; returns the rebuilt text.
std::string roundTrip(std::string_view text, const RegisterSpec* spec = nullptr) {
  bool async_header = text.substr(1, 5) != "VNRRG" && text.substr(1, 5) != "VNWRG";
  Message m = split(text, async_header);
  if (!spec) spec = findRegister(registerIdOf(m));
  EXPECT_NE(spec, nullptr) << text;
  if (!spec) return {};
  RegisterResult<RegisterValue> value = parseAsciiFields(*spec, m.parameters);
  EXPECT_TRUE(value.ok()) << text << ": " << value.message();
  if (!value) return {};
  std::string rebuilt = "$";
  rebuilt += m.head;
  rebuilt += formatAsciiFields(*value);
  rebuilt += "*";
  rebuilt += m.checksum;
  return rebuilt;
}

// An example whose printed checksum verifies and which must be reproduced exactly.
void expectVerifiedExample(std::string_view text) {
  bool async_header = text.substr(1, 5) != "VNRRG" && text.substr(1, 5) != "VNWRG";
  Message m = split(text, async_header);
  EXPECT_TRUE(verifies(m)) << "printed checksum does not verify: " << text;
  EXPECT_EQ(roundTrip(text), text);
}

// --- System (chapter 5) ---------------------------------------------------------------

TEST(RegisterExamples, YawPitchRollIn351) { expectVerifiedExample("$VNRRG,08,-114.314,+000.058,-001.773*5F"); }

TEST(RegisterExamples, ReadWriteRegisterCommands) {
  expectVerifiedExample("$VNRRG,5,9600*65");  // 5.1.1 response
  expectVerifiedExample("$VNWRG,5,9600*60");  // 5.1.2 command and response
}

TEST(RegisterExamples, UserTag) { expectVerifiedExample("$VNRRG,00,SENSOR_A14*52"); }
TEST(RegisterExamples, HardwareRevisionCrc) { expectVerifiedExample("$VNRRG,02,3*9472"); }
TEST(RegisterExamples, SerialNumberIsZeroPaddedToTenDigits) { expectVerifiedExample("$VNRRG,03,0100011981*5D"); }

TEST(RegisterExamples, FirmwareVersionCorrected) {
  // Printed "0.2.0.0.1" (five numbers) fails the CRC; "2.0.0.1" verifies.
  EXPECT_FALSE(verifies(split("$VNRRG,04,0.2.0.0.1*9986", false)));
  expectVerifiedExample("$VNRRG,04,2.0.0.1*9986");
  RegisterResult<RegisterValue> v = parseAsciiFields(*findRegister(4), "2.0.0.1");
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v->integer("MajorVersion"), 2);
  EXPECT_EQ(v->integer("HotFix"), 1);
  // Five numbers are not a firmware version.
  EXPECT_EQ(parseAsciiFields(*findRegister(4), "0.2.0.0.1").code(), ErrorCode::kInvalidParameter);
}

TEST(RegisterExamples, BaudRateAdorAdof) {
  expectVerifiedExample("$VNWRG,05,115200*58");
  expectVerifiedExample("$VNWRG,06,0*6C");
  expectVerifiedExample("$VNWRG,07,40*59");
}

TEST(RegisterExamples, SynchronizationControl) {
  expectVerifiedExample("$VNRRG,32,3,0,0,0,6,1,0,100000000,0*6B");
}

TEST(RegisterExamples, AsyncYprFromCommunicationProtocolSection) {
  // 5.2.10: the VNYPR message carries register 8's fields.
  const RegisterSpec* ypr = findRegister(8);
  ASSERT_EQ(ypr->async_header, "VNYPR");
  std::string_view text = "$VNYPR,+010.071,+000.278,-002.026*60";
  EXPECT_TRUE(verifies(split(text, true)));
  EXPECT_EQ(roundTrip(text, ypr), text);
}

TEST(RegisterExamples, BinaryOutputRegisterPrintsGroupsInHex) {
  // The register's own example "$VNWRG,75,2,4,1,8*XX" has no checksum to
  // decide it; chapter 4 prints OutputGroup with 2 and OutputField with 4
  // hex digits, which is how vnstack formats them (errata).
  for (int id : {75, 76, 77}) {
    const RegisterSpec* spec = findRegister(id);
    RegisterResult<RegisterValue> v = parseAsciiFields(*spec, "2,4,1,8");
    ASSERT_TRUE(v.ok()) << v.message();
    EXPECT_EQ(formatAsciiFields(*v), "2,4,01,0008");
    EXPECT_TRUE(validate(*v).ok());
  }
}

TEST(RegisterExamples, BinaryOutputChapter4Case1) {
  std::string_view text = "$VNWRG,75,2,16,01,0029*XX";
  EXPECT_EQ(roundTrip(text), text);
  RegisterResult<RegisterValue> v = parseAsciiFields(*findRegister(75), split(text, false).parameters);
  ASSERT_TRUE(v.ok());
  RegisterResult<BinaryOutputConfig> c = binaryOutputConfig(*v);
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->async_mode, 2);
  EXPECT_EQ(c->rate_divisor, 16);
  binary::OutputSelection expected;  // TimeStartup, YawPitchRoll, AngularRate (manual 4.2.4)
  expected.set(binary::Group::kCommon, 0).set(binary::Group::kCommon, 3).set(binary::Group::kCommon, 5);
  EXPECT_EQ(c->selection, expected);
}

TEST(RegisterExamples, BinaryOutputChapter4Case2WithSpaces) {
  // Printed with a space after each comma; the values are accepted and the
  // device's own formatting has no spaces.
  RegisterResult<RegisterValue> v = parseAsciiFields(*findRegister(75), " 1, 16, 15, 0001, 000C, 0014");
  ASSERT_TRUE(v.ok()) << v.message();
  EXPECT_EQ(formatAsciiFields(*v), "1,16,15,0001,000C,0014");
  RegisterResult<BinaryOutputConfig> c = binaryOutputConfig(*v);
  ASSERT_TRUE(c.ok()) << c.message();
  binary::OutputSelection expected;  // manual 4.2.5
  expected.set(binary::Group::kCommon, 0)
      .set(binary::Group::kImu, 2)
      .set(binary::Group::kImu, 3)
      .set(binary::Group::kAttitude, 2)
      .set(binary::Group::kAttitude, 4);
  EXPECT_EQ(c->selection, expected);
}

TEST(RegisterExamples, BinaryOutputChapter4Case3ExtensionWord) {
  std::string_view text = "$VNWRG,75,1,160,1D,0001,000C,8006,0001,0014*XX";
  EXPECT_EQ(roundTrip(text), text);
  RegisterResult<RegisterValue> v = parseAsciiFields(*findRegister(75), split(text, false).parameters);
  ASSERT_TRUE(v.ok());
  RegisterResult<BinaryOutputConfig> c = binaryOutputConfig(*v);
  ASSERT_TRUE(c.ok()) << c.message();
  binary::OutputSelection expected;  // manual 4.2.6: GNSS bits 1, 2 and 15 (RawMeas)
  expected.set(binary::Group::kCommon, 0)
      .set(binary::Group::kImu, 2)
      .set(binary::Group::kImu, 3)
      .set(binary::Group::kGnss, 1)
      .set(binary::Group::kGnss, 2)
      .set(binary::Group::kGnss, 15)
      .set(binary::Group::kAttitude, 2)
      .set(binary::Group::kAttitude, 4);
  EXPECT_EQ(c->selection, expected);
  // And back: the selection gives the same words.
  EXPECT_EQ(formatAsciiFields(binaryOutputValue(*findRegister(75), *c)), "1,160,1D,0001,000C,8006,0001,0014");
}

TEST(RegisterExamples, NmeaOutputRegisters) {
  EXPECT_EQ(roundTrip("$VNWRG,101,1,5,0,0,1FF*XX"), "$VNWRG,101,1,5,0,0,1FF*XX");
  EXPECT_EQ(roundTrip("$VNWRG,102,1,5,0,0,1FF*XX"), "$VNWRG,102,1,5,0,0,1FF*XX");
  RegisterResult<RegisterValue> v = parseAsciiFields(*findRegister(101), "1,5,0,0,1FF");
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v->integer("MessageSelection"), 0x1FF);
  EXPECT_TRUE(validate(*v).ok());
}

// --- IMU (chapter 6) -------------------------------------------------------------------

TEST(RegisterExamples, ImuMeasurements) {
  // Printed across two lines in the manual; joined, the checksum verifies.
  expectVerifiedExample(
      "$VNRRG,54,-02.0841,+00.6045,+02.8911,+00.381,-00.154,-09.657,-00.005683,+00.000262,+00.001475,+21.6,"
      "+00099.761*5B");
}

TEST(RegisterExamples, DeltaThetaDeltaVelocity) {
  expectVerifiedExample("$VNRRG,80,+0.665016,-000.119,-000.409,-000.025,+000.011,-000.084,-006.702*6A");
}

TEST(RegisterExamples, Compensations) {
  expectVerifiedExample("$VNRRG,23,1,0,0,0,1,0,0,0,1,0,0,0*73");
  expectVerifiedExample("$VNRRG,25,1,0,0,0,1,0,0,0,1,0,0,0*75");
  expectVerifiedExample("$VNRRG,84,1,0,0,0,1,0,0,0,1,0,0,0*7E");
  expectVerifiedExample("$VNRRG,26,1,0,0,0,1,0,0,0,1*6A");
}

TEST(RegisterExamples, ImuFilteringConfiguration) { expectVerifiedExample("$VNRRG,85,0,5,5,5,0,0,3,3,3,0*78"); }

TEST(RegisterExamples, DeltaThetaConfigurationHasFiveParameters) {
  // Printed with four zeros, which fails the checksum; the register has five
  // fields and five zeros verify.
  EXPECT_FALSE(verifies(split("$VNRRG,82,0,0,0,0*65", false)));
  expectVerifiedExample("$VNRRG,82,0,0,0,0,0*65");
  EXPECT_EQ(parseAsciiFields(*findRegister(82), "0,0,0,0").code(), ErrorCode::kNotEnoughParameters);
}

// --- GNSS (chapter 7) --------------------------------------------------------------------

TEST(RegisterExamples, GnssSolutions) {
  expectVerifiedExample(
      "$VNRRG,58,333733.000159,1694,3,05,+32.95622080,-096.71415970,+00169.457,-000.850,-000.580,-002.860,"
      "+005.573,+003.644,+009.760,+003.320,2.00E-08*0E");
  expectVerifiedExample(
      "$VNRRG,59,333752.800322,1694,3,06,-0626351.600,-5320522.490,+3449975.910,-000.810,-002.970,+000.850,"
      "+010.170,+010.170,+010.170,+002.740,1.80E-08*35");
}

TEST(RegisterExamples, GnssConfiguration) { expectVerifiedExample("$VNRRG,55,0,0,5,0,1*6B"); }

TEST(RegisterExamples, GnssAntennaOffsetCorrected) {
  // "0,0,0" fails the 8-bit checksum; the fixed format the other GNSS
  // registers use, "+00.000" three times, verifies (a likely reading of an
  // 8-bit XOR, not a proof: see errata).
  EXPECT_FALSE(verifies(split("$VNRRG,57,0,0,0*68", false)));
  expectVerifiedExample("$VNRRG,57,+00.000,+00.000,+00.000*68");
  RegisterResult<RegisterValue> v = parseAsciiFields(*findRegister(57), "0,0,0");
  ASSERT_TRUE(v.ok());  // a host may still write it that way
}

// --- Attitude (chapter 8) -----------------------------------------------------------------

TEST(RegisterExamples, AttitudeMeasurements) {
  expectVerifiedExample("$VNRRG,8,+006.271,+000.031,-002.000*66");
  expectVerifiedExample("$VNRRG,9,-0.017386,-0.000303,+0.055490,+0.998308*4F");
  expectVerifiedExample(
      "$VNRRG,27,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,-0.001222,-0.000450,"
      "-0.001218*4F");
  expectVerifiedExample(
      "$VNRRG,15,-0.017057,-0.000767,+0.056534,+0.998255,+1.0670,-0.2568,+3.0696,-0.019,+0.320,-09.802,-0.002801,"
      "-0.001186,-0.001582*65");
  expectVerifiedExample("$VNRRG,17,+1.0647,-0.2498,+3.0628*66");
  expectVerifiedExample("$VNRRG,18,+00.013,+00.354,-09.801*65");
  expectVerifiedExample("$VNRRG,19,+0.002112,-0.000362,-0.000876*6C");
  expectVerifiedExample(
      "$VNRRG,20,+1.0684,-0.2578,+3.0649,-00.005,+00.341,-09.780,-0.000963,+0.000840,-0.000466*64");
  expectVerifiedExample("$VNRRG,115,-00.122,+00.029,+00.031*51");
}

TEST(RegisterExamples, YbaExamplePrintedUnderRegister240IsRegister239) {
  // Printed as "$VNRRG,240,..." in the YIA section; the checksum verifies
  // only with 239 (YBA), whose own section lost its example.
  std::string_view printed =
      "$VNRRG,240,-124.642,+000.993,-000.203,+00.009,-00.027,+00.084,-0.000479,-0.000522,+00.000076*5F";
  EXPECT_FALSE(verifies(split(printed, false)));
  expectVerifiedExample(
      "$VNRRG,239,-124.642,+000.993,-000.203,+00.009,-00.027,+00.084,-0.000479,-0.000522,+00.000076*5F");
}

TEST(RegisterExamples, VpeBasicControl) { expectVerifiedExample("$VNRRG,35,1,1,1,1*75"); }

TEST(RegisterExamples, HeaveConfigurationCorrected) {
  // The CRC of the printed "0,0.05,20.0,...,0.0,0.0" is 0xF820, not 0x8F51;
  // the shortest formatting "0,0.05,20,0.05,0.08,0,0" gives 0x8F51.
  EXPECT_FALSE(verifies(split("$VNRRG,116,0,0.05,20.0,0.05,0.08,0.0,0.0*8F51", false)));
  expectVerifiedExample("$VNRRG,116,0,0.05,20,0.05,0.08,0,0*8F51");
}

// --- INS (chapter 9) -------------------------------------------------------------------------

TEST(RegisterExamples, InsSolutions) {
  // The manual breaks these lines after a sign ("- 000.225"); the spaces are
  // layout, not data (an even number of them, so the XOR cannot tell).
  expectVerifiedExample(
      "$VNRRG,63,333811.902862,1694,0004,+009.500,-004.754,-000.225,+32.95602815,-096.71424297,+00171.195,"
      "-000.840,-000.396,-000.109,07.8,01.6,0.23*5F");
  expectVerifiedExample(
      "$VNRRG,64,333837.222917,1694,0004,+009.315,-004.767,-000.193,-0626356.433,-5320530.947,+3449961.679,"
      "-000.224,-000.476,-000.564,07.7,01.5,0.22*65");
  RegisterResult<RegisterValue> v = parseAsciiFields(
      *findRegister(63),
      "333811.902862,1694,0004,+009.500,-004.754,-000.225,+32.95602815,-096.71424297,+00171.195,-000.840,-000.396,"
      "-000.109,07.8,01.6,0.23");
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v->integer("Status"), 0x0004);  // hexadecimal
  EXPECT_DOUBLE_EQ(v->real("Latitude"), 32.95602815);
}

TEST(RegisterExamples, InsStatesPrintAngularRateAfterAttitude) {
  const char* lla =
      "$VNRRG,72,+170.420,+001.398,+001.806,+00.000295,-00.000911,-00.000905,+32.95680804,-096.71414860,"
      "+00179.592,+000.181,-000.073,-000.050,+00.209,-00.322,-10.040*52";
  expectVerifiedExample(lla);
  const char* ecef =
      "$VNRRG,73,+170.558,+001.267,+001.762,+00.001502,-00.000403,+00.000394,-626343.88590823,-5320499.92650050,"
      "+3450022.606,+000.001,-000.010,+000.094,+00.255,-00.308,-10.060*50";
  expectVerifiedExample(ecef);
  // The async form carries the same fields.
  std::string_view async =
      "$VNISE,+170.558,+001.267,+001.762,+00.001502,-00.000403,+00.000394,-626343.88590823,-5320499.92650050,"
      "+3450022.606,+000.001,-000.010,+000.094,+00.255,-00.308,-10.060*XX";
  EXPECT_EQ(roundTrip(async, findRegister(73)), async);
  // Magnitudes identify the triples: ~1e-4 rad/s rates, ~-10 m/s^2 accel Z.
  RegisterResult<RegisterValue> v = parseAsciiFields(*findRegister(72), split(lla, false).parameters);
  ASSERT_TRUE(v.ok());
  EXPECT_NEAR(v->real("AngularRateX"), 0.000295, 1e-9);
  EXPECT_NEAR(v->real("AccelZ"), -10.040, 1e-5);
  EXPECT_NEAR(v->real("Latitude"), 32.95680804, 1e-12);
}

TEST(RegisterExamples, InsBasicConfiguration) { expectVerifiedExample("$VNRRG,67,3,1,1,0*71"); }

TEST(RegisterExamples, StartupFilterBiasHasSevenParameters) {
  // Printed "$ VNWRG,74,0,0,0,0,0,0*69" (six zeros) fails; seven verify.
  EXPECT_FALSE(verifies(split("$VNWRG,74,0,0,0,0,0,0*69", false)));
  expectVerifiedExample("$VNWRG,74,0,0,0,0,0,0,0*69");
}

// --- Hard/soft iron, world models (chapters 10, 11) ---------------------------------------------

TEST(RegisterExamples, MagnetometerCalibrationControl) { expectVerifiedExample("$VNRRG,44,1,2,5*69"); }

TEST(RegisterExamples, CalculatedMagnetometerCalibration) {
  // Printed as "$VNRRG,46,..." in register 47's section; that checksum
  // verifies for 46, so the example's ID was mistyped before its checksum was
  // computed.  Register 47's own response is the same values with ID 47.
  Message m = split("$VNRRG,46,1,0,0,0,1,0,0,0,1,0,0,0*70", false);
  EXPECT_TRUE(verifies(m));
  const RegisterSpec* spec = findRegister(47);
  RegisterResult<RegisterValue> v = parseAsciiFields(*spec, m.parameters);
  ASSERT_TRUE(v.ok()) << v.message();
  EXPECT_EQ(formatAsciiFields(*v), m.parameters);
  std::string corrected = "VNRRG,47," + formatAsciiFields(*v);
  EXPECT_EQ(checksum8(corrected), 0x71);
}

TEST(RegisterExamples, ReferenceVectors) { expectVerifiedExample("$VNWRG,21,1,0,1.8,0,0,-9.79375*56"); }

TEST(RegisterExamples, ReferenceVectorConfigurationHasNineParameters) {
  // Printed with eight parameters; one reserved 0 is missing (checksum 0x52
  // printed 0x4E); with it the checksum verifies.
  EXPECT_FALSE(verifies(split("$VNRRG,83,0,0,0,1000,0.000,+00.0000000,+000.0000000,+00000.000*4E", false)));
  expectVerifiedExample("$VNRRG,83,0,0,0,0,1000,0.000,+00.0000000,+000.0000000,+00000.000*4E");
}

// --- SPI (manual 3.6.3, 5.1.1, 5.1.2) --------------------------------------------------------

std::vector<std::uint8_t> encode(const RegisterValue& v) {
  std::vector<std::uint8_t> out(binarySize(v));
  Result<std::size_t> n = encodeBinary(v, out);
  EXPECT_TRUE(n.ok()) << n.message();
  return out;
}

TEST(RegisterSpiExamples, BaudRate115200) {
  RegisterResult<RegisterValue> v = parseAsciiFields(*findRegister(5), "115200");
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(encode(*v), (std::vector<std::uint8_t>{0x00, 0xC2, 0x01, 0x00}));
}

TEST(RegisterSpiExamples, BaudRate9600ReadAndWrite) {
  // 5.1.1/5.1.2: payload 80 25 00 00.
  std::vector<std::uint8_t> payload = {0x80, 0x25, 0x00, 0x00};
  RegisterResult<RegisterValue> v = decodeBinary(*findRegister(5), payload);
  ASSERT_TRUE(v.ok()) << v.message();
  EXPECT_EQ(v->integer("BaudRate"), 9600);
  EXPECT_EQ(v->size(), 1u);  // no serial port on SPI
  EXPECT_EQ(encode(*v), payload);
}

TEST(RegisterSpiExamples, VpeBasicControlWrite) {
  RegisterResult<RegisterValue> v = parseAsciiFields(*findRegister(35), "1,2,1,1");
  ASSERT_TRUE(v.ok());
  EXPECT_TRUE(validate(*v).ok());
  EXPECT_EQ(encode(*v), (std::vector<std::uint8_t>{0x01, 0x02, 0x01, 0x01}));
}

TEST(RegisterSpiExamples, BinaryExamplesFloatLayout) {
  // The float bytes of binary example case 1 (4.3.7) as register 8's payload.
  std::vector<std::uint8_t> payload = {0x93, 0x50, 0x2E, 0x42, 0x83, 0x3E, 0xF1, 0x3F, 0x48, 0xB5, 0x04, 0xBB};
  RegisterResult<RegisterValue> v = decodeBinary(*findRegister(8), payload);
  ASSERT_TRUE(v.ok());
  EXPECT_FLOAT_EQ(static_cast<float>(v->real("Yaw")), 43.578686f);
  EXPECT_FLOAT_EQ(static_cast<float>(v->real("Pitch")), 1.8847202f);
  EXPECT_FLOAT_EQ(static_cast<float>(v->real("Roll")), -2.0249654e-3f);
  EXPECT_EQ(encode(*v), payload);
}

TEST(RegisterSpiExamples, PaddingBytesAreZeroAndSkipped) {
  // Register 58: u8 NumSats at 11, then 4 padding bytes before the double at 16.
  RegisterResult<RegisterValue> v = parseAsciiFields(
      *findRegister(58),
      "333733.000159,1694,3,05,+32.95622080,-096.71415970,+00169.457,-000.850,-000.580,-002.860,+005.573,+003.644,"
      "+009.760,+003.320,2.00E-08");
  ASSERT_TRUE(v.ok());
  std::vector<std::uint8_t> bytes = encode(*v);
  ASSERT_EQ(bytes.size(), 72u);
  EXPECT_EQ(bytes[8], 1694 & 0xFF);
  EXPECT_EQ(bytes[9], 1694 >> 8);
  EXPECT_EQ(bytes[10], 3);
  EXPECT_EQ(bytes[11], 5);
  for (int i = 12; i < 16; ++i) EXPECT_EQ(bytes[i], 0) << i;
  double lat = 0;
  std::memcpy(&lat, &bytes[16], 8);  // little-endian host
  EXPECT_DOUBLE_EQ(lat, 32.95622080);
}

}  // namespace
}  // namespace vn::protocol
