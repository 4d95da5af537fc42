#include "vn/ctl/monitor.h"

#include <lcm/lcm-cpp.hpp>

#include <array>
#include <cstdarg>
#include <cstdio>

namespace vn::ctl {

namespace {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  std::array<char, 512> buf{};
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf.data(), buf.size(), fmt, args);
  va_end(args);
  return buf.data();
}

const char* linkName(std::int8_t state) {
  switch (state) {
    case status_t::LINK_DISCONNECTED: return "DISCONNECTED";
    case status_t::LINK_CONNECTING: return "CONNECTING";
    case status_t::LINK_CONFIGURING: return "CONFIGURING";
    case status_t::LINK_STREAMING: return "STREAMING";
    case status_t::LINK_STALLED: return "STALLED";
    default: return "UNKNOWN";
  }
}

const char* fixName(std::int8_t fix) {
  switch (fix) {
    case gnss_t::FIX_NONE: return "none";
    case gnss_t::FIX_TIME_ONLY: return "time only";
    case gnss_t::FIX_2D: return "2D";
    case gnss_t::FIX_3D: return "3D";
    case gnss_t::FIX_SBAS: return "SBAS";
    default: return "?";
  }
}

const char* insModeName(std::int32_t status) {
  switch (status & ins_t::INS_MODE_MASK) {
    case ins_t::INS_MODE_NOT_TRACKING: return "not tracking";
    case ins_t::INS_MODE_ALIGNING: return "aligning";
    case ins_t::INS_MODE_TRACKING: return "tracking";
    default: return "loss of GNSS";
  }
}

std::string vec(const float* v) { return format("[%+8.3f %+8.3f %+8.3f]", double(v[0]), double(v[1]), double(v[2])); }

std::string age(std::int64_t now, std::int64_t then) {
  if (then <= 0) return "never";
  return format("%.1f s ago", static_cast<double>(now - then) / 1e6);
}

}  // namespace

Monitor::Monitor(lcm::LCM& lcm, const std::string& prefix)
    : prefix_(prefix.empty() ? "" : prefix + "_"), lcm_(lcm) {
  subscriptions_[0] = lcm_.subscribeFunction(
      prefix_ + "STATUS", +[](const lcm::ReceiveBuffer*, const std::string&, const status_t* m, Monitor* self) { self->status_ = *m; },
      this);
  subscriptions_[1] = lcm_.subscribeFunction(
      prefix_ + "IMU",
      +[](const lcm::ReceiveBuffer*, const std::string&, const imu_t* m, Monitor* self) {
        self->imu_ = *m;
        ++self->imu_count_;
      },
      this);
  subscriptions_[2] = lcm_.subscribeFunction(
      prefix_ + "GNSS",
      +[](const lcm::ReceiveBuffer*, const std::string&, const gnss_t* m, Monitor* self) {
        self->gnss_ = *m;
        ++self->gnss_count_;
      },
      this);
  subscriptions_[3] = lcm_.subscribeFunction(
      prefix_ + "INS",
      +[](const lcm::ReceiveBuffer*, const std::string&, const ins_t* m, Monitor* self) {
        self->ins_ = *m;
        ++self->ins_count_;
      },
      this);
}

Monitor::~Monitor() {
  for (void* s : subscriptions_)
    if (s) lcm_.unsubscribe(static_cast<lcm::Subscription*>(s));
}

void Monitor::poll(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) break;
    lcm_.handleTimeout(static_cast<int>(left));
  }
}

