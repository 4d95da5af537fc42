// Test helpers for the binary output tests: a little-endian byte builder that
// writes the manual's wire types without using the code under test, random
// values for every member, and a per-field comparison that lists, from the
// manual's field sections, which members each field carries.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "vn/protocol/binary_output.h"

namespace vn::protocol::binary::testing {

static_assert(std::endian::native == std::endian::little, "the byte builder copies host bytes");

struct Bytes {
  std::vector<std::uint8_t> v;
  template <class T>
  Bytes& put(T value) {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    v.insert(v.end(), b, b + sizeof(T));
    return *this;
  }
  Bytes& u8(unsigned x) { return put(static_cast<std::uint8_t>(x)); }
  Bytes& s8(int x) { return put(static_cast<std::int8_t>(x)); }
  Bytes& u16(unsigned x) { return put(static_cast<std::uint16_t>(x)); }
  Bytes& s16(int x) { return put(static_cast<std::int16_t>(x)); }
  Bytes& u32(std::uint32_t x) { return put(x); }
  Bytes& u64(std::uint64_t x) { return put(x); }
  Bytes& f32(float x) { return put(x); }
  Bytes& f64(double x) { return put(x); }
  Bytes& f32s(std::initializer_list<float> xs) {
    for (float x : xs) f32(x);
    return *this;
  }
  Bytes& f64s(std::initializer_list<double> xs) {
    for (double x : xs) f64(x);
    return *this;
  }
};

// The manual's reference CRC (3.8.3), independent of checksum.cc.
inline std::uint16_t referenceCrc(const std::uint8_t* data, std::size_t n) {
  unsigned short crc = 0;
  for (std::size_t i = 0; i < n; ++i) {
    crc = static_cast<unsigned short>(static_cast<unsigned char>(crc >> 8) | (crc << 8));
    crc = static_cast<unsigned short>(crc ^ data[i]);
    crc = static_cast<unsigned short>(crc ^ (static_cast<unsigned char>(crc & 0xff) >> 4));
    crc = static_cast<unsigned short>(crc ^ (crc << 12));
    crc = static_cast<unsigned short>(crc ^ ((crc & 0x00ff) << 5));
  }
  return crc;
}

// Sync + `header` (group byte and field words as the manual lays them out)
// + `payload` + the reference CRC, most significant byte first.
inline std::vector<std::uint8_t> framePacket(const std::vector<std::uint8_t>& header,
                                             const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> p = {0xFA};
  p.insert(p.end(), header.begin(), header.end());
  p.insert(p.end(), payload.begin(), payload.end());
  std::uint16_t crc = referenceCrc(p.data() + 1, p.size() - 1);
  p.push_back(static_cast<std::uint8_t>(crc >> 8));
  p.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  return p;
}

template <class T>
void randomBits(T& x, std::mt19937_64& rng) {
  std::uint64_t r = rng();
  std::memcpy(static_cast<void*>(&x), &r, sizeof(T));
}
template <class M>
void randomMatrix(M& m, std::mt19937_64& rng) {
  for (Eigen::Index i = 0; i < m.size(); ++i) randomBits(m.data()[i], rng);
}

// Every member gets random bits (floats may be NaN: comparisons are bitwise).
inline void randomFill(BinaryOutput& o, std::mt19937_64& rng) {
  auto& t = o.time;
  randomBits(t.startup_ns, rng); randomBits(t.gps_ns, rng); randomBits(t.gps_tow_ns, rng);
  randomBits(t.gps_week, rng); randomBits(t.sync_in_ns, rng); randomBits(t.gps_pps_ns, rng);
  randomBits(t.utc, rng); randomBits(t.sync_in_count, rng); randomBits(t.sync_out_count, rng);
  randomBits(t.status, rng);
  auto& i = o.imu;
  randomBits(i.status, rng); randomMatrix(i.uncomp_mag, rng); randomMatrix(i.uncomp_accel, rng);
  randomMatrix(i.uncomp_gyro, rng); randomBits(i.temperature, rng); randomBits(i.pressure, rng);
  randomBits(i.delta_time, rng); randomMatrix(i.delta_theta, rng); randomMatrix(i.delta_vel, rng);
  randomMatrix(i.mag, rng); randomMatrix(i.accel, rng); randomMatrix(i.angular_rate, rng);
  auto& g = o.gnss;
  randomBits(g.utc, rng); randomBits(g.tow_ns, rng); randomBits(g.week, rng); randomBits(g.num_sats, rng);
  randomBits(g.fix, rng); randomMatrix(g.pos_lla, rng); randomMatrix(g.pos_ecef, rng);
  randomMatrix(g.vel_ned, rng); randomMatrix(g.vel_ecef, rng); randomMatrix(g.pos_u, rng);
  randomBits(g.vel_u, rng); randomBits(g.time_u, rng); randomBits(g.time_info.status, rng);
  randomBits(g.time_info.leap_seconds, rng);
  randomBits(g.dop.gdop, rng); randomBits(g.dop.pdop, rng); randomBits(g.dop.tdop, rng); randomBits(g.dop.vdop, rng);
  randomBits(g.dop.hdop, rng); randomBits(g.dop.ndop, rng); randomBits(g.dop.edop, rng);
  randomBits(g.sat_info.num_sats, rng); randomBits(g.sat_info.reserved, rng);
  for (auto& s : g.sat_info.sats) {
    randomBits(s.sys, rng); randomBits(s.sv_id, rng); randomBits(s.flags, rng); randomBits(s.cno, rng);
    randomBits(s.qi, rng); randomBits(s.el, rng); randomBits(s.az, rng);
  }
  randomBits(g.raw_meas.tow, rng); randomBits(g.raw_meas.week, rng); randomBits(g.raw_meas.num_sats, rng);
  randomBits(g.raw_meas.reserved, rng);
  for (auto& s : g.raw_meas.sats) {
    randomBits(s.sys, rng); randomBits(s.sv_id, rng); randomBits(s.freq, rng); randomBits(s.chan, rng);
    randomBits(s.slot, rng); randomBits(s.cno, rng); randomBits(s.flags, rng); randomBits(s.pr, rng);
    randomBits(s.cp, rng); randomBits(s.dp, rng);
  }
  auto& a = o.attitude;
  randomMatrix(a.ypr, rng); randomMatrix(a.quaternion.coeffs(), rng); randomMatrix(a.dcm, rng);
  randomMatrix(a.mag_ned, rng); randomMatrix(a.accel_ned, rng); randomMatrix(a.linear_accel_body, rng);
  randomMatrix(a.linear_accel_ned, rng); randomMatrix(a.ypr_u, rng); randomBits(a.heave.heave, rng);
  randomBits(a.heave.heave_rate, rng); randomBits(a.heave.delayed_heave, rng);
  auto& n = o.ins;
  randomBits(n.status, rng); randomMatrix(n.pos_lla, rng); randomMatrix(n.pos_ecef, rng);
  randomMatrix(n.vel_body, rng); randomMatrix(n.vel_ned, rng); randomMatrix(n.vel_ecef, rng);
  randomMatrix(n.mag_ecef, rng); randomMatrix(n.accel_ecef, rng); randomMatrix(n.linear_accel_ecef, rng);
  randomBits(n.pos_u, rng); randomBits(n.vel_u, rng);
}

template <class T>
bool same(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
template <class S, int R, int C>
bool same(const Eigen::Matrix<S, R, C>& a, const Eigen::Matrix<S, R, C>& b) {
  return std::memcmp(a.data(), b.data(), sizeof(S) * R * C) == 0;
}
inline bool same(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b) { return same(a.coeffs(), b.coeffs()); }

// Whether `a` and `b` agree bitwise on every member field (group, bit)
// carries.  The member lists follow the manual's field sections.
inline bool sameField(Group group, int bit, const BinaryOutput& a, const BinaryOutput& b) {
  const auto &t = a.time, &u = b.time;
  const auto &i = a.imu, &j = b.imu;
  const auto &g = a.gnss, &h = b.gnss;
  const auto &p = a.attitude, &q = b.attitude;
  const auto &n = a.ins, &m = b.ins;
  switch (group) {
    case Group::kCommon:
      switch (bit) {
        case 0: return same(t.startup_ns, u.startup_ns);
        case 1: return same(t.gps_ns, u.gps_ns);
        case 2: return same(t.sync_in_ns, u.sync_in_ns);
        case 3: return same(p.ypr, q.ypr);
        case 4: return same(p.quaternion, q.quaternion);
        case 5: return same(i.angular_rate, j.angular_rate);
        case 6: return same(n.pos_lla, m.pos_lla);
        case 7: return same(n.vel_ned, m.vel_ned);
        case 8: return same(i.accel, j.accel);
        case 9: return same(i.uncomp_accel, j.uncomp_accel) && same(i.uncomp_gyro, j.uncomp_gyro);
        case 10: return same(i.mag, j.mag) && same(i.temperature, j.temperature) && same(i.pressure, j.pressure);
        case 11:
          return same(i.delta_time, j.delta_time) && same(i.delta_theta, j.delta_theta) &&
                 same(i.delta_vel, j.delta_vel);
        case 12: return same(n.status, m.status);
        case 13: return same(t.sync_in_count, u.sync_in_count);
        case 14: return same(t.gps_pps_ns, u.gps_pps_ns);
      }
      break;
    case Group::kTime:
      switch (bit) {
        case 0: return same(t.startup_ns, u.startup_ns);
        case 1: return same(t.gps_ns, u.gps_ns);
        case 2: return same(t.gps_tow_ns, u.gps_tow_ns);
        case 3: return same(t.gps_week, u.gps_week);
        case 4: return same(t.sync_in_ns, u.sync_in_ns);
        case 5: return same(t.gps_pps_ns, u.gps_pps_ns);
        case 6: return t.utc == u.utc;
        case 7: return same(t.sync_in_count, u.sync_in_count);
        case 8: return same(t.sync_out_count, u.sync_out_count);
        case 9: return same(t.status, u.status);
      }
      break;
    case Group::kImu:
      switch (bit) {
        case 0: return same(i.status, j.status);
        case 1: return same(i.uncomp_mag, j.uncomp_mag);
        case 2: return same(i.uncomp_accel, j.uncomp_accel);
        case 3: return same(i.uncomp_gyro, j.uncomp_gyro);
        case 4: return same(i.temperature, j.temperature);
        case 5: return same(i.pressure, j.pressure);
        case 6: return same(i.delta_time, j.delta_time) && same(i.delta_theta, j.delta_theta);
        case 7: return same(i.delta_vel, j.delta_vel);
        case 8: return same(i.mag, j.mag);
        case 9: return same(i.accel, j.accel);
        case 10: return same(i.angular_rate, j.angular_rate);
      }
      break;
    case Group::kGnss:
      switch (bit) {
        case 0: return g.utc == h.utc;
        case 1: return same(g.tow_ns, h.tow_ns);
        case 2: return same(g.week, h.week);
        case 3: return same(g.num_sats, h.num_sats);
        case 4: return same(g.fix, h.fix);
        case 5: return same(g.pos_lla, h.pos_lla);
        case 6: return same(g.pos_ecef, h.pos_ecef);
        case 7: return same(g.vel_ned, h.vel_ned);
        case 8: return same(g.vel_ecef, h.vel_ecef);
        case 9: return same(g.pos_u, h.pos_u);
        case 10: return same(g.vel_u, h.vel_u);
        case 11: return same(g.time_u, h.time_u);
        case 12: return g.time_info == h.time_info;
        case 13:
          return same(g.dop.gdop, h.dop.gdop) && same(g.dop.pdop, h.dop.pdop) && same(g.dop.tdop, h.dop.tdop) &&
                 same(g.dop.vdop, h.dop.vdop) && same(g.dop.hdop, h.dop.hdop) && same(g.dop.ndop, h.dop.ndop) &&
                 same(g.dop.edop, h.dop.edop);
        case 14: {
          if (g.sat_info.num_sats != h.sat_info.num_sats || g.sat_info.reserved != h.sat_info.reserved) return false;
          for (int k = 0; k < g.sat_info.num_sats; ++k)
            if (!(g.sat_info.sats[k] == h.sat_info.sats[k])) return false;
          return true;
        }
        case 15: {
          const auto &r = g.raw_meas, &s = h.raw_meas;
          if (!same(r.tow, s.tow) || r.week != s.week || r.num_sats != s.num_sats || r.reserved != s.reserved)
            return false;
          for (int k = 0; k < r.num_sats; ++k) {
            const auto &x = r.sats[k], &y = s.sats[k];
            if (x.sys != y.sys || x.sv_id != y.sv_id || x.freq != y.freq || x.chan != y.chan || x.slot != y.slot ||
                x.cno != y.cno || x.flags != y.flags || !same(x.pr, y.pr) || !same(x.cp, y.cp) || !same(x.dp, y.dp))
              return false;
          }
          return true;
        }
      }
      break;
    case Group::kAttitude:
      switch (bit) {
        case 1: return same(p.ypr, q.ypr);
        case 2: return same(p.quaternion, q.quaternion);
        case 3: return same(p.dcm, q.dcm);
        case 4: return same(p.mag_ned, q.mag_ned);
        case 5: return same(p.accel_ned, q.accel_ned);
        case 6: return same(p.linear_accel_body, q.linear_accel_body);
        case 7: return same(p.linear_accel_ned, q.linear_accel_ned);
        case 8: return same(p.ypr_u, q.ypr_u);
        case 12:
          return same(p.heave.heave, q.heave.heave) && same(p.heave.heave_rate, q.heave.heave_rate) &&
                 same(p.heave.delayed_heave, q.heave.delayed_heave);
      }
      break;
    case Group::kIns:
      switch (bit) {
        case 0: return same(n.status, m.status);
        case 1: return same(n.pos_lla, m.pos_lla);
        case 2: return same(n.pos_ecef, m.pos_ecef);
        case 3: return same(n.vel_body, m.vel_body);
        case 4: return same(n.vel_ned, m.vel_ned);
        case 5: return same(n.vel_ecef, m.vel_ecef);
        case 6: return same(n.mag_ecef, m.mag_ecef);
        case 7: return same(n.accel_ecef, m.accel_ecef);
        case 8: return same(n.linear_accel_ecef, m.linear_accel_ecef);
        case 9: return same(n.pos_u, m.pos_u);
        case 10: return same(n.vel_u, m.vel_u);
      }
      break;
  }
  return false;
}

}  // namespace vn::protocol::binary::testing
