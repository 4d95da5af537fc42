// Async ASCII outputs (register 6) and the measurement-register replies that
// carry the same fields: the manual's examples parsed to the printed values
// and re-formatted byte for byte, register 30's T/S fields, and random values
// of every type through format -> parse.
#include "vn/protocol/async_ascii.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "vn/protocol/ascii_command.h"

namespace vn::protocol::ascii {
namespace {

unsigned xorOf(std::string_view s) {
  unsigned x = 0;
  for (char c : s) x ^= static_cast<unsigned char>(c);
  return x;
}

std::vector<std::string> splitFields(std::string_view line) {
  // The test's own split: after the header, up to '*'.
  line = line.substr(0, line.find('*'));
  std::vector<std::string> out;
  std::size_t start = line.find(',');
  while (start != std::string_view::npos) {
    const std::size_t next = line.find(',', start + 1);
    out.emplace_back(line.substr(start + 1, next == std::string_view::npos ? next : next - start - 1));
    start = next;
  }
  return out;
}

// Members of each payload in wire order, as the measurement register tables
// list them (written from the manual, independently of the library's lists),
// with a realistic range for random values.
struct Ref {
  std::variant<float*, double*, std::uint8_t*, std::uint16_t*> p;
  double lo, hi;
  bool hex = false;
};
void add3(std::vector<Ref>& r, std::array<float, 3>& v, double lo, double hi) {
  for (float& x : v) r.push_back({&x, lo, hi});
}
void add3(std::vector<Ref>& r, std::array<double, 3>& v, double lo, double hi) {
  for (double& x : v) r.push_back({&x, lo, hi});
}
void addLla(std::vector<Ref>& r, std::array<double, 3>& v) {
  r.push_back({&v[0], -90, 90});
  r.push_back({&v[1], -180, 180});
  r.push_back({&v[2], -500, 12000});
}

std::vector<Ref> refs(AsyncPayload& payload) {
  std::vector<Ref> r;
  std::visit(
      [&](auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, YawPitchRoll>) {
          add3(r, m.ypr, -180, 180);
        } else if constexpr (std::is_same_v<T, Quaternion>) {
          for (float& x : m.quaternion) r.push_back({&x, -1, 1});
        } else if constexpr (std::is_same_v<T, QuaternionMagAccelRate>) {
          for (float& x : m.quaternion) r.push_back({&x, -1, 1});
          add3(r, m.mag, -8, 8); add3(r, m.accel, -99, 99); add3(r, m.gyro, -5, 5);
        } else if constexpr (std::is_same_v<T, DirectionCosineMatrix>) {
          for (float& x : m.dcm) r.push_back({&x, -1, 1});
        } else if constexpr (std::is_same_v<T, Magnetic>) {
          add3(r, m.mag, -8, 8);
        } else if constexpr (std::is_same_v<T, Acceleration>) {
          add3(r, m.accel, -99, 99);
        } else if constexpr (std::is_same_v<T, AngularRate>) {
          add3(r, m.gyro, -5, 5);
        } else if constexpr (std::is_same_v<T, MagAccelRate>) {
          add3(r, m.mag, -8, 8); add3(r, m.accel, -99, 99); add3(r, m.gyro, -5, 5);
        } else if constexpr (std::is_same_v<T, YprMagAccelRate>) {
          add3(r, m.ypr, -180, 180); add3(r, m.mag, -8, 8); add3(r, m.accel, -99, 99); add3(r, m.gyro, -5, 5);
        } else if constexpr (std::is_same_v<T, YprBodyAccelRate>) {
          add3(r, m.ypr, -180, 180); add3(r, m.body_accel, -99, 99); add3(r, m.gyro, -5, 5);
        } else if constexpr (std::is_same_v<T, YprInertialAccelRate>) {
          add3(r, m.ypr, -180, 180); add3(r, m.inertial_accel, -99, 99); add3(r, m.gyro, -5, 5);
        } else if constexpr (std::is_same_v<T, ImuMeasurements>) {
          add3(r, m.mag, -8, 8); add3(r, m.accel, -99, 99); add3(r, m.gyro, -5, 5);
          r.push_back({&m.temperature, -40, 85});
          r.push_back({&m.pressure, 0, 120});
        } else if constexpr (std::is_same_v<T, GnssLla> || std::is_same_v<T, GnssEcef>) {
          r.push_back({&m.tow, 0, 604800});
          r.push_back({&m.week, 0, 4000});
          r.push_back({&m.fix, 0, 4});
          r.push_back({&m.num_sats, 0, 60});
          if constexpr (std::is_same_v<T, GnssLla>) {
            addLla(r, m.lla);
            add3(r, m.vel_ned, -500, 500);
          } else {
            add3(r, m.position, -7e6, 7e6);
            add3(r, m.velocity, -500, 500);
          }
          add3(r, m.pos_acc, 0, 999);
          r.push_back({&m.speed_acc, 0, 999});
          r.push_back({&m.time_acc, 1e-9, 1e-3});
        } else if constexpr (std::is_same_v<T, InsLla> || std::is_same_v<T, InsEcef>) {
          r.push_back({&m.tow, 0, 604800});
          r.push_back({&m.week, 0, 4000});
          r.push_back({&m.status, 0, 0xFFFF, true});
          add3(r, m.ypr, -180, 180);
          if constexpr (std::is_same_v<T, InsLla>) {
            addLla(r, m.lla);
            add3(r, m.vel_ned, -500, 500);
          } else {
            add3(r, m.position, -7e6, 7e6);
            add3(r, m.velocity, -500, 500);
          }
          r.push_back({&m.att_uncertainty, 0, 99});
          r.push_back({&m.pos_uncertainty, 0, 99});
          r.push_back({&m.vel_uncertainty, 0, 9.99});
        } else if constexpr (std::is_same_v<T, InsStateLla>) {
          // The manual's examples' order: rates second (docs/manual-errata.md).
          add3(r, m.ypr, -180, 180); add3(r, m.gyro, -5, 5); addLla(r, m.lla);
          add3(r, m.vel_ned, -500, 500); add3(r, m.accel, -99, 99);
        } else if constexpr (std::is_same_v<T, InsStateEcef>) {
          add3(r, m.ypr, -180, 180); add3(r, m.gyro, -5, 5); add3(r, m.position, -7e6, 7e6);
          add3(r, m.velocity, -500, 500); add3(r, m.accel, -99, 99);
        } else if constexpr (std::is_same_v<T, DeltaThetaVelocity>) {
          r.push_back({&m.delta_time, 0, 1});
          add3(r, m.delta_theta, -180, 180); add3(r, m.delta_velocity, -99, 99);
        } else if constexpr (std::is_same_v<T, Heave>) {
          r.push_back({&m.heave, -10, 10});
          r.push_back({&m.heave_rate, -10, 10});
          r.push_back({&m.delayed_heave, -10, 10});
        } else {
          static_assert(sizeof(T) == 0, "payload without a reference field list");
        }
      },
      payload);
  return r;
}

double valueOf(const Ref& ref) {
  return std::visit([](auto* p) { return static_cast<double>(*p); }, ref.p);
}

// The printed field as a number, by the C library.
double printedValue(const std::string& text, bool hex) {
  return hex ? static_cast<double>(std::strtoul(text.c_str(), nullptr, 16)) : std::strtod(text.c_str(), nullptr);
}

// The parsed member equals the printed text: the same conversion the C
// library makes, narrowed to the member's type.
void expectMemberEqualsText(const Ref& ref, const std::string& text) {
  const double printed = printedValue(text, ref.hex);
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        EXPECT_EQ(*p, static_cast<T>(printed)) << "field text " << text;
      },
      ref.p);
}

