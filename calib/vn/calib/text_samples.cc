#include "vn/calib/text_samples.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace vn::calib {

Result<std::vector<TimedVector>> parseTimedVectors(const std::string& text, const std::string& origin) {
  std::vector<TimedVector> out;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    for (char& c : line) {
      if (c == ',' || c == '\t' || c == '\r') c = ' ';
    }
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos || line[first] == '#' || line[first] == '%') continue;
    double v[4];
    const char* p = line.c_str();
    int n = 0;
    for (; n < 5; ++n) {
      char* end = nullptr;
      const double x = std::strtod(p, &end);
      if (end == p) break;
      if (n < 4) v[n] = x;
      if (!std::isfinite(x)) {
        return Status::Error(origin + ":" + std::to_string(line_no) + ": value " + std::to_string(n + 1) +
                             " is not finite; expected `time x y z`");
      }
      p = end;
    }
    while (*p == ' ') ++p;
    if (n != 4 || *p != '\0') {
      return Status::Error(origin + ":" + std::to_string(line_no) + ": expected 4 numbers `time x y z`, got '" +
                           line.substr(first, 60) + "'");
    }
    out.push_back({v[0], Eigen::Vector3d(v[1], v[2], v[3])});
  }
  if (out.empty()) return Status::Error(origin + ": no samples (expected lines `time x y z`)");
  return out;
}

Result<std::vector<TimedVector>> readTimedVectors(const std::string& path) {
  std::ifstream f(path);
  if (!f) return Status::Error("cannot open " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return parseTimedVectors(ss.str(), path);
}

}  // namespace vn::calib
