#include "vn/protocol/tss1.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>

namespace vn::protocol::tss1 {
namespace {

// Manual 7.3.11 prints ":00FFFF 0000F 0014 -0048" and says 27 characters;
// that is 24 + CR LF.  The heave field's sign space ("mdddd") merged with the
// separator before it; restored, the sample is 25 + CR LF (manual-errata.md).
constexpr std::string_view kPrinted = ":00FFFF 0000F 0014 -0048";
constexpr std::string_view kSample = ":00FFFF  0000F 0014 -0048";

std::string format(const Tss1& s) {
  std::array<char, 64> buffer{};
  auto n = formatTss1(s, buffer);
  EXPECT_TRUE(n.ok()) << n.message();
  return n.ok() ? std::string(buffer.data(), *n) : std::string();
}

TEST(Tss1, ManualSample) {
  EXPECT_EQ(kSample.size() + 2, kSentenceLength);
  auto s = parseTss1(kSample);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(s->horizontal_accel_mps2, 0.0);
  EXPECT_DOUBLE_EQ(s->vertical_accel_mps2, -0.000625);  // FFFF = -1 count
  EXPECT_EQ(s->heave_m, 0.0);
  EXPECT_EQ(s->status, StatusFlag::kFullAidedStable);
  EXPECT_DOUBLE_EQ(s->roll_deg, 0.14);
  EXPECT_DOUBLE_EQ(s->pitch_deg, -0.48);
  EXPECT_EQ(format(*s), std::string(kSample) + "\r\n");

  auto printed = parseTss1(kPrinted);
  ASSERT_FALSE(printed.ok());
  EXPECT_NE(printed.message().find("has 24 characters"), std::string::npos) << printed.message();
  EXPECT_NE(printed.message().find("expected 25"), std::string::npos) << printed.message();
}

TEST(Tss1, FieldLimits) {
  // Largest counts of each field: FF, 7FFF, 9999 cm, 9000 (0.01 deg).
  auto s = parseTss1(":FF7FFF -9999h-9000  9000\r\n");
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_DOUBLE_EQ(s->horizontal_accel_mps2, 255 * 0.03835);
  EXPECT_DOUBLE_EQ(s->vertical_accel_mps2, 32767 * 0.000625);
  EXPECT_DOUBLE_EQ(s->heave_m, -99.99);
  EXPECT_EQ(s->status, StatusFlag::kHeadingAidedUnstable);
  EXPECT_DOUBLE_EQ(s->roll_deg, -90.0);
  EXPECT_DOUBLE_EQ(s->pitch_deg, 90.0);
  EXPECT_EQ(format(*s), ":FF7FFF -9999h-9000  9000\r\n");

  auto low = parseTss1(":0a8000  0001F 0000 -0001");  // lower-case hex accepted
  ASSERT_TRUE(low.ok()) << low.message();
  EXPECT_DOUBLE_EQ(low->horizontal_accel_mps2, 10 * 0.03835);
  EXPECT_DOUBLE_EQ(low->vertical_accel_mps2, -20.48);
  EXPECT_DOUBLE_EQ(low->heave_m, 0.01);
  EXPECT_EQ(format(*low), ":0A8000  0001F 0000 -0001\r\n");
}

TEST(Tss1, FormatRoundsAndRefusesOutOfRange) {
  Tss1 s;
  s.horizontal_accel_mps2 = 1.0;  // 26.08 counts -> 1A
  s.vertical_accel_mps2 = 0.01;   // 16 counts -> 0010
  s.heave_m = -0.126;             // -12.6 cm -> -0013
  s.roll_deg = 1.234;
  s.pitch_deg = -45.0;
  EXPECT_EQ(format(s), ":1A0010 -0013F 0123 -4500\r\n");

  std::array<char, 64> buffer{};
  struct Case {
    Tss1 value;
    const char* says;
  };
  Tss1 a;
  a.horizontal_accel_mps2 = 9.81;  // the manual's range end needs 256 counts
  Tss1 b;
  b.vertical_accel_mps2 = -20.5;
  Tss1 c;
  c.heave_m = 100.0;
  Tss1 d;
  d.roll_deg = 90.01;
  Tss1 e;
  e.pitch_deg = std::nan("");
  Tss1 f;
  f.status = static_cast<StatusFlag>('G');
  for (const Case& k : {Case{a, "horizontal acceleration"}, Case{b, "vertical acceleration"}, Case{c, "heave"},
                        Case{d, "roll"}, Case{e, "pitch"}, Case{f, "status flag"}}) {
    auto r = formatTss1(k.value, buffer);
    ASSERT_FALSE(r.ok()) << k.says;
    EXPECT_NE(r.message().find(k.says), std::string::npos) << r.message();
  }
  std::array<char, 26> small{};
  auto r = formatTss1(Tss1{}, small);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("needs 27"), std::string::npos);
}

TEST(Tss1, RefusesMalformed) {
  const std::pair<std::string_view, const char*> cases[] = {
      {";00FFFF  0000F 0014 -0048", "start of packet"},
      {":0GFFFF  0000F 0014 -0048", "horizontal acceleration"},
      {":00FFXF  0000F 0014 -0048", "vertical acceleration"},
      {":00FFFFx 0000F 0014 -0048", "separator"},
      {":00FFFF +0000F 0014 -0048", "heave"},
      {":00FFFF  0000G 0014 -0048", "status flag"},
      {":00FFFF  0000F+0014 -0048", "roll"},
      {":00FFFF  0000F 9001 -0048", "roll"},
      {":00FFFF  0000F 0014x-0048", "separator before pitch"},
      {":00FFFF  0000F 0014 -00a8", "pitch"},
      {":00FFFF  0000F 0014 -0048\r\n\r\n", "characters"},
  };
  for (auto [text, says] : cases) {
    auto r = parseTss1(text);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.message().find(says), std::string::npos) << text << ": " << r.message();
  }
}

TEST(Tss1, RandomRoundTrips) {
  std::mt19937 rng(27);
  for (int trial = 0; trial < 5000; ++trial) {
    Tss1 s;
    s.horizontal_accel_mps2 = static_cast<double>(rng() % 256) * kHorizontalAccelLsb;
    s.vertical_accel_mps2 = static_cast<double>(static_cast<long>(rng() % 65536) - 32768) * kVerticalAccelLsb;
    s.heave_m = static_cast<double>(static_cast<long>(rng() % 19999) - 9999) * kHeaveLsb;
    s.status = rng() % 2 ? StatusFlag::kFullAidedStable : StatusFlag::kHeadingAidedUnstable;
    s.roll_deg = static_cast<double>(static_cast<long>(rng() % 18001) - 9000) * kAngleLsb;
    s.pitch_deg = static_cast<double>(static_cast<long>(rng() % 18001) - 9000) * kAngleLsb;
    const std::string text = format(s);
    ASSERT_EQ(text.size(), kSentenceLength);
    auto back = parseTss1(text);
    ASSERT_TRUE(back.ok()) << text << ": " << back.message();
    EXPECT_EQ(*back, s) << text;  // counts times the same LSB: the same doubles
    EXPECT_EQ(format(*back), text);
  }
}

}  // namespace
}  // namespace vn::protocol::tss1
