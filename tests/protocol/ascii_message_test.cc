// Framing of serial ASCII lines: checksum kinds and policy, malformed lines,
// and formatting back (manual 3.5.1, 3.8).
#include "vn/protocol/ascii_message.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <limits>
#include <memory>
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

// Independent oracles: XOR as 3.8.2 states it, and the 3.8.3 reference code.
unsigned xorOf(std::string_view s) {
  unsigned x = 0;
  for (char c : s) x ^= static_cast<unsigned char>(c);
  return x;
}
unsigned manualCrc(std::string_view s) {
  unsigned short crc = 0;
  for (char ch : s) {
    auto b = static_cast<unsigned char>(ch);
    crc = static_cast<unsigned short>(static_cast<unsigned char>(crc >> 8) | (crc << 8));
    crc = static_cast<unsigned short>(crc ^ b);
    crc = static_cast<unsigned short>(crc ^ (static_cast<unsigned char>(crc & 0xff) >> 4));
    crc = static_cast<unsigned short>(crc ^ (crc << 12));
    crc = static_cast<unsigned short>(crc ^ ((crc & 0x00ff) << 5));
  }
  return crc;
}
std::string withXor(std::string body) {
  char cs[4];
  std::snprintf(cs, sizeof cs, "%02X", xorOf(body));
  return "$" + body + "*" + cs;
}

// Parses from a heap block of exactly the text's size, so a read past the
// end is an AddressSanitizer error rather than a silent read of the terminator.
ParseResult<Line> parseExact(const std::string& text, const ParseOptions& options = {}) {
  auto block = std::make_unique<char[]>(text.size() == 0 ? 1 : text.size());
  std::copy(text.begin(), text.end(), block.get());
  auto result = parseLine(std::string_view(block.get(), text.size()), options);
  // Views must not outlive the block: check the outcome here, return a copy of the verdict only.
  if (result) return ParseResult<Line>(Line{});
  return result;
}

void expectError(const std::string& text, ErrorCode code, const ParseOptions& options = {}) {
  auto r = parseExact(text, options);
  ASSERT_FALSE(r.ok()) << "accepted: " << text;
  EXPECT_EQ(r.errorCode(), code) << text << " -> " << r.message();
  EXPECT_FALSE(r.message().empty());
}

TEST(AsciiLine, SplitsHeaderFieldsAndBody) {
  auto r = parseLine("$VNRRG,08,-114.314,+000.058,-001.773*5F\r\n");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->header, "VNRRG");
  ASSERT_EQ(r->fields.size(), 4u);
  EXPECT_EQ(r->fields[0], "08");
  EXPECT_EQ(r->fields[1], "-114.314");
  EXPECT_EQ(r->fields[3], "-001.773");
  EXPECT_EQ(r->body, "VNRRG,08,-114.314,+000.058,-001.773");
  EXPECT_EQ(r->checksum, Checksum::k8Bit);
}

TEST(AsciiLine, NoFieldsAndEmptyFields) {
  auto wnv = parseLine("$VNWNV*57");
  ASSERT_TRUE(wnv.ok());
  EXPECT_EQ(wnv->header, "VNWNV");
  EXPECT_TRUE(wnv->fields.empty());
  auto empty = parseLine(hold(withXor("VNWRG,00,,")));
  ASSERT_TRUE(empty.ok()) << empty.message();
  ASSERT_EQ(empty->fields.size(), 3u);
  EXPECT_EQ(empty->fields[1], "");
  EXPECT_EQ(empty->fields[2], "");
}

TEST(AsciiLine, TerminatorsAccepted) {
  for (const char* t : {"", "\r\n", "\r", "\n"}) {
    auto r = parseLine(hold(std::string("$VNRRG,8*4B") + t));
    EXPECT_TRUE(r.ok()) << "terminator " << (t[0] ? int(t[0]) : 0) << ": " << r.message();
  }
}

