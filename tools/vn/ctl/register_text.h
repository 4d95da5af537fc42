// Register values as vnctl shows and takes them: one text per field, typed
// descriptions with field names and units, and the validation every write
// passes before anything is sent (the device's own rules, from the register
// catalogue).
#pragma once
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vn/ctl/outcome.h"
#include "vn/protocol/register_value.h"

namespace vn::ctl {

using protocol::RegisterSpec;
using protocol::RegisterValue;

// Field `i` as a parameter the device accepts: decimal integers, upper-case
// hex padded as the device prints it for hex fields, the shortest text that
// reads back to the same float/double, the text of a character field.
std::string fieldText(const RegisterValue& value, std::size_t i);
// Every present field's text, in the register's field order: the values of
// a reg_request_t OP_WRITE.
std::vector<std::string> fieldTexts(const RegisterValue& value);

// The value a write would send: read-only registers, wrong counts, junk,
// out-of-range or disallowed values are refused (kUsage) with a message
// naming the register, the field and what is accepted.
Expected<RegisterValue> parseWriteValues(const RegisterSpec& spec, std::span<const std::string> values);
// The values a device reply carried (kDeviceError when they do not parse).
Expected<RegisterValue> parseReplyValues(const RegisterSpec& spec, std::span<const std::string> values);

// The register as the device prints it ("+1.000000,..."), for comparing a
// write with its read-back at the precision the device reports.
std::string devicePrint(const RegisterValue& value);

// A multi-line view: title, then one line per field with name, value, unit
// and type; registers 75-77 add the selected output fields, 6 and 7 what
// they select.
std::string describe(const RegisterValue& value);
// One line saying what registers 6, 7 and 75-77 configure ("VNINS at 40 Hz",
// "serial port 1 at 400 Hz: Common.TimeStartup, ..."); "" for other registers.
std::string outputSummary(const RegisterValue& value);

// "c00 1 -> 1.02, b0 0 -> 0.1": the fields whose device print differs.
std::string fieldChanges(const RegisterValue& from, const RegisterValue& to);

}  // namespace vn::ctl
