#include "vn/protocol/nmea_output.h"

#include <array>
#include <charconv>
#include <string>

namespace vn::protocol::nmea {
namespace {

using M = OutputMessage;
using T = SentenceType;
constexpr std::array<OutputMessageInfo, kOutputMessageCount> kMessages = {{
    {M::kRmcGnss, T::kRmc, DataSource::kGnss, "RMC (GNSS)"},
    {M::kRmcIns, T::kRmc, DataSource::kIns, "RMC (INS)"},
    {M::kGgaGnss, T::kGga, DataSource::kGnss, "GGA (GNSS)"},
    {M::kGgaIns, T::kGga, DataSource::kIns, "GGA (INS)"},
    {M::kGllGnss, T::kGll, DataSource::kGnss, "GLL (GNSS)"},
    {M::kGllIns, T::kGll, DataSource::kIns, "GLL (INS)"},
    {M::kGsaGnss, T::kGsa, DataSource::kGnss, "GSA (GNSS)"},
    {M::kGsvGnss, T::kGsv, DataSource::kGnss, "GSV (GNSS)"},
    {M::kHdgIns, T::kHdg, DataSource::kIns, "HDG (INS)"},
    {M::kHdtIns, T::kHdt, DataSource::kIns, "HDT (INS)"},
    {M::kThsIns, T::kThs, DataSource::kIns, "THS (INS)"},
    {M::kVtgGnss, T::kVtg, DataSource::kGnss, "VTG (GNSS)"},
    {M::kVtgIns, T::kVtg, DataSource::kIns, "VTG (INS)"},
    {M::kZdaGnss, T::kZda, DataSource::kGnss, "ZDA (GNSS)"},
    {M::kZdaIns, T::kZda, DataSource::kIns, "ZDA (INS)"},
    {M::kPashrIns, T::kPashr, DataSource::kIns, "PASHR (INS)"},
    {M::kTss1Ins, std::nullopt, DataSource::kIns, "TSS1 (INS)"},
}};

std::uint32_t gnssMask() {
  std::uint32_t mask = 0;
  for (const auto& info : kMessages) {
    if (info.source == DataSource::kGnss) mask |= 1u << static_cast<unsigned>(info.message);
  }
  return mask;
}

}  // namespace

const OutputMessageInfo& outputMessageInfo(OutputMessage message) {
  return kMessages[static_cast<std::size_t>(message)];
}

std::span<const OutputMessageInfo> outputMessages() { return kMessages; }

unsigned NmeaOutputConfig::rateHz(OutputMessage m) const {
  return port != OutputPort::kNone && has(m) ? rate_hz : 0u;
}

NmeaOutputRegister NmeaOutputConfig::toRegister() const {
  return NmeaOutputRegister{static_cast<std::uint8_t>(port), rate_hz, 0, 0, messages};
}

Result<NmeaOutputConfig> NmeaOutputConfig::fromRegister(const NmeaOutputRegister& r) {
  if (r.port > 3) {
    return Status::Error("NMEA output Port is " + std::to_string(r.port) +
                         "; expected 0 (none), 1 (serial 1), 2 (serial 2) or 3 (both)");
  }
  if (r.rate != 0 && r.rate != 1 && r.rate != 5 && r.rate != 10 && r.rate != 20) {
    return Status::Error("NMEA output Rate is " + std::to_string(r.rate) + " Hz; expected 0, 1, 5, 10 or 20");
  }
  if (r.mode != 0) {
    return Status::Error("NMEA output Mode is " + std::to_string(r.mode) + "; the manual reserves it: must be 0");
  }
  if (r.reserved != 0) {
    return Status::Error("NMEA output Reserved field is " + std::to_string(r.reserved) + "; must be 0");
  }
  if ((r.selection & ~kOutputMessageMask) != 0) {
    return Status::Error("NMEA message selection sets reserved bits 17-31 (selection " +
                         std::to_string(r.selection) + "); expected only bits 0-16");
  }
  const std::uint32_t gnss = r.selection & gnssMask();
  if (r.rate > 5 && gnss != 0) {
    std::string names;
    for (const auto& info : kMessages) {
      if ((gnss >> static_cast<unsigned>(info.message)) & 1u) names += (names.empty() ? "" : ", ") + std::string(info.name);
    }
    return Status::Error("NMEA output Rate is " + std::to_string(r.rate) + " Hz but GNSS-derived messages (" +
                         names + ") accept only 1 or 5 Hz; INS-derived ones accept 1, 5, 10 or 20");
  }
  NmeaOutputConfig config;
  config.port = static_cast<OutputPort>(r.port);
  config.rate_hz = r.rate;
  config.messages = r.selection;
  return config;
}

Result<NmeaOutputConfig> parseNmeaOutputFields(std::string_view text) {
  static constexpr const char* kNames[] = {"Port", "Rate", "Mode", "Reserved", "Message selection"};
  std::array<std::uint32_t, 5> values{};
  std::size_t index = 0;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    const std::string_view field = text.substr(begin, comma == text.npos ? text.npos : comma - begin);
    if (index == values.size()) {
      return Status::Error("NMEA output register has more than 5 fields in " + std::string(text) +
                           "; expected Port,Rate,Mode,Reserved,Selection");
    }
    const int base = index == 4 ? 16 : 10;
    std::uint32_t value = 0;
    auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value, base);
    if (field.empty() || error != std::errc() || end != field.data() + field.size() ||
        (index < 4 && value > 255)) {
      return Status::Error("NMEA output register field " + std::string(kNames[index]) + " is '" + std::string(field) +
                           "'; expected " + (index == 4 ? "a hexadecimal bit mask" : "an integer 0-255"));
    }
    values[index++] = value;
    if (comma == text.npos) break;
    begin = comma + 1;
  }
  if (index != values.size()) {
    return Status::Error("NMEA output register has " + std::to_string(index) +
                         " fields; expected 5: Port,Rate,Mode,Reserved,Selection");
  }
  return NmeaOutputConfig::fromRegister({static_cast<std::uint8_t>(values[0]), static_cast<std::uint8_t>(values[1]),
                                         static_cast<std::uint8_t>(values[2]), static_cast<std::uint8_t>(values[3]),
                                         values[4]});
}

Result<std::size_t> formatNmeaOutputFields(const NmeaOutputConfig& config, std::span<char> out) {
  char buffer[32];
  char* p = buffer;
  char* const end = buffer + sizeof buffer;
  const NmeaOutputRegister r = config.toRegister();
  const unsigned small[] = {r.port, r.rate, r.mode, r.reserved};
  for (unsigned v : small) {
    p = std::to_chars(p, end, v).ptr;
    *p++ = ',';
  }
  p = std::to_chars(p, end, r.selection, 16).ptr;
  for (char* c = buffer; c != p; ++c) {
    if (*c >= 'a' && *c <= 'f') *c = static_cast<char>(*c - 'a' + 'A');
  }
  const std::size_t length = static_cast<std::size_t>(p - buffer);
  if (out.size() < length) {
    return Status::Error("output buffer holds " + std::to_string(out.size()) + " characters; the fields need " +
                         std::to_string(length));
  }
  std::copy(buffer, p, out.begin());
  return length;
}

}  // namespace vn::protocol::nmea