struct Example {
  const char* text;
  AsyncType type;
};

// Measurement register replies (6.1, 7.1, 8.2, 9.2); each checksum verifies
// as written here.  Where this differs from the manual, manual-errata.md says why.
const Example kRegisterExamples[] = {
    {"$VNRRG,08,-114.314,+000.058,-001.773*5F", AsyncType::kYpr},
    {"$VNRRG,8,+006.271,+000.031,-002.000*66", AsyncType::kYpr},
    {"$VNRRG,9,-0.017386,-0.000303,+0.055490,+0.998308*4F", AsyncType::kQtn},
    {"$VNRRG,27,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,-0.001222,-0.000450,"
     "-0.001218*4F",
     AsyncType::kYmr},
    // Printed "-0.019,+0.320": two '0's fewer, which an XOR cannot see.
    {"$VNRRG,15,-0.017057,-0.000767,+0.056534,+0.998255,+1.0670,-0.2568,+3.0696,-00.019,+00.320,-09.802,-0.002801,"
     "-0.001186,-0.001582*65",
     AsyncType::kQmr},
    {"$VNRRG,17,+1.0647,-0.2498,+3.0628*66", AsyncType::kMag},
    {"$VNRRG,18,+00.013,+00.354,-09.801*65", AsyncType::kAcc},
    {"$VNRRG,19,+0.002112,-0.000362,-0.000876*6C", AsyncType::kGyr},
    {"$VNRRG,20,+1.0684,-0.2578,+3.0649,-00.005,+00.341,-09.780,-0.000963,+0.000840,-0.000466*64", AsyncType::kMar},
    {"$VNRRG,115,-00.122,+00.029,+00.031*51", AsyncType::kHve},
    {"$VNRRG,54,-02.0841,+00.6045,+02.8911,+00.381,-00.154,-09.657,-00.005683,+00.000262,+00.001475,+21.6,"
     "+00099.761*5B",
     AsyncType::kImu},
    {"$VNRRG,80,+0.665016,-000.119,-000.409,-000.025,+000.011,-000.084,-006.702*6A", AsyncType::kDtv},
    {"$VNRRG,58,333733.000159,1694,3,05,+32.95622080,-096.71415970,+00169.457,-000.850,-000.580,-002.860,+005.573,"
     "+003.644,+009.760,+003.320,2.00E-08*0E",
     AsyncType::kGps},
    {"$VNRRG,59,333752.800322,1694,3,06,-0626351.600,-5320522.490,+3449975.910,-000.810,-002.970,+000.850,"
     "+010.170,+010.170,+010.170,+002.740,1.80E-08*35",
     AsyncType::kGpe},
    {"$VNRRG,63,333811.902862,1694,0004,+009.500,-004.754,-000.225,+32.95602815,-096.71424297,+00171.195,-000.840,"
     "-000.396,-000.109,07.8,01.6,0.23*5F",
     AsyncType::kIns},
    {"$VNRRG,64,333837.222917,1694,0004,+009.315,-004.767,-000.193,-0626356.433,-5320530.947,+3449961.679,"
     "-000.224,-000.476,-000.564,07.7,01.5,0.22*65",
     AsyncType::kIne},
    // 9.2.3/9.2.4 as printed: the angular rates second (ASCII order; the
    // binary offset table puts them last; docs/manual-errata.md).
    {"$VNRRG,72,+170.420,+001.398,+001.806,+00.000295,-00.000911,-00.000905,+32.95680804,-096.71414860,"
     "+00179.592,+000.181,-000.073,-000.050,+00.209,-00.322,-10.040*52",
     AsyncType::kIsl},
    {"$VNRRG,73,+170.558,+001.267,+001.762,+00.001502,-00.000403,+00.000394,-626343.88590823,-5320499.92650050,"
     "+3450022.606,+000.001,-000.010,+000.094,+00.255,-00.308,-10.060*50",
     AsyncType::kIse},
};

