// Property tests over every register: random valid values survive
// ASCII formatting and parsing (within the printed precision) and the binary
// layout (exactly).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "vn/protocol/binary_layout.h"
#include "vn/protocol/register_catalogue.h"
#include "vn/protocol/register_value.h"

namespace vn::protocol {
namespace {

std::int64_t typeMax(FieldType t) {
  switch (t) {
    case FieldType::kU8:
    case FieldType::kHex8: return 0xFF;
    case FieldType::kU16:
    case FieldType::kHex16: return 0xFFFF;
    case FieldType::kU32:
    case FieldType::kHex32: return 0xFFFFFFFFll;
    case FieldType::kS8: return 127;
    case FieldType::kS16: return 32767;
    case FieldType::kS32: return 2147483647;
    default: return 0;
  }
}
std::int64_t typeMin(FieldType t) {
  switch (t) {
    case FieldType::kS8: return -128;
    case FieldType::kS16: return -32768;
    case FieldType::kS32: return -2147483648ll;
    default: return 0;
  }
}

// A random rotation from a random unit quaternion (textbook formula, not the
// code under test).
void randomRotation(std::mt19937& rng, double c[9]) {
  std::normal_distribution<double> n(0, 1);
  double q[4] = {n(rng), n(rng), n(rng), n(rng)};
  double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& x : q) x /= norm;
  double x = q[0], y = q[1], z = q[2], w = q[3];
  double m[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
                 2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                 2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
  for (int i = 0; i < 9; ++i) c[i] = m[i];
}

// A random selection of defined binary output fields.
binary::OutputSelection randomSelection(std::mt19937& rng) {
  binary::OutputSelection s;
  std::bernoulli_distribution pick(0.3);
  for (int g = 0; g < binary::kGroupCount; ++g) {
    if (!pick(rng)) continue;
    for (int bit = 0; bit < 16; ++bit)
      if (binary::fieldInfo(static_cast<binary::Group>(g), bit) && pick(rng)) s.set(static_cast<binary::Group>(g), bit);
  }
  return s;
}

RegisterValue randomValue(const RegisterSpec& spec, std::mt19937& rng) {
  RegisterValue v(spec);
  if (spec.repeats_last) {
    BinaryOutputConfig config;
    config.async_mode = static_cast<std::uint16_t>(rng() % 4);
    config.rate_divisor = static_cast<std::uint16_t>(rng() % 65536);
    config.selection = randomSelection(rng);
    return binaryOutputValue(spec, config);
  }
  std::size_t fields = spec.requiredFields();
  if (spec.maxFields() > fields && rng() % 2) fields = spec.maxFields();
  v.resize(fields);
  std::uniform_real_distribution<double> real(-2000.0, 2000.0);
  std::uniform_int_distribution<int> exponent(-12, 6);
  for (std::size_t i = 0; i < fields; ++i) {
    const FieldSpec& f = v.field(i);
    if (f.type == FieldType::kChars) {
      std::string text;
      std::size_t n = rng() % (f.length + 1u);
      while (text.size() < n) {
        char c = static_cast<char>(0x20 + rng() % 95);
        if (c != '$' && c != ',' && c != '*') text += c;
      }
      v.setText(text);
    } else if (isReal(f.type)) {
      double x = real(rng);
      if (f.format.style == AsciiFormat::Style::kScientific) x = std::fabs(x) * std::pow(10.0, exponent(rng));
      // Unsigned fixed formats print quantities that are never negative.
      if (f.format.style == AsciiFormat::Style::kFixed && !f.format.sign) x = std::fabs(x);
      v.setReal(i, x);
    } else if (!f.allowed.empty()) {
      v.setInteger(i, f.allowed[rng() % f.allowed.size()]);
    } else if (f.min < f.max) {
      v.setInteger(i, f.min + static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(f.max - f.min + 1)));
    } else {
      std::uniform_int_distribution<std::int64_t> d(typeMin(f.type), typeMax(f.type));
      std::int64_t x = d(rng);
      if (f.valid_bits) x &= f.valid_bits;
      v.setInteger(i, x);
    }
  }
  if (spec.id == 26) {
    double c[9];
    randomRotation(rng, c);
    for (std::size_t i = 0; i < 9; ++i) v.setReal(i, c[i]);
  }
  if (spec.id == 101 || spec.id == 102) {
    // GNSS-derived NMEA messages only run at 0, 1 or 5 Hz.
    if (v.integer("MessageSelection") & 0x28D5) v.setInteger("Rate", std::int64_t{5});
  }
  return v;
}

// How far a printed value may be from the original.
double tolerance(const FieldSpec& f, double x) {
  double ulp = std::fabs(x) * (f.type == FieldType::kFloat ? 1.2e-7 : 2.3e-16);
  switch (f.format.style) {
    case AsciiFormat::Style::kFixed: return 0.5 * std::pow(10.0, -f.format.precision) + ulp;
    case AsciiFormat::Style::kScientific: {
      if (x == 0) return 0;
      double decade = std::pow(10.0, std::floor(std::log10(std::fabs(x))));
      return 0.5 * decade * std::pow(10.0, -f.format.precision) + ulp;
    }
    default: return 0;  // shortest round-trip text is exact
  }
}

class RegisterRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(RegisterRoundTrip, AsciiThenParseGivesTheSameValue) {
  const RegisterSpec& spec = *findRegister(GetParam());
  std::mt19937 rng(1000u + spec.id);
  for (int trial = 0; trial < 300; ++trial) {
    RegisterValue v = randomValue(spec, rng);
    ASSERT_TRUE(validate(v).ok()) << validate(v).message();
    std::string text = formatAsciiFields(v);
    ASSERT_FALSE(text.empty() && v.size() > 1);
    RegisterResult<RegisterValue> back = parseAsciiFields(spec, text);
    ASSERT_TRUE(back.ok()) << text << ": " << back.message();
    ASSERT_EQ(back->size(), v.size()) << text;
    EXPECT_EQ(back->text(), v.text());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const FieldSpec& f = v.field(i);
      if (isReal(f.type)) {
        EXPECT_NEAR(back->real(i), v.real(i), tolerance(f, v.real(i))) << f.name << " in " << text;
      } else if (isInteger(f.type)) {
        EXPECT_EQ(back->integer(i), v.integer(i)) << f.name << " in " << text;
      }
    }
    // The text is the device's: formatting what was parsed reproduces it.
    EXPECT_EQ(formatAsciiFields(*back), text);
  }
}

