// Strict reading of the sensor models' YAML: every key is known, every value
// has the right type and range, and a mistake names the key and what is
// allowed.  Shared by the model option readers; not a general YAML layer.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vn/protocol/status.h"

namespace vn::sim::yaml {

using vn::protocol::Status;

// The mapping at `path` (e.g. "imu.gyro") may hold only `allowed` keys.  A
// null or absent node is an empty mapping (all defaults).
Status checkKeys(const YAML::Node& map, const std::string& path,
                 std::initializer_list<std::string_view> allowed);

// Reads map[key] into `out` when present; leaves it untouched when absent.
// Values outside [min, max] are refused with the range in the message.
Status readNumber(const YAML::Node& map, const std::string& path, const char* key, double& out,
                  double min, double max);
Status readInteger(const YAML::Node& map, const std::string& path, const char* key, int& out,
                   int min, int max);
Status readBool(const YAML::Node& map, const std::string& path, const char* key, bool& out);
Status readVector3(const YAML::Node& map, const std::string& path, const char* key,
                   Eigen::Vector3d& out);
Status readOptionalVector3(const YAML::Node& map, const std::string& path, const char* key,
                           std::optional<Eigen::Vector3d>& out);
// A 3x3 matrix as a sequence of 9 numbers, row-major.
Status readMatrix3(const YAML::Node& map, const std::string& path, const char* key,
                   Eigen::Matrix3d& out);
Status readOptionalMatrix3(const YAML::Node& map, const std::string& path, const char* key,
                           std::optional<Eigen::Matrix3d>& out);

// map[key] when present: a sequence of strings such as ["120:30", "400:10"]
// (`form` names one, e.g. "\"start:duration\""), each handed to `take`; its
// error comes back prefixed with key[i].
Status readStringList(const YAML::Node& map, const std::string& path, const char* key, std::string_view form,
                      const std::function<Status(const std::string&)>& take);

// The same, each string parsed by `parse` (returning a Result<T>) into `out`.
template <typename T, typename Parse>
Status readParsedList(const YAML::Node& map, const std::string& path, const char* key, std::string_view form,
                      Parse parse, std::vector<T>& out) {
  return readStringList(map, path, key, form, [&](const std::string& text) -> Status {
    auto parsed = parse(text);
    if (!parsed) return parsed.status();
    out.push_back(*parsed);
    return Status::Ok();
  });
}

// The whole of `text` as a finite decimal number (flag and list values such as "120:30").
bool parseFiniteDouble(std::string_view text, double& out);

// map[key], or a null node when map is absent, not a mapping or lacks the key.
// (yaml-cpp throws on any use of the "zombie" node a missing key returns.)
YAML::Node child(const YAML::Node& map, const char* key);

// "a.b" from "a" and "b" (or "b" when the parent path is empty).
std::string join(const std::string& path, std::string_view key);

}  // namespace vn::sim::yaml
