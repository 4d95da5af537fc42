// Fills every member of every vnstack LCM type with distinct non-zero values
// and reads them back as text, for the round-trip tests.  Each type's member
// list is written once here and used for both.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "lcm_source.h"
#include "vn/calibration_t.hpp"
#include "vn/device_time_t.hpp"
#include "vn/gnss_raw_sat_t.hpp"
#include "vn/gnss_raw_t.hpp"
#include "vn/gnss_sat_info_t.hpp"
#include "vn/gnss_sat_t.hpp"
#include "vn/gnss_t.hpp"
#include "vn/heave_t.hpp"
#include "vn/imu_t.hpp"
#include "vn/ins_state_t.hpp"
#include "vn/ins_t.hpp"
#include "vn/reg_reply_t.hpp"
#include "vn/reg_request_t.hpp"
#include "vn/sim_truth_t.hpp"
#include "vn/status_t.hpp"
#include "vn/timing_t.hpp"
#include "vn/utc_time_t.hpp"

namespace vn::test {

// Each type's member list, written once and used both to fill a message and
// to read it back.  F: a member; S: a variable-length array and its count.
#define F(field) v(#field, m.field)
#define S(field, count) v.sequence(#field, m.field, m.count)

template <class V> void visit(vn::utc_time_t& m, V& v);
template <class V> void visit(vn::device_time_t& m, V& v);
template <class V> void visit(vn::timing_t& m, V& v);
template <class V> void visit(vn::imu_t& m, V& v);
template <class V> void visit(vn::gnss_t& m, V& v);
template <class V> void visit(vn::gnss_sat_t& m, V& v);
template <class V> void visit(vn::gnss_sat_info_t& m, V& v);
template <class V> void visit(vn::gnss_raw_sat_t& m, V& v);
template <class V> void visit(vn::gnss_raw_t& m, V& v);
template <class V> void visit(vn::ins_t& m, V& v);
template <class V> void visit(vn::status_t& m, V& v);
template <class V> void visit(vn::reg_request_t& m, V& v);
template <class V> void visit(vn::reg_reply_t& m, V& v);
template <class V> void visit(vn::ins_state_t& m, V& v);
template <class V> void visit(vn::heave_t& m, V& v);
template <class V> void visit(vn::calibration_t& m, V& v);
template <class V> void visit(vn::sim_truth_t& m, V& v);

template <class V> void visit(vn::utc_time_t& m, V& v) {
  F(year); F(month); F(day); F(hour); F(minute); F(second); F(millisecond);
}
template <class V> void visit(vn::device_time_t& m, V& v) {
  F(binary_output);
  F(has_time_startup); F(time_startup_ns); F(has_time_gps); F(time_gps_ns); F(has_gps_tow); F(gps_tow_ns);
  F(has_gps_week); F(gps_week); F(has_time_sync_in); F(time_sync_in_ns); F(has_time_pps); F(time_pps_ns);
  F(has_time_utc); F(time_utc); F(has_sync_in_count); F(sync_in_count); F(has_sync_out_count);
  F(sync_out_count); F(has_time_status); F(time_status); F(has_host_time); F(host_time_us);
}
template <class V> void visit(vn::timing_t& m, V& v) { F(utime); F(time); }
template <class V> void visit(vn::imu_t& m, V& v) {
  F(utime); F(time); F(has_imu_status); F(imu_status); F(has_uncomp_mag); F(uncomp_mag_gauss);
  F(has_uncomp_accel); F(uncomp_accel_mps2); F(has_uncomp_gyro); F(uncomp_gyro_radps); F(has_temp); F(temp_c);
  F(has_pres); F(pres_kpa); F(has_delta_time); F(delta_time_s); F(has_delta_theta); F(delta_theta_deg);
  F(has_delta_vel); F(delta_vel_mps); F(delta_frame); F(has_mag); F(mag_gauss); F(has_accel); F(accel_mps2);
  F(has_angular_rate); F(angular_rate_radps);
}
template <class V> void visit(vn::gnss_t& m, V& v) {
  F(utime); F(time); F(has_utc); F(utc); F(has_tow); F(tow_ns); F(has_week); F(week); F(has_num_sats);
  F(num_sats); F(has_fix); F(fix); F(has_pos_lla); F(lat_deg); F(lon_deg); F(alt_m); F(has_pos_ecef);
  F(pos_ecef_m); F(has_vel_ned); F(vel_ned_mps); F(has_vel_ecef); F(vel_ecef_mps); F(has_pos_u);
  F(pos_u_ned_m); F(has_vel_u); F(vel_u_mps); F(has_time_u); F(time_u_s); F(has_time_info);
  F(time_info_status); F(leap_seconds); F(has_dop); F(gdop); F(pdop); F(tdop); F(vdop); F(hdop); F(ndop);
  F(edop);
}
template <class V> void visit(vn::gnss_sat_t& m, V& v) {
  F(sys); F(sv_id); F(flags); F(cno_dbhz); F(quality); F(elevation_deg); F(azimuth_deg);
}
template <class V> void visit(vn::gnss_sat_info_t& m, V& v) { F(utime); F(time); F(num_sats); S(sats, num_sats); }
template <class V> void visit(vn::gnss_raw_sat_t& m, V& v) {
  F(sys); F(sv_id); F(freq); F(chan); F(slot); F(cno_dbhz); F(flags); F(pseudorange_m);
  F(carrier_phase_cycles); F(doppler_hz);
}
template <class V> void visit(vn::gnss_raw_t& m, V& v) {
  F(utime); F(time); F(tow_s); F(week); F(num_sats); S(sats, num_sats);
}
template <class V> void visit(vn::ins_t& m, V& v) {
  F(utime); F(time); F(has_ins_status); F(ins_status); F(has_ypr); F(ypr_deg); F(has_quat); F(quat_xyzw);
  F(has_dcm); F(dcm_ned_to_body); F(has_mag_ned); F(mag_ned_gauss); F(has_accel_ned); F(accel_ned_mps2);
  F(has_linear_accel_body); F(linear_accel_body_mps2); F(has_linear_accel_ned); F(linear_accel_ned_mps2);
  F(has_ypr_u); F(ypr_u_deg); F(has_heave); F(heave_m); F(heave_rate_mps); F(delayed_heave_m);
  F(has_pos_lla); F(lat_deg); F(lon_deg); F(alt_m); F(has_pos_ecef); F(pos_ecef_m); F(has_vel_body);
  F(vel_body_mps); F(has_vel_ned); F(vel_ned_mps); F(has_vel_ecef); F(vel_ecef_mps); F(has_mag_ecef);
  F(mag_ecef_gauss); F(has_accel_ecef); F(accel_ecef_mps2); F(has_linear_accel_ecef);
  F(linear_accel_ecef_mps2); F(has_pos_u); F(pos_u_m); F(has_vel_u); F(vel_u_mps);
}
template <class V> void visit(vn::status_t& m, V& v) {
  F(utime); F(has_device_time); F(time_startup_ns); F(last_packet_utime); F(channel_prefix); F(port); F(baud);
  F(link_state); F(model); F(hardware_revision); F(serial_number); F(firmware); F(bytes_received);
  F(bytes_discarded); F(packets_binary); F(packets_ascii); F(crc_failures); F(checksum_failures); F(resyncs);
  F(reconnects); F(publish_failures); F(device_errors); F(last_device_error_code); F(last_device_error_name);
  F(requests_handled); F(requests_failed); F(n_rates); S(rate_names, n_rates); S(rates_hz, n_rates);
  F(last_error); F(last_error_utime); F(packets_unexpected); F(packets_implausible); F(packets_unframed);
  F(packets_undecodable);
}
template <class V> void visit(vn::reg_request_t& m, V& v) {
  F(utime); F(request_id); F(client); F(op); F(register_id); F(n_values); S(values, n_values); F(raw_command);
  F(timeout_ms);
}
template <class V> void visit(vn::reg_reply_t& m, V& v) {
  F(utime); F(request_id); F(op); F(register_id); F(sent_utime); F(ok); F(result); F(error_code);
  F(error_name); F(n_values); S(values, n_values); S(field_names, n_values); F(response); F(message);
}
template <class V> void visit(vn::ins_state_t& m, V& v) {
  F(utime); F(time_startup_ns); F(has_time_gps); F(time_gps_ns); F(ins_status); F(quat_xyzw); F(ypr_deg);
  F(dcm_ned_to_body); F(lat_deg); F(lon_deg); F(alt_m); F(pos_ecef_m); F(vel_ned_mps); F(vel_body_mps);
  F(vel_ecef_mps); F(accel_body_mps2); F(accel_ned_mps2); F(linear_accel_body_mps2); F(linear_accel_ned_mps2);
  F(angular_rate_radps); F(gyro_bias_radps); F(accel_bias_mps2); F(baro_bias_m); F(att_sigma_deg);
  F(pos_sigma_ned_m); F(vel_sigma_ned_mps);
}
template <class V> void visit(vn::heave_t& m, V& v) {
  F(utime); F(time_startup_ns); F(has_time_gps); F(time_gps_ns); F(valid); F(heave_m); F(heave_rate_mps);
  F(wave_period_s); F(has_delayed); F(delayed_heave_m); F(delayed_time_startup_ns); F(delayed_time_gps_ns);
}
template <class V> void visit(vn::calibration_t& m, V& v) {
  F(utime); F(first_time_startup_ns); F(last_time_startup_ns); F(source); F(kind); F(register_id); F(c); F(b);
  F(reference_norm); F(n_samples); F(residual_rms_before); F(residual_rms_after); F(residual_max_before);
  F(residual_max_after); F(coverage); F(condition_number); F(verdict); F(reason);
}
template <class V> void visit(vn::sim_truth_t& m, V& v) {
  F(utime); F(scenario_time_s); F(time_startup_ns); F(time_gps_ns); F(scenario); F(lat_deg); F(lon_deg);
  F(alt_m); F(quat_xyzw); F(ypr_deg); F(vel_ned_mps); F(accel_ned_mps2); F(specific_force_body_mps2);
  F(angular_rate_radps); F(mag_body_gauss); F(heave_m); F(heave_rate_mps); F(gyro_bias_radps); F(gyro_gain);
  F(gyro_noise_radps); F(accel_bias_mps2); F(accel_gain); F(accel_noise_mps2); F(mag_hard_iron_gauss);
  F(mag_soft_iron); F(mag_noise_gauss); F(pres_bias_kpa);
}
#undef F
#undef S

template <class T, class V>
concept Visitable = requires(T& t, V& v) { visit(t, v); };

// Walks a message; Derived decides what to do with each scalar.
template <class Derived>
struct Walker {
  int depth = 0;
  std::vector<std::string> path;
  std::set<std::string> top_level;  // member names seen at depth 0