TEST(AsyncAscii, RegisterExamplesChecksumsVerify) {
  for (const Example& ex : kRegisterExamples) {
    const std::string_view t = ex.text;
    const std::string body(t.substr(1, t.find('*') - 1));
    char cs[4];
    std::snprintf(cs, sizeof cs, "%02X", xorOf(body));
    EXPECT_EQ(std::string(t.substr(t.find('*') + 1)), cs) << ex.text;
  }
  // The manual's own texts that the entries above repair verify as printed too.
  EXPECT_EQ(xorOf("VNRRG,72,+170.420,+001.398,+001.806,+00.000295,-00.000911,-00.000905,+32.95680804,"
                  "-096.71414860,+00179.592,+000.181,-000.073,-000.050,+00.209,-00.322,-10.040"),
            0x52u);
  EXPECT_EQ(xorOf("VNRRG,73,+170.558,+001.267,+001.762,+00.001502,-00.000403,+00.000394,-626343.88590823,"
                  "-5320499.92650050,+3450022.606,+000.001,-000.010,+000.094,+00.255,-00.308,-10.060"),
            0x50u);
  EXPECT_EQ(xorOf("VNRRG,15,-0.017057,-0.000767,+0.056534,+0.998255,+1.0670,-0.2568,+3.0696,-0.019,+0.320,-09.802,"
                  "-0.002801,-0.001186,-0.001582"),
            0x65u);
}

