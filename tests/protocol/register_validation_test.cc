// The device's rules: each bad value, count or access is refused with the
// error code the device answers with, and the message names the field and
// what would be accepted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include <string>
#include <vector>

#include "vn/protocol/register_catalogue.h"
#include "vn/protocol/register_value.h"

namespace vn::protocol {
namespace {

using ::testing::HasSubstr;

const RegisterSpec& reg(int id) { return *findRegister(id); }

// parseWrite's verdict on "$VNWRG,<id>,<parameters>".
RegisterResult<RegisterValue> write(int id, std::string_view parameters) { return parseWrite(reg(id), parameters); }

void expectRefused(int id, std::string_view parameters, ErrorCode code, std::string_view mentions = {}) {
  RegisterResult<RegisterValue> r = write(id, parameters);
  ASSERT_FALSE(r.ok()) << id << ": " << parameters << " was accepted";
  EXPECT_EQ(r.code(), code) << id << ": " << parameters << ": " << r.message();
  if (!mentions.empty()) {
    EXPECT_NE(r.message().find(mentions), std::string::npos) << r.message();
  }
}

void expectAccepted(int id, std::string_view parameters) {
  RegisterResult<RegisterValue> r = write(id, parameters);
  EXPECT_TRUE(r.ok()) << id << ": " << parameters << ": " << r.message();
}

// --- Access and existence -----------------------------------------------------------

TEST(RegisterValidation, ReadOnlyRegisterIsUnauthorizedAccess) {
  for (int id : {1, 2, 3, 4, 8, 54, 58, 63, 72, 115, 239, 240, 46, 47}) {
    expectRefused(id, "1", ErrorCode::kUnauthorizedAccess, "read-only");
  }
  EXPECT_EQ(checkWritable(reg(8)).code(), ErrorCode::kUnauthorizedAccess);
  EXPECT_TRUE(checkWritable(reg(5)).ok());
}

TEST(RegisterValidation, UnknownRegisterIsInvalidRegister) {
  for (int id : {10, 11, 100, 200, 255, 256, -1}) {
    RegisterResult<const RegisterSpec*> r = lookupRegister(id);
    ASSERT_FALSE(r.ok()) << id;
    EXPECT_EQ(r.code(), ErrorCode::kInvalidRegister);
    EXPECT_NE(r.message().find(std::to_string(id)), std::string::npos);
  }
  ASSERT_TRUE(lookupRegister(5).ok());
  EXPECT_EQ((*lookupRegister(5))->id, 5);
}

// --- Parameter counts ---------------------------------------------------------------------

TEST(RegisterValidation, TooFewAndTooManyParameters) {
  expectRefused(5, "", ErrorCode::kNotEnoughParameters, "BaudRate");
  expectRefused(5, "9600,1,2", ErrorCode::kTooManyParameters, "1 to 2");
  expectRefused(23, "1,0,0,0,1,0,0,0,1,0,0", ErrorCode::kNotEnoughParameters, "12");
  expectRefused(23, "1,0,0,0,1,0,0,0,1,0,0,0,0", ErrorCode::kTooManyParameters, "12");
  expectRefused(35, "1,1,1", ErrorCode::kNotEnoughParameters);
  expectRefused(35, "1,1,1,1,1", ErrorCode::kTooManyParameters);
  expectRefused(75, "1,16", ErrorCode::kNotEnoughParameters, "OutputGroup");
  expectRefused(75, "1,16,3F,1,1,1,1,1,1,1,1,1,1,1,1,1", ErrorCode::kTooManyParameters);
  // More commas than any register has fields.
  expectRefused(0, "a,b,c,d,e,f,g,h,i,j,k,l,m,n,o,p,q,r,s,t,u,v,w", ErrorCode::kTooManyParameters);
  expectRefused(0, "SENSOR,A", ErrorCode::kTooManyParameters);
}

TEST(RegisterValidation, OptionalSerialPortIsEchoedOnlyWhenGiven) {
  for (int id : {5, 6, 7}) {
    const char* value = id == 5 ? "115200" : id == 6 ? "14" : "50";
    RegisterResult<RegisterValue> without = write(id, value);
    ASSERT_TRUE(without.ok()) << without.message();
    EXPECT_EQ(formatAsciiFields(*without), value);
    std::string with_port = std::string(value) + ",2";
    RegisterResult<RegisterValue> with = write(id, with_port);
    ASSERT_TRUE(with.ok()) << with.message();
    EXPECT_EQ(formatAsciiFields(*with), with_port);
    EXPECT_EQ(with->integer("SerialPort"), 2);
    expectRefused(id, std::string(value) + ",3", ErrorCode::kInvalidParameter, "SerialPort");
    expectRefused(id, std::string(value) + ",0", ErrorCode::kInvalidParameter, "SerialPort");
  }
}

// --- Accepted values ----------------------------------------------------------------------

TEST(RegisterValidation, BaudRates) {
  for (int baud : {9600, 19200, 38400, 57600, 115200, 128000, 230400, 460800, 921600})
    expectAccepted(5, std::to_string(baud));
  for (int baud : {0, 1200, 4800, 14400, 76800, 250000, 1000000})
    expectRefused(5, std::to_string(baud), ErrorCode::kInvalidParameter, "9600, 19200, 38400");
}

TEST(RegisterValidation, AsyncOutputTypes) {
  const std::vector<int> table = {0, 1, 2, 8, 9, 10, 11, 12, 13, 14, 16, 17, 19, 20, 21, 22, 23, 28, 29, 30, 34};
  for (int v = 0; v <= 40; ++v) {
    bool listed = std::find(table.begin(), table.end(), v) != table.end();
    RegisterResult<RegisterValue> r = write(6, std::to_string(v));
    EXPECT_EQ(r.ok(), listed) << "ADOR " << v;
    if (!listed) {
      EXPECT_EQ(r.code(), ErrorCode::kInvalidParameter);
    }
  }
}

TEST(RegisterValidation, AsyncOutputFrequencies) {
  const std::vector<int> table = {1, 2, 4, 5, 10, 20, 25, 40, 50, 100, 200};
  for (int v = 0; v <= 400; ++v) {
    bool listed = std::find(table.begin(), table.end(), v) != table.end();
    RegisterResult<RegisterValue> r = write(7, std::to_string(v));
    EXPECT_EQ(r.ok(), listed) << "ADOF " << v;
    if (!listed) {
      EXPECT_EQ(r.code(), ErrorCode::kInvalidParameter);
    }
  }
  expectRefused(7, "3", ErrorCode::kInvalidParameter, "Adof");
}

TEST(RegisterValidation, EnumeratedFields) {
  expectRefused(32, "2,0,0,0,6,1,0,100000000,0", ErrorCode::kInvalidParameter, "SyncInMode");
  expectRefused(32, "3,2,0,0,6,1,0,100000000,0", ErrorCode::kInvalidParameter, "SyncInEdge");
  expectRefused(32, "3,0,0,0,4,1,0,100000000,0", ErrorCode::kInvalidParameter, "SyncOutMode");
  expectRefused(30, "0,0,0,0,0,0,1", ErrorCode::kInvalidParameter, "SerialChecksum");  // serial has no "off"
  expectRefused(30, "5,0,0,0,1,0,1", ErrorCode::kInvalidParameter, "SerialCount");
  expectRefused(30, "0,0,0,0,1,2,1", ErrorCode::kInvalidParameter, "SpiChecksum");
  expectRefused(30, "0,0,0,0,1,0,3", ErrorCode::kInvalidParameter, "ErrorMode");
  expectRefused(85, "0,4,4,4,0,0,4,3,3,0", ErrorCode::kInvalidParameter, "AccelFilterMode");
  expectRefused(82, "3,0,0,0,0", ErrorCode::kInvalidParameter, "IntegrationFrame");
  expectRefused(55, "0,0,1,0,1", ErrorCode::kInvalidParameter, "Rate");  // must be 5
  expectRefused(55, "0,4,5,0,1", ErrorCode::kInvalidParameter, "PpsSource");
  expectRefused(35, "2,1,1,1", ErrorCode::kInvalidParameter, "Enable");
  expectRefused(35, "1,3,1,1", ErrorCode::kInvalidParameter, "HeadingMode");
  expectRefused(67, "4,0,1,0", ErrorCode::kInvalidParameter, "Scenario");
  expectRefused(44, "3,3,5", ErrorCode::kInvalidParameter, "HsiMode");
  expectRefused(44, "1,2,5", ErrorCode::kInvalidParameter, "HsiOutput");
  expectRefused(44, "1,3,0", ErrorCode::kInvalidParameter, "1..5");
  expectRefused(44, "1,3,6", ErrorCode::kInvalidParameter, "ConvergeRate");
  expectRefused(83, "2,1,0,0,1000,0,0,0,0", ErrorCode::kInvalidParameter, "UseMagModel");
  expectRefused(101, "4,5,0,0,1", ErrorCode::kInvalidParameter, "Port");
  expectRefused(101, "1,2,0,0,1", ErrorCode::kInvalidParameter, "Rate");
  expectRefused(75, "4,16,01,0001", ErrorCode::kInvalidParameter, "AsyncMode");
  expectAccepted(32, "6,1,4,0,3,0,10,500000,0");
  expectAccepted(44, "2,1,1");
}

TEST(RegisterValidation, ReservedFieldsAndBitsMustBeZero) {
  expectRefused(32, "3,0,0,1,6,1,0,100000000,0", ErrorCode::kInvalidParameter, "Reserved1");
  expectRefused(32, "3,0,0,0,6,1,0,100000000,7", ErrorCode::kInvalidParameter, "Reserved2");
  expectRefused(82, "0,0,0,1,0", ErrorCode::kInvalidParameter, "Reserved1");
  expectRefused(82, "0,0,0,0,1", ErrorCode::kInvalidParameter, "Reserved2");
  expectRefused(83, "1,1,1,0,1000,0,0,0,0", ErrorCode::kInvalidParameter, "Resv1");
  expectRefused(55, "0,0,5,1,1", ErrorCode::kInvalidParameter, "TimeSyncDelta");
  expectRefused(67, "3,0,1,1", ErrorCode::kInvalidParameter, "Resv2");
  expectRefused(101, "1,5,1,0,1", ErrorCode::kInvalidParameter, "Mode");
  expectRefused(101, "1,5,0,1,1", ErrorCode::kInvalidParameter, "Reserved");
  // NMEA selection bits 17-31 are reserved.
  expectAccepted(101, "1,5,0,0,1FFFF");
  expectRefused(101, "1,5,0,0,20000", ErrorCode::kInvalidParameter, "reserved bits 0x20000");
}

TEST(RegisterValidation, NmeaGnssMessagesOnlyAtOneOrFiveHz) {
  expectAccepted(101, "1,20,0,0,2");    // RMC from the INS at 20 Hz
  expectAccepted(101, "1,5,0,0,1");     // RMC from the GNSS at 5 Hz
  expectRefused(101, "1,10,0,0,1", ErrorCode::kInvalidParameter, "GNSS");  // RMC from the GNSS at 10 Hz
  expectRefused(102, "3,20,0,0,80", ErrorCode::kInvalidParameter, "GNSS");  // GSV
}

TEST(RegisterValidation, UserTagCharacters) {
  expectAccepted(0, "SENSOR_A14");
  expectAccepted(0, " ~!#%&()+-./:;<=>?@[]^_{|}");
  expectAccepted(0, "");
  expectRefused(0, "A$B", ErrorCode::kInvalidParameter, "0x24");
  expectRefused(0, "A*B", ErrorCode::kInvalidParameter, "0x2A");
  expectRefused(0, "A\tB", ErrorCode::kInvalidParameter, "0x09");
  expectRefused(0, "A\x7F", ErrorCode::kInvalidParameter, "0x7F");
  expectRefused(0, "caf\xC3\xA9", ErrorCode::kInvalidParameter, "0x20-0x7E");
  // A comma inside one field (the span interface) is refused as a character.
  std::string_view comma[] = {"A,B"};
  RegisterResult<RegisterValue> r = parseWrite(reg(0), comma);
  EXPECT_EQ(r.code(), ErrorCode::kInvalidParameter);
  EXPECT_THAT(r.message(), HasSubstr("0x2C"));
}

TEST(RegisterValidation, UserTagLongerThan20IsTruncated) {
  RegisterResult<RegisterValue> r = write(0, "ABCDEFGHIJKLMNOPQRSTUVWXYZ");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->text(), "ABCDEFGHIJKLMNOPQRST");
  EXPECT_EQ(binarySize(*r), 20u);
}

TEST(RegisterValidation, ReferenceFrameRotationMustBeARotation) {
  expectAccepted(26, "1,0,0,0,1,0,0,0,1");
  expectAccepted(26, "0,1,0,-1,0,0,0,0,1");                        // 90 deg about z
  expectAccepted(26, "0.70710678,0.70710678,0,-0.70710678,0.70710678,0,0,0,1");  // 45 deg about z
  expectRefused(26, "1,0,0,0,1,0,0,0,-1", ErrorCode::kInvalidParameter, "right-handed");  // a reflection
  expectRefused(26, "0.5,0,0,0,1,0,0,0,1", ErrorCode::kInvalidParameter, "orthonormal");
  expectRefused(26, "1,0.001,0,0,1,0,0,0,1", ErrorCode::kInvalidParameter, "orthonormal");
  expectRefused(26, "1.1,0,0,0,1,0,0,0,1", ErrorCode::kInvalidParameter, "[-1, 1]");
  // Within the 1e-5 tolerance.
  expectAccepted(26, "1,0.000001,0,-0.000001,1,0,0,0,1");
}

TEST(RegisterValidation, BinaryOutputWordsMustMatchTheGroups) {
  expectAccepted(75, "0,0,0");
  expectAccepted(75, "2,16,01,0029");
  expectAccepted(76, "1,160,1D,0001,000C,8006,0001,0014");
  expectAccepted(77, "1,4,08,8000,0001");  // RawMeas alone: an empty first word that extends
  // Groups 1 and 3 need two words.
  expectRefused(75, "1,16,05,0001", ErrorCode::kInvalidParameter, "more OutputField words");
  expectRefused(75, "1,16,01,0001,0002", ErrorCode::kInvalidParameter, "takes 1 OutputField word");
  // An extension bit asks for a word that is not there.
  expectRefused(75, "1,16,08,8006", ErrorCode::kInvalidParameter, "bit 15");
  // Group 7 and the extension bit of the group byte are reserved.
  expectRefused(75, "1,16,40,0001", ErrorCode::kInvalidParameter, "OutputGroup");
  expectRefused(75, "1,16,81,0001", ErrorCode::kInvalidParameter, "OutputGroup");
  // A group selected with no field, a reserved field (attitude bit 0), a
  // field that does not exist (common bit 15).
  expectRefused(75, "1,16,01,0000", ErrorCode::kInvalidParameter, "reserved field");
  expectRefused(75, "1,16,10,0001", ErrorCode::kInvalidParameter, "reserved field");
  expectRefused(75, "1,16,01,8000,0001", ErrorCode::kInvalidParameter, "reserved field");
  // No group, but words.
  expectRefused(75, "1,16,00,0001", ErrorCode::kInvalidParameter, "no output group");
}

TEST(RegisterValidation, BinaryOutputValueFromASelection) {
  binary::OutputSelection s;
  s.set(binary::Group::kTime, binary::time::kGpsTow).set(binary::Group::kIns, binary::ins::kPosLla);
  RegisterValue v = binaryOutputValue(reg(76), {1, 8, s});
  EXPECT_EQ(formatAsciiFields(v), "1,8,22,0004,0002");
  EXPECT_TRUE(validate(v).ok());
  std::vector<std::uint8_t> bytes(binarySize(v));
  ASSERT_EQ(bytes.size(), 10u);
  ASSERT_TRUE(encodeBinary(v, bytes).ok());
  EXPECT_EQ(bytes, (std::vector<std::uint8_t>{0x01, 0x00, 0x08, 0x00, 0x22, 0x00, 0x04, 0x00, 0x02, 0x00}));
}

// --- Junk and formatting the host may send --------------------------------------------------

TEST(RegisterValidation, JunkIsInvalidParameterNamingFieldAndType) {
  expectRefused(5, "abc", ErrorCode::kInvalidParameter, "BaudRate");
  expectRefused(5, "abc", ErrorCode::kInvalidParameter, "uint32");
  expectRefused(5, "96OO", ErrorCode::kInvalidParameter, "not an integer");
  expectRefused(5, "9600.0", ErrorCode::kInvalidParameter, "not an integer");
  expectRefused(5, "-9600", ErrorCode::kInvalidParameter, "out of range");
  expectRefused(5, "4294967296", ErrorCode::kInvalidParameter, "out of range");
  expectRefused(35, "256,1,1,1", ErrorCode::kInvalidParameter, "uint8, 0..255");
  expectRefused(35, "++1,1,1,1", ErrorCode::kInvalidParameter, "Enable");
  expectRefused(23, "1,0,0,0,1,0,0,0,1,0,0,x", ErrorCode::kInvalidParameter, "b2");
  expectRefused(23, "1,0,0,0,1,0,0,0,1,0,0,1.2.3", ErrorCode::kInvalidParameter, "float");
  expectRefused(23, "1,0,0,0,1,0,0,0,1,0,0,nan", ErrorCode::kInvalidParameter, "b2");
  expectRefused(23, "1,0,0,0,1,0,0,0,1,0,0,inf", ErrorCode::kInvalidParameter, "b2");
  expectRefused(23, "1,0,0,0,1,0,0,0,1,0,0,1e39", ErrorCode::kInvalidParameter, "float range");
  expectRefused(23, "1,0,0,0,1,0,0,0,1,0,0,", ErrorCode::kInvalidParameter, "b2");
  expectRefused(101, "1,5,0,0,1FG", ErrorCode::kInvalidParameter, "hexadecimal");
  expectRefused(101, "1,5,0,0,100000000", ErrorCode::kInvalidParameter, "out of range");
  expectRefused(75, "1,16,01,10000", ErrorCode::kInvalidParameter, "hex16");
}

TEST(RegisterValidation, AnyDecimalFormattingIsAccepted) {
  for (std::string_view baud : {"9600", "+9600", "09600", " 9600", "9600 "}) {
    RegisterResult<RegisterValue> r = write(5, baud);
    ASSERT_TRUE(r.ok()) << baud << ": " << r.message();
    EXPECT_EQ(r->integer("BaudRate"), 9600);
  }
  RegisterResult<RegisterValue> r = write(21, "1e0,+.5,-5.,0.25E+1,-0,+1.8");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->real("MagRefX"), 1.0);
  EXPECT_EQ(r->real("MagRefY"), 0.5);
  EXPECT_EQ(r->real("MagRefZ"), -5.0);
  EXPECT_EQ(r->real("AccRefX"), 2.5);
  EXPECT_EQ(r->real("AccRefY"), 0.0);
  EXPECT_EQ(r->real("AccRefZ"), static_cast<double>(1.8f));  // stored as the float the device holds
  RegisterResult<RegisterValue> hex = write(101, "1,5,0,0,0x1ff");
  ASSERT_TRUE(hex.ok()) << hex.message();
  EXPECT_EQ(hex->integer("MessageSelection"), 0x1FF);
}

