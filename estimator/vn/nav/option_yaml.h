// Strict reading of a flat YAML mapping of numbers into an options struct:
// every key must be one of the listed ones, every value a finite number inside
// its range.  Errors name the key ("heave.max_wave_period") and what is
// allowed.  The AHRS and heave options use it; not a general YAML layer.
#pragma once

#include <initializer_list>
#include <string>

#include <yaml-cpp/yaml.h>

#include "vn/nav/status.h"

namespace vn::nav {

struct NumberKey {
  const char* key;
  double* value;  // left untouched when the key is absent
  double min;
  double max;
};

// A mapping that may also hold sub-mappings: `children` lists the keys whose
// values are mappings read by the caller (child()).
Status readNumberMap(const YAML::Node& map, const std::string& path,
                     std::initializer_list<NumberKey> numbers,
                     std::initializer_list<const char*> children = {});

// map[key] or a null node (never yaml-cpp's throwing "zombie" node).
YAML::Node childNode(const YAML::Node& map, const char* key);

}  // namespace vn::nav
