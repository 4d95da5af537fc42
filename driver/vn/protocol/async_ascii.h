// The asynchronous ASCII outputs selected by register 6 (manual 5.2.7), with
// the fields and units of the measurement register each one sends (6.1, 7.1,
// 8.2, 9.2), and the counter/status fields register 30 may append (5.2.10).
//
// Numbers are printed the way the device prints them, e.g. yaw "+010.071":
// every field has a fixed format read from the manual's example responses
// (docs/manual-errata.md lists the ones no example shows).  Parsing accepts any
// width, so a message from other firmware still parses.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <variant>

#include "vn/protocol/ascii_message.h"
#include "vn/protocol/status.h"

namespace vn::protocol::ascii {

// Register 6 (ADOR) values; the enumerator is the number written to the register.
enum class AsyncType : std::uint8_t {
  kYpr = 1,   // VNYPR  yaw, pitch, roll                                register 8
  kQtn = 2,   // VNQTN  quaternion                                      register 9
  kQmr = 8,   // VNQMR  quaternion, mag, accel, angular rate            register 15
  kDcm = 9,   // VNDCM  direction cosine matrix                         (no register in this manual)
  kMag = 10,  // VNMAG  magnetic                                        register 17
  kAcc = 11,  // VNACC  acceleration                                    register 18
  kGyr = 12,  // VNGYR  angular rate                                    register 19
  kMar = 13,  // VNMAR  mag, accel, angular rate                        register 20
  kYmr = 14,  // VNYMR  ypr, mag, accel, angular rate                   register 27
  kYba = 16,  // VNYBA  ypr, body true acceleration, angular rate       register 239
  kYia = 17,  // VNYIA  ypr, inertial true acceleration, angular rate   register 240
  kImu = 19,  // VNIMU  IMU measurements incl. temperature, pressure    register 54
  kGps = 20,  // VNGPS  GNSS solution LLA                               register 58
  kGpe = 21,  // VNGPE  GNSS solution ECEF                              register 59
  kIns = 22,  // VNINS  INS solution LLA                                register 63
  kIne = 23,  // VNINE  INS solution ECEF                               register 64
  kIsl = 28,  // VNISL  INS state LLA                                   register 72
  kIse = 29,  // VNISE  INS state ECEF                                  register 73
  kDtv = 30,  // VNDTV  delta theta and delta velocity                  register 80
  kHve = 34,  // VNHVE  heave                                           register 115
};
// In the order of the AsyncPayload alternatives.
inline constexpr std::array<AsyncType, 20> kAllAsyncTypes = {
    AsyncType::kYpr, AsyncType::kQtn, AsyncType::kQmr, AsyncType::kDcm, AsyncType::kMag,
    AsyncType::kAcc, AsyncType::kGyr, AsyncType::kMar, AsyncType::kYmr, AsyncType::kYba,
    AsyncType::kYia, AsyncType::kImu, AsyncType::kGps, AsyncType::kGpe, AsyncType::kIns,
    AsyncType::kIne, AsyncType::kIsl, AsyncType::kIse, AsyncType::kDtv, AsyncType::kHve,
};

std::string_view asyncHeader(AsyncType type);  // "VNYPR"
std::optional<AsyncType> asyncTypeFromHeader(std::string_view header);
// From a register 6 value; nullopt for 0 (off) and for values the manual does not list.
std::optional<AsyncType> asyncTypeFromAdor(unsigned ador);
// The measurement register whose fields the output carries (nullopt for DCM).
std::optional<std::uint8_t> measurementRegister(AsyncType type);
std::optional<AsyncType> asyncTypeFromRegister(unsigned register_id);
// Number of data fields (without the appended T/S).
std::size_t asyncFieldCount(AsyncType type);

using Vec3f = std::array<float, 3>;
using Vec3d = std::array<double, 3>;

// Units as the measurement registers give them: degrees, Gauss, m/s^2, rad/s,
// m, m/s, s, °C, kPa.  Quaternions have the scalar last.
struct YawPitchRoll { Vec3f ypr{}; };                        // deg
struct Quaternion { std::array<float, 4> quaternion{}; };
struct QuaternionMagAccelRate {
  std::array<float, 4> quaternion{};
  Vec3f mag{};    // Gauss, compensated
  Vec3f accel{};  // m/s^2, compensated
  Vec3f gyro{};   // rad/s, compensated
};
struct DirectionCosineMatrix { std::array<float, 9> dcm{}; };  // row-major
struct Magnetic { Vec3f mag{}; };
struct Acceleration { Vec3f accel{}; };
struct AngularRate { Vec3f gyro{}; };
struct MagAccelRate { Vec3f mag{}, accel{}, gyro{}; };
struct YprMagAccelRate { Vec3f ypr{}, mag{}, accel{}, gyro{}; };
struct YprBodyAccelRate { Vec3f ypr{}, body_accel{}, gyro{}; };          // true acceleration, no gravity
struct YprInertialAccelRate { Vec3f ypr{}, inertial_accel{}, gyro{}; };  // in the inertial frame
struct ImuMeasurements {
  Vec3f mag{}, accel{}, gyro{};  // uncompensated
  float temperature = 0;         // °C
  float pressure = 0;            // kPa
};
struct GnssLla {
  double tow = 0;            // s, GPS time of week
  std::uint16_t week = 0;
  std::uint8_t fix = 0;      // 0 none, 1 time only, 2 2D, 3 3D, 4 SBAS
  std::uint8_t num_sats = 0;
  Vec3d lla{};               // deg, deg, m above the WGS-84 ellipsoid
  Vec3f vel_ned{};           // m/s
  Vec3f pos_acc{};           // m, north/east/vertical accuracy estimate
  float speed_acc = 0;       // m/s
  float time_acc = 0;        // s
};
struct GnssEcef {
  double tow = 0;
  std::uint16_t week = 0;
  std::uint8_t fix = 0;
  std::uint8_t num_sats = 0;
  Vec3d position{};  // m, ECEF
  Vec3f velocity{};  // m/s, ECEF
  Vec3f pos_acc{};   // m
  float speed_acc = 0;
  float time_acc = 0;
};
struct InsLla {
  double tow = 0;
  std::uint16_t week = 0;
  std::uint16_t status = 0;  // INS status word, hexadecimal on the wire
  Vec3f ypr{};
  Vec3d lla{};
  Vec3f vel_ned{};
  float att_uncertainty = 0;  // deg
  float pos_uncertainty = 0;  // m
  float vel_uncertainty = 0;  // m/s
};
struct InsEcef {
  double tow = 0;
  std::uint16_t week = 0;
  std::uint16_t status = 0;
  Vec3f ypr{};
  Vec3d position{};
  Vec3f velocity{};
  float att_uncertainty = 0;
  float pos_uncertainty = 0;
  float vel_uncertainty = 0;
};
struct InsStateLla { Vec3f ypr{}; Vec3d lla{}; Vec3f vel_ned{}; Vec3f accel{}; Vec3f gyro{}; };       // accel, gyro: body
struct InsStateEcef { Vec3f ypr{}; Vec3d position{}; Vec3f velocity{}; Vec3f accel{}; Vec3f gyro{}; };
struct DeltaThetaVelocity {
  float delta_time = 0;     // s
  Vec3f delta_theta{};      // deg, principal rotation vector
  Vec3f delta_velocity{};   // m/s
};
struct Heave { float heave = 0, heave_rate = 0, delayed_heave = 0; };  // m, m/s, m

// Alternative i is kAllAsyncTypes[i].
using AsyncPayload =
    std::variant<YawPitchRoll, Quaternion, QuaternionMagAccelRate, DirectionCosineMatrix, Magnetic, Acceleration,
                 AngularRate, MagAccelRate, YprMagAccelRate, YprBodyAccelRate, YprInertialAccelRate,
                 ImuMeasurements, GnssLla, GnssEcef, InsLla, InsEcef, InsStateLla, InsStateEcef,
                 DeltaThetaVelocity, Heave>;

struct AsyncMessage {
  AsyncPayload payload;
  std::optional<std::uint32_t> count;   // ",T<decimal>": register 30 SerialCount
  std::optional<std::uint16_t> status;  // ",S<4 hex>": register 30 SerialStatus

