#include "vn/nav/wmm.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include <GeographicLib/SphericalHarmonic1.hpp>

#include "vn/nav/wgs84.h"

namespace vn::nav {

// The coefficient vectors and the series that points into them; built once,
// never moved (SphericalHarmonic1 keeps pointers to the vectors' elements).
struct MagneticModel::Series {
  static constexpr double kReferenceRadius = 6371200.0;  // m, the WMM's "a"
  std::vector<double> g, h, dg, dh;  // GeographicLib's column-major C, S, C', S'
  GeographicLib::SphericalHarmonic1 harmonic;
};

namespace {

constexpr int kMaxDegree = 133;  // WMMHR's degree; anything above is not a WMM
constexpr double kMaxAbsCoefficient = 1e6;  // nT or nT/yr; the main field's g10 is ~3e4

// Splits a line into whitespace-separated tokens without allocating per token.
int tokenize(std::string_view line, std::string_view* out, int max_tokens) {
  int n = 0;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (n < max_tokens) out[n] = line.substr(start, i - start);
    ++n;
  }
  return n;
}

bool toDouble(std::string_view s, double& v) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(v);
}

bool toInt(std::string_view s, int& v) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size();
}

std::string quote(std::string_view line) {
  constexpr size_t kMax = 60;
  return "'" + std::string(line.substr(0, kMax)) + (line.size() > kMax ? "...'" : "'");
}

// Index of (n, m) in GeographicLib's column-major layout for maximum degree N.
int cIndex(int N, int n, int m) { return m * N - m * (m - 1) / 2 + n; }

}  // namespace

Result<MagneticModel> MagneticModel::load(const std::string& cof_path) {
  std::ifstream in(cof_path, std::ios::binary);
  if (!in) return Status::Error("cannot open WMM coefficient file '" + cof_path + "' (expected e.g. data/wmm/WMM2025.COF)");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Status::Error("cannot read WMM coefficient file '" + cof_path + "'");
  Result<MagneticModel> model = parse(text);
  if (!model.ok()) return Status::Error("WMM coefficient file '" + cof_path + "': " + model.message());
  return model;
}

Result<MagneticModel> MagneticModel::parse(std::string_view text) {
  struct Row {
    int n, m;
    double g, h, dg, dh;
  };
  std::vector<Row> rows;
  MagneticModel model;
  bool have_header = false;
  bool terminated = false;
  int line_no = 0;
  int max_n = 0;
  size_t pos = 0;
  while (pos < text.size() && !terminated) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    const std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    std::string_view tok[7];
    const int count = tokenize(line, tok, 7);
    if (count == 0) continue;
    const std::string where = "line " + std::to_string(line_no) + " " + quote(line) + ": ";
    if (!have_header) {
      // "    2025.0            WMM2025        11/13/2024"
      double epoch = 0.0;
      if (count < 2 || !toDouble(tok[0], epoch) || epoch < 1900.0 || epoch > 2200.0) {
        return Status::Error(where + "expected the header 'epoch name release-date', e.g. '2025.0 WMM2025 11/13/2024'");
      }
      model.epoch_ = epoch;
      model.name_ = std::string(tok[1]);
      have_header = true;
      continue;
    }
    if (tok[0].size() >= 4 && tok[0].find_first_not_of('9') == std::string_view::npos) {
      terminated = true;  // the two lines of 9s
      continue;
    }
    Row r{};
    if (count != 6 || !toInt(tok[0], r.n) || !toInt(tok[1], r.m) || !toDouble(tok[2], r.g) ||
        !toDouble(tok[3], r.h) || !toDouble(tok[4], r.dg) || !toDouble(tok[5], r.dh)) {
      return Status::Error(where + "expected 6 numbers 'n m g h dg dh' (degree, order, nT, nT, nT/yr, nT/yr)");
    }
    if (std::abs(r.g) > kMaxAbsCoefficient || std::abs(r.h) > kMaxAbsCoefficient ||
        std::abs(r.dg) > kMaxAbsCoefficient || std::abs(r.dh) > kMaxAbsCoefficient) {
      return Status::Error(where + "coefficients must lie within +-1e6 nT (nT/yr); the largest, g10, is ~30000 nT");
    }
    if (r.n < 1 || r.n > kMaxDegree || r.m < 0 || r.m > r.n) {
      return Status::Error(where + "degree n must be 1.." + std::to_string(kMaxDegree) + " and order m 0..n");
    }
    if (r.m == 0 && (r.h != 0.0 || r.dh != 0.0)) {
      return Status::Error(where + "h and dh must be 0 for order m = 0 (there is no sin(0 lon) term)");
    }
    max_n = std::max(max_n, r.n);
    rows.push_back(r);
  }
  if (!have_header) return Status::Error("no header line; expected 'epoch name release-date' then 'n m g h dg dh' lines");
  if (rows.empty()) return Status::Error("no coefficient lines after the header; expected 'n m g h dg dh' lines");

  const int N = max_n;
  const int c_size = (N + 1) * (N + 2) / 2;
  const int s_size = N * (N + 1) / 2;
  auto series = std::make_shared<Series>();
  series->g.assign(c_size, 0.0);
  series->dg.assign(c_size, 0.0);
  series->h.assign(s_size, 0.0);
  series->dh.assign(s_size, 0.0);
  std::vector<bool> seen(c_size, false);
  for (const Row& r : rows) {
    const int k = cIndex(N, r.n, r.m);
    if (seen[k]) {
      return Status::Error("coefficient n=" + std::to_string(r.n) + " m=" + std::to_string(r.m) +
                           " appears twice; each (n, m) must appear once");
    }
    seen[k] = true;
    series->g[k] = r.g;
    series->dg[k] = r.dg;
    if (r.m > 0) {
      series->h[k - (N + 1)] = r.h;
      series->dh[k - (N + 1)] = r.dh;
    }
  }
  for (int n = 1; n <= N; ++n) {
    for (int m = 0; m <= n; ++m) {
      if (!seen[cIndex(N, n, m)]) {
        return Status::Error("coefficient n=" + std::to_string(n) + " m=" + std::to_string(m) +
                             " is missing; a degree-" + std::to_string(N) +
                             " model needs every 1 <= n <= " + std::to_string(N) + ", 0 <= m <= n (truncated file?)");
      }
    }
  }
  try {
    series->harmonic = GeographicLib::SphericalHarmonic1(series->g, series->h, N, series->dg, series->dh, N,
                                                         Series::kReferenceRadius,
                                                         GeographicLib::SphericalHarmonic1::SCHMIDT);
  } catch (const std::exception& e) {
    return Status::Error(std::string("cannot set up the spherical-harmonic series: ") + e.what());
  }
  model.series_ = std::move(series);
  model.degree_ = N;
  return model;
}