TEST(AsciiLine, EightBitChecksumEitherCase) {
  // The printed example *5F and its lowercase form both verify.
  EXPECT_TRUE(parseLine("$VNRRG,08,-114.314,+000.058,-001.773*5F").ok());
  EXPECT_TRUE(parseLine("$VNRRG,08,-114.314,+000.058,-001.773*5f").ok());
}

TEST(AsciiLine, Crc16EitherCase) {
  // Register 2's example carries a CRC (5.2.3): 9472.
  auto r = parseLine("$VNRRG,02,3*9472");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->checksum, Checksum::kCrc16);
  // 16-bit CRC of a line with hex letters in it, from the manual's reference code.
  const std::string body = "VNRRG,04,2.0.0.1";
  ASSERT_EQ(manualCrc(body), 0x9986u);
  EXPECT_TRUE(parseLine(hold("$" + body + "*9986")).ok());
  char lower[8];
  std::snprintf(lower, sizeof lower, "%04x", manualCrc("VNRRG,5"));
  EXPECT_TRUE(parseLine(hold(std::string("$VNRRG,5*") + lower)).ok()) << lower;
}

TEST(AsciiLine, BypassOnlyWhenAllowed) {
  auto host = parseLine("$VNRRG,1*XX", ParseOptions::fromHost());
  ASSERT_TRUE(host.ok()) << host.message();
  EXPECT_EQ(host->checksum, Checksum::kBypass8);
  auto host16 = parseLine("$VNRRG,1*XXXX", ParseOptions::fromHost());
  ASSERT_TRUE(host16.ok());
  EXPECT_EQ(host16->checksum, Checksum::kBypass16);
  // A host reading device output refuses it, and says what would verify.
  auto device = parseLine("$VNRRG,1*XX", ParseOptions::fromDevice());
  ASSERT_FALSE(device.ok());
  EXPECT_EQ(device.errorCode(), ErrorCode::kInvalidChecksum);
  char expected[4];
  std::snprintf(expected, sizeof expected, "%02X", xorOf("VNRRG,1"));
  EXPECT_NE(device.message().find(expected), std::string::npos) << device.message();
  // The bypass is uppercase X only (3.8.1), and only as the whole checksum.
  expectError("$VNRRG,1*xx", ErrorCode::kInvalidChecksum, ParseOptions::fromHost());
  expectError("$VNRRG,1*X5", ErrorCode::kInvalidChecksum, ParseOptions::fromHost());
  expectError("$VNRRG,1*XXX", ErrorCode::kInvalidChecksum, ParseOptions::fromHost());
}

TEST(AsciiLine, NoChecksumOnlyWhenRegister30TurnsItOff) {
  expectError("$VNYPR,+010.071,+000.278,-002.026\r\n", ErrorCode::kInvalidChecksum);
  ParseOptions off;
  off.checksum_optional = true;
  auto r = parseLine("$VNYPR,+010.071,+000.278,-002.026\r\n", off);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->checksum, Checksum::kNone);
  EXPECT_EQ(r->fields.size(), 3u);
  // A line that does carry a checksum is still checked.
  expectError("$VNYPR,+010.071,+000.278,-002.026*61", ErrorCode::kInvalidChecksum, off);
  // And '*' with nothing after it is not "no checksum".
  expectError("$VNYPR,+010.071,+000.278,-002.026*", ErrorCode::kInvalidChecksum, off);
}

TEST(AsciiLine, Register30ChecksumValues) {
  Checksum c{};
  ASSERT_TRUE(checksumFromRegister30(0, c));
  EXPECT_EQ(c, Checksum::kNone);
  ASSERT_TRUE(checksumFromRegister30(1, c));
  EXPECT_EQ(c, Checksum::k8Bit);
  ASSERT_TRUE(checksumFromRegister30(3, c));
  EXPECT_EQ(c, Checksum::kCrc16);
  EXPECT_FALSE(checksumFromRegister30(2, c));
  EXPECT_FALSE(checksumFromRegister30(4, c));
}

