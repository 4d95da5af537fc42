// The "Binary output field map" table of docs/channels.md, read as rows:
// the documentation is the contract that both the message definitions
// (tests/lcmtypes) and vn-driver's message builder (tests/driver) are
// checked against, so one reader serves both.
#pragma once

#include <cctype>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace vn::test {

struct ChannelMapRow {
  int line = 0;                       // in docs/channels.md
  int group = 0;                      // 1..6, the manual's numbering
  std::string group_label;            // "Common", ... (after the number)
  int bit = -1;
  std::string field;
  std::string message;
  std::vector<std::string> members;
  std::vector<std::string> presence;  // has_* flags, or {"message"}
};

inline std::string trimCell(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(" \t") - begin + 1);
}

inline std::string unquoteCell(std::string s) {
  s = trimCell(s);
  if (s.size() >= 2 && s.front() == '`' && s.back() == '`') s = s.substr(1, s.size() - 2);
  return s;
}

inline std::vector<std::string> splitCellList(const std::string& cell) {
  std::vector<std::string> out;
  std::stringstream ss(cell);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(unquoteCell(item));
  return out;
}

inline std::vector<ChannelMapRow> readChannelMap(const std::string& path) {
  std::ifstream in(path);
  std::vector<ChannelMapRow> rows;
  std::string line;
  bool in_section = false;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## Binary output field map";
    if (!in_section || line.rfind("| ", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    std::string cell;
    while (std::getline(ss, cell, '|')) cells.push_back(trimCell(cell));
    if (cells.size() < 6 || cells[0].empty() || !std::isdigit(static_cast<unsigned char>(cells[0][0]))) continue;
    ChannelMapRow r;
    r.line = n;
    std::size_t space = cells[0].find(' ');
    r.group = std::stoi(cells[0].substr(0, space));
    r.group_label = space == std::string::npos ? "" : cells[0].substr(space + 1);
    r.bit = std::stoi(cells[1]);
    r.field = cells[2];
    r.message = unquoteCell(cells[3]);
    r.members = splitCellList(cells[4]);
    r.presence = splitCellList(cells[5]);
    rows.push_back(r);
  }
  return rows;
}

// The "Derived members" table of docs/channels.md: members vn-driver
// computes rather than copies from a field (message, members, presence).
inline std::vector<ChannelMapRow> readDerivedMembers(const std::string& path) {
  std::ifstream in(path);
  std::vector<ChannelMapRow> rows;
  std::string line;
  bool in_section = false;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## Derived members";
    if (!in_section || line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    std::string cell;
    while (std::getline(ss, cell, '|')) cells.push_back(trimCell(cell));
    if (cells.size() < 4) continue;
    ChannelMapRow r;
    r.line = n;
    r.message = unquoteCell(cells[0]);
    r.members = splitCellList(cells[1]);
    r.presence = splitCellList(cells[2]);
    r.field = cells[3];
    rows.push_back(r);
  }
  return rows;
}

}  // namespace vn::test
