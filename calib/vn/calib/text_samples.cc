#include "vn/calib/text_samples.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace vn::calib {
namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Parses one number at `pos` (after skipping blanks); false when there is none.
bool nextNumber(std::string_view line, std::size_t& pos, double& out) {
  while (pos < line.size() && isSpace(line[pos])) ++pos;
  if (pos >= line.size()) return false;
  std::size_t begin = pos;
  if (line[begin] == '+') ++begin;  // from_chars refuses a leading '+', text files may have one
  const char* first = line.data() + begin;
  const char* last = line.data() + line.size();
  auto [ptr, ec] = std::from_chars(first, last, out);
  if (ec != std::errc() || ptr == first) return false;
  pos = static_cast<std::size_t>(ptr - line.data());
  return pos >= line.size() || isSpace(line[pos]);  // "1.0abc" is not a number
}

std::string excerpt(std::string_view line) {
  constexpr std::size_t kMax = 60;
  std::string s(line.substr(0, kMax));
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return line.size() > kMax ? s + "..." : s;
}

}  // namespace

Result<Vector3Series> parseTextSamples(std::string_view text, const std::string& origin) {
  Vector3Series series;
  // A sample line is about 60 characters in the imu_tk files; reserving from
  // that avoids regrowing the vectors many times for large recordings.
  series.reserve(text.size() / 48 + 1);
  std::size_t line_no = 0;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(begin, end - begin);
    begin = end + 1;
    ++line_no;
    std::size_t pos = 0;
    while (pos < line.size() && isSpace(line[pos])) ++pos;
    if (pos == line.size() || line[pos] == '#' || line[pos] == '%') continue;
    double v[4];
    for (int i = 0; i < 4; ++i) {
      if (!nextNumber(line, pos, v[i]) || !std::isfinite(v[i])) {
        return Status::Error(origin + ":" + std::to_string(line_no) + ": expected 4 finite numbers 'time x y z', got '" +
                             excerpt(line) + "'");
      }
    }
    while (pos < line.size() && isSpace(line[pos])) ++pos;
    if (pos != line.size()) {
      return Status::Error(origin + ":" + std::to_string(line_no) + ": more than 4 columns in '" + excerpt(line) +
                           "'; expected 'time x y z'");
    }
    if (!series.empty() && v[0] < series.time.back()) {
      return Status::Error(origin + ":" + std::to_string(line_no) + ": time " + std::to_string(v[0]) +
                           " s is earlier than the line before (" + std::to_string(series.time.back()) +
                           " s); samples must be in time order");
    }
    series.push_back(v[0], Eigen::Vector3d(v[1], v[2], v[3]));
  }
  if (series.empty()) {
    return Status::Error(origin + ": no samples; expected lines of 'time x y z'");
  }
  return series;
}

Result<Vector3Series> readTextSamples(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Status::Error("cannot open sample file " + path);
  std::string text;
  f.seekg(0, std::ios::end);
  const std::streamoff size = f.tellg();
  if (size > 0) {
    text.resize(static_cast<std::size_t>(size));
    f.seekg(0, std::ios::beg);
    f.read(text.data(), size);
    if (!f) return Status::Error("reading " + path + " failed");
  }
  return parseTextSamples(text, path);
}

}  // namespace vn::calib
