#include "vn/protocol/async_ascii.h"

#include <cfloat>
#include <cmath>
#include <string>
#include <utility>

namespace vn::protocol::ascii {
namespace {

struct TypeInfo {
  AsyncType type;
  std::string_view header;
  int register_id;  // -1: none
};

// Same order as kAllAsyncTypes and AsyncPayload.
constexpr std::array<TypeInfo, 20> kTypes = {{
    {AsyncType::kYpr, "VNYPR", 8},    {AsyncType::kQtn, "VNQTN", 9},    {AsyncType::kQmr, "VNQMR", 15},
    {AsyncType::kDcm, "VNDCM", -1},   {AsyncType::kMag, "VNMAG", 17},   {AsyncType::kAcc, "VNACC", 18},
    {AsyncType::kGyr, "VNGYR", 19},   {AsyncType::kMar, "VNMAR", 20},   {AsyncType::kYmr, "VNYMR", 27},
    {AsyncType::kYba, "VNYBA", 239},  {AsyncType::kYia, "VNYIA", 240},  {AsyncType::kImu, "VNIMU", 54},
    {AsyncType::kGps, "VNGPS", 58},   {AsyncType::kGpe, "VNGPE", 59},   {AsyncType::kIns, "VNINS", 63},
    {AsyncType::kIne, "VNINE", 64},   {AsyncType::kIsl, "VNISL", 72},   {AsyncType::kIse, "VNISE", 73},
    {AsyncType::kDtv, "VNDTV", 80},   {AsyncType::kHve, "VNHVE", 115},
}};
static_assert(std::variant_size_v<AsyncPayload> == kTypes.size());

std::size_t indexOf(AsyncType type) {
  for (std::size_t i = 0; i < kTypes.size(); ++i) {
    if (kTypes[i].type == type) return i;
  }
  return 0;  // unreachable for a valid enumerator
}

// How one field is printed.  Widths and precisions are the device's, read
// from the manual's example responses.
struct Format {
  enum Kind : std::uint8_t { kFixed, kScientific, kDecimal, kHex } kind;
  std::uint8_t width;      // minimum characters, zero-padded (sign included)
  std::uint8_t precision;  // digits after the point
  bool sign;               // '+' printed for non-negative values
};
constexpr Format fixedSigned(int width, int precision) {
  return {Format::kFixed, static_cast<std::uint8_t>(width), static_cast<std::uint8_t>(precision), true};
}
constexpr Format fixedUnsigned(int width, int precision) {
  return {Format::kFixed, static_cast<std::uint8_t>(width), static_cast<std::uint8_t>(precision), false};
}
constexpr Format scientific(int precision) {
  return {Format::kScientific, 0, static_cast<std::uint8_t>(precision), false};
}
constexpr Format decimal(int width) { return {Format::kDecimal, static_cast<std::uint8_t>(width), 0, false}; }
constexpr Format hexadecimal(int width) { return {Format::kHex, static_cast<std::uint8_t>(width), 0, false}; }

// Attitude and compensated sensors (8.2): +006.271, -0.017386, +1.0647, +00.013, +0.002112.
constexpr Format kAngle = fixedSigned(8, 3);
constexpr Format kUnitComponent = fixedSigned(9, 6);  // quaternion and DCM elements
constexpr Format kMag = fixedSigned(7, 4);
constexpr Format kAccel = fixedSigned(7, 3);
constexpr Format kGyro = fixedSigned(9, 6);
// IMU measurements (6.1.1): -02.0841, +00.381, -00.005683, +21.6, +00099.761.
constexpr Format kImuMag = fixedSigned(8, 4);
constexpr Format kImuGyro = fixedSigned(10, 6);
constexpr Format kTemperature = fixedSigned(5, 1);
constexpr Format kPressure = fixedSigned(10, 3);
// GNSS and INS (7.1, 9.2): 333733.000159, 1694, 3, 05, 0004, +32.95622080,
// -096.71415970, +00169.457, -0626351.600, -000.850, 2.00E-08, 07.8, 0.23.
constexpr Format kTow = fixedUnsigned(13, 6);
constexpr Format kWeek = decimal(4);
constexpr Format kFix = decimal(1);
constexpr Format kNumSats = decimal(2);
constexpr Format kInsStatus = hexadecimal(4);
constexpr Format kLatitude = fixedSigned(12, 8);
constexpr Format kLongitude = fixedSigned(13, 8);
constexpr Format kAltitude = fixedSigned(10, 3);
constexpr Format kEcefPosition = fixedSigned(12, 3);
constexpr Format kVelocity = fixedSigned(8, 3);
constexpr Format kGnssAccuracy = fixedSigned(8, 3);
constexpr Format kTimeAccuracy = scientific(2);
constexpr Format kAttPosUncertainty = fixedUnsigned(4, 1);
constexpr Format kVelUncertainty = fixedUnsigned(4, 2);
constexpr Format kStateRate = fixedSigned(10, 6);  // INS state angular rate: +00.000295
// Delta theta/velocity (6.1.2): +0.665016, -000.119, -000.025.
constexpr Format kDeltaTime = fixedSigned(9, 6);
constexpr Format kDelta = fixedSigned(8, 3);
// Heave (8.2.11): -00.122.
constexpr Format kHeave = fixedSigned(7, 3);

// One function per payload lists its fields in wire order; the same list
// drives parsing, formatting and counting.
template <class F> void fields(F& f, YawPitchRoll& m) { f(m.ypr, kAngle); }
template <class F> void fields(F& f, Quaternion& m) { f(m.quaternion, kUnitComponent); }
template <class F> void fields(F& f, QuaternionMagAccelRate& m) {
  f(m.quaternion, kUnitComponent); f(m.mag, kMag); f(m.accel, kAccel); f(m.gyro, kGyro);
}
template <class F> void fields(F& f, DirectionCosineMatrix& m) { f(m.dcm, kUnitComponent); }
template <class F> void fields(F& f, Magnetic& m) { f(m.mag, kMag); }
template <class F> void fields(F& f, Acceleration& m) { f(m.accel, kAccel); }
template <class F> void fields(F& f, AngularRate& m) { f(m.gyro, kGyro); }
template <class F> void fields(F& f, MagAccelRate& m) { f(m.mag, kMag); f(m.accel, kAccel); f(m.gyro, kGyro); }
template <class F> void fields(F& f, YprMagAccelRate& m) {
  f(m.ypr, kAngle); f(m.mag, kMag); f(m.accel, kAccel); f(m.gyro, kGyro);
}
template <class F> void fields(F& f, YprBodyAccelRate& m) { f(m.ypr, kAngle); f(m.body_accel, kAccel); f(m.gyro, kGyro); }
template <class F> void fields(F& f, YprInertialAccelRate& m) {
  f(m.ypr, kAngle); f(m.inertial_accel, kAccel); f(m.gyro, kGyro);
}
template <class F> void fields(F& f, ImuMeasurements& m) {
  f(m.mag, kImuMag); f(m.accel, kAccel); f(m.gyro, kImuGyro); f(m.temperature, kTemperature);
  f(m.pressure, kPressure);
}
template <class F> void fields(F& f, GnssLla& m) {
  f(m.tow, kTow); f(m.week, kWeek); f(m.fix, kFix); f(m.num_sats, kNumSats);
  f(m.lla[0], kLatitude); f(m.lla[1], kLongitude); f(m.lla[2], kAltitude);
  f(m.vel_ned, kVelocity); f(m.pos_acc, kGnssAccuracy); f(m.speed_acc, kGnssAccuracy); f(m.time_acc, kTimeAccuracy);
}
template <class F> void fields(F& f, GnssEcef& m) {
  f(m.tow, kTow); f(m.week, kWeek); f(m.fix, kFix); f(m.num_sats, kNumSats);
  f(m.position, kEcefPosition); f(m.velocity, kVelocity); f(m.pos_acc, kGnssAccuracy);
  f(m.speed_acc, kGnssAccuracy); f(m.time_acc, kTimeAccuracy);
}
template <class F> void fields(F& f, InsLla& m) {
  f(m.tow, kTow); f(m.week, kWeek); f(m.status, kInsStatus); f(m.ypr, kAngle);
  f(m.lla[0], kLatitude); f(m.lla[1], kLongitude); f(m.lla[2], kAltitude); f(m.vel_ned, kVelocity);
  f(m.att_uncertainty, kAttPosUncertainty); f(m.pos_uncertainty, kAttPosUncertainty);
  f(m.vel_uncertainty, kVelUncertainty);
}
template <class F> void fields(F& f, InsEcef& m) {
  f(m.tow, kTow); f(m.week, kWeek); f(m.status, kInsStatus); f(m.ypr, kAngle);
  f(m.position, kEcefPosition); f(m.velocity, kVelocity);
  f(m.att_uncertainty, kAttPosUncertainty); f(m.pos_uncertainty, kAttPosUncertainty);
  f(m.vel_uncertainty, kVelUncertainty);
}
// ASCII order as the manual's examples print it (ypr, rate, position,
// velocity, accel), which the register catalogue also parses; the binary
// register layout keeps the offset table's order (docs/manual-errata.md).
template <class F> void fields(F& f, InsStateLla& m) {
  f(m.ypr, kAngle); f(m.gyro, kStateRate); f(m.lla[0], kLatitude); f(m.lla[1], kLongitude);
  f(m.lla[2], kAltitude); f(m.vel_ned, kVelocity); f(m.accel, kAccel);
}
// The device prints the ECEF position of ISE with the ISL latitude/longitude/
// altitude formats: -626343.88590823,-5320499.92650050,+3450022.606.
template <class F> void fields(F& f, InsStateEcef& m) {
  f(m.ypr, kAngle); f(m.gyro, kStateRate); f(m.position[0], kLatitude); f(m.position[1], kLongitude);
  f(m.position[2], kAltitude); f(m.velocity, kVelocity); f(m.accel, kAccel);
}
template <class F> void fields(F& f, DeltaThetaVelocity& m) {
  f(m.delta_time, kDeltaTime); f(m.delta_theta, kDelta); f(m.delta_velocity, kDelta);
}
template <class F> void fields(F& f, Heave& m) { f(m.heave, kHeave); f(m.heave_rate, kHeave); f(m.delayed_heave, kHeave); }

struct Counter {
  std::size_t n = 0;
  template <class T, std::size_t N> void operator()(std::array<T, N>&, Format) { n += N; }
  template <class T> void operator()(T&, Format) { ++n; }
};

struct Writer {
  LineWriter& w;
  template <class T, std::size_t N> void operator()(std::array<T, N>& a, Format f) {
    for (T& x : a) (*this)(x, f);
  }
  void real(double v, Format f) {
    if (f.kind == Format::kScientific) {
      w.fieldScientific(v, f.precision);
    } else {
      w.fieldFixed(v, f.width, f.precision, f.sign);
    }
  }
  void operator()(float& v, Format f) { real(static_cast<double>(v), f); }
  void operator()(double& v, Format f) { real(v, f); }
  void integer(std::uint64_t v, Format f) {
    if (f.kind == Format::kHex) {
      w.fieldHex(v, f.width);
    } else {
      w.fieldUnsigned(v, f.width);
    }
  }
  void operator()(std::uint8_t& v, Format f) { integer(v, f); }
  void operator()(std::uint16_t& v, Format f) { integer(v, f); }
};

// Reads the next field into each member; the first failure stops it.  Its
// message is assembled only when asked, so a good line allocates nothing.
struct Reader {
  std::span<const std::string_view> in;
  std::size_t next = 0;
  const char* expected = nullptr;  // set on failure: what the field should have been
  std::size_t failed = 0;