TEST_P(RegisterRoundTrip, BinaryThenDecodeIsIdentical) {
  const RegisterSpec& spec = *findRegister(GetParam());
  std::mt19937 rng(2000u + spec.id);
  std::vector<std::uint8_t> bytes(256);
  for (int trial = 0; trial < 300; ++trial) {
    RegisterValue v = randomValue(spec, rng);
    Result<std::size_t> n = encodeBinary(v, bytes);
    ASSERT_TRUE(n.ok()) << n.message();
    ASSERT_EQ(*n, binarySize(v));
    RegisterResult<RegisterValue> back = decodeBinary(spec, std::span(bytes.data(), *n));
    ASSERT_TRUE(back.ok()) << back.message();
    // The serial-port parameter of 5-7 exists only in ASCII.
    RegisterValue expected = v;
    bool ascii_only = false;
    for (const FieldSpec& f : spec.fields) ascii_only |= f.offset == kAsciiOnly;
    if (ascii_only) expected.resize(spec.requiredFields());
    EXPECT_TRUE(*back == expected) << formatAsciiFields(*back) << " vs " << formatAsciiFields(expected);
  }
}

std::vector<int> allIds() {
  std::vector<int> ids;
  for (const RegisterSpec& r : allRegisters()) ids.push_back(r.id);
  return ids;
}

INSTANTIATE_TEST_SUITE_P(EveryRegister, RegisterRoundTrip, ::testing::ValuesIn(allIds()),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return std::string(findRegister(param.param)->short_name);
                         });

TEST(RegisterRoundTrip, ShortestFormatIsExactForFloats) {
  // Values whose decimal text is long: shortest text still reads back exactly.
  const RegisterSpec& spec = *findRegister(23);
  RegisterValue v(spec);
  const double xs[] = {0.1, 1.0 / 3.0, -9.793746, 1e-7, 3.4e38, -1.17549435e-38, 123456.789};
  for (std::size_t i = 0; i < 7; ++i) v.setReal(i, xs[i]);
  RegisterResult<RegisterValue> back = parseAsciiFields(spec, formatAsciiFields(v));
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_TRUE(*back == v) << formatAsciiFields(v);
}

}  // namespace
}  // namespace vn::protocol
