// The World Magnetic Model: the main geomagnetic field as a degree-12
// spherical-harmonic series with linear secular variation, read from NOAA's
// .COF coefficient file (data/wmm/WMM2025.COF).
//
//   MagneticModel model = *MagneticModel::load(dir + "/wmm/WMM2025.COF");
//   MagneticField b = model.field(lat, lon, h, 2026.5);   // b.ned_nT ...
//
// Synthesis follows the WMM technical report: the potential is evaluated with
// Schmidt semi-normalised Legendre functions in geocentric spherical
// coordinates (reference radius 6371.2 km) and the field is rotated into the
// geodetic NED frame at the given WGS-84 position.  The model has no crustal or
// external fields; expect local departures of hundreds of nT.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "vn/nav/status.h"

namespace vn::nav {

struct MagneticField {
  Eigen::Vector3d ned_nT = Eigen::Vector3d::Zero();  // X north, Y east, Z down (nT)
  double horizontal_nT = 0.0;  // H
  double total_nT = 0.0;       // F
  double inclination = 0.0;    // I, rad, positive when the field points below the horizon
  double declination = 0.0;    // D, rad, positive east of true north
  // False when the date is outside the model's validity window: the values are
  // then an extrapolation.  See MagneticModel::checkDate for the message.
  bool date_within_validity = false;
};

class MagneticModel {
 public:
  // Reads a NOAA .COF file.  Fails, saying which line and what was expected,
  // when the file is missing, unreadable, truncated or malformed.
  static Result<MagneticModel> load(const std::string& cof_path);
  // The same from the text of a .COF file.
  static Result<MagneticModel> parse(std::string_view cof_text);

  // The field at geodetic latitude lat, longitude lon (rad), height h above the
  // WGS-84 ellipsoid (m), at decimal_year (e.g. 2025.5 = early July 2025).
  // Allocation-free; 1-2 microseconds (tests/bench/wmm_bench.cc).
  MagneticField field(double lat, double lon, double h, double decimal_year) const;

  // Ok inside [validFrom(), validUntil()], else an error naming the window.
  Status checkDate(double decimal_year) const;

  double epoch() const { return epoch_; }
  double validFrom() const { return epoch_; }
  double validUntil() const { return epoch_ + kValidityYears; }
  const std::string& name() const { return name_; }
  int degree() const { return degree_; }

 private:
  static constexpr double kValidityYears = 5.0;  // every WMM is issued for five years
  struct Series;
  MagneticModel() = default;

  std::shared_ptr<const Series> series_;  // immutable, shared by copies
  double epoch_ = 0.0;
  std::string name_;
  int degree_ = 0;
};

// Decimal year as the WMM uses it: year + (day of year - 1 + seconds / 86400) / days in year.
// Fails for a month or day that does not exist.
Result<double> decimalYear(int year, int month, int day, double seconds_of_day = 0.0);

}  // namespace vn::nav