TEST(AsciiLineMalformed, MissingDollar) {
  expectError("", ErrorCode::kInvalidCommand);
  expectError("\r\n", ErrorCode::kInvalidCommand);
  expectError("VNRRG,8*4B", ErrorCode::kInvalidCommand);
  expectError(" $VNRRG,8*4B", ErrorCode::kInvalidCommand);
}

TEST(AsciiLineMalformed, MissingStar) { expectError("$VNRRG,8\r\n", ErrorCode::kInvalidChecksum); }

TEST(AsciiLineMalformed, BadHexAndWrongLength) {
  expectError("$VNRRG,8*4G", ErrorCode::kInvalidChecksum);
  expectError("$VNRRG,8*G4", ErrorCode::kInvalidChecksum);
  expectError("$VNRRG,8*4", ErrorCode::kInvalidChecksum);
  expectError("$VNRRG,8*4B4", ErrorCode::kInvalidChecksum);
  expectError("$VNRRG,8*4B4B4", ErrorCode::kInvalidChecksum);
  expectError("$VNRRG,8*4B ", ErrorCode::kInvalidChecksum);
  expectError("$VNRRG,8*4B*4B", ErrorCode::kInvalidChecksum);
  expectError("$VNRRG,8*4B\r\n\r\n", ErrorCode::kInvalidChecksum);
  expectError("$VNRRG,8*-4B", ErrorCode::kInvalidChecksum);
}

TEST(AsciiLineMalformed, WrongChecksumNamesTheRightOne) {
  auto r = parseLine("$VNRRG,8*4A");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errorCode(), ErrorCode::kInvalidChecksum);
  EXPECT_NE(r.message().find("4B"), std::string::npos) << r.message();
  // Every other 8-bit value fails too.
  for (unsigned v = 0; v < 256; ++v) {
    if (v == 0x4B) continue;
    char cs[4];
    std::snprintf(cs, sizeof cs, "%02X", v);
    expectError(std::string("$VNRRG,8*") + cs, ErrorCode::kInvalidChecksum);
  }
  // A single flipped bit anywhere in the body is caught by the CRC.
  const std::string body = "VNRRG,08,-114.314,+000.058,-001.773";
  char crc[8];
  std::snprintf(crc, sizeof crc, "%04X", manualCrc(body));
  ASSERT_TRUE(parseLine(hold("$" + body + "*" + crc)).ok());
  for (std::size_t i = 0; i < body.size(); ++i) {
    std::string broken = body;
    broken[i] = static_cast<char>(broken[i] ^ 0x01);
    auto b = parseLine(hold("$" + broken + "*" + crc));
    EXPECT_FALSE(b.ok()) << broken;
  }
}

TEST(AsciiLineMalformed, TooManyFields) {
  std::string body = "VNWRG";
  for (std::size_t i = 0; i < kMaxFields; ++i) body += ",1";
  auto full = parseLine(hold(withXor(body)));
  ASSERT_TRUE(full.ok()) << full.message();
  EXPECT_EQ(full->fields.size(), kMaxFields);
  expectError(withXor(body + ",1"), ErrorCode::kTooManyParameters);
}

TEST(AsciiLineMalformed, OverLong) {
  // 256 characters with the terminator fit the device's buffer; 257 do not.
  std::string body = "VNWRG,00,";
  const std::size_t fixed = 1 + 3 + 2;  // '$', "*hh", "\r\n"
  body.append(kMaxLineLength - fixed - body.size(), 'A');
  const std::string fits = withXor(body) + "\r\n";
  ASSERT_EQ(fits.size(), kMaxLineLength);
  EXPECT_TRUE(parseExact(fits).ok());
  expectError(withXor(body + "A") + "\r\n", ErrorCode::kSerialBufferOverflow);
  expectError(std::string(10000, '$'), ErrorCode::kSerialBufferOverflow);
}

