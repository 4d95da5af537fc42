#include "vn/protocol/nmea.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "../support/allocation_counter.h"

namespace vn::protocol::nmea {
namespace {

// The manual's example sentences (7.3), as printed.
constexpr std::string_view kRmc = "$GPRMC,193144.00,A,3253.508483,N,09642.202932,W,0.015,242.35,260116,3.44,E,D,V*51";
constexpr std::string_view kGga = "$GPGGA,193144.00,3253.508483,N,09642.202932,W,2,10,0.83,185.976,M,-25.278,M,,0000*6A";
constexpr std::string_view kGll = "$GPGLL,3253.508483,N,09642.202932,W,193144.00,A,D*70";
constexpr std::string_view kGsa12 = "$GPGSA,A,3,01,10,11,12,14,18,22,25,26,31,,,1.34,0.83,1.05,1*18";
constexpr std::string_view kGsa13a = "$GPGSA,A,3,01,03,10,11,14,16,22,23,25,26,31,46,1.33,0.71,1.13,1*18";
constexpr std::string_view kGsa13bPrinted = "$GPGSA,A,3,51,,,,,,1.33,0.71,1.13,1*1F";
constexpr std::string_view kGsa13b = "$GPGSA,A,3,51,,,,,,,,,,,,1.33,0.71,1.13,1*1F";  // 12 slots (errata)
constexpr std::array<std::string_view, 4> kGsv = {
    "$GPGSV,4,1,14,01,26,305,45,03,02,311,37,10,49,119,48,11,21,282,44,1*62",
    "$GPGSV,4,2,14,12,08,043,36,14,53,033,49,18,17,126,41,22,83,005,47,1*62",
    "$GPGSV,4,3,14,25,26,078,48,26,08,171,43,31,72,199,49,32,38,316,,1*6F",
    "$GPGSV,4,4,14,46,50,182,45,51,50,199,45,1*6D",
};
constexpr std::string_view kHdt = "$GPHDT,307.84,T*0D";
constexpr std::string_view kThsPrinted = "$GPTH,88.01,A*36";
constexpr std::string_view kThs = "$GPTHS,88.01,A*36";  // the checksum verifies only with the S
constexpr std::string_view kVtg = "$GPVTG,242.35,T,238.91,M,0.015,N,0.028,K,D*2B";
constexpr std::string_view kZda = "$GPZDA,193144.00,26,01,2016,00,00*6C";
constexpr std::string_view kPashr = "$PASHR,193144.00,88.01,T,+0.14,-0.49,,0.088,0.088,19.922,1*27";

// Independent oracle: XOR of the characters between '$' and '*'.
unsigned xorBetween(std::string_view s) {
  unsigned x = 0;
  for (std::size_t i = 1; i < s.find('*'); ++i) x ^= static_cast<unsigned char>(s[i]);
  return x;
}
unsigned printedChecksum(std::string_view s) { return static_cast<unsigned>(std::stoul(std::string(s.substr(s.find('*') + 1)), nullptr, 16)); }

// The manual's ddmm.mmmm definition, computed here rather than by the parser.
constexpr double kLat = 32.0 + 53.508483 / 60.0;
constexpr double kLon = -(96.0 + 42.202932 / 60.0);

template <typename T>
std::string format(const T& s) {
  std::array<char, 1024> buffer{};
  auto n = formatSentence(s, buffer);
  EXPECT_TRUE(n.ok()) << n.message();
  return n.ok() ? std::string(buffer.data(), *n) : std::string();
}

std::string line(std::string_view s) { return std::string(s) + "\r\n"; }

TEST(NmeaChecksum, ManualExamples) {
  for (std::string_view s : {kRmc, kGga, kGll, kGsa12, kGsa13a, kGsa13bPrinted, kGsa13b, kGsv[0], kGsv[1], kGsv[2],
                             kGsv[3], kHdt, kThs, kVtg, kZda, kPashr}) {
    EXPECT_EQ(xorBetween(s), printedChecksum(s)) << s;
  }
  // The printed THS header lacks its S: XOR 0x65, printed 0x36 (manual-errata.md).
  EXPECT_EQ(xorBetween(kThsPrinted), 0x65u);
  EXPECT_NE(xorBetween(kThsPrinted), printedChecksum(kThsPrinted));
  // Six extra commas XOR to zero, so the checksum cannot tell the printed
  // 6-slot GSA line from the 12-slot one.
  EXPECT_EQ(printedChecksum(kGsa13bPrinted), printedChecksum(kGsa13b));
}

TEST(NmeaManual, Rmc) {
  auto s = parseRmc(kRmc);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(s->talker, Talker::kGps);
  EXPECT_EQ(s->time, (UtcTime{19, 31, 44.0}));
  EXPECT_TRUE(s->valid);
  EXPECT_NEAR(*s->latitude_deg, kLat, 1e-12);
  EXPECT_NEAR(*s->longitude_deg, kLon, 1e-12);
  EXPECT_EQ(s->speed_knots, 0.015);
  EXPECT_EQ(s->course_true_deg, 242.35);
  EXPECT_EQ(s->date, (Date{2016, 1, 26}));
  EXPECT_EQ(s->magnetic_variation_deg, 3.44);
  EXPECT_EQ(s->mode, ModeIndicator::kDifferential);
  EXPECT_EQ(s->navigational_status, NavigationalStatus::kNotValid);
  EXPECT_EQ(format(*s), line(kRmc));
}

TEST(NmeaManual, Gga) {
  auto s = parseGga(kGga);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(s->time, (UtcTime{19, 31, 44.0}));
  EXPECT_NEAR(*s->latitude_deg, kLat, 1e-12);
  EXPECT_NEAR(*s->longitude_deg, kLon, 1e-12);
  EXPECT_EQ(s->quality, GgaQuality::kDifferential);
  EXPECT_EQ(s->satellites_used, 10);
  EXPECT_EQ(s->hdop, 0.83);
  EXPECT_EQ(s->altitude_msl_m, 185.976);
  EXPECT_EQ(s->geoid_separation_m, -25.278);
  EXPECT_FALSE(s->differential_age_s.has_value());
  EXPECT_EQ(s->station_id, 0);
  EXPECT_EQ(format(*s), line(kGga));
}

TEST(NmeaManual, Gll) {
  auto s = parseGll(kGll);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_NEAR(*s->latitude_deg, kLat, 1e-12);
  EXPECT_NEAR(*s->longitude_deg, kLon, 1e-12);
  EXPECT_EQ(s->time, (UtcTime{19, 31, 44.0}));
  EXPECT_EQ(s->status, GllStatus::kValid);
  EXPECT_EQ(s->mode, ModeIndicator::kDifferential);
  EXPECT_EQ(format(*s), line(kGll));
}

TEST(NmeaManual, GsaTwelveOrFewer) {
  auto s = parseGsa(kGsa12);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(s->selection, SelectionMode::kAutomatic);
  EXPECT_EQ(s->fix, FixType::k3d);
  const std::vector<std::uint8_t> ids(s->satellites().begin(), s->satellites().end());
  EXPECT_EQ(ids, (std::vector<std::uint8_t>{1, 10, 11, 12, 14, 18, 22, 25, 26, 31}));
  EXPECT_EQ(s->pdop, 1.34);
  EXPECT_EQ(s->hdop, 0.83);
  EXPECT_EQ(s->vdop, 1.05);
  EXPECT_EQ(s->system_id, 1);
  EXPECT_EQ(format(*s), line(kGsa12));
}

TEST(NmeaManual, GsaThirteenSatellitesTwoLines) {
  auto first = parseGsa(kGsa13a);
  ASSERT_TRUE(first.ok()) << first.message();
  EXPECT_EQ(first->id_count, 12);
  auto second = parseGsa(kGsa13b);
  ASSERT_TRUE(second.ok()) << second.message();
  EXPECT_EQ(second->id_count, 1);
  EXPECT_EQ(second->ids[0], 51);
  Gsa all = *first;
  ASSERT_TRUE(appendGsa(all, *second).ok());
  EXPECT_EQ(all.id_count, 13);
  EXPECT_EQ(all.sentenceCount(), 2u);
  EXPECT_EQ(all.ids[12], 51);
  EXPECT_EQ(all.pdop, 1.33);
  EXPECT_EQ(format(all), line(kGsa13a) + line(kGsa13b));

  // The printed second line has 6 satellite slots; a GSA has 12.
  auto printed = parseGsa(kGsa13bPrinted);
  ASSERT_FALSE(printed.ok());
  EXPECT_NE(printed.message().find("12 satellite fields"), std::string::npos) << printed.message();

  Gsa other = *first;
  other.pdop = 2.0;
  EXPECT_FALSE(appendGsa(other, *second).ok());
}

TEST(NmeaManual, GsvFourSentences) {
  GsvAssembler assembler;
  for (std::size_t i = 0; i < kGsv.size(); ++i) {
    auto s = parseGsv(kGsv[i]);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(s->sentence_count, 4);
    EXPECT_EQ(s->sentence_number, i + 1);
    EXPECT_EQ(s->satellites_in_view, 14);
    EXPECT_EQ(s->signal_id, 1);
    EXPECT_EQ(format(*s), line(kGsv[i]));
    EXPECT_FALSE(assembler.complete());
    ASSERT_TRUE(assembler.add(*s).ok());
  }
  ASSERT_TRUE(assembler.complete());
  const SkyView& view = assembler.skyView();
  ASSERT_EQ(view.count, 14);
  EXPECT_EQ(view.satellites[0], (SatelliteInView{1, 26, 305, 45}));
  EXPECT_EQ(view.satellites[5], (SatelliteInView{14, 53, 33, 49}));
  EXPECT_EQ(view.satellites[11].id, 32);
  EXPECT_EQ(view.satellites[11].azimuth_deg, 316);
  EXPECT_FALSE(view.satellites[11].snr_dbhz.has_value());  // "32,38,316,," : not tracked
  EXPECT_EQ(view.satellites[13], (SatelliteInView{51, 50, 199, 45}));

  std::array<char, 512> buffer{};
  auto n = formatSkyView(view, buffer);
  ASSERT_TRUE(n.ok()) << n.message();
  EXPECT_EQ(std::string(buffer.data(), *n), line(kGsv[0]) + line(kGsv[1]) + line(kGsv[2]) + line(kGsv[3]));
}

TEST(NmeaManual, HdtThsVtgZdaPashr) {
  auto hdt = parseHdt(kHdt);
  ASSERT_TRUE(hdt.ok()) << hdt.message();
  EXPECT_EQ(hdt->heading_deg, 307.84);
  EXPECT_EQ(format(*hdt), line(kHdt));

  auto thsPrinted = parseSentence(kThsPrinted);
  ASSERT_FALSE(thsPrinted.ok());
  EXPECT_NE(thsPrinted.message().find("XOR to *65"), std::string::npos) << thsPrinted.message();
  auto ths = parseThs(kThs);
  ASSERT_TRUE(ths.ok()) << ths.message();
  EXPECT_EQ(ths->heading_deg, 88.01);
  EXPECT_EQ(ths->mode, ThsMode::kAutonomous);
  EXPECT_EQ(format(*ths), line(kThs));

  auto vtg = parseVtg(kVtg);
  ASSERT_TRUE(vtg.ok()) << vtg.message();
  EXPECT_EQ(vtg->course_true_deg, 242.35);
  EXPECT_EQ(vtg->course_magnetic_deg, 238.91);
  EXPECT_EQ(vtg->speed_knots, 0.015);
  EXPECT_EQ(vtg->speed_kmh, 0.028);
  EXPECT_EQ(vtg->mode, ModeIndicator::kDifferential);
  EXPECT_EQ(format(*vtg), line(kVtg));

  auto zda = parseZda(kZda);
  ASSERT_TRUE(zda.ok()) << zda.message();
  EXPECT_EQ(zda->time, (UtcTime{19, 31, 44.0}));
  EXPECT_EQ(zda->date, (Date{2016, 1, 26}));
  EXPECT_EQ(zda->zone_hours, 0);
  EXPECT_EQ(zda->zone_minutes, 0);
  EXPECT_EQ(format(*zda), line(kZda));

  auto pashr = parsePashr(kPashr);
  ASSERT_TRUE(pashr.ok()) << pashr.message();
  EXPECT_EQ(pashr->time, (UtcTime{19, 31, 44.0}));
  EXPECT_EQ(pashr->heading_deg, 88.01);
  EXPECT_EQ(pashr->roll_deg, 0.14);
  EXPECT_EQ(pashr->pitch_deg, -0.49);
  EXPECT_FALSE(pashr->heave_m.has_value());
  EXPECT_EQ(pashr->roll_accuracy_deg, 0.088);
  EXPECT_EQ(pashr->pitch_accuracy_deg, 0.088);
  EXPECT_EQ(pashr->heading_accuracy_deg, 19.922);
  EXPECT_EQ(pashr->gnss_quality, 1);
  EXPECT_EQ(format(*pashr), line(kPashr));
}

TEST(NmeaManual, DispatchByAddress) {
  const std::pair<std::string_view, SentenceType> cases[] = {
      {kRmc, SentenceType::kRmc}, {kGga, SentenceType::kGga}, {kGll, SentenceType::kGll},
      {kGsa12, SentenceType::kGsa}, {kGsv[0], SentenceType::kGsv}, {kHdt, SentenceType::kHdt},
      {kThs, SentenceType::kThs}, {kVtg, SentenceType::kVtg}, {kZda, SentenceType::kZda},
      {kPashr, SentenceType::kPashr}};
  for (auto [text, type] : cases) {
    auto s = parseSentence(line(text));
    ASSERT_TRUE(s.ok()) << text << ": " << s.message();
    EXPECT_EQ(sentenceType(*s), type);
    std::array<char, 256> buffer{};
    auto n = formatSentence(*s, buffer);
    ASSERT_TRUE(n.ok());
    EXPECT_EQ(std::string(buffer.data(), *n), line(text));
  }
  auto wrong = parseGga(kRmc);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.message().find("expected GGA"), std::string::npos);
}

// HDG has no manual example; this one is built from the NMEA layout and its
// checksum computed independently.
TEST(Nmea, HdgLayout) {
  Hdg hdg{Talker::kGps, 101.5, -2.25, 3.44};
  const std::string text = format(hdg);
  const std::string body = "$GPHDG,101.50,2.25,W,3.44,E";
  char sum[3];
  std::snprintf(sum, sizeof sum, "%02X", xorBetween(body + "*"));
  EXPECT_EQ(text, body + "*" + sum + "\r\n");
  auto back = parseHdg(text);
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(*back, hdg);
}

TEST(Nmea, ParsesOtherValidFormatting) {
  // Lower-case checksum, no CR LF, fewer decimals, NMEA 2.2 field counts, another talker.
  auto rmc = parseRmc("$GNRMC,193144,A,3253.5,S,09642.2,E,1,2,260116,,,A*" +
                      [] {
                        char s[3];
                        std::snprintf(s, sizeof s, "%02x", xorBetween("$GNRMC,193144,A,3253.5,S,09642.2,E,1,2,260116,,,A*"));
                        return std::string(s);
                      }());
  ASSERT_TRUE(rmc.ok()) << rmc.message();
  EXPECT_EQ(rmc->talker, Talker::kMultiGnss);
  EXPECT_EQ(rmc->time, (UtcTime{19, 31, 44.0}));
  EXPECT_NEAR(*rmc->latitude_deg, -(32.0 + 53.5 / 60.0), 1e-12);
  EXPECT_NEAR(*rmc->longitude_deg, 96.0 + 42.2 / 60.0, 1e-12);
  EXPECT_EQ(rmc->speed_knots, 1.0);
  EXPECT_FALSE(rmc->magnetic_variation_deg.has_value());
  EXPECT_EQ(rmc->mode, ModeIndicator::kAutonomous);
  EXPECT_FALSE(rmc->navigational_status.has_value());

  auto old = parseRmc("$GPRMC,,V,,,,,,,,,*31");
  ASSERT_TRUE(old.ok()) << old.message();
  EXPECT_FALSE(old->valid);
  EXPECT_FALSE(old->time || old->latitude_deg || old->date || old->mode);
  EXPECT_EQ(format(*old), "$GPRMC,,V,,,,,,,,,*31\r\n");

  auto vtg = parseVtg("$GPVTG,,,,,0.015,N,0.028,K*" + [] {
    char s[3];
    std::snprintf(s, sizeof s, "%02X", xorBetween("$GPVTG,,,,,0.015,N,0.028,K*"));
    return std::string(s);
  }());
  ASSERT_TRUE(vtg.ok()) << vtg.message();
  EXPECT_FALSE(vtg->course_true_deg.has_value());
  EXPECT_FALSE(vtg->mode.has_value());
}

TEST(Nmea, ParseAndFormatDoNotAllocate) {
  std::array<char, 256> buffer{};
  const long before = vn::test::allocations();
  for (std::string_view text : {kRmc, kGga, kGsa12, kGsv[2], kPashr}) {
    auto s = parseSentence(text);
    ASSERT_TRUE(s.ok());
    auto n = formatSentence(*s, buffer);
    ASSERT_TRUE(n.ok());
  }
  EXPECT_EQ(vn::test::allocations(), before);
  EXPECT_FALSE(parseSentence("$GPHDT,1,T*00").ok());  // an error message does allocate: the counter works
  EXPECT_GT(vn::test::allocations(), before);
}

TEST(Nmea, RefusesMalformedSentences) {
  struct Case {
    std::string text;
    const char* says;
  };
  const Case cases[] = {
      {"GPHDT,307.84,T*0D", "starts with '$'"},
      {"$GPHDT,307.84,T", "no '*'"},
      {"$GPHDT,307.84,T*0", "two hex digits"},
      {"$GPHDT,307.84,T*0DX", "two hex digits"},
      {"$GPHDT,307.84,T*0E", "XOR to *0D"},
      {"$GPHDT,307.8\t4,T*0D", "not allowed"},
      {"$XXHDT,307.84,T*00", "talker ID 'XX'"},
      {"$GPXYZ,1*00", "sentence type 'XYZ'"},
      {"$GPRMC,193144.00,A*00", "expected 11"},
      {"$GPHDT,abc,T*00", "field 2 (heading)"},
      {"$GPHDT,360.00,T*00", "0 to 360 (exclusive)"},
      {"$GPHDT,307.84,M*00", "'T' or empty"},
      {"$GPGLL,3253.508483,X,09642.202932,W,193144.00,A,D*00", "one of N S"},
      {"$GPGLL,325.508483,N,09642.202932,W,193144.00,A,D*00", "ddmm.mmmm"},
      {"$GPGLL,3260.000000,N,09642.202932,W,193144.00,A,D*00", "minutes < 60"},
      {"$GPGLL,3253.508483,N,09642.202932,W,253144.00,A,D*00", "hour < 24"},
      {"$GPGLL,3253.508483,N,09642.202932,W,193144.00,A,Q*00", "mode indicator"},
      {"$GPGGA,193144.00,3253.508483,N,09642.202932,W,9,10,0.83,185.976,M,-25.278,M,,0000*00", "0 to 8"},
      {"$GPZDA,193144.00,26,,2016,00,00*00", "all given or all empty"},
      {"$GPGSV,4,5,14,01,26,305,45,1*00", "at most the number of sentences"},
      {"$GPGSV,4,1,14,01,26,305*00", "3 + 4 per satellite"},
      {"$GPRMC,193144.00,A,3253.508483,N,09642.202932,W,0.015,242.35,321316,3.44,E,D,V*00", "ddmmyy"},
  };
  for (const Case& c : cases) {
    // Fix the checksum where the case is about something else, so each case
    // fails for its own reason.
    std::string text = c.text;
    const std::size_t star = text.find('*');
    if (star != std::string::npos && text.substr(star) == "*00") {
      char sum[3];
      std::snprintf(sum, sizeof sum, "%02X", xorBetween(text));
      text.replace(star + 1, 2, sum);
    }
    auto r = parseSentence(text);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.message().find(c.says), std::string::npos) << text << "\n  said: " << r.message();
  }
}

