// ASCII commands and responses: every example of manual 5.1, 8.1, 9.1 and the
// register examples, the device error codes a bad command maps to, VNERR for
// every code, and random commands through build -> parse.
#include "vn/protocol/ascii_command.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <deque>
#include <random>
#include <string>
#include <vector>

namespace vn::protocol::ascii {
namespace {

// Keeps a built line alive for the rest of the test program, so the views a
// parse returns stay valid (parsing a temporary std::string does not compile).
std::string_view hold(std::string s) {
  static std::deque<std::string> kept;
  return kept.emplace_back(std::move(s));
}

unsigned xorOf(std::string_view s) {
  unsigned x = 0;
  for (char c : s) x ^= static_cast<unsigned char>(c);
  return x;
}

std::string format(const Command& c, Checksum mode) {
  char buf[kMaxLineLength];
  auto r = formatCommand(c, mode, buf);
  EXPECT_TRUE(r.ok()) << r.message();
  return r.ok() ? std::string(*r) : std::string();
}
std::string format(const Response& c, Checksum mode) {
  char buf[kMaxLineLength];
  auto r = formatResponse(c, mode, buf);
  EXPECT_TRUE(r.ok()) << r.message();
  return r.ok() ? std::string(*r) : std::string();
}

struct CommandExample {
  const char* text;  // as in the manual (corrections noted)
  CommandId id;
  int register_id;   // -1: none
  int argument;      // -1: none
  std::vector<std::string> values;
};

// Host -> device examples.  "*XX" ones use the bypass (a host may).
const CommandExample kCommandExamples[] = {
    {"$VNRRG,8*4B", CommandId::kReadRegister, 8, -1, {}},                        // 3.5.1
    {"$VNRRG,1*XX", CommandId::kReadRegister, 1, -1, {}},                        // 3.8.1
    {"$VNRRG,5*46", CommandId::kReadRegister, 5, -1, {}},                        // 5.1.1
    {"$VNWRG,5,9600*60", CommandId::kWriteRegister, 5, -1, {"9600"}},            // 5.1.2
    {"$VNWNV*57", CommandId::kWriteSettings, -1, -1, {}},                        // 5.1.3
    {"$VNRFS*5F", CommandId::kRestoreFactorySettings, -1, -1, {}},               // 5.1.4, printed $VNRF5*5F
    {"$VNRST*4D", CommandId::kReset, -1, -1, {}},                                // 5.1.5
    {"$VNFWU*XX", CommandId::kFirmwareUpdate, -1, -1, {}},                       // 5.1.6
    {"$VNCMD*XX", CommandId::kCommandPrompt, -1, -1, {}},                        // 5.1.7
    {"$VNASY,0*XX", CommandId::kAsyncPause, -1, 0, {}},                          // 5.1.8
    {"$VNASY,1*XX", CommandId::kAsyncPause, -1, 1, {}},                          // 5.1.8
    {"$VNBOM,1*XX", CommandId::kBinaryOutputPoll, -1, 1, {}},                    // 5.1.9, N = 1-3
    {"$VNBOM,2*XX", CommandId::kBinaryOutputPoll, -1, 2, {}},
    {"$VNBOM,3*XX", CommandId::kBinaryOutputPoll, -1, 3, {}},
    {"$VNKMD,1*47", CommandId::kKnownMagneticDisturbance, -1, 1, {}},            // 8.1.1
    {"$VNKAD,1*4B", CommandId::kKnownAccelerationDisturbance, -1, 1, {}},        // 8.1.2
    {"$VNSGB*XX", CommandId::kSetGyroBias, -1, -1, {}},                          // 8.1.3
    {"$VNSFB*4F", CommandId::kSetFilterBias, -1, -1, {}},                        // 9.1.1, printed *4D
    {"$VNWRG,05,115200*58", CommandId::kWriteRegister, 5, -1, {"115200"}},       // 5.2.6
    {"$VNWRG,06,0*6C", CommandId::kWriteRegister, 6, -1, {"0"}},                 // 5.2.7
    {"$VNWRG,07,40*59", CommandId::kWriteRegister, 7, -1, {"40"}},               // 5.2.8
    {"$VNWRG,75,2,16,01,0029*XX", CommandId::kWriteRegister, 75, -1, {"2", "16", "01", "0029"}},  // 4.2.4
    // 4.2.5, printed with spaces after the commas (lost in conversion; no other example has them).
    {"$VNWRG,75,1,16,15,0001,000C,0014*XX", CommandId::kWriteRegister, 75, -1,
     {"1", "16", "15", "0001", "000C", "0014"}},
    {"$VNWRG,75,1,160,1D,0001,000C,8006,0001,0014*XX", CommandId::kWriteRegister, 75, -1,  // 4.2.6
     {"1", "160", "1D", "0001", "000C", "8006", "0001", "0014"}},
    {"$VNWRG,21,1,0,1.8,0,0,-9.79375*56", CommandId::kWriteRegister, 21, -1,  // 11.1.1
     {"1", "0", "1.8", "0", "0", "-9.79375"}},
};

TEST(AsciiCommand, ManualExamplesParseAndReformatByteForByte) {
  for (const CommandExample& ex : kCommandExamples) {
    SCOPED_TRACE(ex.text);
    const std::string_view text = ex.text;
    // Checksum stated in the manual, verified independently of the parser.
    const std::string body(text.substr(1, text.find('*') - 1));
    const std::string printed(text.substr(text.find('*') + 1));
    if (printed != "XX") {
      char cs[4];
      std::snprintf(cs, sizeof cs, "%02X", xorOf(body));
      EXPECT_EQ(printed, cs);
    }
    auto c = parseCommand(text);
    ASSERT_TRUE(c.ok()) << c.message();
    EXPECT_EQ(c->id, ex.id);
    if (ex.register_id >= 0) {
      EXPECT_EQ(c->register_id, ex.register_id);
    }
    if (ex.argument >= 0) {
      EXPECT_EQ(c->argument, ex.argument);
    }
    ASSERT_EQ(c->values.size(), ex.values.size());
    for (std::size_t i = 0; i < ex.values.size(); ++i) EXPECT_EQ(c->values[i], ex.values[i]);
    const Checksum mode = printed == "XX" ? Checksum::kBypass8 : Checksum::k8Bit;
    EXPECT_EQ(format(*c, mode), std::string(text) + "\r\n");
  }
}

TEST(AsciiCommand, ManualMisprintsDoNotVerify) {
  // $VNRF5*5F: the XOR of "VNRF5" is 0x39; "VNRFS" gives the printed 5F.
  EXPECT_EQ(xorOf("VNRFS"), 0x5Fu);
  auto rf5 = parseCommand("$VNRF5*5F");
  ASSERT_FALSE(rf5.ok());
  EXPECT_EQ(rf5.errorCode(), ErrorCode::kInvalidChecksum);
  // Even with its own checksum, VNRF5 is no command.
  auto rf5_bypass = parseCommand("$VNRF5*XX");
  ASSERT_FALSE(rf5_bypass.ok());
  EXPECT_EQ(rf5_bypass.errorCode(), ErrorCode::kInvalidCommand);
  // $VNSFB*4D: the XOR of "VNSFB" is 0x4F.
  auto sfb = parseCommand("$VNSFB*4D");
  ASSERT_FALSE(sfb.ok());
  EXPECT_EQ(sfb.errorCode(), ErrorCode::kInvalidChecksum);
  // 4.2.5 as printed, with spaces: " 75" is no register number.
  auto spaced = parseCommand("$VNWRG, 75, 1, 16, 15, 0001, 000C, 0014*XX");
  ASSERT_FALSE(spaced.ok());
  EXPECT_EQ(spaced.errorCode(), ErrorCode::kInvalidParameter);
}

TEST(AsciiCommand, HeadersAndNames) {
  EXPECT_EQ(kAllCommands.size(), 13u);
  for (CommandId id : kAllCommands) {
    ASSERT_EQ(commandFromHeader(commandHeader(id)), id);
    EXPECT_FALSE(commandName(id).empty());
  }
  EXPECT_EQ(commandHeader(CommandId::kRestoreFactorySettings), "VNRFS");
  EXPECT_EQ(commandName(CommandId::kSetFilterBias), "Set Filter Bias");
  EXPECT_FALSE(commandFromHeader("VNERR"));
  EXPECT_FALSE(commandFromHeader("VNYPR"));
}

struct BadCommand {
  const char* body;  // checksummed by the test
  ErrorCode code;
};

TEST(AsciiCommand, ParseErrorsMapToDeviceErrorCodes) {
  const BadCommand cases[] = {
      {"VNXYZ", ErrorCode::kInvalidCommand},
      {"VNYPR,+010.071,+000.278,-002.026", ErrorCode::kInvalidCommand},  // an output, not a command
      {"VNERR,03", ErrorCode::kInvalidCommand},
      {"GPGGA,1", ErrorCode::kInvalidCommand},
      {"VNRRG", ErrorCode::kNotEnoughParameters},
      {"VNRRG,8,1", ErrorCode::kTooManyParameters},   // only registers 5-7 take a serial port
      {"VNRRG,05,1,1", ErrorCode::kTooManyParameters},
      {"VNRRG,05,3", ErrorCode::kInvalidParameter},     // ports are 1 and 2 (5.2.6)
      {"VNRRG,06,0", ErrorCode::kInvalidParameter},
      {"VNRRG,07,x", ErrorCode::kInvalidParameter},
      {"VNRRG,200,1", ErrorCode::kInvalidRegister},
      {"VNRRG,x8", ErrorCode::kInvalidParameter},
      {"VNRRG,", ErrorCode::kInvalidParameter},
      {"VNRRG,-1", ErrorCode::kInvalidParameter},
      {"VNRRG,256", ErrorCode::kInvalidRegister},
      {"VNRRG,99999", ErrorCode::kInvalidRegister},
      {"VNWRG", ErrorCode::kNotEnoughParameters},
      {"VNWRG,5", ErrorCode::kNotEnoughParameters},
      {"VNWRG,300,1", ErrorCode::kInvalidRegister},
      {"VNWNV,1", ErrorCode::kTooManyParameters},
      {"VNRFS,0", ErrorCode::kTooManyParameters},
      {"VNRST,", ErrorCode::kTooManyParameters},
      {"VNFWU,1", ErrorCode::kTooManyParameters},
      {"VNCMD,1", ErrorCode::kTooManyParameters},
      {"VNSGB,1", ErrorCode::kTooManyParameters},
      {"VNSFB,1", ErrorCode::kTooManyParameters},
      {"VNASY", ErrorCode::kNotEnoughParameters},
      {"VNASY,2", ErrorCode::kInvalidParameter},
      {"VNASY,0,1", ErrorCode::kTooManyParameters},
      {"VNBOM,0", ErrorCode::kInvalidParameter},
      {"VNBOM,4", ErrorCode::kInvalidParameter},
      {"VNBOM,N", ErrorCode::kInvalidParameter},
      {"VNKMD,2", ErrorCode::kInvalidParameter},
      {"VNKMD", ErrorCode::kNotEnoughParameters},
      {"VNKAD,-1", ErrorCode::kInvalidParameter},
      {"VNKAD,1.0", ErrorCode::kInvalidParameter},
  };
  for (const BadCommand& bad : cases) {
    char cs[4];
    std::snprintf(cs, sizeof cs, "%02X", xorOf(bad.body));
    const std::string text = std::string("$") + bad.body + "*" + cs + "\r\n";
    auto r = parseCommand(text);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_EQ(r.errorCode(), bad.code) << text << " -> " << r.message();
    EXPECT_FALSE(r.message().empty());
  }
  // Framing errors come through with their codes.
  EXPECT_EQ(parseCommand("$VNRRG,8*4A").errorCode(), ErrorCode::kInvalidChecksum);
  EXPECT_EQ(parseCommand("VNRRG,8*4B").errorCode(), ErrorCode::kInvalidCommand);
  EXPECT_EQ(parseCommand(hold(std::string(300, 'A'))).errorCode(), ErrorCode::kSerialBufferOverflow);
}

TEST(AsciiCommand, ReadOfRegisters5To7TakesTheSerialPort) {
  // 5.2.6-5.2.8: registers 5, 6 and 7 take the serial port as an optional
  // parameter; on a read it names the port whose value is read (errata).
  for (const char* body : {"VNRRG,05,2", "VNRRG,06,1", "VNRRG,7,2"}) {
    char cs[4];
    std::snprintf(cs, sizeof cs, "%02X", xorOf(body));
    const std::string_view text = hold(std::string("$") + body + "*" + cs + "\r\n");
    auto c = parseCommand(text);
    ASSERT_TRUE(c.ok()) << text << ": " << c.message();
    EXPECT_EQ(c->id, CommandId::kReadRegister);
    EXPECT_EQ(c->port, body[std::string_view(body).size() - 1] - '0') << text;
    EXPECT_TRUE(c->values.empty());
    EXPECT_EQ(format(*c, Checksum::k8Bit), text) << "re-formatted byte for byte";
  }
  EXPECT_EQ(parseCommand("$VNRRG,5*46")->port, 0) << "5.1.1's example names no port";
  EXPECT_EQ(format(readRegister(5, 2), Checksum::kBypass8), "$VNRRG,05,2*XX\r\n");
  char buf[64];
  EXPECT_FALSE(formatCommand(readRegister(8, 1), Checksum::k8Bit, buf).ok()) << "register 8 has no serial port";
  EXPECT_FALSE(formatCommand(readRegister(5, 3), Checksum::k8Bit, buf).ok()) << "there is no port 3";
}

TEST(AsciiCommand, FormatRefusesInvalidCommands) {
  char buf[64];
  EXPECT_FALSE(formatCommand(writeRegister(5, {}), Checksum::k8Bit, buf).ok());
  EXPECT_FALSE(formatCommand(simpleCommand(CommandId::kBinaryOutputPoll, 0), Checksum::k8Bit, buf).ok());
  EXPECT_FALSE(formatCommand(simpleCommand(CommandId::kAsyncPause, 2), Checksum::k8Bit, buf).ok());
  EXPECT_FALSE(formatCommand(writeRegister(0, {"bad*tag"}), Checksum::k8Bit, buf).ok());
  EXPECT_TRUE(formatCommand(simpleCommand(CommandId::kBinaryOutputPoll, 3), Checksum::k8Bit, buf).ok());
}

TEST(AsciiCommand, BuildersUseTheDeviceStyle) {
  // Register ids are zero-padded to two digits, as the device prints them (3.5.1 "08").
  EXPECT_EQ(format(readRegister(8), Checksum::k8Bit), "$VNRRG,08*" + [] {
    char cs[4];
    std::snprintf(cs, sizeof cs, "%02X", xorOf("VNRRG,08"));
    return std::string(cs);
  }() + "\r\n");
  EXPECT_EQ(format(writeRegister(5, {"115200"}), Checksum::k8Bit), "$VNWRG,05,115200*58\r\n");
  EXPECT_EQ(format(simpleCommand(CommandId::kWriteSettings), Checksum::k8Bit), "$VNWNV*57\r\n");
  EXPECT_EQ(format(simpleCommand(CommandId::kKnownMagneticDisturbance, 1), Checksum::k8Bit), "$VNKMD,1*47\r\n");
  Command rrg240 = readRegister(240);
  EXPECT_EQ(format(rrg240, Checksum::kBypass8), "$VNRRG,240*XX\r\n");
}

// --- responses ---------------------------------------------------------------

struct ResponseExample {
  const char* text;
  CommandId id;
  int register_id;
  std::vector<std::string> values;
};

// Device -> host examples whose checksum verifies as printed (or as noted).
const ResponseExample kResponseExamples[] = {
    {"$VNRRG,08,-114.314,+000.058,-001.773*5F", CommandId::kReadRegister, 8, {"-114.314", "+000.058", "-001.773"}},
    {"$VNRRG,5,9600*65", CommandId::kReadRegister, 5, {"9600"}},
    {"$VNWRG,5,9600*60", CommandId::kWriteRegister, 5, {"9600"}},
    {"$VNWNV*57", CommandId::kWriteSettings, -1, {}},
    {"$VNRFS*5F", CommandId::kRestoreFactorySettings, -1, {}},  // printed $VNRF5*5F
    {"$VNRST*4D", CommandId::kReset, -1, {}},
    {"$VNKMD,1*47", CommandId::kKnownMagneticDisturbance, -1, {}},
    {"$VNKAD,1*4B", CommandId::kKnownAccelerationDisturbance, -1, {}},
    {"$VNSFB*4F", CommandId::kSetFilterBias, -1, {}},  // printed *4D
    {"$VNRRG,00,SENSOR_A14*52", CommandId::kReadRegister, 0, {"SENSOR_A14"}},
    {"$VNRRG,02,3*9472", CommandId::kReadRegister, 2, {"3"}},                     // CRC16
    {"$VNRRG,03,0100011981*5D", CommandId::kReadRegister, 3, {"0100011981"}},
    {"$VNRRG,04,2.0.0.1*9986", CommandId::kReadRegister, 4, {"2.0.0.1"}},         // printed 0.2.0.0.1
    {"$VNRRG,32,3,0,0,0,6,1,0,100000000,0*6B", CommandId::kReadRegister, 32,
     {"3", "0", "0", "0", "6", "1", "0", "100000000", "0"}},
    {"$VNRRG,23,1,0,0,0,1,0,0,0,1,0,0,0*73", CommandId::kReadRegister, 23,
     {"1", "0", "0", "0", "1", "0", "0", "0", "1", "0", "0", "0"}},
    {"$VNRRG,25,1,0,0,0,1,0,0,0,1,0,0,0*75", CommandId::kReadRegister, 25,
     {"1", "0", "0", "0", "1", "0", "0", "0", "1", "0", "0", "0"}},
    {"$VNRRG,84,1,0,0,0,1,0,0,0,1,0,0,0*7E", CommandId::kReadRegister, 84,
     {"1", "0", "0", "0", "1", "0", "0", "0", "1", "0", "0", "0"}},
    {"$VNRRG,26,1,0,0,0,1,0,0,0,1*6A", CommandId::kReadRegister, 26, {"1", "0", "0", "0", "1", "0", "0", "0", "1"}},
    {"$VNRRG,85,0,5,5,5,0,0,3,3,3,0*78", CommandId::kReadRegister, 85,
     {"0", "5", "5", "5", "0", "0", "3", "3", "3", "0"}},
    {"$VNRRG,82,0,0,0,0,0*65", CommandId::kReadRegister, 82, {"0", "0", "0", "0", "0"}},  // printed with 4 values
    {"$VNRRG,55,0,0,5,0,1*6B", CommandId::kReadRegister, 55, {"0", "0", "5", "0", "1"}},
    {"$VNRRG,35,1,1,1,1*75", CommandId::kReadRegister, 35, {"1", "1", "1", "1"}},
    {"$VNRRG,67,3,1,1,0*71", CommandId::kReadRegister, 67, {"3", "1", "1", "0"}},
    {"$VNRRG,44,1,2,5*69", CommandId::kReadRegister, 44, {"1", "2", "5"}},
    {"$VNRRG,46,1,0,0,0,1,0,0,0,1,0,0,0*70", CommandId::kReadRegister, 46,  // printed under register 47
     {"1", "0", "0", "0", "1", "0", "0", "0", "1", "0", "0", "0"}},
    {"$VNRRG,83,0,0,0,0,1000,0.000,+00.0000000,+000.0000000,+00000.000*4E", CommandId::kReadRegister, 83,
     {"0", "0", "0", "0", "1000", "0.000", "+00.0000000", "+000.0000000", "+00000.000"}},  // printed with 8 values
};

TEST(AsciiResponse, ManualExamplesParseAndReformatByteForByte) {
  for (const ResponseExample& ex : kResponseExamples) {
    SCOPED_TRACE(ex.text);
    const std::string_view text = ex.text;
    const std::string printed(text.substr(text.find('*') + 1));
    auto r = parseResponse(text);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r->kind, Response::Kind::kReply);
    EXPECT_EQ(r->command.id, ex.id);
    if (ex.register_id >= 0) {
      EXPECT_EQ(r->command.register_id, ex.register_id);
    }
    ASSERT_EQ(r->command.values.size(), ex.values.size());
    for (std::size_t i = 0; i < ex.values.size(); ++i) EXPECT_EQ(r->command.values[i], ex.values[i]);
    EXPECT_EQ(format(*r, printed.size() == 4 ? Checksum::kCrc16 : Checksum::k8Bit), std::string(text) + "\r\n");
  }
}

TEST(AsciiResponse, ManualExamplesThatDoNotVerify) {
  // As printed; manual-errata.md says which way each one is read.
  const char* printed[] = {
      "$VNRRG,04,0.2.0.0.1*9986",  // CRC of 2.0.0.1
      "$VNRRG,82,0,0,0,0*65",      // needs the fifth (reserved) field
      "$VNRRG,83,0,0,0,1000,0.000,+00.0000000,+000.0000000,+00000.000*4E",  // needs the second reserved field
      "$VNRRG,57,0,0,0*68",        // no unique correction
      "$VNRRG,116,0,0.05,20.0,0.05,0.08,0.0,0.0*8F51",  // no correction found
      "$VNERR, 03*72",             // the space is a conversion artefact
  };
  for (const char* text : printed) {
    auto r = parseResponse(text);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_EQ(r.errorCode(), ErrorCode::kInvalidChecksum) << text;
  }
}

TEST(AsciiResponse, PlaceholderChecksumsOnDeviceOutput) {
  // The manual prints some device replies with "*XX" (5.1.6, 5.1.7, 8.1.3,
  // 5.2.11-15, 9.2.4): a placeholder, not something a device sends.  A host
  // refuses it by default and reads it when told to.
  const char* examples[] = {"$VNFWU*XX",          "$VNCMD*XX",          "$VNSGB*XX",
                            "$VNWRG,75,2,4,1,8*XX", "$VNWRG,76,2,4,1,8*XX", "$VNWRG,77,2,4,1,8*XX",
                            "$VNWRG,101,1,5,0,0,1FF*XX", "$VNWRG,102,1,5,0,0,1FF*XX"};
  for (const char* text : examples) {
    EXPECT_EQ(parseResponse(text).errorCode(), ErrorCode::kInvalidChecksum) << text;
    auto r = parseResponse(text, ParseOptions::fromHost());
    ASSERT_TRUE(r.ok()) << text << ": " << r.message();
    EXPECT_EQ(format(*r, Checksum::kBypass8), std::string(text) + "\r\n");
  }
  auto bom = parseResponse("$VNWRG,101,1,5,0,0,1FF*XX", ParseOptions::fromHost());
  ASSERT_TRUE(bom.ok());
  EXPECT_EQ(bom->command.register_id, 101);
  EXPECT_EQ(bom->command.register_digits, 3);
}

TEST(AsciiResponse, ErrorMessageExample) {
  // 5.2.10 prints "$VNERR, 03*72"; without the space the XOR is 0x72.
  EXPECT_EQ(xorOf("VNERR,03"), 0x72u);
  auto r = parseResponse("$VNERR,03*72\r\n");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->kind, Response::Kind::kError);
  EXPECT_EQ(r->error(), ErrorCode::kInvalidChecksum);
  EXPECT_EQ(format(*r, Checksum::k8Bit), "$VNERR,03*72\r\n");
}

