#include "vn/nav/option_yaml.h"

#include <cmath>
#include <cstring>
#include <locale>
#include <sstream>

namespace vn::nav {
namespace {

std::string joinPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string formatNumber(double v) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << v;
  return out.str();
}

// A finite decimal number and nothing else ("1.5abc" and "nan" are refused).
bool parseNumber(const YAML::Node& node, double& out) {
  if (!node.IsScalar()) return false;
  const std::string& s = node.Scalar();
  if (s.empty()) return false;
  std::istringstream in(s);
  in.imbue(std::locale::classic());
  double v = 0.0;
  in >> v;
  if (in.fail() || !in.eof() || !std::isfinite(v)) return false;
  out = v;
  return true;
}

}  // namespace

YAML::Node childNode(const YAML::Node& map, const char* key) {
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node();
  const YAML::Node node = map[key];
  return node.IsDefined() ? node : YAML::Node();
}

Status readNumberMap(const YAML::Node& map, const std::string& path,
                     std::initializer_list<NumberKey> numbers,
                     std::initializer_list<const char*> children) {
  if (!map.IsDefined() || map.IsNull()) return Status::Ok();
  if (!map.IsMap()) return Status::Error((path.empty() ? std::string("document") : path) +
                                         ": expected a mapping");
  for (const auto& entry : map) {
    const std::string key = entry.first.Scalar();
    bool known = false;
    for (const NumberKey& n : numbers) known = known || key == n.key;
    for (const char* c : children) known = known || key == c;
    if (!known) {
      std::string allowed;
      for (const NumberKey& n : numbers) allowed += (allowed.empty() ? "" : ", ") + std::string(n.key);
      for (const char* c : children) allowed += (allowed.empty() ? "" : ", ") + std::string(c);
      return Status::Error("unknown key '" + joinPath(path, key) + "' (allowed: " + allowed + ")");
    }
  }
  for (const NumberKey& n : numbers) {
    const YAML::Node node = childNode(map, n.key);
    if (!node.IsDefined() || node.IsNull()) continue;
    const std::string where = joinPath(path, n.key);
    double v = 0.0;
    if (!parseNumber(node, v)) {
      return Status::Error(where + ": expected a number, got '" +
                           (node.IsScalar() ? node.Scalar() : std::string("a non-scalar")) + "'");
    }
    if (v < n.min || v > n.max) {
      return Status::Error(where + " = " + formatNumber(v) + " is out of range [" +
                           formatNumber(n.min) + ", " + formatNumber(n.max) + "]");
    }
    *n.value = v;
  }
  return Status::Ok();
}

}  // namespace vn::nav