TEST(AsciiLineMalformed, EmbeddedControlBytes) {
  // The checksum is made to verify, so the byte itself is what is rejected.
  for (char bad : {'\0', '\r', '\n', '\t', '\x7f', '\x1b'}) {
    const std::string in_field = withXor(std::string("VNWRG,00,AB") + bad + "CD");
    expectError(in_field, ErrorCode::kInvalidParameter);
    const std::string in_header = withXor(std::string("VNR") + bad + "G,8");
    expectError(in_header, ErrorCode::kInvalidCommand);
  }
  expectError(withXor("VNWRG,00,caf\xc3\xa9"), ErrorCode::kInvalidParameter);
  // A stray CR changes the XOR, so the checksum fails first.
  std::string good = "$VNRRG,8*4B";
  good.insert(5, 1, '\r');
  expectError(good, ErrorCode::kInvalidChecksum);
  // A NUL does not change an XOR: the 8-bit checksum still verifies, the byte check catches it.
  std::string nul = "$VNRRG,8*4B";
  nul.insert(5, 1, '\0');
  expectError(nul, ErrorCode::kInvalidCommand);
  nul = "$VNRRG,8*4B";
  nul.insert(8, 1, '\0');
  expectError(nul, ErrorCode::kInvalidParameter);
}

TEST(AsciiLineMalformed, BadHeaderOrStrayDollar) {
  expectError(withXor("vnrrg,8"), ErrorCode::kInvalidCommand);
  expectError(withXor(",8"), ErrorCode::kInvalidCommand);
  expectError("$*00", ErrorCode::kInvalidCommand);
  expectError(withXor("$VNRRG,8"), ErrorCode::kInvalidCommand);
  expectError(withXor("VNRRG,8$VNRRG,8"), ErrorCode::kInvalidParameter);
}

TEST(AsciiLineMalformed, EveryPrefixAndTruncationIsSafe) {
  // Each prefix of a good line is parsed from an exactly-sized buffer; only
  // the whole line (with or without its terminator pieces) is accepted.
  const std::string line = "$VNRRG,08,-114.314,+000.058,-001.773*5F\r\n";
  for (std::size_t n = 0; n <= line.size(); ++n) {
    auto r = parseExact(line.substr(0, n));
    const bool whole = n >= line.size() - 2;
    EXPECT_EQ(r.ok(), whole) << n << ": " << r.message();
  }
}

TEST(AsciiLineMalformed, RandomBytesNeverCrash) {
  std::mt19937 rng(7);
  constexpr char kAlphabet[] = "$VNRG,*0123456789ABCDEFX\r\n.+-\0 ";
  const std::string alphabet(kAlphabet, sizeof kAlphabet - 1);  // keeps the NUL
  for (int trial = 0; trial < 20000; ++trial) {
    std::string s(rng() % 80, ' ');
    for (char& c : s) c = alphabet[rng() % alphabet.size()];
    if (trial % 2) s.insert(0, "$VN");
    auto r = parseExact(s, ParseOptions::fromHost());
    if (!r.ok()) {
      EXPECT_FALSE(r.message().empty());
    }
  }
}

TEST(AsciiFormat, LineWithEachChecksum) {
  char buf[64];
  auto n = formatLine("VNRRG,8", Checksum::k8Bit, buf);
  ASSERT_TRUE(n.ok()) << n.message();
  EXPECT_EQ(std::string_view(buf, *n), "$VNRRG,8*4B\r\n");
  n = formatLine("VNRRG,02,3", Checksum::kCrc16, buf);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(std::string_view(buf, *n), "$VNRRG,02,3*9472\r\n");
  n = formatLine("VNRRG,1", Checksum::kBypass8, buf);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(std::string_view(buf, *n), "$VNRRG,1*XX\r\n");
  n = formatLine("VNRRG,1", Checksum::kBypass16, buf);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(std::string_view(buf, *n), "$VNRRG,1*XXXX\r\n");
  n = formatLine("VNYPR,+010.071,+000.278,-002.026", Checksum::kNone, buf);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(std::string_view(buf, *n), "$VNYPR,+010.071,+000.278,-002.026\r\n");
}

