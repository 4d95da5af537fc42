// The EGM96 geoid: its height N above the WGS-84 ellipsoid, for converting
// between ellipsoidal height (GNSS, ECEF) and mean-sea-level altitude (NMEA GGA,
// barometers, maps): h_msl = h_ellipsoid - N.
//
// Bilinear interpolation on NGA's 15' WW15MGH grid (data/egm96/
// WW15MGH_721x1440_int16be_cm.bin): 721 rows from 90 N to 90 S, 1440 columns
// from 0 E eastward, big-endian int16 centimetres.  Interpolation error against
// the full spherical-harmonic EGM96 is a few cm in mountains, mm elsewhere.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "vn/nav/status.h"

namespace vn::nav {

class Geoid {
 public:
  static constexpr int kRows = 721;
  static constexpr int kColumns = 1440;
  static constexpr double kSpacingDeg = 0.25;

  // Fails when the file is missing, has the wrong size, or holds values no
  // EGM96 undulation can have (wrong byte order, wrong file).
  static Result<Geoid> load(const std::string& grid_path);
  // The same from the file's bytes.
  static Result<Geoid> parse(std::string_view bytes);

  // N (m) at geodetic latitude lat and longitude lon (rad); any finite
  // longitude, latitude clamped to [-pi/2, pi/2].  NaN for non-finite input.
  double undulation(double lat, double lon) const;

  double mslFromEllipsoidHeight(double h_ellipsoid, double lat, double lon) const {
    return h_ellipsoid - undulation(lat, lon);
  }
  double ellipsoidHeightFromMsl(double h_msl, double lat, double lon) const {
    return h_msl + undulation(lat, lon);
  }

 private:
  Geoid() = default;
  std::shared_ptr<const std::vector<std::int16_t>> grid_cm_;  // row-major, host order
};

}  // namespace vn::nav