TEST(AsyncAscii, RegisterExamplesParseToPrintedValuesAndReformatByteForByte) {
  for (const Example& ex : kRegisterExamples) {
    SCOPED_TRACE(ex.text);
    auto reply = parseResponse(ex.text);
    ASSERT_TRUE(reply.ok()) << reply.message();
    ASSERT_EQ(asyncTypeFromRegister(reply->command.register_id), ex.type);
    auto payload = parseAsyncFields(ex.type, reply->command.values.view());
    ASSERT_TRUE(payload.ok()) << payload.message();
    const auto texts = splitFields(ex.text);
    auto members = refs(*payload);
    ASSERT_EQ(members.size() + 1, texts.size());
    for (std::size_t i = 0; i < members.size(); ++i) expectMemberEqualsText(members[i], texts[i + 1]);

    char buf[kMaxLineLength];
    LineWriter w(buf);
    w.header("VNRRG");
    w.fieldUnsigned(reply->command.register_id, reply->command.register_digits);
    writeAsyncFields(*payload, w);
    auto line = w.finish(Checksum::k8Bit);
    ASSERT_TRUE(line.ok()) << line.message();
    EXPECT_EQ(*line, std::string(ex.text) + "\r\n");
  }
}

TEST(AsyncAscii, SpotValuesFromTheManual) {
  auto gps = parseResponse(kRegisterExamples[12].text);
  ASSERT_TRUE(gps.ok());
  auto g = parseAsyncFields(AsyncType::kGps, gps->command.values.view());
  ASSERT_TRUE(g.ok());
  const auto& lla = std::get<GnssLla>(*g);
  EXPECT_DOUBLE_EQ(lla.tow, 333733.000159);
  EXPECT_EQ(lla.week, 1694);
  EXPECT_EQ(lla.fix, 3);
  EXPECT_EQ(lla.num_sats, 5);
  EXPECT_DOUBLE_EQ(lla.lla[0], 32.95622080);
  EXPECT_DOUBLE_EQ(lla.lla[1], -96.71415970);
  EXPECT_FLOAT_EQ(lla.time_acc, 2.00e-08f);

  auto ins = parseResponse(kRegisterExamples[14].text);
  ASSERT_TRUE(ins.ok());
  auto i = parseAsyncFields(AsyncType::kIns, ins->command.values.view());
  ASSERT_TRUE(i.ok());
  EXPECT_EQ(std::get<InsLla>(*i).status, 0x0004);
  EXPECT_FLOAT_EQ(std::get<InsLla>(*i).vel_uncertainty, 0.23f);

  auto ise = parseResponse(kRegisterExamples[17].text);
  ASSERT_TRUE(ise.ok());
  auto s = parseAsyncFields(AsyncType::kIse, ise->command.values.view());
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(std::get<InsStateEcef>(*s).position[0], -626343.88590823);
  EXPECT_DOUBLE_EQ(std::get<InsStateEcef>(*s).position[2], 3450022.606);
  EXPECT_FLOAT_EQ(std::get<InsStateEcef>(*s).gyro[0], 0.001502f);
}

