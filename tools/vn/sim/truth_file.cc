#include "vn/sim/truth_file.h"

#include <cerrno>
#include <cstring>

namespace vn::sim {

protocol::Result<TruthFile> TruthFile::create(const std::string& path) {
  TruthFile file;
  file.path_ = path;
  file.file_.reset(std::fopen(path.c_str(), "w"));
  if (!file.file_) return protocol::Status::Error("cannot write truth file " + path + ": " + std::strerror(errno));
  std::fputs(
      "time_s,time_startup_ns,lat_deg,lon_deg,height_m,vn_mps,ve_mps,vd_mps,yaw_deg,pitch_deg,roll_deg,"
      "qx,qy,qz,qw,wx_radps,wy_radps,wz_radps,fx_mps2,fy_mps2,fz_mps2,heave_m,heave_rate_mps,"
      "gyro_bias_x_radps,gyro_bias_y_radps,gyro_bias_z_radps,accel_bias_x_mps2,accel_bias_y_mps2,"
      "accel_bias_z_mps2,gnss_outage\n",
      file.file_.get());
  return file;
}

protocol::Status TruthFile::write(const SimTruthRecord& r, std::int64_t time_startup_ns) {
  int n = std::fprintf(file_.get(),
                       "%.6f,%lld,%.10f,%.10f,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.9f,%.9f,%.9f,%.9f,"
                       "%.8f,%.8f,%.8f,%.6f,%.6f,%.6f,%.5f,%.5f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d\n",
                       r.time, static_cast<long long>(time_startup_ns), r.latitude_deg, r.longitude_deg, r.height,
                       r.velocity_ned[0], r.velocity_ned[1], r.velocity_ned[2], r.ypr_deg[0], r.ypr_deg[1],
                       r.ypr_deg[2], r.quaternion[0], r.quaternion[1], r.quaternion[2], r.quaternion[3],
                       r.angular_rate_body[0], r.angular_rate_body[1], r.angular_rate_body[2],
                       r.specific_force_body[0], r.specific_force_body[1], r.specific_force_body[2], r.heave,
                       r.heave_rate, r.gyro_bias[0], r.gyro_bias[1], r.gyro_bias[2], r.accel_bias[0],
                       r.accel_bias[1], r.accel_bias[2], r.gnss_outage ? 1 : 0);
  if (n < 0) return protocol::Status::Error("write to truth file " + path_ + " failed: " + std::strerror(errno));
  return protocol::Status::Ok();
}

protocol::Status TruthFile::close() {
  if (!file_) return protocol::Status::Ok();
  bool ok = std::fflush(file_.get()) == 0;
  int saved = errno;
  file_.reset();
  if (!ok) return protocol::Status::Error("truth file " + path_ + ": " + std::strerror(saved));
  return protocol::Status::Ok();
}

}  // namespace vn::sim