TEST(AsciiResponse, ErrorMessageForEveryCode) {
  // Table 3.7; the code travels as two hex digits.
  const std::pair<ErrorCode, const char*> codes[] = {
      {ErrorCode::kHardFault, "01"},           {ErrorCode::kSerialBufferOverflow, "02"},
      {ErrorCode::kInvalidChecksum, "03"},     {ErrorCode::kInvalidCommand, "04"},
      {ErrorCode::kNotEnoughParameters, "05"}, {ErrorCode::kTooManyParameters, "06"},
      {ErrorCode::kInvalidParameter, "07"},    {ErrorCode::kInvalidRegister, "08"},
      {ErrorCode::kUnauthorizedAccess, "09"},  {ErrorCode::kWatchdogReset, "0A"},
      {ErrorCode::kOutputBufferOverflow, "0B"}, {ErrorCode::kInsufficientBaudRate, "0C"},
      {ErrorCode::kErrorBufferOverflow, "FF"},
  };
  for (auto [code, digits] : codes) {
    const std::string body = std::string("VNERR,") + digits;
    char cs[4];
    std::snprintf(cs, sizeof cs, "%02X", xorOf(body));
    const std::string want = "$" + body + "*" + cs + "\r\n";
    char buf[32];
    auto line = formatError(code, Checksum::k8Bit, buf);
    ASSERT_TRUE(line.ok());
    EXPECT_EQ(*line, want);
    auto r = parseResponse(want);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r->error(), code);
    EXPECT_EQ(r->error_number, static_cast<std::uint8_t>(code));
  }
  // Lowercase and one digit parse too; a code the manual does not list is kept as a number.
  auto lower = parseResponse(hold("$VNERR,0a*" + [] {
    char cs[4];
    std::snprintf(cs, sizeof cs, "%02X", xorOf("VNERR,0a"));
    return std::string(cs);
  }()));
  ASSERT_TRUE(lower.ok());
  EXPECT_EQ(lower->error(), ErrorCode::kWatchdogReset);
  auto unknown = parseResponse("$VNERR,0D*XX", ParseOptions::fromHost());
  ASSERT_TRUE(unknown.ok());
  EXPECT_EQ(unknown->error_number, 0x0D);
  EXPECT_FALSE(unknown->error().has_value());
  for (const char* bad : {"$VNERR*XX", "$VNERR,03,04*XX", "$VNERR,100*XX", "$VNERR,G1*XX", "$VNERR,*XX"}) {
    EXPECT_FALSE(parseResponse(bad, ParseOptions::fromHost()).ok()) << bad;
  }
}