TEST(Nmea, RefusesValuesItCannotWrite) {
  std::array<char, 256> buffer{};
  Rmc rmc;
  rmc.latitude_deg = 91.0;
  auto r = formatSentence(rmc, buffer);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("latitude"), std::string::npos) << r.message();

  Hdt hdt{Talker::kGps, 360.0};
  EXPECT_FALSE(formatSentence(hdt, buffer).ok());
  hdt.heading_deg = std::nan("");
  EXPECT_FALSE(formatSentence(hdt, buffer).ok());

  Rmc nav;
  nav.navigational_status = NavigationalStatus::kSafe;
  EXPECT_FALSE(formatSentence(nav, buffer).ok());

  Rmc y;
  y.date = Date{1999, 1, 1};
  EXPECT_FALSE(formatSentence(y, buffer).ok());

  std::array<char, 10> small{};
  auto tooSmall = formatSentence(parseRmc(kRmc).value(), small);
  ASSERT_FALSE(tooSmall.ok());
  EXPECT_NE(tooSmall.message().find("needs 83"), std::string::npos) << tooSmall.message();
}

TEST(Nmea, RoundingEdges) {
  // 359.996 rounds to 360.00, which is written 0.00; minutes that round to 60 carry.
  EXPECT_EQ(format(Hdt{Talker::kGps, 359.996}).substr(0, 13), "$GPHDT,0.00,T");
  Gll gll;
  gll.latitude_deg = 10.0 - 1e-10;
  gll.longitude_deg = -0.0;
  const std::string text = format(gll);
  EXPECT_EQ(text.substr(0, 32), "$GPGLL,1000.000000,N,00000.00000") << text;
  Pashr p;
  p.roll_deg = -0.001;  // rounds to zero: no "-0.00"
  EXPECT_NE(format(p).find(",+0.00,"), std::string::npos) << format(p);
  UtcTime late{23, 59, 59.999};
  Zda zda;
  zda.time = late;
  EXPECT_EQ(format(zda).substr(0, 16), "$GPZDA,235959.99");
}