MagneticField MagneticModel::field(double lat, double lon, double h, double decimal_year) const {
  const Eigen::Vector3d r_e = ecefFromLla({lat, lon, h});
  // The series is V / a with V the WMM potential; B = -grad V.  Working in
  // Cartesian ECEF keeps the poles regular (no 1 / cos(latitude)).
  Eigen::Vector3d grad;
  series_->harmonic(decimal_year - epoch_, r_e.x(), r_e.y(), r_e.z(), grad.x(), grad.y(), grad.z());
  const Eigen::Vector3d b_e = -Series::kReferenceRadius * grad;

  MagneticField f;
  f.ned_nT = rotationNedToEcef(lat, lon).transpose() * b_e;
  f.horizontal_nT = std::hypot(f.ned_nT.x(), f.ned_nT.y());
  f.total_nT = f.ned_nT.norm();
  f.inclination = std::atan2(f.ned_nT.z(), f.horizontal_nT);
  f.declination = std::atan2(f.ned_nT.y(), f.ned_nT.x());
  f.date_within_validity = decimal_year >= validFrom() && decimal_year <= validUntil();
  return f;
}

Status MagneticModel::checkDate(double decimal_year) const {
  if (decimal_year >= validFrom() && decimal_year <= validUntil()) return Status::Ok();
  std::ostringstream msg;
  msg.setf(std::ios::fixed);
  msg.precision(3);
  msg << "decimal year " << decimal_year << " is outside " << name_ << "'s validity window ";
  msg.precision(1);
  msg << validFrom() << "-" << validUntil() << "; the field there is an extrapolation (use the model for that epoch)";
  return Status::Error(msg.str());
}

Result<double> decimalYear(int year, int month, int day, double seconds_of_day) {
  static constexpr int kDaysBefore[12] = {0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334};
  static constexpr int kDaysIn[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  if (month < 1 || month > 12) return Status::Error("month " + std::to_string(month) + " must be 1..12");
  const int days_in_month = kDaysIn[month - 1] + (month == 2 && leap ? 1 : 0);
  if (day < 1 || day > days_in_month) {
    return Status::Error("day " + std::to_string(day) + " must be 1.." + std::to_string(days_in_month) +
                         " for month " + std::to_string(month) + " of " + std::to_string(year));
  }
  if (!(seconds_of_day >= 0.0 && seconds_of_day <= 86401.0)) {  // 86401: a leap second
    return Status::Error("seconds of day " + std::to_string(seconds_of_day) + " must be 0..86401");
  }
  const int day_of_year = kDaysBefore[month - 1] + (month > 2 && leap ? 1 : 0) + day;
  const double days_in_year = leap ? 366.0 : 365.0;
  return year + (day_of_year - 1 + seconds_of_day / 86400.0) / days_in_year;
}

}  // namespace vn::nav
