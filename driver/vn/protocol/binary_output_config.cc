#include "vn/protocol/binary_output_config.h"

#include <bit>
#include <cctype>
#include <charconv>
#include <cstdio>

#include "vn/protocol/binary_output.h"

namespace vn::protocol::binary {
namespace {

constexpr int kMaxTokens = 3 + kGroupCount * 2;  // AsyncMode, RateDivisor, OutputGroup, two words per group
constexpr std::array<std::string_view, kGroupCount> kGroupPrefixes = {"Common", "Time",     "Imu",
                                                                      "Gnss",   "Attitude", "Ins"};
constexpr std::array<ErrorCode, 4> kConfigErrors = {ErrorCode::kInvalidParameter, ErrorCode::kNotEnoughParameters,
                                                    ErrorCode::kTooManyParameters, ErrorCode::kInsufficientBaudRate};

Status deviceStatus(ErrorCode code, const std::string& what) {
  return Status::Error(std::string(errorName(code)) + ": " + what);
}
Status invalidParameter(const std::string& what) { return deviceStatus(ErrorCode::kInvalidParameter, what); }

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

// An unsigned number filling the whole token, at most `max`.
template <class T>
bool parseNumber(std::string_view token, int base, unsigned max, T& value) {
  unsigned v = 0;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, v, base);
  if (token.empty() || ec != std::errc() || ptr != end || v > max) return false;
  value = static_cast<T>(v);
  return true;
}

std::string hexWord(unsigned value, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%0*X", digits, value);
  return buf;
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

}  // namespace

std::optional<ErrorCode> deviceError(const Status& status) {
  for (ErrorCode code : kConfigErrors) {
    std::string prefix = std::string(errorName(code)) + ":";
    if (status.message().starts_with(prefix)) return code;
  }
  return std::nullopt;
}

Status validate(const BinaryOutputConfig& config) {
  if (config.async_mode > 3)
    return invalidParameter("AsyncMode " + std::to_string(config.async_mode) +
                            "; expected 0 (off), 1 (port 1), 2 (port 2) or 3 (both)");
  for (int g = 0; g < kGroupCount; ++g) {
    auto group = static_cast<Group>(g);
    std::uint32_t mask = config.selection.fields[g];
    while (mask != 0) {
      int bit = std::countr_zero(mask);
      mask &= mask - 1;
      if (fieldInfo(group, bit) == nullptr)
        return invalidParameter("group " + std::to_string(g + 1) + " (" + std::string(groupName(group)) +
                                ") selects reserved field bit " + std::to_string(bit));
    }
  }
  return Status::Ok();
}

Result<BinaryOutputConfig> parseBinaryOutputConfig(std::string_view fields) {
  std::array<std::string_view, kMaxTokens> tokens;
  int count = 0;
  for (std::string_view rest = fields;;) {
    std::size_t comma = rest.find(',');
    if (count == kMaxTokens)
      return deviceStatus(ErrorCode::kTooManyParameters,
                          "binary output register has more than " + std::to_string(kMaxTokens) +
                              " values (AsyncMode, RateDivisor, OutputGroup and at most two words per group)");
    tokens[count++] = trim(rest.substr(0, comma));
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (count < 3)
    return deviceStatus(ErrorCode::kNotEnoughParameters,
                        "binary output register needs AsyncMode,RateDivisor,OutputGroup[,OutputField...]; got " +
                            quoted(fields));

  BinaryOutputConfig config;
  if (!parseNumber(tokens[0], 10, 0xFFFF, config.async_mode))
    return invalidParameter("AsyncMode " + quoted(tokens[0]) + " is not a decimal number 0-3");
  if (!parseNumber(tokens[1], 10, 0xFFFF, config.rate_divisor))
    return invalidParameter("RateDivisor " + quoted(tokens[1]) + " is not a decimal number 0-65535");
  std::uint8_t groups = 0;
  if (tokens[2].size() > 2 || !parseNumber(tokens[2], 16, 0xFF, groups))
    return invalidParameter("OutputGroup " + quoted(tokens[2]) + " is not a hexadecimal byte (e.g. 01, 1D)");
  if (groups & 0xC0)
    return invalidParameter("OutputGroup " + hexWord(groups, 2) +
                            " sets bit 6 or 7 (group 7, or a second group byte for groups 8-14); the VN-200 has "
                            "groups 1-6 (bits 0-5)");

  const int group_count = std::popcount(groups);
  int next = 3;
  for (int g = 0; g < kGroupCount; ++g) {
    if (!((groups >> g) & 1u)) continue;
    std::uint32_t mask = 0;
    for (int word_index = 0;; ++word_index) {
      if (word_index * 15 >= kMaxFieldBits)
        return invalidParameter("group " + std::to_string(g + 1) +
                                " has a third field word; a group has at most two (30 field bits)");
      if (next >= count)
        return invalidParameter("OutputGroup " + hexWord(groups, 2) + " selects " + std::to_string(group_count) +
                                " groups but the field words run out at group " + std::to_string(g + 1) +
                                "; give one word sequence per group");
      std::uint16_t word = 0;
      if (tokens[next].size() > 4 || !parseNumber(tokens[next], 16, 0xFFFF, word))
        return invalidParameter("OutputField " + quoted(tokens[next]) +
                                " is not a hexadecimal 16-bit word (e.g. 0029, 8006)");
      ++next;
      mask |= static_cast<std::uint32_t>(word & 0x7FFFu) << (15 * word_index);
      if (!(word & 0x8000u)) break;
    }
    if (mask == 0)
      return invalidParameter("group " + std::to_string(g + 1) + " (" + std::string(groupName(static_cast<Group>(g))) +
                              ") is selected in OutputGroup but its field word selects no field");
    config.selection.fields[g] = mask;
  }
  if (next != count)
    return invalidParameter("OutputGroup " + hexWord(groups, 2) + " selects " + std::to_string(group_count) +
                            " groups, whose field words end after value " + std::to_string(next) + " of " +
                            std::to_string(count) + "; remove the extra words or select their groups");
  if (Status s = validate(config); !s.ok()) return s;
  return config;
}

std::string formatBinaryOutputConfig(const BinaryOutputConfig& config) {
  std::string out = std::to_string(config.async_mode) + "," + std::to_string(config.rate_divisor) + "," +
                    hexWord(config.selection.groupMask(), 2);
  std::array<std::uint8_t, 1 + kGroupCount * 4> header{};
  std::size_t n = writeHeader(config.selection, header.data());
  for (std::size_t i = 1; i + 1 < n; i += 2) out += "," + hexWord(header[i] | (header[i + 1] << 8), 4);
  return out;
}

bool sendsOnPort(const BinaryOutputConfig& config, int port) {
  return (port == 1 || port == 2) && (config.async_mode == port || config.async_mode == 3);
}

double outputRateHz(const BinaryOutputConfig& config) {
  if (config.async_mode == 0 || config.rate_divisor == 0 || config.selection.empty()) return 0.0;
  return static_cast<double>(kImuRateHz) / config.rate_divisor;
}

double bytesPerSecond(const BinaryOutputConfig& config, int elements) {
  if (outputRateHz(config) == 0.0) return 0.0;
  // Multiply before dividing: the product is an exact integer, so a load
  // exactly at a baud limit compares equal instead of off by rounding.
  return static_cast<double>(packetSize(config.selection, elements) * kImuRateHz) / config.rate_divisor;
}

Status checkBaudRate(std::span<const BinaryOutputConfig> configs, int port, std::uint32_t baud, int elements) {
  if (port != 1 && port != 2)
    return invalidParameter("serial port " + std::to_string(port) + "; the VN-200 has ports 1 and 2");
  double need = 0;
  for (const BinaryOutputConfig& c : configs)
    if (sendsOnPort(c, port)) need += bytesPerSecond(c, elements);
  double carried = baud / 10.0;
  if (need <= carried) return Status::Ok();
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "binary outputs on port %d need %.1f bytes/s; %u baud carries %.1f bytes/s (baud/10), so it needs at "
                "least %.0f baud",
                port, need, baud, carried, need * 10.0);
  return deviceStatus(ErrorCode::kInsufficientBaudRate, buf);
}

Result<std::uint32_t> minimumBaudRate(std::span<const BinaryOutputConfig> configs, int port, int elements) {
  Status last = Status::Ok();
  for (std::uint32_t baud : kBaudRates) {
    last = checkBaudRate(configs, port, baud, elements);
    if (last.ok()) return baud;
    if (deviceError(last) != ErrorCode::kInsufficientBaudRate) return last;
  }
  return last;
}

std::string fieldName(Group group, int bit) {
  const FieldInfo* info = fieldInfo(group, bit);
  if (info == nullptr) return {};
  return std::string(kGroupPrefixes[static_cast<int>(group)]) + "." + std::string(info->name);
}

Result<OutputSelection> selectionFromNames(std::span<const std::string_view> names) {
  OutputSelection selection;
  for (std::string_view raw : names) {
    std::string_view name = trim(raw);
    std::size_t dot = name.find('.');
    if (dot == std::string_view::npos)
      return Status::Error("field name " + quoted(name) + " has no group; expected Group.Field, e.g. Imu.UncompAccel");
    std::string_view group_part = name.substr(0, dot);
    std::string_view field_part = name.substr(dot + 1);
    int group = -1;
    for (int g = 0; g < kGroupCount; ++g)
      if (equalsIgnoreCase(group_part, kGroupPrefixes[g]) || equalsIgnoreCase(group_part, groupName(Group(g))))
        group = g;
    if (group < 0)
      return Status::Error("unknown group " + quoted(group_part) + " in " + quoted(name) +
                           "; expected Common, Time, Imu, Gnss, Attitude or Ins");
    int found = -1;
    for (int bit = 0; bit < 32 && found < 0; ++bit) {
      const FieldInfo* info = fieldInfo(Group(group), bit);
      if (info != nullptr && equalsIgnoreCase(field_part, info->name)) found = bit;
    }
    if (found < 0) {
      std::string known;
      for (int bit = 0; bit < 32; ++bit)
        if (const FieldInfo* info = fieldInfo(Group(group), bit)) known += (known.empty() ? "" : ", ") + std::string(info->name);
      return Status::Error("unknown field " + quoted(field_part) + " in group " +
                           std::string(kGroupPrefixes[group]) + "; its fields are " + known);
    }
    selection.set(Group(group), found);
  }
  return selection;
}

Result<OutputSelection> selectionFromNames(std::string_view comma_separated) {
  std::vector<std::string_view> names;
  for (std::string_view rest = comma_separated;;) {
    std::size_t comma = rest.find(',');
    std::string_view name = trim(rest.substr(0, comma));
    if (name.empty()) return Status::Error("empty field name in " + quoted(comma_separated));
    names.push_back(name);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return selectionFromNames(std::span<const std::string_view>(names));
}

std::vector<std::string> fieldNames(const OutputSelection& selection) {
  std::vector<std::string> names;
  for (int g = 0; g < kGroupCount; ++g) {
    for (int bit = 0; bit < 32; ++bit)
      if (selection.has(Group(g), bit)) {
        std::string name = fieldName(Group(g), bit);
        names.push_back(name.empty() ? std::string(kGroupPrefixes[g]) + ".Reserved" + std::to_string(bit) : name);
      }
  }
  return names;
}

}  // namespace vn::protocol::binary
