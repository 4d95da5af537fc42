// Typed register values: parsing and formatting the ASCII parameters of
// $VNRRG/$VNWRG, the little-endian binary layout used on SPI, the device's
// validation rules and the factory defaults.  Nothing here allocates except
// the std::string conveniences and error messages.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "vn/protocol/binary_layout.h"
#include "vn/protocol/binary_output_config.h"
#include "vn/protocol/error_code.h"
#include "vn/protocol/register_catalogue.h"
#include "vn/protocol/status.h"

namespace vn::protocol {

// A refusal as the device would answer it: the $VNERR code plus a message
// naming the field and what would be accepted.
class [[nodiscard]] RegisterStatus {
 public:
  static RegisterStatus Ok() { return RegisterStatus(); }
  static RegisterStatus Error(ErrorCode code, std::string message) {
    return RegisterStatus(code, std::move(message));
  }
  bool ok() const { return status_.ok(); }
  explicit operator bool() const { return ok(); }
  ErrorCode code() const { return code_; }  // meaningless when ok()
  const std::string& message() const { return status_.message(); }
  const Status& status() const { return status_; }

 private:
  RegisterStatus() : status_(Status::Ok()) {}
  RegisterStatus(ErrorCode code, std::string message) : code_(code), status_(Status::Error(std::move(message))) {}
  ErrorCode code_ = ErrorCode::kInvalidParameter;
  Status status_;
};

// A value, or the RegisterStatus saying why there is none.
template <typename T>
class [[nodiscard]] RegisterResult {
 public:
  RegisterResult(T value) : result_(std::move(value)), error_(RegisterStatus::Ok()) {}  // NOLINT: implicit by design
  RegisterResult(RegisterStatus error) : result_(error.status()), error_(std::move(error)) {}  // NOLINT

  bool ok() const { return result_.ok(); }
  explicit operator bool() const { return ok(); }
  ErrorCode code() const { return error_.code(); }
  const std::string& message() const { return error_.message(); }
  const RegisterStatus& error() const { return error_; }
  const T& value() const& { return result_.value(); }
  T& value() & { return result_.value(); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  Result<T> result_;
  RegisterStatus error_;
};

// One register's contents: its spec and a value per present field.  Integer
// fields hold an int64, float/double fields a double (a float field's double
// is always exactly a float), and the character field its text.  Fixed
// capacity: copying or filling one never allocates.
class RegisterValue {
 public:
  static constexpr std::size_t kMaxFields = 20;
  static constexpr std::size_t kMaxText = 24;

  // Every required field zero (text empty), optional fields absent, no
  // OutputField words.
  explicit RegisterValue(const RegisterSpec& spec);

  const RegisterSpec& spec() const { return *spec_; }
  // Fields present: the required ones plus any optional ones given.
  std::size_t size() const { return size_; }
  // Adds or drops optional trailing fields or OutputField words; must stay
  // within [spec.requiredFields(), spec.maxFields()].  New fields are zero.
  bool resize(std::size_t fields);
  // The spec of field `i`; for registers 75-77 every index from 3 on is the
  // OutputField spec.
  const FieldSpec& field(std::size_t i) const;
  // Binary offset of field `i` (OutputField words: 6 + 2 * (i - 3)).
  std::uint16_t offset(std::size_t i) const;

  std::int64_t integer(std::size_t i) const { return integers_[i]; }
  double real(std::size_t i) const { return reals_[i]; }
  std::string_view text() const { return {text_.data(), text_size_}; }
  // By field name; the field must exist (asserted).
  std::int64_t integer(std::string_view name) const;
  double real(std::string_view name) const;

  void setInteger(std::size_t i, std::int64_t v) { integers_[i] = v; }
  // Rounds to float for float fields, so the value always matches its binary form.
  void setReal(std::size_t i, double v);
  // Keeps the first kMaxText (or the field's length) characters.
  void setText(std::string_view text);
  void setInteger(std::string_view name, std::int64_t v);
  void setReal(std::string_view name, double v);

