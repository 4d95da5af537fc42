// The YAML of `vnctl dump` / `vnctl load`: a dump parses back to the same
// writable values, and every kind of mistake in a file is one line naming
// the file, the line and what would be right.
#include <gtest/gtest.h>

#include "vn/ctl/config_file.h"

namespace vn::ctl {
namespace {

std::vector<RegisterValue> factoryValues() {
  std::vector<RegisterValue> v;
  for (const auto& spec : protocol::allRegisters()) v.push_back(protocol::factoryDefault(spec));
  return v;
}

TEST(ConfigFile, DumpParsesBackToTheSameWritableValuesBaudLast) {
  auto values = factoryValues();
  // A non-default output configuration with two field words (manual 5.2.11's example form).
  values[0] = protocol::factoryDefault(*protocol::findRegister(0));
  for (auto& v : values)
    if (v.spec().id == 75) v = *protocol::parseAsciiFields(v.spec(), "1,16,05,0001,000C");
  std::string yaml = dumpYaml(values, std::vector<std::string>{"a header"});
  EXPECT_EQ(yaml.rfind("# a header", 0), 0u) << yaml.substr(0, 40);
  auto entries = parseConfigYaml(yaml, "dump.yaml");
  ASSERT_TRUE(entries) << entries.failure().message;
  std::size_t configuration = 0;
  for (const auto& spec : protocol::allRegisters()) configuration += isConfiguration(spec);
  ASSERT_EQ(entries->size(), configuration);
  EXPECT_EQ(entries->back().value.spec().id, 5) << "the baud rate is written last";
  for (const auto& e : *entries) {
    const auto& want = *std::find_if(values.begin(), values.end(),
                                     [&](const RegisterValue& v) { return v.spec().id == e.value.spec().id; });
    EXPECT_EQ(devicePrint(e.value), devicePrint(want)) << e.value.spec().short_name;
    EXPECT_GT(e.line, 0);
  }
  // Read-only and state registers are dumped, but not loaded.
  EXPECT_NE(yaml.find("read_only:"), std::string::npos);
  EXPECT_NE(yaml.find("ModelNumber:"), std::string::npos);
  EXPECT_NE(yaml.find("SynchronizationStatus:"), std::string::npos);
}

std::string error(const std::string& yaml) {
  auto entries = parseConfigYaml(yaml, "cfg.yaml");
  if (entries) return "";
  EXPECT_EQ(entries.failure().exit, Exit::kUsage);
  EXPECT_EQ(entries.failure().message.find('\n'), std::string::npos) << "one line: " << entries.failure().message;
  return entries.failure().message;
}

const char* kMag =
    "    c00: 1\n    c01: 0\n    c02: 0\n    c10: 0\n    c11: 1\n    c12: 0\n"
    "    c20: 0\n    c21: 0\n    c22: 1\n    b0: 0\n    b1: 0\n    b2: 0\n";

TEST(ConfigFile, TypoInARegisterNameIsOneLineWithTheLineAndASuggestion) {
  std::string m = error(std::string("registers:\n  SerialBaudRate:\n    BaudRate: 115200\n  MagnetometerCompensaton:\n") + kMag);
  EXPECT_NE(m.find("cfg.yaml line 4"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean MagnetometerCompensation"), std::string::npos) << m;
}

TEST(ConfigFile, TypoInAFieldNameSuggestsTheField) {
  std::string text = std::string("registers:\n  MagnetometerCompensation:\n") + kMag;
  text.replace(text.find("b1:"), 3, "bl:");
  std::string m = error(text);
  EXPECT_NE(m.find("unknown field 'bl'"), std::string::npos) << m;
  // "bl" is one edit from each of b0, b1 and b2: all three are offered.
  EXPECT_NE(m.find("did you mean b0, b1 or b2?"), std::string::npos) << m;
  EXPECT_NE(m.find("line 13"), std::string::npos) << m;
  text.replace(text.find("bl:"), 3, "b1:");
  text.replace(text.find("c22:"), 4, "c222:");
  m = error(text);
  EXPECT_NE(m.find("did you mean c22?"), std::string::npos) << m;
}

TEST(ConfigFile, MissingFieldReadOnlyRegisterAndBadValuesAreNamed) {
  std::string text = std::string("registers:\n  MagnetometerCompensation:\n") + kMag;
  text.erase(text.find("    c22: 1\n"), 11);
  std::string m = error(text);
  EXPECT_NE(m.find("missing field c22"), std::string::npos) << m;

  m = error("registers:\n  ModelNumber:\n    ProductName: VN-100\n");
  EXPECT_NE(m.find("line 2"), std::string::npos) << m;
  EXPECT_NE(m.find("read_only"), std::string::npos) << m;

  m = error("registers:\n  SerialBaudRate:\n    BaudRate: 12345\n");
  EXPECT_NE(m.find("line 2"), std::string::npos) << m;
  EXPECT_NE(m.find("BaudRate"), std::string::npos) << m;
  EXPECT_NE(m.find("921600"), std::string::npos) << m;
}

TEST(ConfigFile, YamlSyntaxAndUnknownKeysAreRefused) {
  std::string m = error("registers:\n  SerialBaudRate:\n    BaudRate: [115200\n");
  EXPECT_NE(m.find("not valid YAML"), std::string::npos) << m;
  EXPECT_NE(m.find("cfg.yaml line"), std::string::npos) << m;
  m = error("regsters:\n  SerialBaudRate:\n    BaudRate: 115200\n");
  EXPECT_NE(m.find("unknown key 'regsters'"), std::string::npos) << m;
  EXPECT_NE(m.find("line 1"), std::string::npos) << m;
  m = error("- 1\n- 2\n");
  EXPECT_NE(m.find("registers"), std::string::npos) << m;
}

TEST(ConfigFile, OptionalAndRepeatingFieldsMayBeLeftOut) {
  // Register 5's serial-port parameter is optional; 75's OutputField words may be none.
  auto entries = parseConfigYaml("registers:\n  SerialBaudRate: {BaudRate: 921600}\n"
                                 "  BinaryOutput2: {AsyncMode: 0, RateDivisor: 0, OutputGroup: \"00\"}\n",
                                 "x");
  ASSERT_TRUE(entries) << entries.failure().message;
  ASSERT_EQ(entries->size(), 2u);
  EXPECT_EQ((*entries)[0].value.spec().id, 76);
  EXPECT_EQ(devicePrint((*entries)[1].value), "921600");
}

}  // namespace
}  // namespace vn::ctl
