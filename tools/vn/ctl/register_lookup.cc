#include "vn/ctl/register_lookup.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <vector>

namespace vn::ctl {

namespace {

std::string folded(std::string_view s) {
  std::string out;
  for (char c : s)
    if (std::isalnum(static_cast<unsigned char>(c))) out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// The candidate nearest to `text`, if it is near enough to be a typo.
template <typename Names>
std::string closest(std::string_view text, const Names& names) {
  const std::string want = folded(text);
  std::string best;
  std::size_t best_distance = want.size() / 3 + 1;
  for (std::string_view name : names) {
    std::size_t d = editDistance(want, folded(name));
    if (d < best_distance) {
      best_distance = d;
      best = std::string(name);
    }
  }
  return best;
}

}  // namespace

std::string registerTitle(const protocol::RegisterSpec& spec) {
  return std::to_string(spec.id) + " " + std::string(spec.short_name) + " (" + std::string(spec.name) + ")";
}

std::string closestRegisterName(std::string_view text) {
  std::vector<std::string_view> names;
  for (const auto& r : protocol::allRegisters()) {
    names.push_back(r.short_name);
    names.push_back(r.name);
  }
  std::string best = closest(text, names);
  if (best.empty()) return best;
  return std::string(protocol::findRegister(best)->short_name);
}

std::string closestFieldName(const protocol::RegisterSpec& spec, std::string_view text) {
  // Every field as near as the nearest: "bl" is as close to b0 as to b1.
  const std::string want = folded(text);
  std::size_t best_distance = want.size() / 3 + 1;
  std::vector<std::string_view> best;
  for (const auto& f : spec.fields) {
    std::size_t d = editDistance(want, folded(f.name));
    if (d < best_distance) {
      best_distance = d;
      best.clear();
    }
    if (d == best_distance) best.push_back(f.name);
  }
  std::string s;
  for (std::size_t i = 0; i < best.size(); ++i)
    s += std::string(i == 0 ? "" : i + 1 == best.size() ? " or " : ", ") + std::string(best[i]);
  return s;
}

Expected<const protocol::RegisterSpec*> resolveRegister(std::string_view text) {
  if (text.empty()) return Failure{Exit::kUsage, "no register given: give its number (e.g. 23) or name (e.g. MagnetometerCompensation)"};
  int id = -1;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec == std::errc() && end == text.data() + text.size()) {
    if (const auto* spec = protocol::findRegister(id)) return spec;
    // The nearest numbers the device has, so the user sees what exists.
    int below = -1, above = -1;
    for (const auto& r : protocol::allRegisters()) {
      if (r.id < id) below = r.id;
      if (r.id > id && above < 0) above = r.id;
    }
    std::string near;
    if (below >= 0) near += std::to_string(below);
    if (above >= 0) near += (near.empty() ? "" : " and ") + std::to_string(above);
    const bool one = below < 0 || above < 0;  // past either end of the catalogue
    return Failure{Exit::kUsage, "register " + std::string(text) + " does not exist on the VN-200 (the nearest " +
                                     (one ? "is " : "are ") + near + "); `vnctl list` shows every register"};
  }
  if (const auto* spec = protocol::findRegister(text)) return spec;
  std::string suggestion = closestRegisterName(text);
  std::string message = "unknown register '" + std::string(text) + "'";
  if (!suggestion.empty())
    message += "; did you mean " + suggestion + " (" + std::to_string(protocol::findRegister(suggestion)->id) + ")?";
  else
    message += "; give a number or a name, `vnctl list` shows every register";
  return Failure{Exit::kUsage, message};
}

}  // namespace vn::ctl