TEST(AsciiResponse, NotAResponse) {
  EXPECT_TRUE(isResponseHeader("VNRRG"));
  EXPECT_TRUE(isResponseHeader("VNERR"));
  EXPECT_TRUE(isResponseHeader("VNSFB"));
  EXPECT_FALSE(isResponseHeader("VNBOM"));
  EXPECT_FALSE(isResponseHeader("VNYPR"));
  EXPECT_FALSE(isResponseHeader("GPGGA"));
  EXPECT_FALSE(parseResponse("$VNYPR,+010.071,+000.278,-002.026*60").ok());
  EXPECT_FALSE(parseResponse("$VNBOM,1*XX", ParseOptions::fromHost()).ok());
  // A read reply needs the register's values; a command that takes none must not carry any.
  EXPECT_EQ(parseResponse("$VNRRG,5*46").errorCode(), ErrorCode::kNotEnoughParameters);
  EXPECT_EQ(parseResponse("$VNRST,1*XX", ParseOptions::fromHost()).errorCode(), ErrorCode::kTooManyParameters);
  char buf[64];
  EXPECT_FALSE(formatResponse(reply(readRegister(5)), Checksum::k8Bit, buf).ok());
}

// --- property tests ------------------------------------------------------------

Command randomCommand(std::mt19937& rng, std::vector<std::string>& storage) {
  const CommandId id = kAllCommands[rng() % kAllCommands.size()];
  Command c;
  c.id = id;
  switch (commandParameters(id)) {
    case Parameters::kNone: break;
    case Parameters::kArgument: {
      const ArgumentRange r = argumentRange(id);
      c.argument = static_cast<std::uint8_t>(r.min + rng() % (r.max - r.min + 1));
      break;
    }
    case Parameters::kRegister:
    case Parameters::kRegisterValues: {
      c.register_id = static_cast<std::uint8_t>(rng() % 256);
      const int needed = c.register_id >= 100 ? 3 : c.register_id >= 10 ? 2 : 1;
      c.register_digits = static_cast<std::uint8_t>(std::max<int>(needed, 1 + int(rng() % 3)));
      if (commandParameters(id) == Parameters::kRegisterValues) {
        storage.clear();
        storage.resize(1 + rng() % 12);
        for (auto& v : storage) {
          v.resize(rng() % 12);
          for (char& ch : v) {
            do {
              ch = static_cast<char>(0x20 + rng() % 95);
            } while (ch == '$' || ch == '*' || ch == ',');
          }
          c.values.push_back(v);
        }
      }
      break;
    }
  }
  return c;
}

