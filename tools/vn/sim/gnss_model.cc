#include "vn/sim/gnss_model.h"

#include <charconv>
#include <cmath>
#include <limits>

#include "vn/nav/wgs84.h"
#include "vn/sim/yaml_options.h"

namespace vn::sim {

Result<GnssOptions> gnssOptionsFromYaml(const YAML::Node& node, const std::string& path) {
  GnssOptions o;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (Status s = yaml::checkKeys(node, path,
                                 {"rate", "horizontal_sigma", "vertical_sigma",
                                  "position_correlation_time", "velocity_noise", "latency",
                                  "fix_type", "num_sats", "outages", "antenna_offset"});
      !s.ok())
    return s;
  if (Status s = yaml::readNumber(node, path, "rate", o.rate, 0.1, 50.0); !s.ok()) return s;
  if (Status s = yaml::readNumber(node, path, "horizontal_sigma", o.horizontal_sigma, 0.0, kInf); !s.ok())
    return s;
  if (Status s = yaml::readNumber(node, path, "vertical_sigma", o.vertical_sigma, 0.0, kInf); !s.ok())
    return s;
  if (Status s = yaml::readNumber(node, path, "position_correlation_time",
                                  o.position_correlation_time, 1e-3, kInf);
      !s.ok())
    return s;
  if (Status s = yaml::readNumber(node, path, "velocity_noise", o.velocity_noise, 0.0, kInf); !s.ok())
    return s;
  if (Status s = yaml::readNumber(node, path, "latency", o.latency, 0.0, 0.999); !s.ok()) return s;
  if (Status s = yaml::readInteger(node, path, "fix_type", o.fix_type, 2, 4); !s.ok()) return s;
  if (Status s = yaml::readInteger(node, path, "num_sats", o.num_sats, 4, 60); !s.ok()) return s;
  if (Status s = yaml::readVector3(node, path, "antenna_offset", o.antenna_offset); !s.ok()) return s;
  if (Status s = yaml::readParsedList(node, path, "outages", "\"start:duration\"", parseTimeWindow, o.outages);
      !s.ok())
    return s;
  if (Status s = validate(o); !s.ok()) return Status::Error(path + "." + s.message());
  return o;
}

Status validate(const GnssOptions& o) {
  if (!(o.rate >= 0.1 && o.rate <= 50.0)) return Status::Error("rate: must be 0.1 to 50 Hz");
  if (!(o.horizontal_sigma >= 0.0) || !(o.vertical_sigma >= 0.0) || !(o.velocity_noise >= 0.0)) {
    return Status::Error("sigma/noise: must be >= 0");
  }
  if (!(o.position_correlation_time > 0.0)) {
    return Status::Error("position_correlation_time: must be > 0 s");
  }
  if (!(o.latency >= 0.0 && o.latency < 1.0)) return Status::Error("latency: must be 0 to <1 s");
  if (o.fix_type < 2 || o.fix_type > 4) return Status::Error("fix_type: must be 2 (2D), 3 (3D) or 4 (SBAS)");
  if (o.num_sats < 4) return Status::Error("num_sats: must be >= 4 for a fix");
  if (!o.antenna_offset.allFinite()) return Status::Error("antenna_offset: must be finite (m)");
  return Status::Ok();
}

Result<GnssModel> GnssModel::create(const GnssOptions& options, std::uint64_t seed) {
  if (Status s = validate(options); !s.ok()) return Status::Error("gnss." + s.message());
  return GnssModel(options, seed);
}

GnssModel::GnssModel(const GnssOptions& o, std::uint64_t seed) : options_(o) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    0x6855u};
  rng_.seed(seq);
  const double dt = 1.0 / o.rate;
  const double sigma[3] = {o.horizontal_sigma, o.horizontal_sigma, o.vertical_sigma};
  for (int i = 0; i < 3; ++i) {
    position_error_[i] = GaussMarkov(sigma[i], o.position_correlation_time, dt);
    position_error_[i].start(rng_);
  }
}

