#include "vn/sim/nmea_payload.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace vn::sim {
namespace {

using protocol::binary::GnssFix;
using protocol::binary::InsMode;
using protocol::binary::TimeUtc;
using Source = nmea::DataSource;

constexpr double kKnotsPerMps = 3600.0 / 1852.0;
constexpr double kKmhPerMps = 3.6;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

double heading360(double deg) {
  double h = std::fmod(deg, 360.0);
  if (h < 0) h += 360.0;
  // Printed with 2 decimals: 359.996 would print as 360.00, outside [0, 360).
  return h >= 359.995 ? 0.0 : h;
}

nmea::UtcTime utcTime(const TimeUtc& t) {
  return {t.hour, t.minute, t.second + t.millisecond / 1000.0};
}
nmea::Date utcDate(const TimeUtc& t) {
  return {static_cast<std::uint16_t>(2000 + t.year), t.month, t.day};
}

struct Fix {
  bool valid = false;
  Eigen::Vector3d lla = Eigen::Vector3d::Zero();  // deg, deg, m
  Eigen::Vector3d vel_ned = Eigen::Vector3d::Zero();
  TimeUtc utc;
};

// GNSS-sourced: the receiver's last solution; INS-sourced: the filter's
// state, valid once it tracks.
Fix fixOf(const DeviceSnapshot& s, Source source) {
  Fix f;
  if (source == Source::kGnss) {
    f.valid = s.out.gnss.fix >= GnssFix::k2D;
    f.lla = s.out.gnss.pos_lla;
    f.vel_ned = s.out.gnss.vel_ned.cast<double>();
    f.utc = s.out.gnss.utc;
  } else {
    const InsMode mode = s.out.ins.status.mode();
    f.valid = mode == InsMode::kTracking || mode == InsMode::kAligning;
    f.lla = s.out.ins.pos_lla;
    f.vel_ned = s.out.ins.vel_ned.cast<double>();
    f.utc = s.out.time.utc;
  }
  return f;
}

double groundSpeed(const Fix& f) { return std::hypot(f.vel_ned.x(), f.vel_ned.y()); }
double course(const Fix& f) { return heading360(std::atan2(f.vel_ned.y(), f.vel_ned.x()) * kDegPerRad); }
nmea::ModeIndicator mode(const Fix& f) {
  return f.valid ? nmea::ModeIndicator::kAutonomous : nmea::ModeIndicator::kNotValid;
}
// Declination from the filter's magnetic field in NED (east of true north
// positive); nullopt without a horizontal field.
std::optional<double> declination(const DeviceSnapshot& s) {
  const auto& m = s.out.attitude.mag_ned;
  if (std::hypot(m.x(), m.y()) == 0.0f) return std::nullopt;
  return std::atan2(static_cast<double>(m.y()), static_cast<double>(m.x())) * kDegPerRad;
}
bool insTracking(const DeviceSnapshot& s) { return s.out.ins.status.mode() == InsMode::kTracking; }

template <typename S>
protocol::Result<std::size_t> format(const S& sentence, std::span<char> out) {
  return nmea::formatSentence(sentence, out);
}

}  // namespace

nmea::Rmc rmcSentence(const DeviceSnapshot& s, Source source) {
  const Fix f = fixOf(s, source);
  nmea::Rmc r;
  r.time = utcTime(f.utc);
  r.valid = f.valid;
  r.latitude_deg = f.lla.x();
  r.longitude_deg = f.lla.y();
  r.speed_knots = groundSpeed(f) * kKnotsPerMps;
  r.course_true_deg = course(f);
  r.date = utcDate(f.utc);
  if (auto d = declination(s)) r.magnetic_variation_deg = *d;
  r.mode = mode(f);
  return r;
}

