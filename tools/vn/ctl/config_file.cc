#include "vn/ctl/config_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "vn/ctl/register_lookup.h"

namespace vn::ctl {

namespace {

using protocol::FieldType;

bool quoted(FieldType t) {
  // Hex and text stay strings: "0029" must not read as a number elsewhere.
  return t == FieldType::kChars || t == FieldType::kHex8 || t == FieldType::kHex16 || t == FieldType::kHex32;
}

void emitField(YAML::Emitter& out, const RegisterValue& v, std::size_t i) {
  if (quoted(v.field(i).type))
    out << YAML::DoubleQuoted << fieldText(v, i);
  else
    out << fieldText(v, i);
}

void emitRegister(YAML::Emitter& out, const RegisterValue& v) {
  const RegisterSpec& spec = v.spec();
  out << YAML::Key << std::string(spec.short_name) << YAML::Comment(std::to_string(spec.id) + " " + std::string(spec.name));
  out << YAML::Value << YAML::BeginMap;
  const std::size_t fixed = spec.repeats_last ? spec.fields.size() - 1 : v.size();
  for (std::size_t i = 0; i < std::min(fixed, v.size()); ++i) {
    out << YAML::Key << std::string(v.field(i).name) << YAML::Value;
    emitField(out, v, i);
  }
  if (spec.repeats_last) {
    out << YAML::Key << std::string(spec.fields.back().name) << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (std::size_t i = fixed; i < v.size(); ++i) emitField(out, v, i);
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
}

std::string at(const std::string& origin, const YAML::Node& node) {
  return origin + " line " + std::to_string(node.Mark().line + 1);
}

Failure bad(const std::string& where, const std::string& what) { return Failure{Exit::kUsage, where + ": " + what}; }

Expected<ConfigEntry> parseRegister(const std::string& origin, const YAML::Node& key, const YAML::Node& body) {
  const std::string name = key.as<std::string>();
  auto spec = resolveRegister(name);
  if (!spec) return bad(at(origin, key), spec.failure().message);
  const RegisterSpec& s = **spec;
  if (!isConfiguration(s))
    return bad(at(origin, key), "register " + registerTitle(s) +
                                    " is not writable configuration; move it under read_only or delete it");
  if (!body.IsMap())
    return bad(at(origin, key), "register " + std::string(s.short_name) + " must be a map of its fields (" +
                                    std::string(s.fields.front().name) + ": ..., ...)");
  std::vector<std::string> values;
  std::vector<bool> seen(s.fields.size(), false);
  for (auto it = body.begin(); it != body.end(); ++it) {
    const std::string field = it->first.as<std::string>();
    int index = protocol::fieldIndex(s, field);
    if (index < 0) {
      std::string near = closestFieldName(s, field);
      return bad(at(origin, it->first), "unknown field '" + field + "' of " + registerTitle(s) +
                                            (near.empty() ? "" : "; did you mean " + near + "?"));
    }
    seen[static_cast<std::size_t>(index)] = true;
  }
  std::string missing;
  for (std::size_t i = 0; i < s.fields.size(); ++i) {
    const auto& f = s.fields[i];
    const bool repeating = s.repeats_last && i + 1 == s.fields.size();
    if (!seen[i]) {
      // Optional trailing fields may be left out, and the repeating one may have no words.
      if (!f.optional && !repeating) missing += (missing.empty() ? "" : ", ") + std::string(f.name);
      continue;
    }
    // The case-insensitive match above may differ from the exact key: find it.
    YAML::Node value;
    for (auto it = body.begin(); it != body.end(); ++it)
      if (protocol::fieldIndex(s, it->first.as<std::string>()) == static_cast<int>(i)) value = it->second;
    if (repeating && value.IsSequence()) {
      for (const auto& word : value) {
        if (!word.IsScalar()) return bad(at(origin, word), std::string(f.name) + " entries must be single values");
        values.push_back(word.Scalar());
      }
    } else if (value.IsScalar()) {
      values.push_back(value.Scalar());
    } else if (value.IsNull()) {
      values.emplace_back();
    } else {
      return bad(at(origin, value), "field " + std::string(f.name) + " of " + std::string(s.short_name) +
                                        (repeating ? " must be a value or a list of values" : " must be one value"));
    }
  }
  if (!missing.empty())
    return bad(at(origin, key), registerTitle(s) + " is missing field" +
                                    (missing.find(',') == std::string::npos ? " " : "s ") + missing);
  auto value = parseWriteValues(s, values);
  if (!value) return bad(at(origin, key), value.failure().message);
  return ConfigEntry{*value, key.Mark().line + 1};
}

}  // namespace

bool isConfiguration(const RegisterSpec& spec) { return spec.writable() && spec.id != 33; }

std::string dumpYaml(std::span<const RegisterValue> values, std::span<const std::string> header) {
  YAML::Emitter out;
  for (const auto& line : header) out << YAML::Comment(line) << YAML::Newline;
  out << YAML::BeginMap;
  for (int pass = 0; pass < 2; ++pass) {
    bool config = pass == 0;
    out << YAML::Key << (config ? "registers" : "read_only") << YAML::Value << YAML::BeginMap;
    for (const auto& v : values)
      if (isConfiguration(v.spec()) == config) emitRegister(out, v);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

Expected<std::vector<ConfigEntry>> parseConfigYaml(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    return Failure{Exit::kUsage, origin + " line " + std::to_string(e.mark.line + 1) + " column " +
                                     std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg};
  }
  if (!root.IsMap())
    return Failure{Exit::kUsage, origin + ": expected a map with 'registers:' (as `vnctl dump` writes)"};
  std::vector<ConfigEntry> entries;
  try {
    for (auto it = root.begin(); it != root.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      if (key == "device" || key == "read_only") continue;
      if (key != "registers")
        return bad(at(origin, it->first), "unknown key '" + key + "'; the keys are registers, read_only and device");
    }
    const YAML::Node registers = root["registers"];
    if (!registers) return Failure{Exit::kUsage, origin + ": no 'registers:' map, so nothing to load"};
    if (!registers.IsMap()) return bad(at(origin, registers), "'registers' must be a map of register name to fields");
    for (auto it = registers.begin(); it != registers.end(); ++it) {
      auto entry = parseRegister(origin, it->first, it->second);
      if (!entry) return entry.failure();
      for (const auto& e : entries)
        if (e.value.spec().id == entry->value.spec().id)
          return bad(at(origin, it->first), "register " + registerTitle(e.value.spec()) + " appears twice (also line " +
                                                std::to_string(e.line) + ")");
      entries.push_back(std::move(*entry));
    }
  } catch (const YAML::Exception& e) {
    return Failure{Exit::kUsage, origin + " line " + std::to_string(e.mark.line + 1) + ": " + e.msg};
  }
  // By ID, but the baud rate last: changing it moves the link under the other writes.
  std::stable_sort(entries.begin(), entries.end(), [](const ConfigEntry& a, const ConfigEntry& b) {
    auto rank = [](const ConfigEntry& e) { return e.value.spec().id == 5 ? 1000 : e.value.spec().id; };
    return rank(a) < rank(b);
  });
  return entries;
}

Expected<std::vector<ConfigEntry>> readConfigFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Failure{Exit::kUsage, "cannot open " + path + ": give a file `vnctl dump` wrote"};
  std::stringstream text;
  text << in.rdbuf();
  return parseConfigYaml(text.str(), path);
}

}  // namespace vn::ctl
