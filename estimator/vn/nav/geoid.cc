#include "vn/nav/geoid.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>

namespace vn::nav {
namespace {

constexpr std::size_t kCells = static_cast<std::size_t>(Geoid::kRows) * Geoid::kColumns;
// EGM96 spans -106.99 m (Indian Ocean) to +85.39 m (New Guinea); anything far
// outside means the bytes are not this grid.
constexpr int kMaxAbsCm = 11000;

}  // namespace

Result<Geoid> Geoid::load(const std::string& grid_path) {
  std::ifstream in(grid_path, std::ios::binary);
  if (!in) {
    return Status::Error("cannot open EGM96 grid '" + grid_path +
                         "' (expected e.g. data/egm96/WW15MGH_721x1440_int16be_cm.bin)");
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Status::Error("cannot read EGM96 grid '" + grid_path + "'");
  Result<Geoid> geoid = parse(bytes);
  if (!geoid.ok()) return Status::Error("EGM96 grid '" + grid_path + "': " + geoid.message());
  return geoid;
}

Result<Geoid> Geoid::parse(std::string_view bytes) {
  if (bytes.size() != 2 * kCells) {
    return Status::Error("has " + std::to_string(bytes.size()) + " bytes; expected " + std::to_string(2 * kCells) +
                         " (721 x 1440 big-endian int16 centimetres)");
  }
  auto grid = std::make_shared<std::vector<std::int16_t>>(kCells);
  for (std::size_t k = 0; k < kCells; ++k) {
    const auto hi = static_cast<unsigned char>(bytes[2 * k]);
    const auto lo = static_cast<unsigned char>(bytes[2 * k + 1]);
    const auto value = static_cast<std::int16_t>(static_cast<std::uint16_t>((hi << 8) | lo));
    if (value > kMaxAbsCm || value < -kMaxAbsCm) {
      return Status::Error("value " + std::to_string(value) + " cm at row " + std::to_string(k / kColumns) +
                           " column " + std::to_string(k % kColumns) + " is outside +-" +
                           std::to_string(kMaxAbsCm / 100) + " m; EGM96 lies within -107..+86 m (wrong byte order?)");
    }
    (*grid)[k] = value;
  }
  Geoid geoid;
  geoid.grid_cm_ = std::move(grid);
  return geoid;
}

double Geoid::undulation(double lat, double lon) const {
  if (!std::isfinite(lat) || !std::isfinite(lon)) return std::numeric_limits<double>::quiet_NaN();
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  // Fractional grid coordinates: row 0 at 90 N growing southward, column 0 at 0 E growing eastward.
  double row = (90.0 - lat * kDegPerRad) / kSpacingDeg;
  row = std::clamp(row, 0.0, static_cast<double>(kRows - 1));
  double col = std::fmod(lon * kDegPerRad, 360.0);
  if (col < 0.0) col += 360.0;
  col /= kSpacingDeg;
  // The last cell row is 719 -> 720, so 90 S interpolates with weight 1 on row 720.
  const int i0 = std::min(static_cast<int>(row), kRows - 2);
  const int j0 = std::min(static_cast<int>(col), kColumns - 1);  // col < 1440 except by rounding
  const int j1 = (j0 + 1) % kColumns;  // wraps across 0 E
  const double fr = row - i0;
  const double fc = col - j0;
  const std::vector<std::int16_t>& g = *grid_cm_;
  const auto at = [&g](int i, int j) { return static_cast<double>(g[static_cast<std::size_t>(i) * kColumns + j]); };
  const double north = (1.0 - fc) * at(i0, j0) + fc * at(i0, j1);
  const double south = (1.0 - fc) * at(i0 + 1, j0) + fc * at(i0 + 1, j1);
  return ((1.0 - fr) * north + fr * south) / 100.0;
}

}  // namespace vn::nav