nmea::Gga ggaSentence(const DeviceSnapshot& s, Source source) {
  const Fix f = fixOf(s, source);
  nmea::Gga g;
  g.time = utcTime(f.utc);
  g.latitude_deg = f.lla.x();
  g.longitude_deg = f.lla.y();
  g.quality = !f.valid ? nmea::GgaQuality::kInvalid
              : source == Source::kIns ? nmea::GgaQuality::kEstimated
              : s.out.gnss.fix == GnssFix::kSbas ? nmea::GgaQuality::kDifferential
                                                 : nmea::GgaQuality::kGps;
  g.satellites_used = std::min<std::uint8_t>(s.out.gnss.num_sats, 99);
  g.hdop = s.out.gnss.dop.hdop;
  // GGA gives mean-sea-level altitude and the geoid separation (NMEA 0183);
  // their sum is the height above the ellipsoid.
  g.altitude_msl_m = f.lla.z() - s.geoid_undulation;
  g.geoid_separation_m = s.geoid_undulation;
  g.station_id = 0;
  return g;
}

nmea::Gll gllSentence(const DeviceSnapshot& s, Source source) {
  const Fix f = fixOf(s, source);
  nmea::Gll g;
  g.latitude_deg = f.lla.x();
  g.longitude_deg = f.lla.y();
  g.time = utcTime(f.utc);
  g.status = f.valid ? nmea::GllStatus::kValid : nmea::GllStatus::kInvalid;
  g.mode = mode(f);
  return g;
}

nmea::Gsa gsaSentence(const DeviceSnapshot& s) {
  const auto& gnss = s.out.gnss;
  nmea::Gsa g;
  g.fix = gnss.fix >= GnssFix::k3D ? nmea::FixType::k3d
          : gnss.fix == GnssFix::k2D ? nmea::FixType::k2d
                                     : nmea::FixType::kNone;
  const int n = std::min<int>(gnss.sat_info.num_sats, protocol::binary::kMaxSatellites);
  for (int i = 0; i < n; ++i) {
    const auto& sat = gnss.sat_info.sats[static_cast<std::size_t>(i)];
    if ((sat.flags & protocol::binary::SatInfoElement::kUsedForNavigation) == 0) continue;
    if (sat.sv_id < 1 || sat.sv_id > 99) continue;
    if (!g.addSatellite(sat.sv_id)) break;
  }
  g.pdop = gnss.dop.pdop;
  g.hdop = gnss.dop.hdop;
  g.vdop = gnss.dop.vdop;
  g.system_id = 1;
  return g;
}

nmea::SkyView gsvSkyView(const DeviceSnapshot& s) {
  const auto& info = s.out.gnss.sat_info;
  nmea::SkyView view;
  view.signal_id = 1;
  const int n = std::min<int>(info.num_sats, protocol::binary::kMaxSatellites);
  for (int i = 0; i < n; ++i) {
    const auto& sat = info.sats[static_cast<std::size_t>(i)];
    if (sat.sv_id < 1 || sat.sv_id > 99) continue;
    nmea::SatelliteInView v;
    v.id = sat.sv_id;
    if ((sat.flags & protocol::binary::SatInfoElement::kAzimuthElevationValid) != 0 && sat.el >= 0) {
      v.elevation_deg = static_cast<std::uint8_t>(std::min<int>(sat.el, 90));
      v.azimuth_deg = static_cast<std::uint16_t>(((sat.az % 360) + 360) % 360);
    }
    if (sat.cno > 0) v.snr_dbhz = std::min<std::uint8_t>(sat.cno, 99);
    if (!view.add(v)) break;
  }
  return view;
}

nmea::Hdg hdgSentence(const DeviceSnapshot& s) {
  nmea::Hdg h;
  const double yaw = s.out.attitude.ypr.x();
  if (auto d = declination(s)) {
    h.heading_deg = heading360(yaw - *d);
    h.variation_deg = *d;
  } else {
    h.heading_deg = heading360(yaw);
  }
  h.deviation_deg = 0.0;
  return h;
}

nmea::Hdt hdtSentence(const DeviceSnapshot& s) {
  nmea::Hdt h;
  h.heading_deg = heading360(s.out.attitude.ypr.x());
  return h;
}

nmea::Ths thsSentence(const DeviceSnapshot& s) {
  nmea::Ths t;
  t.heading_deg = heading360(s.out.attitude.ypr.x());
  t.mode = insTracking(s) ? nmea::ThsMode::kAutonomous : nmea::ThsMode::kNotValid;
  return t;
}