  std::string where() const {
    std::string s;
    for (const std::string& p : path) s += (s.empty() || p[0] == '[' ? "" : ".") + p;
    return s;
  }

  template <class T>
  void operator()(const std::string& name, T& x) {
    if (depth == 0) top_level.insert(name);
    path.push_back(name);
    ++depth;
    member(x);
    --depth;
    path.pop_back();
  }

  template <class T>
  void member(T& x) {
    if constexpr (std::is_array_v<T>) {
      for (std::size_t i = 0; i < std::extent_v<T>; ++i) (*this)("[" + std::to_string(i) + "]", x[i]);
    } else if constexpr (Visitable<T, Derived>) {
      visit(x, static_cast<Derived&>(*this));
    } else {
      static_cast<Derived&>(*this).scalar(x);
    }
  }

  template <class T, class Count>
  void sequence(const std::string& name, std::vector<T>& items, Count& count) {
    static_cast<Derived&>(*this).prepare(items, count);
    if (depth == 0) top_level.insert(name);
    for (std::size_t i = 0; i < items.size(); ++i) {
      path.push_back(name);
      ++depth;
      (*this)("[" + std::to_string(i) + "]", items[i]);
      --depth;
      path.pop_back();
    }
  }
};

// Gives every scalar a distinct non-zero value that uses its type's range
// (an int64 above 2^32, an int16 above 2^8, ...), so a member decoded into
// the wrong slot or with the wrong width cannot compare equal.
// Member names declared `boolean` in any .lcm source.
inline const std::set<std::string>& booleanNames() {
  static const std::set<std::string> names = [] {
    std::set<std::string> out;
    for (const auto& [type, s] : parseAllLcm())
      for (const LcmMember& m : s.members)
        if (m.type == "boolean") out.insert(m.name);
    return out;
  }();
  return names;
}

struct Filler : Walker<Filler> {
  int k = 0;
  static constexpr int kElements = 3;