TEST(Nmea, GsvAssemblerRefusesBrokenSets) {
  GsvAssembler a;
  auto second = parseGsv(kGsv[1]);
  ASSERT_TRUE(second.ok());
  EXPECT_FALSE(a.add(*second).ok());  // no sentence 1 yet
  auto first = parseGsv(kGsv[0]);
  ASSERT_TRUE(a.add(*first).ok());
  auto third = parseGsv(kGsv[2]);
  Status skipped = a.add(*third);
  ASSERT_FALSE(skipped.ok());
  EXPECT_NE(skipped.message().find("expected sentence 2"), std::string::npos) << skipped.message();
  EXPECT_FALSE(a.complete());
}

// ---- random round trips: format -> parse -> same values -> same text.

std::mt19937 rng(2016);
double quantized(double lo, double hi, int decimals) {
  const double scale = std::pow(10.0, decimals);
  std::uniform_int_distribution<long long> d(std::llround(lo * scale), std::llround(hi * scale) - 1);
  return static_cast<double>(d(rng)) / scale;
}
template <typename T>
std::optional<T> maybe(T value) {
  return rng() % 5 == 0 ? std::nullopt : std::optional<T>(value);
}
UtcTime randomTime() {
  return UtcTime{static_cast<std::uint8_t>(rng() % 24), static_cast<std::uint8_t>(rng() % 60), quantized(0, 60, 2)};
}
Talker randomTalker() { return static_cast<Talker>(rng() % 6); }
ModeIndicator randomMode() { return static_cast<ModeIndicator>("ADEFMNPRS"[rng() % 9]); }
// Latitude/longitude as whole micro-minutes, the resolution written.
double randomAngle(double limit) {
  std::uniform_int_distribution<long long> d(-std::llround(limit * 60e6), std::llround(limit * 60e6));
  return static_cast<double>(d(rng)) / 60e6;
}