nmea::Vtg vtgSentence(const DeviceSnapshot& s, Source source) {
  const Fix f = fixOf(s, source);
  nmea::Vtg v;
  v.course_true_deg = course(f);
  if (auto d = declination(s)) v.course_magnetic_deg = heading360(course(f) - *d);
  v.speed_knots = groundSpeed(f) * kKnotsPerMps;
  v.speed_kmh = groundSpeed(f) * kKmhPerMps;
  v.mode = mode(f);
  return v;
}

nmea::Zda zdaSentence(const DeviceSnapshot& s, Source source) {
  const TimeUtc& t = source == Source::kGnss ? s.out.gnss.utc : s.out.time.utc;
  nmea::Zda z;
  z.time = utcTime(t);
  z.date = utcDate(t);
  z.zone_hours = 0;
  z.zone_minutes = 0;
  return z;
}

nmea::Pashr pashrSentence(const DeviceSnapshot& s) {
  const auto& a = s.out.attitude;
  nmea::Pashr p;
  p.time = utcTime(s.out.time.utc);
  p.heading_deg = heading360(a.ypr.x());
  p.roll_deg = a.ypr.z();
  p.pitch_deg = a.ypr.y();
  p.heave_m = -static_cast<double>(a.heave.heave);  // the device's heave is down-positive
  p.roll_accuracy_deg = a.ypr_u.z();
  p.pitch_accuracy_deg = a.ypr_u.y();
  p.heading_accuracy_deg = a.ypr_u.x();
  p.gnss_quality = s.out.gnss.fix >= GnssFix::k2D ? 1 : 0;
  return p;
}

protocol::tss1::Tss1 tss1Sentence(const DeviceSnapshot& s) {
  const auto& a = s.out.attitude;
  protocol::tss1::Tss1 t;
  const Eigen::Vector3d lin = a.linear_accel_ned.cast<double>();
  // Clamped to the 2-hex-digit field: the sentence saturates, it is not dropped.
  t.horizontal_accel_mps2 = std::min(std::hypot(lin.x(), lin.y()), 255 * protocol::tss1::kHorizontalAccelLsb);
  t.vertical_accel_mps2 = std::clamp(-lin.z(), -20.48, 20.479);  // up-positive
  t.heave_m = -static_cast<double>(a.heave.heave);
  t.status = insTracking(s) ? protocol::tss1::StatusFlag::kFullAidedStable
                            : protocol::tss1::StatusFlag::kHeadingAidedUnstable;
  t.roll_deg = a.ypr.z();
  t.pitch_deg = a.ypr.y();
  return t;
}

protocol::Result<std::size_t> formatNmeaOutput(nmea::OutputMessage message, const DeviceSnapshot& s,
                                               std::span<char> out) {
  using M = nmea::OutputMessage;
  switch (message) {
    case M::kRmcGnss: return format(rmcSentence(s, Source::kGnss), out);
    case M::kRmcIns: return format(rmcSentence(s, Source::kIns), out);
    case M::kGgaGnss: return format(ggaSentence(s, Source::kGnss), out);
    case M::kGgaIns: return format(ggaSentence(s, Source::kIns), out);
    case M::kGllGnss: return format(gllSentence(s, Source::kGnss), out);
    case M::kGllIns: return format(gllSentence(s, Source::kIns), out);
    case M::kGsaGnss: return format(gsaSentence(s), out);
    case M::kGsvGnss: return nmea::formatSkyView(gsvSkyView(s), out);
    case M::kHdgIns: return format(hdgSentence(s), out);
    case M::kHdtIns: return format(hdtSentence(s), out);
    case M::kThsIns: return format(thsSentence(s), out);
    case M::kVtgGnss: return format(vtgSentence(s, Source::kGnss), out);
    case M::kVtgIns: return format(vtgSentence(s, Source::kIns), out);
    case M::kZdaGnss: return format(zdaSentence(s, Source::kGnss), out);
    case M::kZdaIns: return format(zdaSentence(s, Source::kIns), out);
    case M::kPashrIns: return format(pashrSentence(s), out);
    case M::kTss1Ins: return protocol::tss1::formatTss1(tss1Sentence(s), out);
  }
  return protocol::Status::Error("NMEA output message bit " + std::to_string(static_cast<int>(message)) +
                                 " is reserved; expected bits 0-16");
}

}  // namespace vn::sim