  int next() { return ++k; }
  int sign() const { return k % 2 ? 1 : -1; }
  // LCM booleans are int8_t in C++ but only 0 and 1 survive other languages
  // (Java decodes any non-zero as true and writes 1), so they get 1.
  void scalar(std::int8_t& x) {
    next();
    x = booleanNames().count(path.back()) ? std::int8_t{1} : static_cast<std::int8_t>(sign() * (k % 120 + 1));
  }
  void scalar(std::int16_t& x) { next(); x = static_cast<std::int16_t>(sign() * (300 + 7 * k)); }
  void scalar(std::int32_t& x) { next(); x = sign() * (70000 + 1009 * k); }
  void scalar(std::int64_t& x) { next(); x = sign() * (5'000'000'000LL + 1'000'003LL * k); }
  void scalar(float& x) { next(); x = static_cast<float>(sign()) * (0.5f + 1.25f * static_cast<float>(k)); }
  void scalar(double& x) { next(); x = sign() * (1.0 / 3.0 + 12345.678901234567 * k); }
  void scalar(std::string& x) { next(); x = "v" + std::to_string(k) + " \xC2\xB5s"; }  // UTF-8 "µs"

  template <class T, class Count>
  void prepare(std::vector<T>& items, Count& count) {
    count = static_cast<Count>(kElements);
    items.resize(kElements);
  }
};

// Writes every scalar as "path=value", floats in exact hexadecimal.
struct Flattener : Walker<Flattener> {
  std::vector<std::string> out;
  bool any_zero = false;

  template <class T>
  void scalar(T& x) {
    std::string value;
    if constexpr (std::is_same_v<T, std::string>) {
      value = '"' + x + '"';
      any_zero |= x.empty();
    } else if constexpr (std::is_floating_point_v<T>) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%a", static_cast<double>(x));
      value = buf;
      any_zero |= x == 0;
    } else {
      value = std::to_string(static_cast<long long>(x));
      any_zero |= x == 0;
    }
    out.push_back(where() + "=" + value);
  }

  template <class T, class Count>
  void prepare(std::vector<T>& items, Count& count) {
    if (static_cast<std::size_t>(count) != items.size())
      out.push_back(where() + " count " + std::to_string(count) + " != size " + std::to_string(items.size()));
  }
};

template <class T>
Flattener flatten(T& m) {
  Flattener f;
  visit(m, f);
  return f;
}

template <class T>
std::vector<std::uint8_t> encode(const T& m) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  int n = m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  EXPECT_EQ(n, static_cast<int>(bytes.size()));
  return bytes;
}

template <class T>
T filled() {
  T m{};
  Filler filler;
  visit(m, filler);
  return m;
}

// Every type, for typed tests; a new .lcm file must be added here.
using AllTypes = ::testing::Types<vn::utc_time_t, vn::device_time_t, vn::timing_t, vn::imu_t, vn::gnss_t,
                                  vn::gnss_sat_t, vn::gnss_sat_info_t, vn::gnss_raw_sat_t, vn::gnss_raw_t,
                                  vn::ins_t, vn::status_t, vn::reg_request_t, vn::reg_reply_t,
                                  vn::ins_state_t, vn::heave_t, vn::calibration_t, vn::sim_truth_t>;

struct TypeNames {
  template <class T>
  static std::string GetName(int) {
    return T::getTypeName();
  }
};

}  // namespace vn::test