template <typename T>
void roundTrip(const T& original, Result<T> (*parse)(std::string_view)) {
  const std::string text = format(original);
  auto back = parse(text);
  ASSERT_TRUE(back.ok()) << text << ": " << back.message();
  EXPECT_EQ(format(*back), text);
}

void expectAngle(const std::optional<double>& a, const std::optional<double>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (a) {
    EXPECT_NEAR(*a, *b, 1e-10);  // parse and generation round differently; a micro-minute is 1.7e-8 deg
  }
}

TEST(NmeaRoundTrip, Random) {
  for (int trial = 0; trial < 500; ++trial) {
    Rmc rmc{randomTalker(), maybe(randomTime()), rng() % 2 == 0, maybe(randomAngle(90)), maybe(randomAngle(180)),
            maybe(quantized(0, 999, 3)), maybe(quantized(0, 360, 2)),
            maybe(Date{static_cast<std::uint16_t>(2000 + rng() % 100), static_cast<std::uint8_t>(1 + rng() % 12),
                       static_cast<std::uint8_t>(1 + rng() % 31)}),
            maybe(quantized(-180, 180, 2)), maybe(randomMode()), std::nullopt};
    if (rmc.mode && rng() % 2) rmc.navigational_status = static_cast<NavigationalStatus>("SCUV"[rng() % 4]);
    roundTrip(rmc, &parseRmc);
    auto rmcBack = parseRmc(format(rmc));
    ASSERT_TRUE(rmcBack.ok());
    expectAngle(rmcBack->latitude_deg, rmc.latitude_deg);
    expectAngle(rmcBack->longitude_deg, rmc.longitude_deg);
    rmcBack->latitude_deg = rmc.latitude_deg;
    rmcBack->longitude_deg = rmc.longitude_deg;
    EXPECT_EQ(*rmcBack, rmc);

    Gga gga{randomTalker(), maybe(randomTime()), maybe(randomAngle(90)), maybe(randomAngle(180)),
            static_cast<GgaQuality>(rng() % 9), maybe(static_cast<std::uint8_t>(rng() % 100)),
            maybe(quantized(0, 99, 2)), maybe(quantized(-500, 9000, 3)), maybe(quantized(-120, 120, 3)),
            maybe(quantized(0, 99, 1)), maybe(static_cast<std::uint16_t>(rng() % 1024))};
    roundTrip(gga, &parseGga);
    auto ggaBack = parseGga(format(gga));
    ASSERT_TRUE(ggaBack.ok());
    expectAngle(ggaBack->latitude_deg, gga.latitude_deg);
    ggaBack->latitude_deg = gga.latitude_deg;
    ggaBack->longitude_deg = gga.longitude_deg;
    EXPECT_EQ(*ggaBack, gga);

    Gll gll{randomTalker(), maybe(randomAngle(90)), maybe(randomAngle(180)), maybe(randomTime()),
            static_cast<GllStatus>("ADV"[rng() % 3]), maybe(randomMode())};
    roundTrip(gll, &parseGll);

    Gsa gsa;
    gsa.talker = randomTalker();
    gsa.selection = rng() % 2 ? SelectionMode::kManual : SelectionMode::kAutomatic;
    gsa.fix = static_cast<FixType>(1 + rng() % 3);
    const auto n = rng() % 37;
    for (std::size_t i = 0; i < n; ++i) gsa.addSatellite(static_cast<std::uint8_t>(1 + rng() % 99));
    gsa.pdop = maybe(quantized(0, 50, 2));
    gsa.hdop = maybe(quantized(0, 50, 2));
    gsa.vdop = maybe(quantized(0, 50, 2));
    gsa.system_id = maybe(static_cast<std::uint8_t>(rng() % 16));
    {
      const std::string text = format(gsa);
      Gsa merged;
      std::size_t begin = 0;
      bool firstLine = true;
      while (begin < text.size()) {
        const std::size_t end = text.find("\r\n", begin) + 2;
        auto part = parseGsa(std::string_view(text).substr(begin, end - begin));
        ASSERT_TRUE(part.ok()) << part.message();
        if (firstLine) {
          merged = *part;
        } else {
          ASSERT_TRUE(appendGsa(merged, *part).ok());
        }
        firstLine = false;
        begin = end;
      }
      EXPECT_EQ(merged, gsa);
    }

    SkyView view;
    view.talker = randomTalker();
    view.signal_id = maybe(static_cast<std::uint8_t>(rng() % 16));
    const auto m = rng() % 37;
    for (std::size_t i = 0; i < m; ++i) {
      view.add({static_cast<std::uint8_t>(1 + rng() % 255), maybe(static_cast<std::uint8_t>(rng() % 91)),
                maybe(static_cast<std::uint16_t>(rng() % 360)), maybe(static_cast<std::uint8_t>(rng() % 100))});
    }
    {
      std::array<char, 1024> buffer{};
      auto written = formatSkyView(view, buffer);
      ASSERT_TRUE(written.ok()) << written.message();
      const std::string_view text(buffer.data(), *written);
      GsvAssembler assembler;
      std::size_t begin = 0;
      while (begin < text.size()) {
        const std::size_t end = text.find("\r\n", begin) + 2;
        auto part = parseGsv(text.substr(begin, end - begin));
        ASSERT_TRUE(part.ok()) << part.message();
        ASSERT_TRUE(assembler.add(*part).ok());
        begin = end;
      }
      ASSERT_TRUE(assembler.complete());
      EXPECT_EQ(assembler.skyView(), view);
    }

    Hdg hdg{randomTalker(), maybe(quantized(0, 360, 2)), maybe(quantized(-180, 180, 2)), maybe(quantized(-180, 180, 2))};
    roundTrip(hdg, &parseHdg);
    EXPECT_EQ(parseHdg(format(hdg)).value(), hdg);
    Hdt hdt{randomTalker(), maybe(quantized(0, 360, 2))};
    EXPECT_EQ(parseHdt(format(hdt)).value(), hdt);
    Ths ths{randomTalker(), maybe(quantized(0, 360, 2)), static_cast<ThsMode>("AEMSV"[rng() % 5])};
    EXPECT_EQ(parseThs(format(ths)).value(), ths);
    Vtg vtg{randomTalker(), maybe(quantized(0, 360, 2)), maybe(quantized(0, 360, 2)), maybe(quantized(0, 500, 3)),
            maybe(quantized(0, 900, 3)), maybe(randomMode())};
    roundTrip(vtg, &parseVtg);
    EXPECT_EQ(parseVtg(format(vtg)).value(), vtg);
    Zda zda{randomTalker(), maybe(randomTime()),
            maybe(Date{static_cast<std::uint16_t>(rng() % 10000), static_cast<std::uint8_t>(1 + rng() % 12),
                       static_cast<std::uint8_t>(1 + rng() % 31)}),
            maybe(static_cast<std::int8_t>(static_cast<int>(rng() % 27) - 13)),
            maybe(static_cast<std::uint8_t>(rng() % 60))};
    roundTrip(zda, &parseZda);
    EXPECT_EQ(parseZda(format(zda)).value(), zda);
    Pashr pashr{maybe(randomTime()), maybe(quantized(0, 360, 2)), maybe(quantized(-180, 180, 2)),
                maybe(quantized(-90, 90, 2)), maybe(quantized(-99, 99, 2)), maybe(quantized(0, 90, 3)),
                maybe(quantized(0, 90, 3)), maybe(quantized(0, 180, 3)), maybe(static_cast<std::uint8_t>(rng() % 3))};
    roundTrip(pashr, &parsePashr);
    EXPECT_EQ(parsePashr(format(pashr)).value(), pashr);
  }
}

}  // namespace
}  // namespace vn::protocol::nmea