TEST(AsyncAscii, YbaExampleIsRegister239) {
  // 8.2.10 prints "$VNRRG,240,..." with *5F; the XOR says 239 (YBA), and its
  // last rate is printed one digit wider than the other two.
  const std::string printed240 =
      "VNRRG,240,-124.642,+000.993,-000.203,+00.009,-00.027,+00.084,-0.000479,-0.000522,+00.000076";
  const std::string as239 =
      "VNRRG,239,-124.642,+000.993,-000.203,+00.009,-00.027,+00.084,-0.000479,-0.000522,+00.000076";
  EXPECT_NE(xorOf(printed240), 0x5Fu);
  EXPECT_EQ(xorOf(as239), 0x5Fu);
  const std::string line_text = "$" + as239 + "*5F";  // the parsed views point into it
  auto reply = parseResponse(line_text);
  ASSERT_TRUE(reply.ok()) << reply.message();
  EXPECT_EQ(asyncTypeFromRegister(reply->command.register_id), AsyncType::kYba);
  auto payload = parseAsyncFields(AsyncType::kYba, reply->command.values.view());
  ASSERT_TRUE(payload.ok()) << payload.message();
  const auto& yba = std::get<YprBodyAccelRate>(*payload);
  EXPECT_FLOAT_EQ(yba.ypr[0], -124.642f);
  EXPECT_FLOAT_EQ(yba.body_accel[2], 0.084f);
  EXPECT_FLOAT_EQ(yba.gyro[2], 0.000076f);
  // Formatted in the common rate format; one '0' less flips the XOR by 0x30.
  char buf[kMaxLineLength];
  LineWriter w(buf);
  w.header("VNRRG");
  w.fieldUnsigned(239);
  writeAsyncFields(*payload, w);
  auto line = w.finish(Checksum::k8Bit);
  ASSERT_TRUE(line.ok());
  EXPECT_EQ(*line,
            "$VNRRG,239,-124.642,+000.993,-000.203,+00.009,-00.027,+00.084,-0.000479,-0.000522,+0.000076*6F\r\n");
}

TEST(AsyncAscii, IseAsyncExample) {
  // 9.2.4's async example, "*XX" and field order as printed (rates second).
  const char* text =
      "$VNISE,+170.558,+001.267,+001.762,+00.001502,-00.000403,+00.000394,-626343.88590823,-5320499.92650050,"
      "+3450022.606,+000.001,-000.010,+000.094,+00.255,-00.308,-10.060*XX";
  EXPECT_FALSE(parseAsync(text).ok());  // a host does not take XX from the device by default
  auto m = parseAsync(text, ParseOptions::fromHost());
  ASSERT_TRUE(m.ok()) << m.message();
  EXPECT_EQ(m->type(), AsyncType::kIse);
  char buf[kMaxLineLength];
  auto line = formatAsync(*m, buf, {.checksum = Checksum::kBypass8});
  ASSERT_TRUE(line.ok());
  EXPECT_EQ(*line, std::string(text) + "\r\n");
}

