// The one code path of vn-estimator: live (LCM), an LCM log and the i2Nav
// text formats all feed decoded messages through an EstimatorPipeline in
// arrival order and publish what it returns.  It owns the Navigator and the
// HeaveFilter and does what lies between messages and filters:
//
//  - ordering on device time (TimeStartup): a duplicated sample is dropped,
//    an older one (out of order) too, one far older (restart_backward_s) is a
//    restarted device: everything starts over;
//  - gaps: a lost message takes its increments with it (the device's delta
//    theta/velocity cover only the interval since its previous output), so
//    a gap up to kMaxBridgedGapS is bridged with the recent mean rate and
//    specific force; a long one restarts the navigator / the heave filter;
//  - the GNSS measurement epoch (latency removed, using the TimeStartup -> GPS
//    offset learnt from IMU packets when the GNSS packet has no GPS time);
//  - KMD / KAD requests a tool sends the driver (<prefix>_REG_REQ): the same
//    known disturbance applied to the host filter (and forgotten when the
//    device restarts, as the device forgets it);
//  - INS_STATE every output_divisor-th accepted IMU sample; HEAVE with it,
//    the heave filter fed with the solution's NED down linear acceleration;
//  - a last guard: a message with a non-finite value is never returned (the
//    navigator is restarted instead).
//
// Allocation-free per message once constructed (errors excepted: their text).
//
//   auto pipeline = *EstimatorPipeline::create(config, &wmm);
//   if (pipeline->addImu(imu, utime).ins_state) publish(pipeline->insState());
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "vn/estimator/estimator_config.h"
#include "vn/estimator/message_conversion.h"
#include "vn/gnss_t.hpp"
#include "vn/heave_t.hpp"
#include "vn/imu_t.hpp"
#include "vn/ins_state_t.hpp"
#include "vn/nav/heave_filter.h"
#include "vn/nav/navigator.h"
#include "vn/nav/wmm.h"
#include "vn/reg_request_t.hpp"

namespace vn::estimator {

struct PipelineStats {
  std::uint64_t imu_accepted = 0;
  std::uint64_t imu_duplicates = 0;     // same TimeStartup as the previous sample
  std::uint64_t imu_out_of_order = 0;   // older than the previous sample (less than a restart)
  std::uint64_t imu_rejected = 0;       // did not convert (no time, NaN, no increments): see last_error
  std::uint64_t imu_refused = 0;        // the navigator did not use it
  std::uint64_t gnss_accepted = 0;
  std::uint64_t gnss_duplicates = 0;
  std::uint64_t gnss_out_of_order = 0;
  std::uint64_t gnss_rejected = 0;
  std::uint64_t gnss_other_time_base = 0;  // TimeStartup too far from the IMU's
  std::uint64_t gnss_refused = 0;
  std::uint64_t device_restarts = 0;      // TimeStartup went back: everything restarted
  std::uint64_t navigator_resets = 0;     // restarts after a long IMU gap or a non-finite solution
  std::uint64_t heave_resets = 0;
  std::uint64_t non_finite_outputs = 0;   // solutions withheld because a value was not finite
  std::uint64_t ins_state_outputs = 0;
  std::uint64_t heave_outputs = 0;
  std::uint64_t disturbance_requests = 0; // KMD / KAD requests applied
  std::uint64_t imu_gaps_bridged = 0;     // samples whose increments were stretched over a gap (lost messages)
  double imu_bridged_s = 0.0;             // device time those gaps added beyond the samples' own intervals
  std::string last_error;                 // the newest rejection's reason
};

class EstimatorPipeline {
 public:
  // The longest IMU gap bridged with the next sample's increments (the
  // navigator takes intervals up to 1 s); longer ones are left unbridged.
  static constexpr double kMaxBridgedGapS = 1.0;
  // The time constant of the mean rate / specific force that fills a gap:
  // several periods of a vehicle's vibration (10-20 Hz), short against its
  // manoeuvres.
  static constexpr double kBridgeAverageS = 0.1;