  AsyncType type() const { return kAllAsyncTypes[payload.index()]; }
};

// A default-valued payload of the type.
AsyncPayload makePayload(AsyncType type);

struct AsyncFormatOptions {
  Checksum checksum = Checksum::k8Bit;
  // With both appended, the manual's example prints T then S, its text says
  // S comes first; the 8-bit checksum cannot tell (docs/manual-errata.md).
  // Default: T then S, as the example.
  bool status_before_count = false;
};

// "$VNYPR,...": header, fields, optional T/S.  T and S are recognised by their
// letter, in either order.  Wrong field count is Not Enough / Too Many
// Parameters, an unparsable number Invalid Parameter.
ParseResult<AsyncMessage> parseAsync(const Line& line);
ParseResult<AsyncMessage> parseAsync(std::string_view text, const ParseOptions& options = ParseOptions::fromDevice());
Result<std::string_view> formatAsync(const AsyncMessage& message, std::span<char> out,
                                     const AsyncFormatOptions& options = {});

// The data fields alone, as in a read-register reply of the measurement
// register ("$VNRRG,08,<fields>"): the same text as the async output.
ParseResult<AsyncPayload> parseAsyncFields(AsyncType type, std::span<const std::string_view> fields);
void writeAsyncFields(const AsyncPayload& payload, LineWriter& writer);

}  // namespace vn::protocol::ascii
