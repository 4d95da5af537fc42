#include "vn/sim/yaml_options.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace vn::sim::yaml {
namespace {

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Null: return "nothing";
    default: return "an undefined value";
  }
}

Status typeError(const std::string& where, const YAML::Node& node, std::string_view expected) {
  return Status::Error(where + ": expected " + std::string(expected) + ", got " + describe(node));
}

// yaml-cpp converts leniently (e.g. "1.5abc" fails, but so may other things);
// parse ourselves so the rule is simple: a finite decimal number.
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

std::string formatNumber(double v) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << v;
  return out.str();
}

Status readFixedSequence(const YAML::Node& map, const std::string& path, const char* key,
                         double* out, int n, bool& present) {
  const YAML::Node node = child(map, key);
  present = node.IsDefined() && !node.IsNull();
  if (!present) return Status::Ok();
  const std::string where = join(path, key);
  if (!node.IsSequence() || static_cast<int>(node.size()) != n) {
    return typeError(where, node, "a sequence of " + std::to_string(n) + " numbers");
  }
  for (int i = 0; i < n; ++i) {
    if (!parseNumber(node[static_cast<std::size_t>(i)], out[i])) {
      return typeError(where + "[" + std::to_string(i) + "]", node[static_cast<std::size_t>(i)],
                       "a number");
    }
  }
  return Status::Ok();
}

}  // namespace

YAML::Node child(const YAML::Node& map, const char* key) {
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node();
  const YAML::Node node = map[key];
  return node.IsDefined() ? node : YAML::Node();
}

Status readStringList(const YAML::Node& map, const std::string& path, const char* key, std::string_view form,
                      const std::function<Status(const std::string&)>& take) {
  const YAML::Node list = child(map, key);
  if (list.IsNull()) return Status::Ok();
  const std::string where = join(path, key);
  if (!list.IsSequence()) return typeError(where, list, "a sequence of " + std::string(form) + " strings");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string item = where + "[" + std::to_string(i) + "]";
    if (!list[i].IsScalar()) return typeError(item, list[i], "a " + std::string(form) + " string");
    if (Status s = take(list[i].Scalar()); !s.ok()) return Status::Error(item + ": " + s.message());
  }
  return Status::Ok();
}

bool parseFiniteDouble(std::string_view text, double& out) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

Status checkKeys(const YAML::Node& map, const std::string& path,
                 std::initializer_list<std::string_view> allowed) {
  if (!map.IsDefined() || map.IsNull()) return Status::Ok();
  if (!map.IsMap()) return typeError(path.empty() ? "document" : path, map, "a mapping");
  for (const auto& entry : map) {
    const std::string key = entry.first.Scalar();
    bool known = false;
    for (std::string_view a : allowed) known = known || a == key;
    if (!known) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      return Status::Error(join(path, key) + ": unknown key; allowed here: " + list);
    }
  }
  return Status::Ok();
}

Status readNumber(const YAML::Node& map, const std::string& path, const char* key, double& out,
                  double min, double max) {
  const YAML::Node node = child(map, key);
  if (!node.IsDefined() || node.IsNull()) return Status::Ok();
  const std::string where = join(path, key);
  double v = 0.0;
  if (!parseNumber(node, v)) return typeError(where, node, "a number");
  if (v < min || v > max) {
    return Status::Error(where + ": " + formatNumber(v) + " is out of range; allowed " +
                         formatNumber(min) + " to " + formatNumber(max));
  }
  out = v;
  return Status::Ok();
}

Status readInteger(const YAML::Node& map, const std::string& path, const char* key, int& out,
                   int min, int max) {
  const YAML::Node node = child(map, key);
  if (!node.IsDefined() || node.IsNull()) return Status::Ok();
  const std::string where = join(path, key);
  double v = 0.0;
  if (!parseNumber(node, v) || v != std::floor(v)) return typeError(where, node, "an integer");
  if (v < min || v > max) {
    return Status::Error(where + ": " + formatNumber(v) + " is out of range; allowed " +
                         std::to_string(min) + " to " + std::to_string(max));
  }
  out = static_cast<int>(v);
  return Status::Ok();
}

Status readBool(const YAML::Node& map, const std::string& path, const char* key, bool& out) {
  const YAML::Node node = child(map, key);
  if (!node.IsDefined() || node.IsNull()) return Status::Ok();
  const std::string where = join(path, key);
  if (node.IsScalar()) {
    const std::string& s = node.Scalar();
    if (s == "true") { out = true; return Status::Ok(); }
    if (s == "false") { out = false; return Status::Ok(); }
  }
  return typeError(where, node, "true or false");
}

Status readVector3(const YAML::Node& map, const std::string& path, const char* key,
                   Eigen::Vector3d& out) {
  Eigen::Vector3d v;
  bool present = false;
  Status s = readFixedSequence(map, path, key, v.data(), 3, present);
  if (s.ok() && present) out = v;
  return s;
}

Status readOptionalVector3(const YAML::Node& map, const std::string& path, const char* key,
                           std::optional<Eigen::Vector3d>& out) {
  Eigen::Vector3d v;
  bool present = false;
  Status s = readFixedSequence(map, path, key, v.data(), 3, present);
  if (s.ok() && present) out = v;
  return s;
}

Status readMatrix3(const YAML::Node& map, const std::string& path, const char* key,
                   Eigen::Matrix3d& out) {
  double v[9];
  bool present = false;
  Status s = readFixedSequence(map, path, key, v, 9, present);
  if (s.ok() && present) out = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v);
  return s;
}

Status readOptionalMatrix3(const YAML::Node& map, const std::string& path, const char* key,
                           std::optional<Eigen::Matrix3d>& out) {
  Eigen::Matrix3d m;
  double v[9];
  bool present = false;
  Status s = readFixedSequence(map, path, key, v, 9, present);
  if (s.ok() && present) {
    m = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v);
    out = m;
  }
  return s;
}

}  // namespace vn::sim::yaml