// --- Binary payload sizes ----------------------------------------------------------------------

TEST(RegisterValidation, BinaryPayloadOfTheWrongSize) {
  std::vector<std::uint8_t> three(3), five(5), seven(7);
  EXPECT_EQ(decodeBinary(reg(5), three).code(), ErrorCode::kNotEnoughParameters);
  EXPECT_EQ(decodeBinary(reg(5), five).code(), ErrorCode::kTooManyParameters);
  EXPECT_EQ(decodeBinary(reg(75), five).code(), ErrorCode::kNotEnoughParameters);
  EXPECT_EQ(decodeBinary(reg(75), seven).code(), ErrorCode::kInvalidParameter);  // half a word
  std::vector<std::uint8_t> out(3);
  RegisterValue v = factoryDefault(reg(5));
  EXPECT_FALSE(encodeBinary(v, out).ok());
}

TEST(RegisterValidation, DecodedValuesAreValidatedToo) {
  // Serial checksum 0 decoded from SPI bytes is refused by validate().
  std::vector<std::uint8_t> bytes = {0, 0, 0, 0, 0, 0, 1};
  RegisterResult<RegisterValue> v = decodeBinary(reg(30), bytes);
  ASSERT_TRUE(v.ok());
  RegisterStatus s = validate(*v);
  EXPECT_EQ(s.code(), ErrorCode::kInvalidParameter);
  EXPECT_THAT(s.message(), HasSubstr("SerialChecksum"));
  EXPECT_THAT(s.message(), HasSubstr("allowed: 1, 3"));
}

}  // namespace
}  // namespace vn::protocol