bool GnssModel::inOutage(double t) const {
  for (const GnssOutage& o : options_.outages) {
    if (o.contains(t)) return true;
  }
  return false;
}

Eigen::Vector3d GnssModel::positionError() const {
  return {position_error_[0].value(), position_error_[1].value(), position_error_[2].value()};
}

GnssFix GnssModel::measure(const TruthState& truth) {
  GnssFix fix;
  fix.time = truth.time;
  fix.delivery_time = truth.time + options_.latency;
  Eigen::Vector3d pos_error, vel_error;
  for (int i = 0; i < 3; ++i) {
    pos_error[i] = position_error_[i].step(rng_);
    vel_error[i] = options_.velocity_noise * normal_(rng_);
  }
  // The satellite count wanders by one now and then (about every 20 s).
  if (uniform_(rng_) < 0.05 / options_.rate) {
    sats_offset_ += (uniform_(rng_) < 0.5) ? -1 : 1;
    sats_offset_ = std::max(-3, std::min(3, sats_offset_));
  }
  if (inOutage(truth.time)) {
    fix.fix = GnssFixType::kNoFix;
    fix.num_sats = static_cast<int>(uniform_(rng_) * 4.0);  // 0..3: not enough for a fix
    return fix;
  }
  fix.fix = static_cast<GnssFixType>(options_.fix_type);
  fix.num_sats = std::max(4, options_.num_sats + sats_offset_);

  // The antenna: r_ant = r_imu + C_nb l_b; v_ant = v + C_nb (w_eb_b x l_b).
  const Eigen::Matrix3d c_nb = truth.q_nb.toRotationMatrix();
  const Eigen::Vector3d lever_n = c_nb * options_.antenna_offset;
  const Eigen::Vector3d w_ie_n = vn::nav::earthRateNed(truth.latitude);
  const Eigen::Vector3d w_eb_b = truth.w_ib_b - c_nb.transpose() * w_ie_n;
  const Eigen::Vector3d v_ant = truth.velocity_ned + c_nb * w_eb_b.cross(options_.antenna_offset);
  const Eigen::Vector3d offset_n = lever_n + pos_error;
  const double r_m = vn::nav::meridianRadius(truth.latitude) + truth.height;
  const double r_n = vn::nav::primeVerticalRadius(truth.latitude) + truth.height;
  fix.latitude = truth.latitude + offset_n.x() / r_m;
  fix.longitude = truth.longitude + offset_n.y() / (r_n * std::cos(truth.latitude));
  fix.height = truth.height - offset_n.z();
  fix.velocity_ned = v_ant + vel_error;
  fix.position_sigma_ned = {options_.horizontal_sigma, options_.horizontal_sigma,
                            options_.vertical_sigma};
  fix.speed_sigma = options_.velocity_noise * std::sqrt(3.0);
  fix.position_error_ned = pos_error;
  fix.velocity_error_ned = vel_error;
  return fix;
}

std::optional<GnssFix> GnssModel::update(const TruthState& truth) {
  // Epochs are on the receiver's grid k / rate; the first sample at or after
  // an epoch measures it (at 800 Hz and 5 Hz the sample falls on it exactly).
  const double epoch = static_cast<double>(next_epoch_) / options_.rate;
  if (truth.time + 1e-9 >= epoch) {
    GnssFix fix = measure(truth);
    fix.time = epoch;
    fix.delivery_time = epoch + options_.latency;
    ++next_epoch_;
    if (pending_count_ < pending_.size()) {
      pending_[(pending_head_ + pending_count_) % pending_.size()] = fix;
      ++pending_count_;
    }
  }
  if (pending_count_ > 0 && truth.time + 1e-9 >= pending_[pending_head_].delivery_time) {
    GnssFix out = pending_[pending_head_];
    pending_head_ = (pending_head_ + 1) % pending_.size();
    --pending_count_;
    return out;
  }
  return std::nullopt;
}

}  // namespace vn::sim