  std::string_view take() { return in[next++]; }
  bool fail(const char* what) {
    if (!expected) {
      expected = what;
      failed = next - 1;
    }
    return false;
  }
  template <class T, std::size_t N> void operator()(std::array<T, N>& a, Format f) {
    for (T& x : a) (*this)(x, f);
  }
  void operator()(double& v, Format) {
    if (expected) return;
    if (!parseReal(take(), v)) fail("a decimal number such as +010.071 or 2.00E-08");
  }
  void operator()(float& v, Format f) {
    double d = 0;
    (*this)(d, f);
    if (expected) return;
    if (std::fabs(d) > static_cast<double>(FLT_MAX)) {
      fail("a number within float range");
      return;
    }
    v = static_cast<float>(d);
  }
  template <class T> void integer(T& v, Format f) {
    if (expected) return;
    std::uint64_t u = 0;
    const std::string_view text = take();
    const std::uint64_t max = static_cast<std::uint64_t>(static_cast<T>(~T{0}));
    const bool ok = f.kind == Format::kHex ? parseHex(text, max, u) : parseUnsigned(text, max, u);
    if (!ok) {
      fail(f.kind == Format::kHex ? "hexadecimal digits (e.g. 0004) within range"
                                  : "decimal digits (e.g. 1694) within range");
      return;
    }
    v = static_cast<T>(u);
  }
  void operator()(std::uint8_t& v, Format f) { integer(v, f); }
  void operator()(std::uint16_t& v, Format f) { integer(v, f); }
};

template <std::size_t... I>
AsyncPayload makeByIndex(std::size_t index, std::index_sequence<I...>) {
  AsyncPayload p;
  ((index == I ? static_cast<void>(p.template emplace<I>()) : static_cast<void>(0)), ...);
  return p;
}

template <typename T>
ParseResult<T> fail(ErrorCode code, std::string message) {
  return ParseResult<T>(code, Status::Error(std::move(message)));
}

}  // namespace

std::string_view asyncHeader(AsyncType type) { return kTypes[indexOf(type)].header; }

std::optional<AsyncType> asyncTypeFromHeader(std::string_view header) {
  for (const TypeInfo& t : kTypes) {
    if (t.header == header) return t.type;
  }
  return std::nullopt;
}

std::optional<AsyncType> asyncTypeFromAdor(unsigned ador) {
  for (const TypeInfo& t : kTypes) {
    if (static_cast<unsigned>(t.type) == ador) return t.type;
  }
  return std::nullopt;
}

std::optional<std::uint8_t> measurementRegister(AsyncType type) {
  const int r = kTypes[indexOf(type)].register_id;
  if (r < 0) return std::nullopt;
  return static_cast<std::uint8_t>(r);
}

std::optional<AsyncType> asyncTypeFromRegister(unsigned register_id) {
  for (const TypeInfo& t : kTypes) {
    if (t.register_id >= 0 && static_cast<unsigned>(t.register_id) == register_id) return t.type;
  }
  return std::nullopt;
}

AsyncPayload makePayload(AsyncType type) {
  return makeByIndex(indexOf(type), std::make_index_sequence<std::variant_size_v<AsyncPayload>>());
}

std::size_t asyncFieldCount(AsyncType type) {
  AsyncPayload p = makePayload(type);
  Counter counter;
  std::visit([&](auto& m) { fields(counter, m); }, p);
  return counter.n;
}

ParseResult<AsyncPayload> parseAsyncFields(AsyncType type, std::span<const std::string_view> in) {
  const std::size_t expected_count = asyncFieldCount(type);
  const std::string_view header = asyncHeader(type);
  if (in.size() != expected_count) {
    return fail<AsyncPayload>(
        in.size() < expected_count ? ErrorCode::kNotEnoughParameters : ErrorCode::kTooManyParameters,
        std::string(header) + " has " + std::to_string(in.size()) + " data fields, expected " +
            std::to_string(expected_count));
  }
  AsyncPayload payload = makePayload(type);
  Reader reader{in};
  std::visit([&](auto& m) { fields(reader, m); }, payload);
  if (reader.expected) {
    return fail<AsyncPayload>(ErrorCode::kInvalidParameter,
                              std::string(header) + " field " + std::to_string(reader.failed + 1) + " '" +
                                  std::string(in[reader.failed].substr(0, 32)) + "': expected " + reader.expected);
  }
  return payload;
}

void writeAsyncFields(const AsyncPayload& payload, LineWriter& writer) {
  AsyncPayload copy = payload;  // the field lists take mutable references; a copy is a few dozen bytes
  Writer w{writer};
  std::visit([&](auto& m) { fields(w, m); }, copy);
}

ParseResult<AsyncMessage> parseAsync(const Line& line) {
  const auto type = asyncTypeFromHeader(line.header);
  if (!type) {
    return fail<AsyncMessage>(ErrorCode::kInvalidCommand,
                              "'" + std::string(line.header.substr(0, 16)) +
                                  "' is not an async output header (VNYPR, VNQTN, ... VNHVE)");
  }
  // Register 30's appended fields are the last one or two, marked by a letter
  // no measurement field starts with.
  std::optional<std::uint32_t> count;
  std::optional<std::uint16_t> status;
  std::size_t data_count = line.fields.size();
  for (int k = 0; k < 2 && data_count > 0; ++k) {
    const std::string_view f = line.fields[data_count - 1];
    if (f.empty() || (f[0] != 'T' && f[0] != 'S')) break;
    std::uint64_t value = 0;
    if (f[0] == 'T') {
      if (count || !parseUnsigned(f.substr(1), UINT32_MAX, value)) {
        return fail<AsyncMessage>(ErrorCode::kInvalidParameter,
                                  "appended counter '" + std::string(f.substr(0, 16)) +
                                      "': expected one T followed by a decimal 32-bit count");
      }
      count = static_cast<std::uint32_t>(value);
    } else {
      if (status || f.size() != 5 || !parseHex(f.substr(1), 0xFFFF, value)) {
        return fail<AsyncMessage>(ErrorCode::kInvalidParameter,
                                  "appended status '" + std::string(f.substr(0, 16)) +
                                      "': expected one S followed by 4 hex digits");
      }
      status = static_cast<std::uint16_t>(value);
    }
    --data_count;
  }
  auto payload = parseAsyncFields(*type, line.fields.view().first(data_count));
  if (!payload) return ParseResult<AsyncMessage>(payload.errorCode(), payload.status());
  return AsyncMessage{std::move(*payload), count, status};
}

ParseResult<AsyncMessage> parseAsync(std::string_view text, const ParseOptions& options) {
  auto line = parseLine(text, options);
  if (!line) return ParseResult<AsyncMessage>(line.errorCode(), line.status());
  return parseAsync(*line);
}

Result<std::string_view> formatAsync(const AsyncMessage& message, std::span<char> out,
                                     const AsyncFormatOptions& options) {
  LineWriter w(out);
  w.header(asyncHeader(message.type()));
  writeAsyncFields(message.payload, w);
  if (options.status_before_count && message.status) w.fieldStatus(*message.status);
  if (message.count) w.fieldCount(*message.count);
  if (!options.status_before_count && message.status) w.fieldStatus(*message.status);
  return w.finish(options.checksum);
}

}  // namespace vn::protocol::ascii
