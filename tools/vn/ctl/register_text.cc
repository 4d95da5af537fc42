#include "vn/ctl/register_text.h"

#include <array>
#include <charconv>
#include <cstdio>

#include "vn/ctl/register_lookup.h"

namespace vn::ctl {

namespace {

using protocol::FieldSpec;
using protocol::FieldType;

std::string hexText(std::int64_t v, unsigned width) {
  std::array<char, 24> buf{};
  std::snprintf(buf.data(), buf.size(), "%0*llX", static_cast<int>(width), static_cast<unsigned long long>(v));
  return buf.data();
}

template <typename F>
std::string shortest(F v) {
  std::array<char, 64> buf{};
  auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return ec == std::errc() ? std::string(buf.data(), end) : std::string("nan");
}

std::vector<std::string_view> views(std::span<const std::string> values) {
  return {values.begin(), values.end()};
}

}  // namespace

std::string fieldText(const RegisterValue& value, std::size_t i) {
  const FieldSpec& f = value.field(i);
  switch (f.type) {
    case FieldType::kChars: return std::string(value.text());
    case FieldType::kFloat: return shortest(static_cast<float>(value.real(i)));
    case FieldType::kDouble: return shortest(value.real(i));
    case FieldType::kHex8:
    case FieldType::kHex16:
    case FieldType::kHex32: return hexText(value.integer(i), f.format.width);
    default: return std::to_string(value.integer(i));
  }
}

std::vector<std::string> fieldTexts(const RegisterValue& value) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < value.size(); ++i) out.push_back(fieldText(value, i));
  return out;
}

Expected<RegisterValue> parseWriteValues(const RegisterSpec& spec, std::span<const std::string> values) {
  if (!spec.writable())
    return Failure{Exit::kUsage, "register " + registerTitle(spec) + " is read-only: it can be read, not written"};
  auto v = views(values);
  auto parsed = protocol::parseWrite(spec, v);
  if (!parsed) return Failure{Exit::kUsage, parsed.message()};
  return *parsed;
}

Expected<RegisterValue> parseReplyValues(const RegisterSpec& spec, std::span<const std::string> values) {
  auto v = views(values);
  auto parsed = protocol::parseAsciiFields(spec, v);
  if (!parsed)
    return Failure{Exit::kDeviceError, "the device's reply for register " + registerTitle(spec) +
                                           " does not parse: " + parsed.message()};
  return *parsed;
}

std::string devicePrint(const RegisterValue& value) { return protocol::formatAsciiFields(value); }

std::string outputSummary(const RegisterValue& value) {
  const RegisterSpec& spec = value.spec();
  if (spec.id == 6) {
    std::int64_t ador = value.integer(std::size_t{0});
    if (ador == 0) return "ASCII async output off";
    for (const auto& r : protocol::allRegisters())
      if (r.ador == ador) return "ASCII async output " + std::string(r.async_header) + " (" + std::string(r.name) + ")";
    return "ASCII async output type " + std::to_string(ador);
  }
  if (spec.id == 7) return "ASCII async output at " + std::to_string(value.integer(std::size_t{0})) + " Hz";
  if (spec.id >= 75 && spec.id <= 77) {
    auto config = protocol::binaryOutputConfig(value);
    if (!config) return "not a valid output configuration: " + config.message();
    const auto& c = *config;
    if (c.async_mode == 0 || c.selection.empty()) return "off";
    std::string port = c.async_mode == 3 ? "serial ports 1 and 2" : "serial port " + std::to_string(c.async_mode);
    std::string s = port;
    if (c.rate_divisor == 0)
      s += ", polled only (RateDivisor 0)";
    else
      s += " at " + shortest(protocol::binary::outputRateHz(c)) + " Hz (800/" + std::to_string(c.rate_divisor) + ")";
    std::string fields;
    for (const auto& n : protocol::binary::fieldNames(c.selection)) fields += (fields.empty() ? "" : ", ") + n;
    return s + ": " + fields;
  }
  return "";
}

std::string describe(const RegisterValue& value) {
  const RegisterSpec& spec = value.spec();
  std::string s = registerTitle(spec) + (spec.writable() ? "" : ", read-only") + "\n";
  for (std::size_t i = 0; i < value.size(); ++i) {
    const FieldSpec& f = value.field(i);
    std::string name(f.name);
    if (spec.repeats_last && i + 1 >= spec.fields.size()) name += "[" + std::to_string(i + 1 - spec.fields.size()) + "]";
    std::string text = fieldText(value, i);
    if (f.type == FieldType::kChars) text = "\"" + text + "\"";
    std::array<char, 160> line{};
    std::snprintf(line.data(), line.size(), "  %-22s %-16s %-8s %s\n", name.c_str(), text.c_str(),
                  std::string(f.unit).c_str(), ("(" + std::string(protocol::fieldTypeName(f.type)) + ")").c_str());
    s += line.data();
  }
  std::string summary = outputSummary(value);
  if (!summary.empty()) s += "  = " + summary + "\n";
  return s;
}

std::string fieldChanges(const RegisterValue& from, const RegisterValue& to) {
  std::string s;
  std::size_t n = std::max(from.size(), to.size());
  for (std::size_t i = 0; i < n; ++i) {
    std::string a = i < from.size() ? fieldText(from, i) : "(none)";
    std::string b = i < to.size() ? fieldText(to, i) : "(none)";
    if (a == b) continue;
    const auto& spec = (i < to.size() ? to : from);
    std::string name(spec.field(i).name);
    if (spec.spec().repeats_last && i + 1 >= spec.spec().fields.size())
      name += "[" + std::to_string(i + 1 - spec.spec().fields.size()) + "]";
    s += (s.empty() ? "" : ", ") + name + " " + a + " -> " + b;
  }
  return s;
}

}  // namespace vn::ctl
