// Reads the .lcm definitions in lcmtypes/ so tests can check documents and
// generated code against the sources without trusting either.  Handles the
// subset of the LCM grammar vnstack uses: one struct per file, members
// `type name[dim]...;`, constants `const type A = 1, B = 2;`, // and /* */
// comments.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace vn::test {

struct LcmMember {
  std::string type;                 // "float", "vn.device_time_t", "device_time_t", ...
  std::string name;
  std::vector<std::string> dims;    // "3", or the name of the count member
};

struct LcmStruct {
  std::string package;
  std::string name;
  std::vector<LcmMember> members;
  std::map<std::string, std::string> constants;       // name -> value text
  std::map<std::string, std::string> constant_types;  // name -> "int8_t", ...

  const LcmMember* member(const std::string& member_name) const {
    for (const LcmMember& m : members)
      if (m.name == member_name) return &m;
    return nullptr;
  }
};

inline std::string lcmDir() { return std::string(VN_SOURCE_DIR) + "/lcmtypes"; }

inline std::string stripComments(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 2, "//") == 0) {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (text.compare(i, 2, "/*") == 0) {
      std::size_t end = text.find("*/", i + 2);
      i = end == std::string::npos ? text.size() : end + 2;
    } else {
      out += text[i++];
    }
  }
  return out;
}

inline std::string trim(const std::string& s) {
  std::size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  std::size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// Parses one .lcm file; an empty name in the result means it did not parse.
inline LcmStruct parseLcmFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = stripComments(buffer.str());

  LcmStruct result;
  std::size_t pkg = text.find("package");
  std::size_t pkg_end = text.find(';', pkg);
  if (pkg == std::string::npos || pkg_end == std::string::npos) return result;
  result.package = trim(text.substr(pkg + 7, pkg_end - pkg - 7));

  std::size_t st = text.find("struct", pkg_end);
  std::size_t open = text.find('{', st);
  std::size_t close = text.rfind('}');
  if (st == std::string::npos || open == std::string::npos || close == std::string::npos || close < open)
    return result;
  std::string name = trim(text.substr(st + 6, open - st - 6));

  std::stringstream body(text.substr(open + 1, close - open - 1));
  std::string statement;
  while (std::getline(body, statement, ';')) {
    statement = trim(statement);
    if (statement.empty()) continue;
    if (statement.rfind("const", 0) == 0) {
      // const TYPE A = 1, B = 2
      std::stringstream ss(statement.substr(5));
      std::string type;
      ss >> type;
      std::string rest;
      std::getline(ss, rest);
      std::stringstream items(rest);
      std::string item;
      while (std::getline(items, item, ',')) {
        std::size_t eq = item.find('=');
        if (eq == std::string::npos) return LcmStruct{};
        result.constants[trim(item.substr(0, eq))] = trim(item.substr(eq + 1));
        result.constant_types[trim(item.substr(0, eq))] = type;
      }
      continue;
    }
    std::stringstream ss(statement);
    LcmMember m;
    std::string decl;
    ss >> m.type;
    std::getline(ss, decl);
    decl = trim(decl);
    std::size_t bracket = decl.find('[');
    m.name = trim(decl.substr(0, bracket));
    while (bracket != std::string::npos) {
      std::size_t end = decl.find(']', bracket);
      if (end == std::string::npos) return LcmStruct{};
      m.dims.push_back(trim(decl.substr(bracket + 1, end - bracket - 1)));
      bracket = decl.find('[', end);
    }
    if (m.type.empty() || m.name.empty()) return LcmStruct{};
    result.members.push_back(m);
  }
  result.name = name;
  return result;
}

// Every struct in lcmtypes/, by name.
inline std::map<std::string, LcmStruct> parseAllLcm() {
  std::map<std::string, LcmStruct> all;
  for (const auto& entry : std::filesystem::directory_iterator(lcmDir())) {
    if (entry.path().extension() != ".lcm") continue;
    LcmStruct s = parseLcmFile(entry.path());
    all[s.name.empty() ? "<unparsed " + entry.path().filename().string() + ">" : s.name] = s;
  }
  return all;
}

}  // namespace vn::test