  friend bool operator==(const RegisterValue& a, const RegisterValue& b);

 private:
  const RegisterSpec* spec_;
  std::size_t size_ = 0;
  std::array<std::int64_t, kMaxFields> integers_{};
  std::array<double, kMaxFields> reals_{};
  std::array<char, kMaxText> text_{};
  std::size_t text_size_ = 0;
};

// --- ASCII -----------------------------------------------------------------

// Reads the parameters after the register ID of a $VNRRG response or a
// $VNWRG command, one string per comma-separated field.  Accepts any decimal
// the host may write ("+5", "05", "1.5e3", ".5"; surrounding spaces), any
// hex digits for hex fields; refuses junk with Invalid Parameter naming the
// field and the expected type, and a wrong count with Not Enough / Too Many
// Parameters.  Numbers are checked against their type's range, not the
// register's rules: call validate() for those.
RegisterResult<RegisterValue> parseAsciiFields(const RegisterSpec& spec, std::span<const std::string_view> fields);
// The same, splitting `parameters` ("9600,1") at commas first.
RegisterResult<RegisterValue> parseAsciiFields(const RegisterSpec& spec, std::string_view parameters);

// Writes the parameters as the device prints them, comma-separated, without
// the register ID: "+006.271,+000.031,-002.000".  Returns the characters
// written, or 0 when `out` is too small (1 KiB holds any register whose
// values are below 1e15 in magnitude).
std::size_t formatAsciiFields(const RegisterValue& value, std::span<char> out);
std::string formatAsciiFields(const RegisterValue& value);

// --- Binary (SPI) ------------------------------------------------------------

// The binary layout's size for this value (registers 75-77 depend on the
// number of OutputField words).
std::size_t binarySize(const RegisterValue& value);
// Little-endian, with zeroed padding bytes where the offsets leave gaps.
// Returns the bytes written; an error when `out` is shorter than binarySize().
Result<std::size_t> encodeBinary(const RegisterValue& value, std::span<std::uint8_t> out);
// Reads exactly one register's payload.  A short payload is Not Enough
// Parameters, a long one Too Many Parameters.  Optional ASCII-only fields
// are absent from the result.
RegisterResult<RegisterValue> decodeBinary(const RegisterSpec& spec, std::span<const std::uint8_t> bytes);

// --- Device rules --------------------------------------------------------------

// Checks the value against the device's rules: accepted values of enumerated
// fields (baud rates, ADOR, ADOF, modes), reserved fields and bits, user tag
// characters, an orthonormal right-handed register 26, binary output words
// consistent with the OutputGroup.  Invalid Parameter with a message naming
// the field and the allowed values.
RegisterStatus validate(const RegisterValue& value);

// Unauthorized Access for a read-only register.
RegisterStatus checkWritable(const RegisterSpec& spec);
// Invalid Register for an ID the device does not have.
RegisterResult<const RegisterSpec*> lookupRegister(int id);

// What the device does with a $VNWRG: checkWritable, parseAsciiFields,
// validate, in that order, answering with the first error.
RegisterResult<RegisterValue> parseWrite(const RegisterSpec& spec, std::span<const std::string_view> fields);
RegisterResult<RegisterValue> parseWrite(const RegisterSpec& spec, std::string_view parameters);

// The register's factory default (manual "Factory Defaults" tables, with the
// decisions in docs/manual-errata.md); simulated values for read-only
// identity and measurement registers.
RegisterValue factoryDefault(const RegisterSpec& spec);

// --- Binary output registers 75-77 ---------------------------------------------

// The typed form of registers 75-77 is binary_output_config.h's.
using binary::BinaryOutputConfig;
// The selection a register 75-77 value describes, decoded with the same
// extension-bit rules as a binary packet header.
RegisterResult<BinaryOutputConfig> binaryOutputConfig(const RegisterValue& value);
// A register 75-77 value for a configuration (`spec` must be one of them,
// and the selection valid()).
RegisterValue binaryOutputValue(const RegisterSpec& spec, const BinaryOutputConfig& config);

}  // namespace vn::protocol