std::string Monitor::frame(std::int64_t now) const {
  std::string s;
  if (!status_) {
    s += "driver: no " + prefix_ + "STATUS received yet\n";
  } else {
    const status_t& st = *status_;
    s += format("driver %-12s  %s at %d baud   status %s\n", linkName(st.link_state), st.port.c_str(), st.baud,
                age(now, st.utime).c_str());
    s += format("device %s  serial %s  firmware %s  hardware rev %d\n", st.model.empty() ? "?" : st.model.c_str(),
                st.serial_number.c_str(), st.firmware.c_str(), st.hardware_revision);
    s += format("bytes %lld (discarded %lld)  packets %lld binary, %lld ASCII  CRC failures %lld  checksum failures %lld  resyncs %lld  reconnects %lld\n",
                static_cast<long long>(st.bytes_received), static_cast<long long>(st.bytes_discarded),
                static_cast<long long>(st.packets_binary), static_cast<long long>(st.packets_ascii),
                static_cast<long long>(st.crc_failures), static_cast<long long>(st.checksum_failures),
                static_cast<long long>(st.resyncs), static_cast<long long>(st.reconnects));
    // Intact packets the driver did not publish, by reason (docs/channels.md).
    s += format("not published: unexpected %lld  implausible %lld  unframed %lld  undecodable %lld\n",
                static_cast<long long>(st.packets_unexpected), static_cast<long long>(st.packets_implausible),
                static_cast<long long>(st.packets_unframed), static_cast<long long>(st.packets_undecodable));
    s += format("device errors %lld (last: %s)  requests %lld handled, %lld failed  publish failures %lld\n",
                static_cast<long long>(st.device_errors),
                st.last_device_error_code == 0 ? "none" : format("0x%02X %s", static_cast<unsigned>(st.last_device_error_code), st.last_device_error_name.c_str()).c_str(),
                static_cast<long long>(st.requests_handled), static_cast<long long>(st.requests_failed),
                static_cast<long long>(st.publish_failures));
    s += "last error: " + (st.last_error.empty() ? std::string("none") : st.last_error + " (" + age(now, st.last_error_utime) + ")") + "\n";
  }
  s += format("\n%-22s %9s  %s\n", "channel", "rate Hz", "latest");
  auto rate = [this](const std::string& name) -> std::string {
    if (status_)
      for (std::size_t i = 0; i < status_->rate_names.size() && i < status_->rates_hz.size(); ++i)
        if (status_->rate_names[i] == name) return format("%9.1f", double(status_->rates_hz[i]));
    return format("%9s", "-");
  };
  if (status_)
    for (const auto& name : status_->rate_names)
      if (name == "binary packets") s += format("%-22s %s\n", name.c_str(), rate(name).c_str());
  {
    std::string latest = "none yet";
    if (imu_) {
      latest.clear();
      const imu_t& m = *imu_;
      if (m.has_accel) latest += "accel " + vec(m.accel_mps2) + " m/s^2  ";
      else if (m.has_uncomp_accel) latest += "uncomp accel " + vec(m.uncomp_accel_mps2) + " m/s^2  ";
      if (m.has_angular_rate) latest += "gyro " + vec(m.angular_rate_radps) + " rad/s  ";
      else if (m.has_uncomp_gyro) latest += "uncomp gyro " + vec(m.uncomp_gyro_radps) + " rad/s  ";
      if (m.has_mag) latest += "mag " + vec(m.mag_gauss) + " G  ";
      else if (m.has_uncomp_mag) latest += "uncomp mag " + vec(m.uncomp_mag_gauss) + " G  ";
      if (m.has_temp) latest += format("temp %.1f C  ", double(m.temp_c));
      if (m.has_pres) latest += format("pres %.2f kPa", double(m.pres_kpa));
    }
    s += format("%-22s %s  %s\n", (prefix_ + "IMU").c_str(), rate(prefix_ + "IMU").c_str(), latest.c_str());
  }
  {
    std::string latest = "none yet";
    if (gnss_) {
      const gnss_t& m = *gnss_;
      latest = format("fix %s  sats %d", m.has_fix ? fixName(m.fix) : "?", m.has_num_sats ? m.num_sats : -1);
      if (m.has_pos_lla) latest += format("  lat %.7f lon %.7f alt %.2f m", m.lat_deg, m.lon_deg, m.alt_m);
      if (m.has_vel_ned) latest += "  vel NED " + vec(m.vel_ned_mps) + " m/s";
    }
    s += format("%-22s %s  %s\n", (prefix_ + "GNSS").c_str(), rate(prefix_ + "GNSS").c_str(), latest.c_str());
  }
  {
    std::string latest = "none yet";
    if (ins_) {
      const ins_t& m = *ins_;
      latest = m.has_ins_status ? format("mode %s%s", insModeName(m.ins_status), (m.ins_status & ins_t::INS_GNSS_FIX) ? ", GNSS fix" : "")
                                : std::string("mode ?");
      if (m.has_ypr) latest += "  ypr " + vec(m.ypr_deg) + " deg";
      if (m.has_pos_lla) latest += format("  lat %.7f lon %.7f alt %.2f m", m.lat_deg, m.lon_deg, m.alt_m);
    }
    s += format("%-22s %s  %s\n", (prefix_ + "INS").c_str(), rate(prefix_ + "INS").c_str(), latest.c_str());
  }
  if (status_)
    for (const auto& name : status_->rate_names) {
      if (name == "binary packets" || name == prefix_ + "IMU" || name == prefix_ + "GNSS" || name == prefix_ + "INS") continue;
      s += format("%-22s %s\n", name.c_str(), rate(name).c_str());
    }
  return s;
}

}  // namespace vn::ctl