// 5.2.10's examples.
TEST(AsyncAscii, YprWithCountAndStatus) {
  struct Case {
    const char* text;
    std::optional<std::uint32_t> count;
    std::optional<std::uint16_t> status;
    bool status_first;
  };
  const Case cases[] = {
      {"$VNYPR,+010.071,+000.278,-002.026*60", std::nullopt, std::nullopt, false},
      {"$VNYPR,+010.071,+000.278,-002.026,T1162704*2F", 1162704u, std::nullopt, false},
      {"$VNYPR,+010.071,+000.278,-002.026,S0000*1F", std::nullopt, std::uint16_t{0}, false},
      {"$VNYPR,+010.071,+000.278,-002.026,T1162704,S0000*50", 1162704u, std::uint16_t{0}, false},
      // The text's order (status first) carries the same XOR, so it parses too.
      {"$VNYPR,+010.071,+000.278,-002.026,S0000,T1162704*50", 1162704u, std::uint16_t{0}, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string_view t = c.text;
    char cs[4];
    std::snprintf(cs, sizeof cs, "%02X", xorOf(t.substr(1, t.find('*') - 1)));
    EXPECT_EQ(std::string(t.substr(t.find('*') + 1)), cs);
    auto m = parseAsync(std::string(c.text) + "\r\n");
    ASSERT_TRUE(m.ok()) << m.message();
    ASSERT_EQ(m->type(), AsyncType::kYpr);
    const auto& ypr = std::get<YawPitchRoll>(m->payload).ypr;
    EXPECT_EQ(ypr[0], 10.071f);
    EXPECT_EQ(ypr[1], 0.278f);
    EXPECT_EQ(ypr[2], -2.026f);
    EXPECT_EQ(m->count, c.count);
    EXPECT_EQ(m->status, c.status);
    char buf[kMaxLineLength];
    auto line = formatAsync(*m, buf, {.checksum = Checksum::k8Bit, .status_before_count = c.status_first});
    ASSERT_TRUE(line.ok());
    EXPECT_EQ(*line, std::string(c.text) + "\r\n");
  }
  // With register 30's checksum off the same message has no '*'.
  ParseOptions off;
  off.checksum_optional = true;
  auto bare = parseAsync("$VNYPR,+010.071,+000.278,-002.026,T1162704\r\n", off);
  ASSERT_TRUE(bare.ok()) << bare.message();
  char buf[kMaxLineLength];
  auto line = formatAsync(*bare, buf, {.checksum = Checksum::kNone});
  ASSERT_TRUE(line.ok());
  EXPECT_EQ(*line, "$VNYPR,+010.071,+000.278,-002.026,T1162704\r\n");
}

TEST(AsyncAscii, Register6Table) {
  // 5.2.7: setting, header.
  const std::pair<unsigned, const char*> table[] = {
      {1, "VNYPR"},  {2, "VNQTN"},  {8, "VNQMR"},  {9, "VNDCM"},  {10, "VNMAG"}, {11, "VNACC"}, {12, "VNGYR"},
      {13, "VNMAR"}, {14, "VNYMR"}, {16, "VNYBA"}, {17, "VNYIA"}, {19, "VNIMU"}, {20, "VNGPS"}, {21, "VNGPE"},
      {22, "VNINS"}, {23, "VNINE"}, {28, "VNISL"}, {29, "VNISE"}, {30, "VNDTV"}, {34, "VNHVE"},
  };
  ASSERT_EQ(std::size(table), kAllAsyncTypes.size());
  for (auto [ador, header] : table) {
    const auto type = asyncTypeFromAdor(ador);
    ASSERT_TRUE(type.has_value()) << ador;
    EXPECT_EQ(static_cast<unsigned>(*type), ador);
    EXPECT_EQ(asyncHeader(*type), header);
    EXPECT_EQ(asyncTypeFromHeader(header), type);
  }
  for (unsigned unused : {0u, 3u, 4u, 5u, 6u, 7u, 15u, 18u, 24u, 27u, 31u, 33u, 35u, 255u}) {
    EXPECT_FALSE(asyncTypeFromAdor(unused).has_value()) << unused;
  }
  EXPECT_FALSE(asyncTypeFromHeader("VNNDTV").has_value());  // 6.1.2's misprint
  EXPECT_FALSE(asyncTypeFromHeader("VNRRG").has_value());
}

TEST(AsyncAscii, MeasurementRegistersAndFieldCounts) {
  // Register ids and field counts from 6.1, 7.1, 8.2, 9.2.
  struct Row {
    AsyncType type;
    int reg;
    std::size_t fields;
  };
  const Row rows[] = {
      {AsyncType::kYpr, 8, 3},    {AsyncType::kQtn, 9, 4},    {AsyncType::kQmr, 15, 13}, {AsyncType::kDcm, -1, 9},
      {AsyncType::kMag, 17, 3},   {AsyncType::kAcc, 18, 3},   {AsyncType::kGyr, 19, 3},  {AsyncType::kMar, 20, 9},
      {AsyncType::kYmr, 27, 12},  {AsyncType::kYba, 239, 9},  {AsyncType::kYia, 240, 9}, {AsyncType::kImu, 54, 11},
      {AsyncType::kGps, 58, 15},  {AsyncType::kGpe, 59, 15},  {AsyncType::kIns, 63, 15}, {AsyncType::kIne, 64, 15},
      {AsyncType::kIsl, 72, 15},  {AsyncType::kIse, 73, 15},  {AsyncType::kDtv, 80, 7},  {AsyncType::kHve, 115, 3},
  };
  for (const Row& row : rows) {
    SCOPED_TRACE(asyncHeader(row.type));
    EXPECT_EQ(asyncFieldCount(row.type), row.fields);
    AsyncPayload p = makePayload(row.type);
    EXPECT_EQ(refs(p).size(), row.fields);
    EXPECT_EQ((AsyncMessage{p, {}, {}}.type()), row.type);
    if (row.reg < 0) {
      EXPECT_FALSE(measurementRegister(row.type).has_value());
    } else {
      EXPECT_EQ(measurementRegister(row.type), row.reg);
      EXPECT_EQ(asyncTypeFromRegister(static_cast<unsigned>(row.reg)), row.type);
    }
  }
}

std::string withXor(const std::string& body) {
  char cs[4];
  std::snprintf(cs, sizeof cs, "%02X", xorOf(body));
  return "$" + body + "*" + cs;
}

TEST(AsyncAsciiMalformed, ErrorsAndCodes) {
  const std::pair<const char*, ErrorCode> cases[] = {
      {"VNYPR,+010.071,+000.278", ErrorCode::kNotEnoughParameters},
      {"VNYPR,+010.071,+000.278,-002.026,+1.0", ErrorCode::kTooManyParameters},
      {"VNYPR", ErrorCode::kNotEnoughParameters},
      {"VNYPR,+010.071,abc,-002.026", ErrorCode::kInvalidParameter},
      {"VNYPR,+010.071,,-002.026", ErrorCode::kInvalidParameter},
      {"VNYPR,+010.071,1e999,-002.026", ErrorCode::kInvalidParameter},
      {"VNYPR,+010.071,1e300,-002.026", ErrorCode::kInvalidParameter},  // beyond float
      {"VNYPR,+010.071,+000.278,-002.026,T", ErrorCode::kInvalidParameter},
      {"VNYPR,+010.071,+000.278,-002.026,T-5", ErrorCode::kInvalidParameter},
      {"VNYPR,+010.071,+000.278,-002.026,T4294967296", ErrorCode::kInvalidParameter},
      {"VNYPR,+010.071,+000.278,-002.026,T1,T2", ErrorCode::kInvalidParameter},
      {"VNYPR,+010.071,+000.278,-002.026,S000", ErrorCode::kInvalidParameter},
      {"VNYPR,+010.071,+000.278,-002.026,S00000", ErrorCode::kInvalidParameter},
      {"VNYPR,+010.071,+000.278,-002.026,SGGGG", ErrorCode::kInvalidParameter},
      {"VNYPR,+010.071,+000.278,-002.026,S0000,S0000", ErrorCode::kInvalidParameter},
      {"VNYPR,+010.071,+000.278,T1,-002.026", ErrorCode::kTooManyParameters},  // T only at the end
      {"VNGPS,333733.000159,1694,3,256,+32.95622080,-096.71415970,+00169.457,-000.850,-000.580,-002.860,+005.573,"
       "+003.644,+009.760,+003.320,2.00E-08",
       ErrorCode::kInvalidParameter},  // NumSats is a uint8
      {"VNINS,333811.902862,1694,G004,+009.500,-004.754,-000.225,+32.95602815,-096.71424297,+00171.195,-000.840,"
       "-000.396,-000.109,07.8,01.6,0.23",
       ErrorCode::kInvalidParameter},  // status is hex
      {"VNXYZ,1", ErrorCode::kInvalidCommand},
      {"VNRRG,08,-114.314,+000.058,-001.773", ErrorCode::kInvalidCommand},
  };
  for (auto [body, code] : cases) {
    auto m = parseAsync(withXor(body));
    ASSERT_FALSE(m.ok()) << body;
    EXPECT_EQ(m.errorCode(), code) << body << " -> " << m.message();
    EXPECT_FALSE(m.message().empty());
  }
  EXPECT_EQ(parseAsync("$VNYPR,+010.071,+000.278,-002.026*61").errorCode(), ErrorCode::kInvalidChecksum);
}

TEST(AsyncAsciiMalformed, FormatRefusesNonFinite) {
  AsyncMessage m{YawPitchRoll{{1.0f, std::nanf(""), 2.0f}}, {}, {}};
  char buf[kMaxLineLength];
  EXPECT_FALSE(formatAsync(m, buf).ok());
  char tiny[10];
  m = AsyncMessage{YawPitchRoll{{1.0f, 2.0f, 3.0f}}, {}, {}};
  EXPECT_FALSE(formatAsync(m, tiny).ok());
}

// Half a unit of the last printed digit, read from the printed text itself.
double printedHalfUnit(const std::string& text) {
  const std::size_t e = text.find_first_of("Ee");
  const std::string mantissa = text.substr(0, e);
  const std::size_t dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  const int exponent = e == std::string::npos ? 0 : std::atoi(text.c_str() + e + 1);
  return 0.5 * std::pow(10.0, exponent - decimals);
}

TEST(AsyncAsciiProperty, RandomValuesOfEveryTypeRoundTrip) {
  std::mt19937_64 rng(99);
  for (AsyncType type : kAllAsyncTypes) {
    SCOPED_TRACE(asyncHeader(type));
    for (int trial = 0; trial < 400; ++trial) {
      AsyncMessage original{makePayload(type), {}, {}};
      auto members = refs(original.payload);
      for (const Ref& ref : members) {
        std::visit(
            [&](auto* p) {
              using T = std::remove_pointer_t<decltype(p)>;
              if constexpr (std::is_integral_v<T>) {
                *p = static_cast<T>(std::uniform_int_distribution<unsigned>(unsigned(ref.lo), unsigned(ref.hi))(rng));
              } else if (ref.lo > 0) {  // log-uniform: small positive values such as TimeAcc
                *p = static_cast<T>(std::exp(std::uniform_real_distribution<double>(std::log(ref.lo),
                                                                                    std::log(ref.hi))(rng)));
              } else {
                *p = static_cast<T>(std::uniform_real_distribution<double>(ref.lo, ref.hi)(rng));
              }
            },
            ref.p);
      }
      if (rng() % 2) original.count = static_cast<std::uint32_t>(rng());
      if (rng() % 2) original.status = static_cast<std::uint16_t>(rng());
      AsyncFormatOptions options;
      options.checksum = rng() % 2 ? Checksum::k8Bit : Checksum::kCrc16;
      options.status_before_count = rng() % 2;

      char buf[kMaxLineLength];
      auto line = formatAsync(original, buf, options);
      ASSERT_TRUE(line.ok()) << line.message();
      const std::string text(*line);
      auto parsed = parseAsync(text);
      ASSERT_TRUE(parsed.ok()) << parsed.message() << " in " << text;
      ASSERT_EQ(parsed->type(), type);
      EXPECT_EQ(parsed->count, original.count);
      EXPECT_EQ(parsed->status, original.status);

      const auto texts = splitFields(text);
      auto back = refs(parsed->payload);
      ASSERT_GE(texts.size(), members.size());
      for (std::size_t i = 0; i < members.size(); ++i) {
        const double want = valueOf(members[i]);
        const double got = valueOf(back[i]);
        const bool is_float = std::holds_alternative<float*>(back[i].p);
        // Half a printed unit, plus one unit in the last place of the member's type for the
        // conversion of the printed decimal back to binary.
        const double tolerance =
            printedHalfUnit(texts[i]) * (1 + 1e-9) + std::fabs(want) * (is_float ? 1.2e-7 : 2.3e-16);
        EXPECT_NEAR(got, want, tolerance) << "field " << i + 1 << " printed " << texts[i];
        // The printed text says the same as the original value, by the C library.
        EXPECT_NEAR(printedValue(texts[i], members[i].hex), want, tolerance) << texts[i];
      }
      // Formatting what was parsed gives the same line.
      char again[kMaxLineLength];
      auto line2 = formatAsync(*parsed, again, options);
      ASSERT_TRUE(line2.ok());
      EXPECT_EQ(*line2, text);
    }
  }
}

}  // namespace
}  // namespace vn::protocol::ascii
