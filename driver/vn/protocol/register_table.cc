// The register table itself: every register of manual chapters 5-11.
// Formats are read off the manual's example responses (checksum-verified,
// see tests/protocol/register_examples_test.cc); where a register prints
// "1,0,0" the device writes the shortest text that reads back the same.
#include <array>

#include "vn/protocol/register_catalogue.h"

namespace vn::protocol {
namespace {

using Style = AsciiFormat::Style;
using T = FieldType;

constexpr AsciiFormat kInt{Style::kInteger};
constexpr AsciiFormat kShort{Style::kShortest};
constexpr AsciiFormat kText{Style::kText};
constexpr AsciiFormat intWidth(std::uint8_t width) { return {Style::kInteger, false, width, 0}; }
// Signed fixed point: "+010.071" is sfix(8, 3).
constexpr AsciiFormat sfix(std::uint8_t width, std::uint8_t precision) { return {Style::kFixed, true, width, precision}; }
// Unsigned fixed point: "07.8" is ufix(4, 1).
constexpr AsciiFormat ufix(std::uint8_t width, std::uint8_t precision) { return {Style::kFixed, false, width, precision}; }
constexpr AsciiFormat sci(std::uint8_t precision) { return {Style::kScientific, false, 0, precision}; }
constexpr AsciiFormat hex(std::uint8_t width) { return {Style::kHex, false, width, 0}; }

constexpr FieldSpec F(std::string_view name, FieldType type, std::uint16_t offset, AsciiFormat format,
                      std::string_view unit = "", std::string_view description = "") {
  FieldSpec f;
  f.name = name;
  f.type = type;
  f.offset = offset;
  f.format = format;
  f.unit = unit;
  f.description = description;
  return f;
}
constexpr FieldSpec allow(FieldSpec f, std::span<const std::int64_t> values) {
  f.allowed = values;
  return f;
}
constexpr FieldSpec bits(FieldSpec f, std::uint32_t mask) {
  f.valid_bits = mask;
  return f;
}
constexpr FieldSpec range(FieldSpec f, std::int64_t lo, std::int64_t hi) {
  f.min = lo;
  f.max = hi;
  return f;
}
constexpr FieldSpec optional(FieldSpec f) {
  f.optional = true;
  return f;
}
constexpr FieldSpec chars(std::string_view name, std::uint8_t length, std::string_view description) {
  FieldSpec f = F(name, T::kChars, 0, kText, "", description);
  f.length = length;
  return f;
}

// Accepted values (manual tables).
constexpr std::int64_t kZero[] = {0};
constexpr std::int64_t kBool[] = {0, 1};
constexpr std::int64_t k012[] = {0, 1, 2};
constexpr std::int64_t k0123[] = {0, 1, 2, 3};
constexpr std::int64_t k01234[] = {0, 1, 2, 3, 4};
constexpr std::int64_t kPorts[] = {1, 2};
constexpr std::int64_t kBaudRates[] = {9600, 19200, 38400, 57600, 115200, 128000, 230400, 460800, 921600};
constexpr std::int64_t kAdor[] = {0, 1, 2, 8, 9, 10, 11, 12, 13, 14, 16, 17, 19, 20, 21, 22, 23, 28, 29, 30, 34};
constexpr std::int64_t kAdof[] = {1, 2, 4, 5, 10, 20, 25, 40, 50, 100, 200};
constexpr std::int64_t kSyncInMode[] = {3, 4, 5, 6};
constexpr std::int64_t kSyncOutMode[] = {0, 1, 2, 3, 6};
constexpr std::int64_t kSerialChecksum[] = {1, 3};
constexpr std::int64_t kSpiChecksum[] = {0, 1, 3};
constexpr std::int64_t kNmeaRate[] = {0, 1, 5, 10, 20};
constexpr std::int64_t kGnssRate[] = {5};
constexpr std::int64_t kAntPower[] = {1};
constexpr std::int64_t kScenario[] = {1, 2, 3};
constexpr std::int64_t kHsiOutput[] = {1, 3};

// ---- System (chapter 5) ----
constexpr FieldSpec kUserTag[] = {
    chars("Tag", 20, "User defined tag; printable ASCII except '$', ',' and '*'; longer input is truncated to 20."),
};
constexpr FieldSpec kModelNumber[] = {chars("ProductName", 24, "Product name.")};
constexpr FieldSpec kHardwareRevision[] = {F("Revision", T::kU32, 0, kInt, "", "Hardware revision.")};
constexpr FieldSpec kSerialNumber[] = {F("SerialNum", T::kU32, 0, intWidth(10), "", "Serial number.")};
constexpr FieldSpec kFirmwareVersion[] = {
    F("MajorVersion", T::kU8, 0, kInt, "", "Major release version of firmware."),
    F("MinorVersion", T::kU8, 1, kInt, "", "Minor release version of firmware."),
    F("FeatureVersion", T::kU8, 2, kInt, "", "Feature release version of the firmware."),
    F("HotFix", T::kU8, 3, kInt, "", "Hot fix number; above 100 reserved for custom firmware."),
};
constexpr FieldSpec kSerialPort =
    optional(allow(F("SerialPort", T::kU8, kAsciiOnly, kInt, "",
                     "Optional: the serial port to change (1 or 2); the active port when left out."),
                   kPorts));
constexpr FieldSpec kSerialBaudRate[] = {
    allow(F("BaudRate", T::kU32, 0, kInt, "", "Serial baud rate."), kBaudRates),
    kSerialPort,
};
constexpr FieldSpec kAsyncOutputType[] = {
    allow(F("Ador", T::kU32, 0, kInt, "", "Asynchronous output register (ADOR table, 0 = off)."), kAdor),
    kSerialPort,
};
constexpr FieldSpec kAsyncOutputFrequency[] = {
    allow(F("Adof", T::kU32, 0, kInt, "Hz", "Asynchronous output frequency."), kAdof),
    kSerialPort,
};
constexpr FieldSpec kCommProtocolControl[] = {
    allow(F("SerialCount", T::kU8, 0, kInt, "", "Counter appended to serial async messages: 0 off, 1 SyncIn count, 2 SyncIn time, 3 SyncOut count, 4 GPS PPS time."), k01234),
    allow(F("SerialStatus", T::kU8, 1, kInt, "", "Status appended to serial async messages: 0 off, 1 VPE, 2 INS."), k012),
    allow(F("SpiCount", T::kU8, 2, kInt, "", "Counter appended to SPI packets (as SerialCount)."), k01234),
    allow(F("SpiStatus", T::kU8, 3, kInt, "", "Status appended to SPI packets (as SerialStatus)."), k012),
    allow(F("SerialChecksum", T::kU8, 4, kInt, "", "Serial checksum: 1 8-bit checksum, 3 16-bit CRC."), kSerialChecksum),
    allow(F("SpiChecksum", T::kU8, 5, kInt, "", "SPI checksum: 0 off, 1 8-bit checksum, 3 16-bit CRC."), kSpiChecksum),
    allow(F("ErrorMode", T::kU8, 6, kInt, "", "On error: 0 ignore, 1 send error, 2 send error and set ADOR off."), k012),
};
constexpr FieldSpec kSyncControl[] = {
    allow(F("SyncInMode", T::kU8, 0, kInt, "", "3 COUNT, 4 IMU, 5 ASYNC, 6 ASYNC3."), kSyncInMode),
    allow(F("SyncInEdge", T::kU8, 1, kInt, "", "0 rising edge, 1 falling edge."), kBool),
    F("SyncInSkipFactor", T::kU16, 2, kInt, "", "Trigger edges skipped before a SyncIn event."),
    allow(F("Reserved1", T::kU32, 4, kInt, "", "Reserved, 0."), kZero),
    allow(F("SyncOutMode", T::kU8, 8, kInt, "", "0 none, 1 IMU start, 2 IMU ready, 3 INS, 6 GPS PPS."), kSyncOutMode),
    allow(F("SyncOutPolarity", T::kU8, 9, kInt, "", "0 negative pulse, 1 positive pulse."), kBool),
    F("SyncOutSkipFactor", T::kU16, 10, kInt, "", "SyncOut events skipped before a pulse."),
    F("SyncOutPulseWidth", T::kU32, 12, kInt, "ns", "SyncOut pulse width."),
    allow(F("Reserved2", T::kU32, 16, kInt, "", "Reserved, 0."), kZero),
};
constexpr FieldSpec kSyncStatus[] = {
    F("SyncInCount", T::kU32, 0, kInt, "", "SyncIn trigger events; writing 0 resets it."),
    F("SyncInTime", T::kU32, 4, kInt, "us", "Time since the last SyncIn trigger; read only."),
    F("SyncOutCount", T::kU32, 8, kInt, "", "SyncOut trigger events; writing 0 resets it."),
};
constexpr FieldSpec kBinaryOutput[] = {
    allow(F("AsyncMode", T::kU16, 0, kInt, "", "0 none, 1 serial port 1, 2 serial port 2, 3 both."), k0123),
    F("RateDivisor", T::kU16, 2, kInt, "", "Divisor of the 800 Hz IMU rate; 0 = poll only."),
    bits(F("OutputGroup", T::kHex16, 4, hex(2), "", "Active output groups, bit 0 = group 1 (Common) .. bit 5 = group 6 (INS)."), 0x3F),
    F("OutputField", T::kHex16, 6, hex(4), "", "Field selection words of the active groups; bit 15 extends a group by another word."),
};
constexpr FieldSpec kNmeaOutput[] = {
    allow(F("Port", T::kU8, 0, kInt, "", "0 none, 1 serial port 1, 2 serial port 2, 3 both."), k0123),
    allow(F("Rate", T::kU8, 1, kInt, "Hz", "Output rate: GNSS messages 1 or 5 Hz, INS messages 1, 5, 10 or 20 Hz."), kNmeaRate),
    allow(F("Mode", T::kU8, 2, kInt, "", "Reserved, 0."), kZero),
    allow(F("Reserved", T::kU8, 3, kInt, "", "Reserved, 0."), kZero),
    bits(F("MessageSelection", T::kHex32, 4, hex(0), "", "Bit per NMEA message (bits 0-16); bits 17-31 reserved."), 0x1FFFF),
};

// ---- IMU (chapter 6) ----
constexpr FieldSpec kImuMeasurements[] = {
    F("MagX", T::kFloat, 0, sfix(8, 4), "Gauss", "Uncompensated magnetic X-axis."),
    F("MagY", T::kFloat, 4, sfix(8, 4), "Gauss", "Uncompensated magnetic Y-axis."),
    F("MagZ", T::kFloat, 8, sfix(8, 4), "Gauss", "Uncompensated magnetic Z-axis."),
    F("AccelX", T::kFloat, 12, sfix(7, 3), "m/s^2", "Uncompensated acceleration X-axis."),
    F("AccelY", T::kFloat, 16, sfix(7, 3), "m/s^2", "Uncompensated acceleration Y-axis."),
    F("AccelZ", T::kFloat, 20, sfix(7, 3), "m/s^2", "Uncompensated acceleration Z-axis."),
    F("GyroX", T::kFloat, 24, sfix(10, 6), "rad/s", "Uncompensated angular rate X-axis."),
    F("GyroY", T::kFloat, 28, sfix(10, 6), "rad/s", "Uncompensated angular rate Y-axis."),
    F("GyroZ", T::kFloat, 32, sfix(10, 6), "rad/s", "Uncompensated angular rate Z-axis."),
    F("Temp", T::kFloat, 36, sfix(5, 1), "C", "IMU temperature."),
    F("Pressure", T::kFloat, 40, sfix(10, 3), "kPa", "Barometric pressure."),
};
constexpr FieldSpec kDeltaThetaVelocity[] = {
    F("DeltaTime", T::kFloat, 0, sfix(9, 6), "s", "Integration interval."),
    F("DeltaThetaX", T::kFloat, 4, sfix(8, 3), "deg", "Delta rotation vector, x."),
    F("DeltaThetaY", T::kFloat, 8, sfix(8, 3), "deg", "Delta rotation vector, y."),
    F("DeltaThetaZ", T::kFloat, 12, sfix(8, 3), "deg", "Delta rotation vector, z."),
    F("DeltaVelocityX", T::kFloat, 16, sfix(8, 3), "m/s", "Delta velocity, x."),
    F("DeltaVelocityY", T::kFloat, 20, sfix(8, 3), "m/s", "Delta velocity, y."),
    F("DeltaVelocityZ", T::kFloat, 24, sfix(8, 3), "m/s", "Delta velocity, z."),
};
// X = C * (M - B): the nine C elements row by row, then B.
constexpr std::array<FieldSpec, 12> compensation(std::string_view bias_unit) {
  constexpr std::string_view kC[] = {"c00", "c01", "c02", "c10", "c11", "c12", "c20", "c21", "c22"};
  constexpr std::string_view kB[] = {"b0", "b1", "b2"};
  std::array<FieldSpec, 12> f{};
  for (std::uint16_t i = 0; i < 9; ++i)
    f[i] = F(kC[i], T::kFloat, static_cast<std::uint16_t>(4 * i), kShort, "", "Compensation matrix C, row-major.");
  for (std::uint16_t i = 0; i < 3; ++i)
    f[9 + i] = F(kB[i], T::kFloat, static_cast<std::uint16_t>(36 + 4 * i), kShort, bias_unit, "Bias B, subtracted before C.");
  return f;
}
constexpr auto kMagCompensation = compensation("Gauss");
constexpr auto kAccelCompensation = compensation("m/s^2");
constexpr auto kGyroCompensation = compensation("rad/s");
constexpr auto kCalculatedMagCalibration = compensation("");
constexpr std::array<FieldSpec, 9> kReferenceFrameRotation = [] {
  std::array<FieldSpec, 9> f{};
  for (std::size_t i = 0; i < 9; ++i) {
    f[i] = kMagCompensation[i];
    f[i].description = "Body-to-user rotation C, row-major; orthonormal and right-handed.";
  }
  return f;
}();
constexpr FieldSpec kImuFiltering[] = {
    F("MagWindowSize", T::kU16, 0, kInt, "", "Samples averaged for magnetic measurements."),
    F("AccelWindowSize", T::kU16, 2, kInt, "", "Samples averaged for accelerations."),
    F("GyroWindowSize", T::kU16, 4, kInt, "", "Samples averaged for angular rates."),
    F("TempWindowSize", T::kU16, 6, kInt, "", "Samples averaged for temperature."),
    F("PresWindowSize", T::kU16, 8, kInt, "", "Samples averaged for pressure."),
    allow(F("MagFilterMode", T::kU8, 10, kInt, "", "0 none, 1 uncompensated, 2 compensated, 3 both."), k0123),
    allow(F("AccelFilterMode", T::kU8, 11, kInt, "", "0 none, 1 uncompensated, 2 compensated, 3 both."), k0123),
    allow(F("GyroFilterMode", T::kU8, 12, kInt, "", "0 none, 1 uncompensated, 2 compensated, 3 both."), k0123),
    allow(F("TempFilterMode", T::kU8, 13, kInt, "", "0 none, 1 uncompensated, 2 compensated, 3 both."), k0123),
    allow(F("PresFilterMode", T::kU8, 14, kInt, "", "0 none, 1 uncompensated, 2 compensated, 3 both."), k0123),
};
constexpr FieldSpec kDeltaThetaVelocityConfig[] = {
    allow(F("IntegrationFrame", T::kU8, 0, kInt, "", "0 body, 1 NED, 2 ECEF."), k012),
    allow(F("GyroCompensation", T::kU8, 1, kInt, "", "0 none, 1 bias."), kBool),
    allow(F("AccelCompensation", T::kU8, 2, kInt, "", "0 none, 1 bias."), kBool),
    allow(F("Reserved1", T::kU8, 3, kInt, "", "Reserved, 0."), kZero),
    allow(F("Reserved2", T::kU16, 4, kInt, "", "Reserved, 0."), kZero),
};

// ---- GNSS (chapter 7) ----
constexpr FieldSpec kGnssFix = allow(F("GnssFix", T::kU8, 10, kInt, "", "0 none, 1 time only, 2 2D, 3 3D, 4 SBAS."), k01234);
constexpr FieldSpec kGnssLla[] = {
    F("Time", T::kDouble, 0, ufix(0, 6), "s", "GPS time of week."),
    F("Week", T::kU16, 8, kInt, "week", "GPS week."),
    kGnssFix,
    F("NumSats", T::kU8, 11, intWidth(2), "", "Satellites used in the solution."),
    F("Latitude", T::kDouble, 16, sfix(12, 8), "deg", "Latitude."),
    F("Longitude", T::kDouble, 24, sfix(13, 8), "deg", "Longitude."),
    F("Altitude", T::kDouble, 32, sfix(10, 3), "m", "Altitude above the WGS84 ellipsoid."),
    F("NedVelX", T::kFloat, 40, sfix(8, 3), "m/s", "Velocity north."),
    F("NedVelY", T::kFloat, 44, sfix(8, 3), "m/s", "Velocity east."),
    F("NedVelZ", T::kFloat, 48, sfix(8, 3), "m/s", "Velocity down."),
    F("NorthAcc", T::kFloat, 52, sfix(8, 3), "m", "North position accuracy."),
    F("EastAcc", T::kFloat, 56, sfix(8, 3), "m", "East position accuracy."),
    F("VertAcc", T::kFloat, 60, sfix(8, 3), "m", "Vertical position accuracy."),
    F("SpeedAcc", T::kFloat, 64, sfix(8, 3), "m/s", "Speed accuracy."),
    F("TimeAcc", T::kFloat, 68, sci(2), "s", "Time accuracy."),
};
constexpr FieldSpec kGnssEcef[] = {
    F("Tow", T::kDouble, 0, ufix(0, 6), "s", "GPS time of week."),
    F("Week", T::kU16, 8, kInt, "week", "GPS week."),
    kGnssFix,
    F("NumSats", T::kU8, 11, intWidth(2), "", "Satellites used in the solution."),
    F("PositionX", T::kDouble, 16, sfix(12, 3), "m", "ECEF X."),
    F("PositionY", T::kDouble, 24, sfix(12, 3), "m", "ECEF Y."),
    F("PositionZ", T::kDouble, 32, sfix(12, 3), "m", "ECEF Z."),
    F("VelocityX", T::kFloat, 40, sfix(8, 3), "m/s", "ECEF X velocity."),
    F("VelocityY", T::kFloat, 44, sfix(8, 3), "m/s", "ECEF Y velocity."),
    F("VelocityZ", T::kFloat, 48, sfix(8, 3), "m/s", "ECEF Z velocity."),
    F("PosAccX", T::kFloat, 52, sfix(8, 3), "m", "ECEF X position accuracy."),
    F("PosAccY", T::kFloat, 56, sfix(8, 3), "m", "ECEF Y position accuracy."),
    F("PosAccZ", T::kFloat, 60, sfix(8, 3), "m", "ECEF Z position accuracy."),
    F("SpeedAcc", T::kFloat, 64, sfix(8, 3), "m/s", "Speed accuracy."),
    F("TimeAcc", T::kFloat, 68, sci(2), "s", "Time accuracy."),
};
constexpr FieldSpec kGnssConfiguration[] = {
    allow(F("Mode", T::kU8, 0, kInt, "", "0 onboard GNSS, 1 external GNSS, 2 external VectorNav sensor."), k012),
    allow(F("PpsSource", T::kU8, 1, kInt, "", "0 GPS_PPS rising, 1 GPS_PPS falling, 2 SyncIn rising, 3 SyncIn falling."), k0123),
    allow(F("Rate", T::kU8, 2, kInt, "Hz", "GNSS navigation rate; must be 5."), kGnssRate),
    allow(F("TimeSyncDelta", T::kU8, 3, kInt, "", "Reserved, 0."), kZero),
    allow(F("AntPower", T::kU8, 4, kInt, "", "Antenna supply; only 1 (internal) on the VN-200."), kAntPower),
};
constexpr FieldSpec kGnssAntennaOffset[] = {
    F("PositionX", T::kFloat, 0, sfix(7, 3), "m", "Antenna A position, vehicle X."),
    F("PositionY", T::kFloat, 4, sfix(7, 3), "m", "Antenna A position, vehicle Y."),
    F("PositionZ", T::kFloat, 8, sfix(7, 3), "m", "Antenna A position, vehicle Z."),
};

// ---- Attitude (chapter 8) ----
constexpr FieldSpec yaw(std::uint16_t at) { return F("Yaw", T::kFloat, at, sfix(8, 3), "deg", "Yaw (+/-180)."); }
constexpr FieldSpec pitch(std::uint16_t at) { return F("Pitch", T::kFloat, at, sfix(8, 3), "deg", "Pitch (+/-90)."); }
constexpr FieldSpec roll(std::uint16_t at) { return F("Roll", T::kFloat, at, sfix(8, 3), "deg", "Roll (+/-180)."); }
constexpr FieldSpec quat(std::string_view name, std::uint16_t at) {
  return F(name, T::kFloat, at, sfix(9, 6), "", "Attitude quaternion; element 3 is the scalar.");
}
constexpr FieldSpec mag(std::string_view name, std::uint16_t at) {
  return F(name, T::kFloat, at, sfix(7, 4), "Gauss", "Compensated magnetic field.");
}
constexpr FieldSpec accel(std::string_view name, std::uint16_t at, AsciiFormat format = sfix(7, 3)) {
  return F(name, T::kFloat, at, format, "m/s^2", "Compensated acceleration.");
}
constexpr FieldSpec gyro(std::string_view name, std::uint16_t at, AsciiFormat format = sfix(9, 6)) {
  return F(name, T::kFloat, at, format, "rad/s", "Compensated angular rate.");
}
constexpr FieldSpec kYawPitchRoll[] = {yaw(0), pitch(4), roll(8)};
constexpr FieldSpec kQuaternion[] = {quat("Quat0", 0), quat("Quat1", 4), quat("Quat2", 8), quat("Quat3", 12)};
constexpr FieldSpec kYmr[] = {
    yaw(0), pitch(4), roll(8), mag("MagX", 12), mag("MagY", 16), mag("MagZ", 20), accel("AccelX", 24),
    accel("AccelY", 28), accel("AccelZ", 32), gyro("GyroX", 36), gyro("GyroY", 40), gyro("GyroZ", 44),
};
// The QMR example prints AccelX/Y one digit narrower than AccelZ.
constexpr FieldSpec kQmr[] = {
    quat("Quat0", 0), quat("Quat1", 4), quat("Quat2", 8), quat("Quat3", 12), mag("MagX", 16), mag("MagY", 20),
    mag("MagZ", 24), accel("AccelX", 28, sfix(6, 3)), accel("AccelY", 32, sfix(6, 3)), accel("AccelZ", 36),
    gyro("GyroX", 40), gyro("GyroY", 44), gyro("GyroZ", 48),
};
constexpr FieldSpec kMag[] = {mag("MagX", 0), mag("MagY", 4), mag("MagZ", 8)};
constexpr FieldSpec kAccel[] = {accel("AccelX", 0), accel("AccelY", 4), accel("AccelZ", 8)};
constexpr FieldSpec kGyro[] = {gyro("GyroX", 0), gyro("GyroY", 4), gyro("GyroZ", 8)};
constexpr FieldSpec kMar[] = {
    mag("MagX", 0),  mag("MagY", 4),    mag("MagZ", 8),    accel("AccelX", 12), accel("AccelY", 16),
    accel("AccelZ", 20), gyro("GyroX", 24), gyro("GyroY", 28), gyro("GyroZ", 32),
};
// The YBA example prints GyroZ one digit wider than GyroX/Y.
constexpr FieldSpec kYba[] = {
    yaw(0), pitch(4), roll(8),
    F("BodyAccelX", T::kFloat, 12, sfix(7, 3), "m/s^2", "True body acceleration (gravity removed), x."),
    F("BodyAccelY", T::kFloat, 16, sfix(7, 3), "m/s^2", "True body acceleration (gravity removed), y."),
    F("BodyAccelZ", T::kFloat, 20, sfix(7, 3), "m/s^2", "True body acceleration (gravity removed), z."),
    gyro("GyroX", 24), gyro("GyroY", 28), gyro("GyroZ", 32, sfix(10, 6)),
};
constexpr FieldSpec kYia[] = {
    yaw(0), pitch(4), roll(8),
    F("InertialAccelX", T::kFloat, 12, sfix(7, 3), "m/s^2", "True acceleration (gravity removed) in the inertial frame, x."),
    F("InertialAccelY", T::kFloat, 16, sfix(7, 3), "m/s^2", "True acceleration (gravity removed) in the inertial frame, y."),
    F("InertialAccelZ", T::kFloat, 20, sfix(7, 3), "m/s^2", "True acceleration (gravity removed) in the inertial frame, z."),
    gyro("GyroX", 24), gyro("GyroY", 28), gyro("GyroZ", 32),
};
constexpr FieldSpec kHeave[] = {
    F("Heave", T::kFloat, 0, sfix(7, 3), "m", "Real-time heave."),
    F("HeaveRate", T::kFloat, 4, sfix(7, 3), "m/s", "Real-time heave rate."),
    F("DelayedHeave", T::kFloat, 8, sfix(7, 3), "m", "Delayed heave (more accurate, 50 s old)."),
};
constexpr FieldSpec kVpeBasicControl[] = {
    allow(F("Enable", T::kU8, 0, kInt, "", "0 disable, 1 enable the VPE."), kBool),
    allow(F("HeadingMode", T::kU8, 1, kInt, "", "0 absolute, 1 relative, 2 indoor."), k012),
    allow(F("FilteringMode", T::kU8, 2, kInt, "", "0 off, 1 mode 1."), kBool),
    allow(F("TuningMode", T::kU8, 3, kInt, "", "0 off, 1 mode 1."), kBool),
};
constexpr FieldSpec kHeaveConfiguration[] = {
    F("InitialWavePeriod", T::kFloat, 0, kShort, "s", "Initial wave period; 0 turns heave off (5.0 recommended)."),
    F("InitialWaveAmplitude", T::kFloat, 4, kShort, "m", "Initial wave amplitude."),
    F("MaxWavePeriod", T::kFloat, 8, kShort, "s", "Maximum wave period."),
    F("MinWaveAmplitude", T::kFloat, 12, kShort, "m", "Minimum wave amplitude."),
    F("DelayedHeaveCutoffFreq", T::kFloat, 16, kShort, "rad/s", "Constant delayed-heave cut-off frequency."),
    F("HeaveCutoffFreq", T::kFloat, 20, kShort, "rad/s", "Constant heave cut-off frequency; 0 = adaptive."),
    F("HeaveRateCutoffFreq", T::kFloat, 24, kShort, "rad/s", "Constant heave-rate cut-off frequency; 0 = adaptive."),
};

// ---- INS (chapter 9) ----
constexpr FieldSpec kInsStatus = F("Status", T::kHex16, 10, hex(4), "", "INS status: mode bits 0-1, GNSS fix bit 2, error bits 3-6.");
constexpr FieldSpec kInsLla[] = {
    F("Time", T::kDouble, 0, ufix(0, 6), "s", "GPS time of week."),
    F("Week", T::kU16, 8, kInt, "week", "GPS week."),
    kInsStatus, yaw(12), pitch(16), roll(20),
    F("Latitude", T::kDouble, 24, sfix(12, 8), "deg", "Geodetic latitude."),
    F("Longitude", T::kDouble, 32, sfix(13, 8), "deg", "Geodetic longitude."),
    F("Altitude", T::kDouble, 40, sfix(10, 3), "m", "Height above the WGS84 ellipsoid."),
    F("NedVelX", T::kFloat, 48, sfix(8, 3), "m/s", "Velocity north."),
    F("NedVelY", T::kFloat, 52, sfix(8, 3), "m/s", "Velocity east."),
    F("NedVelZ", T::kFloat, 56, sfix(8, 3), "m/s", "Velocity down."),
    F("AttUncertainty", T::kFloat, 60, ufix(4, 1), "deg", "Attitude uncertainty."),
    F("PosUncertainty", T::kFloat, 64, ufix(4, 1), "m", "Position uncertainty."),
    F("VelUncertainty", T::kFloat, 68, ufix(4, 2), "m/s", "Velocity uncertainty."),
};
constexpr FieldSpec kInsEcef[] = {
    F("Time", T::kDouble, 0, ufix(0, 6), "s", "GPS time of week."),
    F("Week", T::kU16, 8, kInt, "week", "GPS week."),
    kInsStatus, yaw(12), pitch(16), roll(20),
    F("PositionX", T::kDouble, 24, sfix(12, 3), "m", "ECEF X."),
    F("PositionY", T::kDouble, 32, sfix(12, 3), "m", "ECEF Y."),
    F("PositionZ", T::kDouble, 40, sfix(12, 3), "m", "ECEF Z."),
    F("VelocityX", T::kFloat, 48, sfix(8, 3), "m/s", "ECEF X velocity."),
    F("VelocityY", T::kFloat, 52, sfix(8, 3), "m/s", "ECEF Y velocity."),
    F("VelocityZ", T::kFloat, 56, sfix(8, 3), "m/s", "ECEF Z velocity."),
    F("AttUncertainty", T::kFloat, 60, ufix(4, 1), "deg", "Attitude uncertainty."),
    F("PosUncertainty", T::kFloat, 64, ufix(4, 1), "m", "Position uncertainty."),
    F("VelUncertainty", T::kFloat, 68, ufix(4, 2), "m/s", "Velocity uncertainty."),
};
// ASCII order (the examples): attitude, angular rate, position, velocity,
// acceleration; binary order (offset table): attitude, position, velocity,
// acceleration, angular rate.
constexpr FieldSpec kInsStateLla[] = {
    yaw(0), pitch(4), roll(8),
    gyro("AngularRateX", 64, sfix(10, 6)), gyro("AngularRateY", 68, sfix(10, 6)), gyro("AngularRateZ", 72, sfix(10, 6)),
    F("Latitude", T::kDouble, 16, sfix(12, 8), "deg", "Geodetic latitude."),
    F("Longitude", T::kDouble, 24, sfix(13, 8), "deg", "Geodetic longitude."),
    F("Altitude", T::kDouble, 32, sfix(10, 3), "m", "Height above the WGS84 ellipsoid."),
    F("VelocityX", T::kFloat, 40, sfix(8, 3), "m/s", "Velocity north."),
    F("VelocityY", T::kFloat, 44, sfix(8, 3), "m/s", "Velocity east."),
    F("VelocityZ", T::kFloat, 48, sfix(8, 3), "m/s", "Velocity down."),
    accel("AccelX", 52), accel("AccelY", 56), accel("AccelZ", 60),
};
constexpr FieldSpec kInsStateEcef[] = {
    yaw(0), pitch(4), roll(8),
    gyro("AngularRateX", 64, sfix(10, 6)), gyro("AngularRateY", 68, sfix(10, 6)), gyro("AngularRateZ", 72, sfix(10, 6)),
    F("PositionX", T::kDouble, 16, sfix(0, 8), "m", "ECEF X."),
    F("PositionY", T::kDouble, 24, sfix(0, 8), "m", "ECEF Y."),
    F("PositionZ", T::kDouble, 32, sfix(12, 3), "m", "ECEF Z."),
    F("VelocityX", T::kFloat, 40, sfix(8, 3), "m/s", "ECEF X velocity."),
    F("VelocityY", T::kFloat, 44, sfix(8, 3), "m/s", "ECEF Y velocity."),
    F("VelocityZ", T::kFloat, 48, sfix(8, 3), "m/s", "ECEF Z velocity."),
    accel("AccelX", 52), accel("AccelY", 56), accel("AccelZ", 60),
};
constexpr FieldSpec kInsBasicConfiguration[] = {
    allow(F("Scenario", T::kU8, 0, kInt, "", "INS mode: 1 with barometer, 2 without barometer, 3 (factory default)."), kScenario),
    allow(F("AhrsAiding", T::kU8, 1, kInt, "", "0 disabled, 1 enabled."), kBool),
    allow(F("Resv1", T::kU8, 2, kInt, "", "Reserved; 1 in the factory default."), kBool),
    allow(F("Resv2", T::kU8, 3, kInt, "", "Reserved, 0."), kZero),
};
constexpr FieldSpec kStartupFilterBias[] = {
    F("GyroBiasX", T::kFloat, 0, kShort, "rad/s", "X-axis gyro bias."),
    F("GyroBiasY", T::kFloat, 4, kShort, "rad/s", "Y-axis gyro bias."),
    F("GyroBiasZ", T::kFloat, 8, kShort, "rad/s", "Z-axis gyro bias."),
    F("AccelBiasX", T::kFloat, 12, kShort, "m/s^2", "X-axis accelerometer bias."),
    F("AccelBiasY", T::kFloat, 16, kShort, "m/s^2", "Y-axis accelerometer bias."),
    F("AccelBiasZ", T::kFloat, 20, kShort, "m/s^2", "Z-axis accelerometer bias."),
    F("PressureBias", T::kFloat, 24, kShort, "m", "Pressure bias."),
};

// ---- Hard/soft iron estimator (chapter 10) ----
constexpr FieldSpec kMagCalibrationControl[] = {
    allow(F("HsiMode", T::kU8, 0, kInt, "", "0 off, 1 run, 2 reset."), k012),
    allow(F("HsiOutput", T::kU8, 1, kInt, "", "1 onboard HSI not applied, 3 applied."), kHsiOutput),
    range(F("ConvergeRate", T::kU8, 2, kInt, "", "1 slow (60-90 s) .. 5 fast (15-20 s)."), 1, 5),
};
// Inferred from the command prompt's "Magnetometer Calibration Status
// (Register 46)" block; the manual prints no table for it.
constexpr FieldSpec kMagCalibrationStatus[] = {
    F("LastBin", T::kU8, 0, kInt, "", "Bin of the last measurement."),
    F("NumMeas", T::kU16, 2, kInt, "", "Measurements in the solution."),
    F("AvgResidual", T::kFloat, 4, ufix(0, 3), "", "Average fit residual."),
    F("LastMeasX", T::kFloat, 8, sfix(6, 3), "Gauss", "Last measurement, x."),
    F("LastMeasY", T::kFloat, 12, sfix(6, 3), "Gauss", "Last measurement, y."),
    F("LastMeasZ", T::kFloat, 16, sfix(6, 3), "Gauss", "Last measurement, z."),
    F("Bin0", T::kU16, 20, kInt, "", "Measurements in bin 0."),
    F("Bin1", T::kU16, 22, kInt, "", "Measurements in bin 1."),
    F("Bin2", T::kU16, 24, kInt, "", "Measurements in bin 2."),
    F("Bin3", T::kU16, 26, kInt, "", "Measurements in bin 3."),
    F("Bin4", T::kU16, 28, kInt, "", "Measurements in bin 4."),
    F("Bin5", T::kU16, 30, kInt, "", "Measurements in bin 5."),
    F("Bin6", T::kU16, 32, kInt, "", "Measurements in bin 6."),
};

// ---- World magnetic and gravity models (chapter 11) ----
constexpr FieldSpec kReferenceVectors[] = {
    F("MagRefX", T::kFloat, 0, kShort, "Gauss", "Magnetic reference, X."),
    F("MagRefY", T::kFloat, 4, kShort, "Gauss", "Magnetic reference, Y."),
    F("MagRefZ", T::kFloat, 8, kShort, "Gauss", "Magnetic reference, Z."),
    F("AccRefX", T::kFloat, 12, kShort, "m/s^2", "Gravity reference, X."),
    F("AccRefY", T::kFloat, 16, kShort, "m/s^2", "Gravity reference, Y."),
    F("AccRefZ", T::kFloat, 20, kShort, "m/s^2", "Gravity reference, Z."),
};
constexpr FieldSpec kReferenceVectorConfig[] = {
    allow(F("UseMagModel", T::kU8, 0, kInt, "", "1 = use the world magnetic model."), kBool),
    allow(F("UseGravityModel", T::kU8, 1, kInt, "", "1 = use the world gravity model."), kBool),
    allow(F("Resv1", T::kU8, 2, kInt, "", "Reserved, 0."), kZero),
    allow(F("Resv2", T::kU8, 3, kInt, "", "Reserved, 0."), kZero),
    F("RecalcThreshold", T::kU32, 4, kInt, "m", "Distance travelled before the models are recalculated."),
    F("Year", T::kFloat, 8, ufix(0, 3), "year", "Reference date as a decimal year."),
    F("Latitude", T::kDouble, 16, sfix(11, 7), "deg", "Reference latitude."),
    F("Longitude", T::kDouble, 24, sfix(12, 7), "deg", "Reference longitude."),
    F("Altitude", T::kDouble, 32, sfix(10, 3), "m", "Reference altitude above the ellipsoid."),
};

struct R {
  std::uint8_t id;
  std::string_view name, short_name;
  Access access;
  Subsystem subsystem;
  std::span<const FieldSpec> fields;
  std::uint16_t size;
  std::string_view header = {};
  std::uint8_t ador = 0;
  std::string_view factory_default = {};
  std::string_view alias = {};
};
constexpr RegisterSpec make(const R& r) {
  RegisterSpec s;
  s.id = r.id;
  s.name = r.name;
  s.short_name = r.short_name;
  s.access = r.access;
  s.subsystem = r.subsystem;
  s.fields = r.fields;
  s.binary_size = r.size;
  s.async_header = r.header;
  s.ador = r.ador;
  s.factory_default = r.factory_default;
  s.alias = r.alias;
  return s;
}
constexpr RegisterSpec dotted(RegisterSpec s) {
  s.dotted = true;
  return s;
}
constexpr RegisterSpec repeating(RegisterSpec s) {
  s.repeats_last = true;
  return s;
}
constexpr RegisterSpec inferred(RegisterSpec s) {
  s.inferred = true;
  return s;
}

constexpr Access RO = Access::kReadOnly;
constexpr Access RW = Access::kReadWrite;
constexpr Subsystem SYS = Subsystem::kSystem, IMU = Subsystem::kImu, GNSS = Subsystem::kGnss,
                    ATT = Subsystem::kAttitude, INS = Subsystem::kIns, HSI = Subsystem::kHardSoftIron,
                    WMM = Subsystem::kWorldModel;
constexpr std::string_view kIdentity12 = "1,0,0,0,1,0,0,0,1,0,0,0";

// Ordered by ID (findRegister relies on it; a test checks).
constexpr RegisterSpec kRegisters[] = {
    make({0, "User Tag", "UserTag", RW, SYS, kUserTag, 20, {}, 0, ""}),
    make({1, "Model Number", "ModelNumber", RO, SYS, kModelNumber, 24, {}, 0, "VN-200T-CR"}),
    make({2, "Hardware Revision", "HardwareRevision", RO, SYS, kHardwareRevision, 4, {}, 0, "3"}),
    make({3, "Serial Number", "SerialNumber", RO, SYS, kSerialNumber, 4, {}, 0, "0100011981"}),
    dotted(make({4, "Firmware Version", "FirmwareVersion", RO, SYS, kFirmwareVersion, 4, {}, 0, "2.0.0.1"})),
    make({5, "Serial Baud Rate", "SerialBaudRate", RW, SYS, kSerialBaudRate, 4, {}, 0, "115200"}),
    make({6, "Async Data Output Type", "AsyncDataOutputType", RW, SYS, kAsyncOutputType, 4, {}, 0, "22",
          "Asynchronous Data Output Type"}),
    make({7, "Async Data Output Frequency", "AsyncDataOutputFrequency", RW, SYS, kAsyncOutputFrequency, 4, {}, 0,
          "40", "Asynchronous Data Output Frequency"}),
    make({8, "Yaw Pitch Roll", "YawPitchRoll", RO, ATT, kYawPitchRoll, 12, "VNYPR", 1, {}, "Yaw, Pitch, and Roll"}),
    make({9, "Attitude Quaternion", "AttitudeQuaternion", RO, ATT, kQuaternion, 16, "VNQTN", 2, "0,0,0,1",
          "Quaternion"}),
    make({15, "Quaternion, Magnetic, Acceleration and Angular Rates", "QuaternionMagneticAccelerationAngularRates",
          RO, ATT, kQmr, 52, "VNQMR", 8, "0,0,0,1,0,0,0,0,0,0,0,0,0"}),
    make({17, "Magnetic Measurements", "MagneticMeasurements", RO, ATT, kMag, 12, "VNMAG", 10}),
    make({18, "Acceleration Measurements", "AccelerationMeasurements", RO, ATT, kAccel, 12, "VNACC", 11}),
    make({19, "Angular Rate Measurements", "AngularRateMeasurements", RO, ATT, kGyro, 12, "VNGYR", 12}),
    make({20, "Magnetic, Acceleration and Angular Rates", "MagneticAccelerationAngularRates", RO, ATT, kMar, 36,
          "VNMAR", 13}),
    make({21, "Magnetic and Gravity Reference Vectors", "MagneticGravityReferenceVectors", RW, WMM,
          kReferenceVectors, 24, {}, 0, "1,0,1.8,0,0,-9.793746"}),
    make({23, "Magnetometer Compensation", "MagnetometerCompensation", RW, IMU, kMagCompensation, 48, {}, 0,
          kIdentity12}),
    make({25, "Acceleration Compensation", "AccelerationCompensation", RW, IMU, kAccelCompensation, 48, {}, 0,
          kIdentity12, "Accelerometer Compensation"}),
    make({26, "Reference Frame Rotation", "ReferenceFrameRotation", RW, IMU, kReferenceFrameRotation, 36, {}, 0,
          "1,0,0,0,1,0,0,0,1"}),
    make({27, "Yaw, Pitch, Roll, Magnetic, Acceleration, and Angular Rates",
          "YawPitchRollMagneticAccelerationAngularRates", RO, ATT, kYmr, 48, "VNYMR", 14}),
    make({30, "Communication Protocol Control", "CommunicationProtocolControl", RW, SYS, kCommProtocolControl, 7,
          {}, 0, "0,0,0,0,1,0,1"}),
    make({32, "Synchronization Control", "SynchronizationControl", RW, SYS, kSyncControl, 20, {}, 0,
          "3,0,0,0,6,1,0,100000000,0"}),
    make({33, "Synchronization Status", "SynchronizationStatus", RW, SYS, kSyncStatus, 12, {}, 0, "0,0,0"}),
    make({35, "VPE Basic Control", "VpeBasicControl", RW, ATT, kVpeBasicControl, 4, {}, 0, "1,1,1,1"}),
    make({44, "Magnetometer Calibration Control", "MagnetometerCalibrationControl", RW, HSI,
          kMagCalibrationControl, 4, {}, 0, "1,3,5"}),
    inferred(make({46, "Magnetometer Calibration Status", "MagnetometerCalibrationStatus", RO, HSI,
                   kMagCalibrationStatus, 34})),
    make({47, "Calculated Magnetometer Calibration", "CalculatedMagnetometerCalibration", RO, HSI,
          kCalculatedMagCalibration, 48, {}, 0, kIdentity12}),
    make({54, "IMU Measurements", "ImuMeasurements", RO, IMU, kImuMeasurements, 44, "VNIMU", 19}),
    make({55, "GNSS Configuration", "GnssConfiguration", RW, GNSS, kGnssConfiguration, 5, {}, 0, "0,0,5,0,1"}),
    make({57, "GNSS Antenna A Offset", "GnssAntennaAOffset", RW, GNSS, kGnssAntennaOffset, 12, {}, 0, "0,0,0"}),
    make({58, "GNSS Solution - LLA", "GnssSolutionLla", RO, GNSS, kGnssLla, 72, "VNGPS", 20}),
    make({59, "GNSS Solution - ECEF", "GnssSolutionEcef", RO, GNSS, kGnssEcef, 72, "VNGPE", 21}),
    make({63, "INS Solution - LLA", "InsSolutionLla", RO, INS, kInsLla, 72, "VNINS", 22}),
    make({64, "INS Solution - ECEF", "InsSolutionEcef", RO, INS, kInsEcef, 72, "VNINE", 23}),
    make({67, "INS Basic Configuration", "InsBasicConfiguration", RW, INS, kInsBasicConfiguration, 4, {}, 0,
          "3,0,1,0"}),
    make({72, "INS State - LLA", "InsStateLla", RO, INS, kInsStateLla, 80, "VNISL", 28}),
    make({73, "INS State - ECEF", "InsStateEcef", RO, INS, kInsStateEcef, 80, "VNISE", 29}),
    make({74, "Startup Filter Bias Estimate", "StartupFilterBiasEstimate", RW, INS, kStartupFilterBias, 28, {}, 0,
          "0,0,0,0,0,0,0"}),
    repeating(make({75, "Binary Output Register 1", "BinaryOutput1", RW, SYS, kBinaryOutput, 6, {}, 0, "0,0,0"})),
    repeating(make({76, "Binary Output Register 2", "BinaryOutput2", RW, SYS, kBinaryOutput, 6, {}, 0, "0,0,0"})),
    repeating(make({77, "Binary Output Register 3", "BinaryOutput3", RW, SYS, kBinaryOutput, 6, {}, 0, "0,0,0"})),
    make({80, "Delta Theta and Delta Velocity", "DeltaThetaDeltaVelocity", RO, IMU, kDeltaThetaVelocity, 28,
          "VNDTV", 30}),
    make({82, "Delta Theta and Delta Velocity Configuration", "DeltaThetaDeltaVelocityConfiguration", RW, IMU,
          kDeltaThetaVelocityConfig, 6, {}, 0, "0,0,0,0,0"}),
    make({83, "Reference Vector Configuration", "ReferenceVectorConfiguration", RW, WMM, kReferenceVectorConfig,
          40, {}, 0, "1,1,0,0,1000,0,0,0,0"}),
    make({84, "Gyro Compensation", "GyroCompensation", RW, IMU, kGyroCompensation, 48, {}, 0, kIdentity12}),
    make({85, "IMU Filtering Configuration", "ImuFilteringConfiguration", RW, IMU, kImuFiltering, 15, {}, 0,
          "0,4,4,4,0,0,3,3,3,0"}),
    make({101, "NMEA Output Register 1", "NmeaOutput1", RW, SYS, kNmeaOutput, 8, {}, 0, "0,0,0,0,0"}),
    make({102, "NMEA Output Register 2", "NmeaOutput2", RW, SYS, kNmeaOutput, 8, {}, 0, "0,0,0,0,0"}),
    make({115, "Heave", "Heave", RO, ATT, kHeave, 12, "VNHVE", 34}),
    make({116, "Heave Configuration", "HeaveConfiguration", RW, ATT, kHeaveConfiguration, 28, {}, 0,
          "0.0,0.05,20.0,0.05,0.08,0.0,0.0", "Heave Basic Configuration"}),
    make({239, "Yaw, Pitch, Roll, True Body Acceleration, and Angular Rates",
          "YawPitchRollTrueBodyAccelerationAngularRates", RO, ATT, kYba, 36, "VNYBA", 16}),
    make({240, "Yaw, Pitch, Roll, True Inertial Acceleration, and Angular Rates",
          "YawPitchRollTrueInertialAccelerationAngularRates", RO, ATT, kYia, 36, "VNYIA", 17}),
};

}  // namespace

std::span<const RegisterSpec> allRegisters() { return kRegisters; }
std::span<const std::int64_t> acceptedBaudRates() { return kBaudRates; }
std::span<const std::int64_t> acceptedAsyncOutputTypes() { return kAdor; }
std::span<const std::int64_t> acceptedAsyncFrequencies() { return kAdof; }

}  // namespace vn::protocol