TEST(AsciiCommandProperty, RandomCommandsBuildParseSame) {
  std::mt19937 rng(2024);
  const Checksum modes[] = {Checksum::k8Bit, Checksum::kCrc16, Checksum::kBypass8, Checksum::kBypass16};
  std::vector<std::string> storage;
  for (int trial = 0; trial < 20000; ++trial) {
    const Command c = randomCommand(rng, storage);
    const Checksum mode = modes[rng() % 4];
    char buf[kMaxLineLength];
    auto line = formatCommand(c, mode, buf);
    ASSERT_TRUE(line.ok()) << line.message();
    auto parsed = parseCommand(*line, ParseOptions::fromHost());
    ASSERT_TRUE(parsed.ok()) << parsed.message() << " in " << *line;
    EXPECT_EQ(*parsed, c) << *line;
  }
}

TEST(AsciiCommandProperty, RandomRepliesBuildParseSame) {
  std::mt19937 rng(77);
  std::vector<std::string> storage;
  for (int trial = 0; trial < 20000; ++trial) {
    Response r;
    if (rng() % 5 == 0) {
      r = Response{};
      r.kind = Response::Kind::kError;
      r.error_number = static_cast<std::uint8_t>(rng() % 256);
    } else {
      Command c = randomCommand(rng, storage);
      if (c.id == CommandId::kBinaryOutputPoll) continue;
      if (c.id == CommandId::kReadRegister) {
        storage.assign(1 + rng() % 5, "+001.250");
        for (const auto& v : storage) c.values.push_back(v);
      }
      r = reply(c);
    }
    char buf[kMaxLineLength];
    auto line = formatResponse(r, rng() % 2 ? Checksum::k8Bit : Checksum::kCrc16, buf);
    ASSERT_TRUE(line.ok()) << line.message();
    auto parsed = parseResponse(*line);
    ASSERT_TRUE(parsed.ok()) << parsed.message() << " in " << *line;
    EXPECT_EQ(*parsed, r) << *line;
  }
}

}  // namespace
}  // namespace vn::protocol::ascii
