#include "vn/estimator/estimator_pipeline.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string_view>

namespace vn::estimator {
namespace {

// x - x is +0 for a finite x and NaN for an infinite or NaN one, so a sum of
// such differences is finite exactly when every value is: one test per
// message instead of a branch per value.  The sum is +0 or NaN in any order
// of addition, so the 62 contiguous doubles go through it as one vectorised
// array (a loop per field cost 460 instructions per INS_STATE at 800 Hz).
bool allFinite(const vn::ins_state_t& m) {
  const Eigen::Map<const Eigen::Array<double, kInsStateDoubles, 1>> v(
      reinterpret_cast<const double*>(insStateDoubleBytes(m)));
  return (v - v).sum() == 0.0;
}

bool allFinite(const vn::heave_t& m) {
  return std::isfinite(m.heave_m) && std::isfinite(m.heave_rate_mps) && std::isfinite(m.wave_period_s) &&
         std::isfinite(m.delayed_heave_m);
}

// "0" / "1" (surrounding blanks allowed), as the ASCII protocol writes KMD/KAD's parameter.
std::optional<bool> flagValue(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  if (text == "1") return true;
  if (text == "0") return false;
  return std::nullopt;
}

}  // namespace

Result<std::unique_ptr<EstimatorPipeline>> EstimatorPipeline::create(const EstimatorConfig& config,
                                                                     const nav::MagneticModel* wmm) {
  if (Status s = validate(config); !s) return s;
  auto navigator = nav::Navigator::create(config.navigator, wmm);
  if (!navigator) return Status::Error("navigator: " + navigator.message());
  return std::unique_ptr<EstimatorPipeline>(new EstimatorPipeline(config, std::move(*navigator)));
}

EstimatorPipeline::EstimatorPipeline(const EstimatorConfig& config, std::unique_ptr<nav::Navigator> navigator)
    : config_(config), navigator_(std::move(navigator)), heave_(config.heave) {}

void EstimatorPipeline::reject(std::uint64_t& counter, const std::string& message) {
  ++counter;
  stats_.last_error = message;
}

void EstimatorPipeline::resetHeave() {
  if (heave_fed_) ++stats_.heave_resets;
  heave_.reset();
  heave_fed_ = false;
}

void EstimatorPipeline::resetNavigator() {
  navigator_->reset();
  have_mean_rate_ = false;
  // The known disturbances are the host's own knowledge, not the filter's state.
  navigator_->setKnownMagneticDisturbance(kmd_);
  navigator_->setKnownAccelerationDisturbance(kad_);
  resetHeave();
}

void EstimatorPipeline::restartAll() {
  ++stats_.device_restarts;
  // A restarted device has forgotten KMD/KAD (they are not saved settings), so the mirror forgets them too.
  kmd_ = kad_ = false;
  resetNavigator();
  have_imu_ = false;
  have_gnss_ = false;
  gps_minus_startup_ns_.reset();
  output_counter_ = 0;
}

bool EstimatorPipeline::admitImuTime(std::int64_t time_ns, std::int64_t& gap_ns) {
  gap_ns = 0;
  if (!have_imu_) return true;
  const std::int64_t diff = time_ns - last_imu_ns_;
  if (diff == 0) {
    ++stats_.imu_duplicates;
    return false;
  }
  if (diff < 0) {
    if (static_cast<double>(-diff) * 1e-9 > config_.restart_backward_s) {
      restartAll();
      return true;
    }
    ++stats_.imu_out_of_order;
    return false;
  }
  gap_ns = diff;
  return true;
}

EstimatorPipeline::Output EstimatorPipeline::addImu(const vn::imu_t& msg, std::int64_t utime) {
  if (!msg.time.has_time_startup) {
    reject(stats_.imu_rejected, "imu_t without TimeStartup; expected Time.TimeStartup in the IMU output");
    return {};
  }
  std::int64_t gap_ns = 0;
  if (!admitImuTime(msg.time.time_startup_ns, gap_ns)) return {};
  const bool own_interval = msg.has_delta_time && msg.delta_time_s > 0.0f;
  if (!have_imu_ && !own_interval) {
    // A rate-only output: the first sample has no interval to integrate
    // over, it only starts the clock for the next one.
    have_imu_ = true;
    last_imu_ns_ = msg.time.time_startup_ns;
    return {};
  }
  auto sample = imuSampleFromMessage(msg, static_cast<double>(gap_ns) * 1e-9);
  if (!sample) {
    reject(stats_.imu_rejected, sample.message());
    return {};
  }
  DeviceStamp stamp;
  stamp.time_startup_ns = msg.time.time_startup_ns;
  const bool gps_valid =
      msg.time.has_time_gps &&
      (!msg.time.has_time_status || (msg.time.time_status & vn::device_time_t::TIME_STATUS_DATE_OK));
  if (gps_valid) {
    gps_minus_startup_ns_ = msg.time.time_gps_ns - msg.time.time_startup_ns;
  }
  if (gps_minus_startup_ns_) {
    stamp.has_time_gps = true;
    stamp.time_gps_ns = msg.time.time_startup_ns + *gps_minus_startup_ns_;
  }
  return process(*sample, stamp, utime, gap_ns);
}

EstimatorPipeline::Output EstimatorPipeline::addImuSample(const nav::ImuSample& imu, const DeviceStamp& stamp,
                                                          std::int64_t utime) {
  std::int64_t gap_ns = 0;
  if (!admitImuTime(stamp.time_startup_ns, gap_ns)) return {};
  if (!std::isfinite(imu.dt) || !(imu.dt > 0.0) || !imu.delta_theta.allFinite() || !imu.delta_v.allFinite()) {
    reject(stats_.imu_rejected, "IMU sample with a non-finite increment or dt <= 0; expected finite values, dt > 0");
    return {};
  }
  return process(imu, stamp, utime, gap_ns);
}

EstimatorPipeline::Output EstimatorPipeline::process(const nav::ImuSample& imu, const DeviceStamp& stamp,
                                                     std::int64_t utime, std::int64_t gap_ns) {
  const double gap = static_cast<double>(gap_ns) * 1e-9;
  if (gap > config_.navigator_reset_gap_s) {
    ++stats_.navigator_resets;
    resetNavigator();
  } else if (gap > config_.heave_reset_gap_s) {
    resetHeave();
  }
  have_imu_ = true;
  last_imu_ns_ = stamp.time_startup_ns;
  ++stats_.imu_accepted;
  // Messages lost upstream (a full receive queue, a dropped datagram, bytes
  // lost on the line) took their increments with them: integrating this
  // sample's alone over its own dt would lose the gap's rotation, velocity
  // change and distance (2 m per 100 ms lost at 20 m/s).  The missing part of the gap gets the mean rate
  // and specific force of the last kBridgeAverageS (vibration averages out
  // there, a single sample's rate carries all of it); the sample's own
  // increment stays as measured.
  const nav::ImuSample* sample = &imu;
  if (gap > 1.5 * imu.dt && gap <= kMaxBridgedGapS) {
    bridged_ = imu;
    const double missing = gap - imu.dt;
    if (have_mean_rate_) {
      bridged_.delta_theta += mean_rate_ * missing;
      bridged_.delta_v += mean_specific_force_ * missing;
    } else {
      bridged_.delta_theta *= gap / imu.dt;
      bridged_.delta_v *= gap / imu.dt;
    }
    bridged_.dt = gap;
    sample = &bridged_;
    ++stats_.imu_gaps_bridged;
    stats_.imu_bridged_s += missing;
  }
  {
    const double w = have_mean_rate_ ? std::min(1.0, imu.dt / kBridgeAverageS) : 1.0;
    mean_rate_ += w * (imu.delta_theta / imu.dt - mean_rate_);
    mean_specific_force_ += w * (imu.delta_v / imu.dt - mean_specific_force_);
    have_mean_rate_ = true;
  }
  if (!navigator_->addImu(*sample)) ++stats_.imu_refused;

  const bool publishing = output_counter_ + 1 >= static_cast<std::uint64_t>(config_.output_divisor);
  if (config_.heave_enabled) {
    // Only the down acceleration: the full solution is assembled only for
    // the samples that are published (output_divisor); on those the heave
    // input is taken from it.
    if (publishing && ins_state_wanted_) (void)navigator_->solution();
    double down = 0.0;
    if (navigator_->linearAccelerationDown(down) && std::isfinite(down)) {
      heave_.update(sample->time, sample->dt, down);
      heave_fed_ = true;
    } else if (heave_fed_) {
      resetHeave();  // the attitude it was resolved with is gone
    }
  }

  Output out;
  ++output_counter_;
  if (!publishing) return out;
  output_counter_ = 0;
  if (!ins_state_wanted_ && navigator_->solutionCertainlyFinite()) {
    // A valid solution (certainly finite implies valid) that the guard below would pass.
    out.ins_state = true;
    ++stats_.ins_state_outputs;
  } else if (const nav::NavSolution& solution = navigator_->solution(); solution.valid || config_.publish_invalid) {
    toMessage(solution, utime, stamp, ins_state_);
    if (allFinite(ins_state_)) {
      out.ins_state = true;
      ++stats_.ins_state_outputs;
    } else {
      ++stats_.non_finite_outputs;
      ++stats_.navigator_resets;
      resetNavigator();
      return out;
    }
  }
  if (config_.heave_enabled && heave_fed_) {
    toMessage(heave_.output(), utime, stamp, heave_msg_);
    if (allFinite(heave_msg_)) {
      out.heave = true;
      ++stats_.heave_outputs;
    } else {
      ++stats_.non_finite_outputs;
      resetHeave();
    }
  }
  return out;
}

void EstimatorPipeline::addGnss(const vn::gnss_t& msg) {
  auto sample = gnssSampleFromMessage(msg, gps_minus_startup_ns_, config_.gnss_max_latency_s);
  if (!sample) {
    reject(stats_.gnss_rejected, sample.message());
    return;
  }
  addGnssSample(*sample, msg.time.time_startup_ns);
}

void EstimatorPipeline::addGnssSample(const nav::GnssSample& gnss, std::int64_t packet_time_ns) {
  if (have_imu_ &&
      std::abs(static_cast<double>(packet_time_ns - last_imu_ns_)) * 1e-9 > config_.gnss_time_window_s) {
    ++stats_.gnss_other_time_base;
    return;
  }
  if (!std::isfinite(gnss.time) || !std::isfinite(gnss.latitude) || !std::isfinite(gnss.longitude) ||
      !std::isfinite(gnss.height) || !gnss.position_sigma.allFinite() || !gnss.velocity_ned.allFinite() ||
      !std::isfinite(gnss.velocity_sigma)) {
    reject(stats_.gnss_rejected, "GNSS sample with a non-finite value; expected finite numbers");
    return;
  }
  if (have_gnss_) {
    if (gnss.time == last_gnss_time_) {
      ++stats_.gnss_duplicates;
      return;
    }
    if (gnss.time < last_gnss_time_) {
      ++stats_.gnss_out_of_order;
      return;
    }
  }
  have_gnss_ = true;
  last_gnss_time_ = gnss.time;
  ++stats_.gnss_accepted;
  if (!navigator_->addGnss(gnss)) ++stats_.gnss_refused;
}

void EstimatorPipeline::addRegRequest(const vn::reg_request_t& msg) {
  const bool mag = msg.op == vn::reg_request_t::OP_KNOWN_MAG_DISTURBANCE;
  const bool accel = msg.op == vn::reg_request_t::OP_KNOWN_ACCEL_DISTURBANCE;
  if (!mag && !accel) return;
  // The driver refuses anything but "0"/"1" (ascii_command.h), so the device would not act on it either.
  if (msg.n_values < 1 || msg.values.empty()) return;
  const auto present = flagValue(msg.values[0]);
  if (!present) return;
  ++stats_.disturbance_requests;
  if (mag) {
    kmd_ = *present;
    navigator_->setKnownMagneticDisturbance(kmd_);
  } else {
    kad_ = *present;
    navigator_->setKnownAccelerationDisturbance(kad_);
  }
}

}  // namespace vn::estimator
