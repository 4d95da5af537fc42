#include "vn/report/log_data.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

#include "vn/lcm_log_io.h"
#include "vn/nav/rotations.h"
#include "vn/calibration_t.hpp"
#include "vn/heave_t.hpp"
#include "vn/ins_state_t.hpp"
#include "vn/imu_t.hpp"
#include "vn/ins_t.hpp"
#include "vn/sim_truth_t.hpp"
#include "vn/status_t.hpp"

namespace vn::report {
namespace {

// An LCM message starts with its type's 64-bit fingerprint, big-endian.
int64_t fingerprint(const void* bytes, int size) {
  if (size < 8) return 0;
  const auto* p = static_cast<const uint8_t*>(bytes);
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return static_cast<int64_t>(v);
}

template <class Msg>
bool decode(const void* bytes, int size, Msg& msg) {
  return msg.decode(bytes, 0, size) >= 0;
}

NavSample fromEstimator(const vn::ins_state_t& m) {
  NavSample s;
  s.time_startup_ns = m.time_startup_ns;
  s.mode = m.ins_status & vn::ins_state_t::INS_MODE_MASK;
  s.lat_deg = m.lat_deg;
  s.lon_deg = m.lon_deg;
  s.alt_m = m.alt_m;
  for (int i = 0; i < 3; ++i) {
    s.ypr_deg[i] = m.ypr_deg[i];
    s.vel_ned_mps[i] = m.vel_ned_mps[i];
    s.att_sigma_deg[i] = m.att_sigma_deg[i];
    s.pos_sigma_ned_m[i] = m.pos_sigma_ned_m[i];
    s.vel_sigma_ned_mps[i] = m.vel_sigma_ned_mps[i];
  }
  for (int i = 0; i < 4; ++i) s.quat_xyzw[i] = m.quat_xyzw[i];
  s.has_sigma = true;
  return s;
}

// The device's solution: only packets with both attitude and position count.
bool fromDevice(const vn::ins_t& m, NavSample& s) {
  if (!m.has_pos_lla || !(m.has_ypr || m.has_quat) || !m.time.has_time_startup) return false;
  s.time_startup_ns = m.time.time_startup_ns;
  s.mode = m.has_ins_status ? (m.ins_status & vn::ins_t::INS_MODE_MASK) : 0;
  s.lat_deg = m.lat_deg;
  s.lon_deg = m.lon_deg;
  s.alt_m = m.alt_m;
  for (int i = 0; i < 3; ++i) {
    s.ypr_deg[i] = m.ypr_deg[i];
    s.vel_ned_mps[i] = m.has_vel_ned ? m.vel_ned_mps[i] : 0.0;
    s.att_sigma_deg[i] = m.has_ypr_u ? m.ypr_u_deg[i] : 0.0;
    s.pos_sigma_ned_m[i] = m.has_pos_u ? m.pos_u_m : 0.0;
    s.vel_sigma_ned_mps[i] = m.has_vel_u ? m.vel_u_mps : 0.0;
  }
  // The report compares both forms; a packet with one of them gets the other.
  if (m.has_quat) {
    for (int i = 0; i < 4; ++i) s.quat_xyzw[i] = m.quat_xyzw[i];
    if (!m.has_ypr) {
      const Eigen::Quaterniond q(m.quat_xyzw[3], m.quat_xyzw[0], m.quat_xyzw[1], m.quat_xyzw[2]);
      const Eigen::Vector3d ypr = nav::yprToDegrees(nav::yprFromQuaternion(q.normalized()));
      for (int i = 0; i < 3; ++i) s.ypr_deg[i] = ypr[i];
    }
  } else {
    const Eigen::Vector4d xyzw =
        nav::xyzwFromQuaternion(nav::quaternionFromYpr(nav::yprFromDegrees({s.ypr_deg[0], s.ypr_deg[1], s.ypr_deg[2]})));
    for (int i = 0; i < 4; ++i) s.quat_xyzw[i] = xyzw[i];
  }
  s.has_sigma = m.has_ypr_u && m.has_pos_u && m.has_vel_u;
  return true;
}

TruthSample fromTruth(const vn::sim_truth_t& m) {
  TruthSample s;
  s.time_startup_ns = m.time_startup_ns;
  s.lat_deg = m.lat_deg;
  s.lon_deg = m.lon_deg;
  s.alt_m = m.alt_m;
  for (int i = 0; i < 3; ++i) {
    s.ypr_deg[i] = m.ypr_deg[i];
    s.vel_ned_mps[i] = m.vel_ned_mps[i];
  }
  for (int i = 0; i < 4; ++i) s.quat_xyzw[i] = m.quat_xyzw[i];
  s.heave_m = m.heave_m;
  return s;
}

bool endsWith(const std::string& s, const char* suffix) {
  const size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

}  // namespace

void addMessage(LogData& data, const void* bytes, int size) {
  ++data.events;
  const int64_t hash = fingerprint(bytes, size);
  bool used = false;
  if (hash == vn::ins_state_t::getHash()) {
    vn::ins_state_t m;
    if ((used = decode(bytes, size, m))) data.estimator.push_back(fromEstimator(m));
  } else if (hash == vn::ins_t::getHash()) {
    vn::ins_t m;
    NavSample s;
    if ((used = decode(bytes, size, m) && fromDevice(m, s))) data.device.push_back(s);
  } else if (hash == vn::sim_truth_t::getHash()) {
    vn::sim_truth_t m;
    if ((used = decode(bytes, size, m))) data.truth.push_back(fromTruth(m));
  } else if (hash == vn::heave_t::getHash()) {
    vn::heave_t m;
    if ((used = decode(bytes, size, m))) {
      HeaveSample s;
      s.time_startup_ns = m.time_startup_ns;
      s.valid = m.valid;
      s.heave_m = m.heave_m;
      s.heave_rate_mps = m.heave_rate_mps;
      s.has_delayed = m.has_delayed;
      s.delayed_heave_m = m.delayed_heave_m;
      s.delayed_time_startup_ns = m.delayed_time_startup_ns;
      data.heave.push_back(s);
    }
  } else if (hash == vn::status_t::getHash()) {
    vn::status_t m;
    if ((used = decode(bytes, size, m))) {
      StatusSample s;
      s.utime = m.utime;
      s.link_state = m.link_state;
      s.bytes_received = m.bytes_received;
      s.crc_failures = m.crc_failures;
      s.checksum_failures = m.checksum_failures;
      s.resyncs = m.resyncs;
      s.reconnects = m.reconnects;
      s.device_errors = m.device_errors;
      s.packets_unexpected = m.packets_unexpected;
      s.packets_implausible = m.packets_implausible;
      s.packets_unframed = m.packets_unframed;
      s.packets_undecodable = m.packets_undecodable;
      for (int i = 0; i < m.n_rates && i < static_cast<int>(m.rate_names.size()); ++i)
        if (endsWith(m.rate_names[i], "IMU")) s.imu_rate_hz = m.rates_hz[i];
      s.last_error = m.last_error;
      data.status.push_back(std::move(s));
    }
  } else if (hash == vn::calibration_t::getHash()) {
    vn::calibration_t m;
    if ((used = decode(bytes, size, m))) {
      CalibrationSample s;
      s.kind = m.kind;
      s.register_id = m.register_id;
      for (int r = 0; r < 3; ++r) {
        s.b[r] = m.b[r];
        for (int c = 0; c < 3; ++c) s.c[r][c] = m.c[r][c];
      }
      s.n_samples = m.n_samples;
      s.reference_norm = m.reference_norm;
      s.residual_rms_before = m.residual_rms_before;
      s.residual_rms_after = m.residual_rms_after;
      s.coverage = m.coverage;
      s.verdict = m.verdict;
      s.reason = m.reason;
      data.calibration.push_back(std::move(s));
    }
  } else if (hash == vn::imu_t::getHash()) {
    vn::imu_t m;
    if (decode(bytes, size, m) && m.has_mag && m.time.has_time_startup) {
      used = true;
      MagSample s;
      s.time_startup_ns = m.time.time_startup_ns;
      s.utime = m.utime;
      s.norm_gauss = std::sqrt(double(m.mag_gauss[0]) * m.mag_gauss[0] + double(m.mag_gauss[1]) * m.mag_gauss[1] +
                               double(m.mag_gauss[2]) * m.mag_gauss[2]);
      s.calibrations_before = static_cast<int>(data.calibration.size());
      data.mag.push_back(s);
    }
  }
  if (!used) ++data.undecoded;
}

Result<LogData> readLog(const std::string& path) {
  // The project's one log reader (vn/lcm_log_io.h), which reads what
  // lcm::LogFile reads and says why a file cannot be opened.
  auto log = vn::lcmlog::LcmLogReader::open(path);
  if (!log) return Status::Error("cannot open the LCM log '" + path + "': " + log.message());
  LogData data;
  while (const vn::lcmlog::LcmLogEvent* event = (*log)->next())
    addMessage(data, event->data, event->datalen);
  if ((*log)->failed()) return Status::Error("'" + path + "': reading the LCM log failed");
  if (data.events == 0)
    return Status::Error("'" + path + "' holds no LCM events; record with lcm-logger while the stack runs");
  return data;
}

}  // namespace vn::report