TEST(AsciiFormat, RefusesWhatWouldBreakTheFraming) {
  char buf[64];
  EXPECT_FALSE(formatLine("VNWRG,00,a*b", Checksum::k8Bit, buf).ok());
  EXPECT_FALSE(formatLine("VNWRG,00,a$b", Checksum::k8Bit, buf).ok());
  EXPECT_FALSE(formatLine(std::string_view("VNWRG,00,a\rb"), Checksum::k8Bit, buf).ok());
  EXPECT_FALSE(formatLine("vnrrg,8", Checksum::k8Bit, buf).ok());
  EXPECT_FALSE(formatLine("", Checksum::k8Bit, buf).ok());
  LineWriter w(buf);
  w.header("VNYPR");
  w.fieldFixed(std::numeric_limits<double>::quiet_NaN(), 8, 3, true);
  EXPECT_FALSE(w.finish(Checksum::k8Bit).ok());
}

TEST(AsciiFormat, BufferTooSmallIsAnErrorNotAnOverrun) {
  const std::string_view body = "VNRRG,08,-114.314,+000.058,-001.773";
  const std::string want = "$VNRRG,08,-114.314,+000.058,-001.773*5F\r\n";
  for (std::size_t size = 0; size < want.size(); ++size) {
    auto block = std::make_unique<char[]>(size == 0 ? 1 : size);
    EXPECT_FALSE(formatLine(body, Checksum::k8Bit, std::span<char>(block.get(), size)).ok()) << size;
  }
  auto block = std::make_unique<char[]>(want.size());
  auto n = formatLine(body, Checksum::k8Bit, std::span<char>(block.get(), want.size()));
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(std::string_view(block.get(), *n), want);
}

TEST(AsciiFormat, LineLongerThanTheDeviceBufferIsAnError) {
  std::array<char, 1024> buf{};
  LineWriter w(buf);
  w.header("VNWRG");
  for (int i = 0; i < 60; ++i) w.field("1234");
  EXPECT_FALSE(w.finish(Checksum::k8Bit).ok());
}

TEST(AsciiFormat, DeviceNumberStyle) {
  // Widths and signs as the manual's examples print them, checked against printf.
  struct Case {
    double value;
    int width, precision;
    bool sign;
    const char* want;
  };
  const Case cases[] = {
      {10.071, 8, 3, true, "+010.071"},        {-114.314, 8, 3, true, "-114.314"},
      {0.278, 8, 3, true, "+000.278"},         {-0.017386, 9, 6, true, "-0.017386"},
      {1.0647, 7, 4, true, "+1.0647"},         {-9.801, 7, 3, true, "-09.801"},
      {32.95622080, 12, 8, true, "+32.95622080"}, {-96.71415970, 13, 8, true, "-096.71415970"},
      {169.457, 10, 3, true, "+00169.457"},    {-626351.6, 12, 3, true, "-0626351.600"},
      {-626343.88590823, 12, 8, true, "-626343.88590823"},  // wider than the width: printed whole
      {333733.000159, 13, 6, false, "333733.000159"},        {7.8, 4, 1, false, "07.8"},
      {0.23, 4, 2, false, "0.23"},             {-0.0004, 8, 3, true, "-000.000"},
      {0.0, 8, 3, true, "+000.000"},
  };
  for (const Case& c : cases) {
    char buf[64];
    LineWriter w(buf);
    w.header("VNX");
    w.fieldFixed(c.value, c.width, c.precision, c.sign);
    auto line = w.finish(Checksum::kNone);
    ASSERT_TRUE(line.ok());
    EXPECT_EQ(w.body(), std::string("VNX,") + c.want);
    char ref[64];
    std::snprintf(ref, sizeof ref, c.sign ? "%+0*.*f" : "%0*.*f", c.width, c.precision, c.value);
    EXPECT_STREQ(ref, c.want) << "printf disagrees with the expected text";
  }
  char buf[64];
  LineWriter w(buf);
  w.header("VNX");
  w.fieldScientific(2.00e-08, 2);
  w.fieldScientific(1.8e-08, 2);
  w.fieldHex(4, 4);
  w.fieldUnsigned(5, 2);
  w.fieldCount(1162704);
  w.fieldStatus(0);
  ASSERT_TRUE(w.finish(Checksum::kNone).ok());
  EXPECT_EQ(w.body(), "VNX,2.00E-08,1.80E-08,0004,05,T1162704,S0000");
}

