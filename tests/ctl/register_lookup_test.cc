// Register lookup by number and name, and the validation every write passes
// before anything is sent.  Expected IDs, names and accepted values are the
// manual's (chapters 5-10; ARCHITECTURE.md lists the IDs its text lost).
#include <gtest/gtest.h>

#include "vn/ctl/register_lookup.h"
#include "vn/ctl/register_text.h"

namespace vn::ctl {
namespace {

int idOf(std::string_view text) {
  auto spec = resolveRegister(text);
  return spec ? (*spec)->id : -1;
}

TEST(RegisterLookup, ByNumberAndByNameIgnoringCaseAndSeparators) {
  EXPECT_EQ(idOf("23"), 23);
  EXPECT_EQ(idOf("MagnetometerCompensation"), 23);
  EXPECT_EQ(idOf("magnetometercompensation"), 23);
  EXPECT_EQ(idOf("Magnetometer Compensation"), 23);
  EXPECT_EQ(idOf("MAGNETOMETER-COMPENSATION"), 23);
  EXPECT_EQ(idOf("GyroCompensation"), 84);
  EXPECT_EQ(idOf("5"), 5);
  EXPECT_EQ(idOf("SerialBaudRate"), 5);
  // IDs the manual's text lost (ARCHITECTURE.md).
  EXPECT_EQ(idOf("CommunicationProtocolControl"), 30);
  EXPECT_EQ(idOf("SynchronizationStatus"), 33);
}

TEST(RegisterLookup, UnknownNumberNamesTheNeighboursThatExist) {
  auto spec = resolveRegister("24");
  ASSERT_FALSE(spec);
  EXPECT_EQ(spec.failure().exit, Exit::kUsage);
  EXPECT_NE(spec.failure().message.find("register 24 does not exist"), std::string::npos) << spec.failure().message;
  EXPECT_NE(spec.failure().message.find("the nearest are 23 and 25"), std::string::npos) << spec.failure().message;
}

TEST(RegisterLookup, ANumberPastTheLastRegisterNamesTheOneNearest) {
  auto spec = resolveRegister("999");
  ASSERT_FALSE(spec);
  // Was "the nearest are 240": one neighbour only past the end of the catalogue.
  EXPECT_NE(spec.failure().message.find("(the nearest is 240)"), std::string::npos) << spec.failure().message;
}

TEST(RegisterLookup, TypoSuggestsTheClosestName) {
  auto spec = resolveRegister("MagnetometerCompensaton");
  ASSERT_FALSE(spec);
  EXPECT_EQ(spec.failure().exit, Exit::kUsage);
  EXPECT_NE(spec.failure().message.find("did you mean MagnetometerCompensation (23)?"), std::string::npos)
      << spec.failure().message;
  auto garbage = resolveRegister("xyzzy");
  ASSERT_FALSE(garbage);
  EXPECT_NE(garbage.failure().message.find("unknown register 'xyzzy'"), std::string::npos);
  EXPECT_EQ(garbage.failure().message.find("did you mean"), std::string::npos) << garbage.failure().message;
  EXPECT_EQ(garbage.failure().message.find('\n'), std::string::npos);
}

std::string writeError(int id, std::vector<std::string> values) {
  auto v = parseWriteValues(*protocol::findRegister(id), values);
  if (v) return "";
  EXPECT_EQ(v.failure().exit, Exit::kUsage);
  return v.failure().message;
}

TEST(WriteValidation, WrongCountNamesTheFieldsAndTheCount) {
  std::string m = writeError(23, {"1", "2"});
  EXPECT_NE(m.find("takes 12 parameters"), std::string::npos) << m;
  EXPECT_NE(m.find("c00"), std::string::npos) << m;
  EXPECT_NE(m.find("got 2"), std::string::npos) << m;
}

TEST(WriteValidation, OutOfRangeNamesTheFieldAndTheAllowedValues) {
  // Manual 5.2.6: the accepted baud rates.
  std::string m = writeError(5, {"12345"});
  EXPECT_NE(m.find("BaudRate"), std::string::npos) << m;
  EXPECT_NE(m.find("921600"), std::string::npos) << m;
  // Register 7 accepts 1, 2, 4, 5, 10, 20, 25, 40, 50, 100, 200 Hz (ARCHITECTURE.md).
  m = writeError(7, {"3"});
  EXPECT_NE(m.find("Adof"), std::string::npos) << m;
  EXPECT_NE(m.find("200"), std::string::npos) << m;
  EXPECT_EQ(writeError(7, {"25"}), "");
}

TEST(WriteValidation, JunkNamesTheField) {
  std::string m = writeError(23, {"1", "0", "zero", "0", "1", "0", "0", "0", "1", "0", "0", "0"});
  EXPECT_NE(m.find("c02"), std::string::npos) << m;
}

TEST(WriteValidation, ReadOnlyRegistersAreRefused) {
  std::string m = writeError(1, {"VN-100"});
  EXPECT_NE(m.find("read-only"), std::string::npos) << m;
  EXPECT_NE(m.find("ModelNumber"), std::string::npos) << m;
  EXPECT_NE(writeError(8, {"0", "0", "0"}).find("read-only"), std::string::npos);
}

TEST(FieldText, ReadsBackToTheSameValue) {
  std::vector<std::string> in = {"1.0000001", "0.1", "-2.5e-7", "0", "1", "0", "0", "0", "1", "0.33333334", "0", "-0.5"};
  auto v = parseWriteValues(*protocol::findRegister(23), in);
  ASSERT_TRUE(v) << v.failure().message;
  auto texts = fieldTexts(*v);
  ASSERT_EQ(texts.size(), 12u);
  EXPECT_EQ(texts[1], "0.1");
  auto again = parseWriteValues(*protocol::findRegister(23), texts);
  ASSERT_TRUE(again);
  for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(again->real(i), v->real(i)) << i;
  // Hex words keep the device's 4-digit print (manual 5.2.11: "0029").
  auto out = parseWriteValues(*protocol::findRegister(75), std::vector<std::string>{"1", "2", "1", "29"});
  ASSERT_TRUE(out) << out.failure().message;
  EXPECT_EQ(fieldTexts(*out), (std::vector<std::string>{"1", "2", "01", "0029"}));
}

TEST(Describe, ShowsFieldNamesUnitsTypesAndWhatOutputsSelect) {
  auto v = parseWriteValues(*protocol::findRegister(23),
                            std::vector<std::string>{"1", "0", "0", "0", "1", "0", "0", "0", "1", "0.25", "0", "0"});
  ASSERT_TRUE(v);
  std::string d = describe(*v);
  EXPECT_NE(d.find("23 MagnetometerCompensation (Magnetometer Compensation)"), std::string::npos) << d;
  EXPECT_NE(d.find("b0"), std::string::npos);
  EXPECT_NE(d.find("0.25"), std::string::npos);
  EXPECT_NE(d.find("Gauss"), std::string::npos) << d;
  EXPECT_NE(d.find("(float)"), std::string::npos) << d;
  // Manual 4.2: group 1 bit 0 is TimeStartup; 800 / 4 = 200 Hz on serial port 1.
  auto out = parseWriteValues(*protocol::findRegister(75), std::vector<std::string>{"1", "4", "01", "0001"});
  ASSERT_TRUE(out);
  std::string s = outputSummary(*out);
  EXPECT_NE(s.find("serial port 1 at 200 Hz"), std::string::npos) << s;
  EXPECT_NE(s.find("TimeStartup"), std::string::npos) << s;
  auto off = parseWriteValues(*protocol::findRegister(75), std::vector<std::string>{"0", "0", "0"});
  ASSERT_TRUE(off);
  EXPECT_EQ(outputSummary(*off), "off");
}

}  // namespace
}  // namespace vn::ctl