  // Fails when the configuration is invalid.  `wmm` may be null (no
  // magnetometer aiding); it must outlive the pipeline.
  static Result<std::unique_ptr<EstimatorPipeline>> create(const EstimatorConfig& config,
                                                           const nav::MagneticModel* wmm);

  struct Output {
    bool ins_state = false;  // insState() holds a new INS_STATE to publish
    bool heave = false;      // heave() holds a new HEAVE to publish
  };

  // One decoded <prefix>_IMU message; `utime` goes into the outputs.
  Output addImu(const vn::imu_t& msg, std::int64_t utime);
  // One decoded <prefix>_GNSS message.
  void addGnss(const vn::gnss_t& msg);
  // One decoded <prefix>_REG_REQ message: only KMD and KAD matter here.
  void addRegRequest(const vn::reg_request_t& msg);

  // The same below the message layer (the i2Nav text formats): `stamp` is the
  // sample's device time (time_startup_ns must match imu.time).
  Output addImuSample(const nav::ImuSample& imu, const DeviceStamp& stamp, std::int64_t utime);
  // `packet_time_ns`: device time the fix arrived (for the time-base check).
  void addGnssSample(const nav::GnssSample& gnss, std::int64_t packet_time_ns);

  // False: the caller never reads insState() (an offline run that writes
  // no log, the i2Nav front end, which reads solution()).  addImu then
  // returns and counts the same outputs and applies the same non-finite
  // guard, but fills no INS_STATE, and where the navigator can tell that its
  // solution is finite (Navigator::solutionCertainlyFinite) the guard does
  // not assemble it.  Default true.
  void setInsStateWanted(bool wanted) { ins_state_wanted_ = wanted; }
  bool insStateWanted() const { return ins_state_wanted_; }

  const vn::ins_state_t& insState() const { return ins_state_; }
  const vn::heave_t& heave() const { return heave_msg_; }
  const nav::NavSolution& solution() const { return navigator_->solution(); }
  const nav::HeaveOutput& heaveOutput() const { return heave_.output(); }
  const PipelineStats& stats() const { return stats_; }
  const EstimatorConfig& config() const { return config_; }
  bool knownMagneticDisturbance() const { return kmd_; }
  bool knownAccelerationDisturbance() const { return kad_; }
  // Offline smoothing: the navigator's error filter observed (null: not).
  void setFilterObserver(nav::FilterObserver* observer) { navigator_->setFilterObserver(observer); }

 private:
  EstimatorPipeline(const EstimatorConfig& config, std::unique_ptr<nav::Navigator> navigator);
  // Ordering of an IMU time; false: drop the sample.  Sets gap_ns.
  bool admitImuTime(std::int64_t time_ns, std::int64_t& gap_ns);
  Output process(const nav::ImuSample& imu, const DeviceStamp& stamp, std::int64_t utime, std::int64_t gap_ns);
  void restartAll();
  void resetNavigator();
  void resetHeave();
  void reject(std::uint64_t& counter, const std::string& message);

  EstimatorConfig config_;
  std::unique_ptr<nav::Navigator> navigator_;
  nav::HeaveFilter heave_;
  bool heave_fed_ = false;
  bool ins_state_wanted_ = true;
  bool kmd_ = false, kad_ = false;

  bool have_imu_ = false;
  std::int64_t last_imu_ns_ = 0;
  std::optional<std::int64_t> gps_minus_startup_ns_;
  bool have_gnss_ = false;
  double last_gnss_time_ = 0.0;
  std::uint64_t output_counter_ = 0;

  nav::ImuSample bridged_;  // kept: bridging a gap allocates nothing
  bool have_mean_rate_ = false;
  Eigen::Vector3d mean_rate_ = Eigen::Vector3d::Zero();            // rad/s, body, low-passed
  Eigen::Vector3d mean_specific_force_ = Eigen::Vector3d::Zero();  // m/s^2, body, low-passed
  vn::ins_state_t ins_state_{};
  vn::heave_t heave_msg_{};
  PipelineStats stats_;
};

}  // namespace vn::estimator