TEST(AsciiFormat, RandomBodiesRoundTrip) {
  std::mt19937 rng(11);
  const Checksum modes[] = {Checksum::k8Bit, Checksum::kCrc16, Checksum::kBypass8, Checksum::kBypass16,
                            Checksum::kNone};
  ParseOptions options = ParseOptions::fromHost();
  options.checksum_optional = true;
  for (int trial = 0; trial < 5000; ++trial) {
    std::string body = "VN";
    for (int i = 0, n = 1 + int(rng() % 3); i < n; ++i) body += char('A' + rng() % 26);
    std::vector<std::string> fields(rng() % 20);
    for (auto& f : fields) {
      f.resize(rng() % 9);
      for (char& c : f) {
        do {
          c = static_cast<char>(0x20 + rng() % 95);
        } while (c == '$' || c == '*' || c == ',');
      }
      body += "," + f;
    }
    const Checksum mode = modes[rng() % 5];
    char buf[kMaxLineLength];
    auto n = formatLine(body, mode, buf);
    ASSERT_TRUE(n.ok()) << n.message();
    auto line = parseLine(std::string_view(buf, *n), options);
    ASSERT_TRUE(line.ok()) << line.message() << " in " << std::string_view(buf, *n);
    EXPECT_EQ(line->body, body);
    EXPECT_EQ(line->checksum, mode);
    ASSERT_EQ(line->fields.size(), fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) EXPECT_EQ(line->fields[i], fields[i]);
  }
}

TEST(AsciiNumbers, Parsing) {
  std::uint64_t u = 0;
  EXPECT_TRUE(parseUnsigned("0100011981", UINT32_MAX, u));
  EXPECT_EQ(u, 100011981u);
  EXPECT_FALSE(parseUnsigned("4294967296", UINT32_MAX, u));
  EXPECT_TRUE(parseUnsigned("4294967295", UINT32_MAX, u));
  EXPECT_FALSE(parseUnsigned("", 255, u));
  EXPECT_FALSE(parseUnsigned("+1", 255, u));
  EXPECT_FALSE(parseUnsigned("256", 255, u));
  EXPECT_FALSE(parseUnsigned("99999999999999999999999", UINT64_MAX, u));
  EXPECT_TRUE(parseHex("1fF", 0xFFFF, u));
  EXPECT_EQ(u, 0x1FFu);
  EXPECT_FALSE(parseHex("10000", 0xFFFF, u));
  EXPECT_FALSE(parseHex("0x1", 0xFFFF, u));
  double d = 0;
  EXPECT_TRUE(parseReal("+010.071", d));
  EXPECT_DOUBLE_EQ(d, 10.071);
  EXPECT_TRUE(parseReal("-096.71415970", d));
  EXPECT_DOUBLE_EQ(d, -96.71415970);
  EXPECT_TRUE(parseReal("2.00E-08", d));
  EXPECT_DOUBLE_EQ(d, 2.00e-08);
  EXPECT_TRUE(parseReal("5", d));
  EXPECT_DOUBLE_EQ(d, 5.0);
  for (const char* bad : {"", "+", "-", "+-1", "--1", "1.0.0", "nan", "inf", "+inf", "1e999", "0x10", "1,0", " 1",
                          "1 ", "E5"}) {
    EXPECT_FALSE(parseReal(bad, d)) << bad;
  }
}

}  // namespace
}  // namespace vn::protocol::ascii
