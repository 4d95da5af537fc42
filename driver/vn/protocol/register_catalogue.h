// The VN-200 register catalogue (manual chapters 5-11): every register's ID,
// names, access, fields with their binary offsets and ASCII formatting, the
// values the device accepts, and its factory default.  This table is the one
// place register layouts are written down; the driver, vn-sim and vnctl all
// read it.  Decisions where the manual is wrong or silent are listed in
// docs/manual-errata.md (section "Register catalogue").
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace vn::protocol {

enum class Access : std::uint8_t {
  kReadOnly,   // a write is answered with Unauthorized Access
  kReadWrite,  // the manual defines no write-only register
};

// The subsystem chapter a register is documented in.
enum class Subsystem : std::uint8_t {
  kSystem,         // chapter 5
  kImu,            // chapter 6
  kGnss,           // chapter 7
  kAttitude,       // chapter 8
  kIns,            // chapter 9
  kHardSoftIron,   // chapter 10
  kWorldModel,     // chapter 11
};
std::string_view subsystemName(Subsystem subsystem);  // "System", "IMU", ...

// How a field is stored in the binary (SPI) layout.  The hex types are
// unsigned integers that the ASCII protocol prints in hexadecimal.
enum class FieldType : std::uint8_t {
  kU8, kU16, kU32, kS8, kS16, kS32, kFloat, kDouble,
  kChars,  // fixed-size character array, NUL padded in binary
  kHex8, kHex16, kHex32,
};
std::string_view fieldTypeName(FieldType type);  // "uint8", "float", "hex16", ...
// Bytes the type occupies in the binary layout (kChars: per character, 1).
std::size_t fieldTypeSize(FieldType type);
bool isInteger(FieldType type);  // every type but float, double and chars
bool isReal(FieldType type);     // float and double

// How the device prints a field in an ASCII response.
struct AsciiFormat {
  enum class Style : std::uint8_t {
    kInteger,     // decimal, zero padded to `width` ("05", "0100011981")
    kFixed,       // fixed point with `precision` decimals, zero padded to `width` ("+010.071")
    kShortest,    // the shortest text that reads back to the same float ("1", "1.8", "-9.79375")
    kScientific,  // mantissa with `precision` decimals and a signed exponent ("2.00E-08")
    kHex,         // upper-case hexadecimal, zero padded to `width` ("0029", "1FF")
    kText,        // the characters as they are
  };
  Style style = Style::kInteger;
  bool sign = false;         // always print a sign (kFixed)
  std::uint8_t width = 0;    // minimum characters, sign included; 0 = no padding
  std::uint8_t precision = 0;
};

// A field's binary offset when the field exists only in the ASCII protocol
// (the optional serial-port parameter of registers 5, 6 and 7).
inline constexpr std::uint16_t kAsciiOnly = 0xFFFF;

struct FieldSpec {
  std::string_view name;         // the manual's name, CamelCase ("MagX", "c00", "SyncInMode")
  FieldType type = FieldType::kU8;
  std::uint16_t offset = 0;      // byte offset in the binary layout, or kAsciiOnly
  std::string_view unit;         // "deg", "m/s^2", "" when dimensionless
  AsciiFormat format;
  std::string_view description;
  // An optional trailing parameter: a command may leave it out, and the
  // response then leaves it out too (registers 5, 6, 7).
  bool optional = false;
  // kChars: the number of characters (20 for the user tag).
  std::uint8_t length = 0;
  // Integers: the values the device accepts; empty = any value of the type.
  std::span<const std::int64_t> allowed = {};
  // Integers: bits that may be set; 0 = any (reserved bits must be zero).
  std::uint32_t valid_bits = 0;
  // Integers: an inclusive range when min < max (e.g. ConvergeRate 1..5).
  std::int64_t min = 0;
  std::int64_t max = 0;
};

struct RegisterSpec {
  std::uint8_t id = 0;
  std::string_view name;        // the manual's name: "Magnetometer Compensation"
  std::string_view short_name;  // CamelCase for vnctl: "MagnetometerCompensation"
  Access access = Access::kReadOnly;
  Subsystem subsystem = Subsystem::kSystem;
  // In the order the ASCII protocol prints them (which for registers 72 and
  // 73 is not the binary order: each field carries its own offset).
  std::span<const FieldSpec> fields;
  // Bytes of the binary layout; for registers 75-77 the size with no
  // OutputField words (each word adds 2).
  std::uint16_t binary_size = 0;
  // Header of the asynchronous message that carries it ("VNYPR"), if any.
  std::string_view async_header;
  // The ADOR value (register 6) that selects it for asynchronous output, 0 if none.
  std::uint8_t ador = 0;
  // The value the device has after Restore Factory Settings, as ASCII
  // parameters (simulated values for identity and measurement registers).
  std::string_view factory_default;
  // A second accepted name, where the manual uses two ("Accelerometer Compensation").
  std::string_view alias;
  // The four fields of register 4 print as one parameter, "2.0.0.1".
  bool dotted = false;
  // The last field repeats (OutputField words of registers 75-77).
  bool repeats_last = false;
  // True when the manual gives no layout and vnstack inferred one (register 46).
  bool inferred = false;

  // Required ASCII parameters (the fields that are not optional; for
  // registers 75-77 the three before the OutputField words).
  std::size_t requiredFields() const;
  // Most ASCII parameters the register takes.
  std::size_t maxFields() const;
  bool writable() const { return access == Access::kReadWrite; }
};

// The most OutputField words a binary output register can hold: two words
// for each of the six groups.
inline constexpr std::size_t kMaxOutputFieldWords = 12;

// Every register the manual defines, ordered by ID.
std::span<const RegisterSpec> allRegisters();
// nullptr when the manual defines no register with that ID.
const RegisterSpec* findRegister(int id);
// By the manual's name, the short name or the alias, ignoring case, spaces,
// '-', ',' and '/' ("yawpitchroll", "Yaw Pitch Roll", "YAW-PITCH-ROLL").
const RegisterSpec* findRegister(std::string_view name);
// The index of a field by name (case-insensitive), or -1.
int fieldIndex(const RegisterSpec& spec, std::string_view field_name);

// The accepted values of the enumerated fields the driver and tools need.
std::span<const std::int64_t> acceptedBaudRates();         // register 5
std::span<const std::int64_t> acceptedAsyncOutputTypes();  // register 6 (ADOR)
std::span<const std::int64_t> acceptedAsyncFrequencies();  // register 7 (ADOF), Hz

}  // namespace vn::protocol
