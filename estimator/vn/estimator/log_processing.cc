#include "vn/estimator/log_processing.h"

#include <cmath>
#include <optional>

#include "vn/protocol/file_replacement.h"
#include "vn/lcm_log_io.h"

#include "vn/reg_request_t.hpp"

namespace vn::estimator {
namespace {

using lcmlog::LcmLogEvent;
using lcmlog::LcmLogReader;
using lcmlog::LcmLogWriter;

// lcm-gen's encode / decode call a helper per field (__int64_t_encode_array
// ...) that GCC at -O2 keeps out of line in messages this size; flattened
// into one function, each field becomes a load, a byte swap and a store.
// The same code, the same bytes (LcmLogIo.*, EstimatorLog*).
template <typename Msg>
[[gnu::flatten]] int decodeEvent(Msg& msg, const LcmLogEvent& event) {
  return msg.decode(event.data, 0, event.datalen);
}

// Encodes `msg` straight into the writer's buffer as one event, with the
// byte swap per field of encodeInsState / encodeHeave (lcm-gen's bytes).
template <typename Msg>
bool writeMessage(LcmLogWriter& log, const std::string& channel, std::int64_t timestamp, const Msg& msg,
                  int (*encode)(const Msg&, std::uint8_t*)) {
  const int size = msg.getEncodedSize();
  std::uint8_t* data = log.reserve(channel, timestamp, size);
  if (data == nullptr || encode(msg, data) != size) return false;
  log.commit();
  return true;
}

// The output log's writes: 1 MiB each rather than the writer's default
// 128 KiB.  The kernel's part of --log --out (46 MB a minute at 800 Hz) is
// then lower (logFileWithOutput, alternated, 15 runs each: CPU median
// 72.6 -> 68.0 ms, sys_ms 15.9 -> 13.0 ms).  O_DIRECT in 1 MiB blocks took
// the kernel's part lower still but the whole run's CPU higher (76.8 against
// 61.8 ms): the process sleeps in every write, and its caches are cold after.
constexpr std::size_t kOutputBufferBytes = 1024 * 1024;

}  // namespace

ChannelNames channelNames(const std::string& input_prefix, const std::string& output_prefix) {
  const std::string in = input_prefix.empty() ? "" : input_prefix + "_";
  const std::string out = output_prefix.empty() ? "" : output_prefix + "_";
  return {in + "IMU", in + "GNSS", in + "REG_REQ", out + "INS_STATE", out + "HEAVE"};
}

std::int64_t nanosFromSeconds(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * 1e9)); }

namespace {

// EstimatorPipeline::setInsStateWanted for one run, then as it was.
class WantedInsState {
 public:
  WantedInsState(EstimatorPipeline& pipeline, bool wanted) : pipeline_(pipeline), before_(pipeline.insStateWanted()) {
    pipeline_.setInsStateWanted(wanted);
  }
  ~WantedInsState() { pipeline_.setInsStateWanted(before_); }
  WantedInsState(const WantedInsState&) = delete;
  WantedInsState& operator=(const WantedInsState&) = delete;

 private:
  EstimatorPipeline& pipeline_;
  bool before_;
};

bool finiteSolution(const nav::NavSolution& s) {
  return s.q_nb.coeffs().allFinite() && std::isfinite(s.latitude) && std::isfinite(s.longitude) &&
         std::isfinite(s.height) && s.velocity_ned.allFinite() && s.position_sigma.allFinite() &&
         s.velocity_sigma.allFinite() && s.attitude_sigma.allFinite() && s.accel_body.allFinite();
}

// The INS_STATE to write: the pipeline's, or with a smoother the smoothed
// solution in the same message (same time stamps and status).
const vn::ins_state_t& outputState(const EstimatorPipeline& pipeline, const nav::RtsSmoother* smoother,
                                   vn::ins_state_t& smoothed, SmoothingStats* smoothing) {
  const vn::ins_state_t& forward = pipeline.insState();
  if (smoother == nullptr) return forward;
  nav::NavSolution solution = pipeline.solution();
  if (!smoother->correct(solution) || !finiteSolution(solution)) return forward;
  smoothed = forward;
  DeviceStamp stamp;
  stamp.time_startup_ns = forward.time_startup_ns;
  stamp.has_time_gps = forward.has_time_gps != 0;
  stamp.time_gps_ns = forward.time_gps_ns;
  toMessage(solution, forward.utime, stamp, smoothed);
  if (smoothing != nullptr) ++smoothing->corrected;
  return smoothed;
}

Result<LogProcessingStats> processLogImpl(const std::string& in_path, const std::string& out_path,
                                          const ChannelNames& channels, EstimatorPipeline& pipeline,
                                          const nav::RtsSmoother* smoother, SmoothingStats* smoothing) {
  auto in = LcmLogReader::open(in_path);
  if (!in) return in.status();
  // Declared before the writer, so that an early return closes the writer
  // first, then removes the partial file.
  std::optional<vn::protocol::FileReplacement> out_file;
  std::unique_ptr<LcmLogWriter> out;
  if (!out_path.empty()) {
    out_file.emplace(out_path);
    if (Status s = out_file->checkFolder(); !s.ok()) return s;
    auto created = LcmLogWriter::create(out_file->partialPath(), kOutputBufferBytes);
    if (!created) return created.status();
    out = std::move(*created);
  }
  LogProcessingStats stats;
  // Without an output log nobody reads the INS_STATE messages.
  const WantedInsState wanted(pipeline, out != nullptr);
  vn::imu_t imu;
  vn::gnss_t gnss;
  vn::reg_request_t request;
  vn::ins_state_t smoothed{};
  auto write_failed = [&] { return Status::Error(out_path + ": writing the output log failed (disk full?)"); };

  while (const LcmLogEvent* event = (*in)->next()) {
    ++stats.events;
    const std::string_view ch = event->channel;
    if (ch == channels.ins_state || ch == channels.heave) continue;  // replaced by this run's outputs
    if (out && !out->write(ch, event->timestamp, event->data, event->datalen)) return write_failed();
    if (ch == channels.imu) {
      if (decodeImu(event->data, event->datalen, imu) < 0) {
        ++stats.decode_errors;
        continue;
      }
      ++stats.imu;
      const auto result = pipeline.addImu(imu, event->timestamp);
      if (out && result.ins_state) {
        if (!writeMessage(*out, channels.ins_state, event->timestamp,
                          outputState(pipeline, smoother, smoothed, smoothing), &encodeInsState))
          return write_failed();
        ++stats.ins_state_written;
      }
      if (out && result.heave) {
        if (!writeMessage(*out, channels.heave, event->timestamp, pipeline.heave(), &encodeHeave)) return write_failed();
        ++stats.heave_written;
      }
    } else if (ch == channels.gnss) {
      if (decodeEvent(gnss, *event) < 0) {
        ++stats.decode_errors;
        continue;
      }
      ++stats.gnss;
      pipeline.addGnss(gnss);
    } else if (ch == channels.reg_request) {
      if (request.decode(event->data, 0, event->datalen) < 0) {
        ++stats.decode_errors;
        continue;
      }
      ++stats.reg_requests;
      pipeline.addRegRequest(request);
    }
  }
  if ((*in)->failed()) return Status::Error(in_path + ": reading the LCM log failed");
  if (out && !out->close()) return write_failed();
  if (out_file) {
    if (Status committed = out_file->commit(); !committed.ok()) return committed;
  }
  return stats;
}

Result<I2navProcessingStats> processI2navImpl(const std::vector<nav::ImuSample>& imu,
                                              const std::vector<nav::GnssSample>& gnss, EstimatorPipeline& pipeline,
                                              std::ostream* nav_out, const nav::RtsSmoother* smoother,
                                              SmoothingStats* smoothing) {
  I2navProcessingStats stats;
  const WantedInsState wanted(pipeline, false);  // the .nav line comes from solution()
  std::size_t next_gnss = 0;
  const int week = pipeline.config().i2nav_gps_week;
  nav::NavSolution solution;
  for (const nav::ImuSample& sample : imu) {
    while (next_gnss < gnss.size() && gnss[next_gnss].time < sample.time) {
      pipeline.addGnssSample(gnss[next_gnss], nanosFromSeconds(gnss[next_gnss].time));
      ++stats.gnss;
      ++next_gnss;
    }
    DeviceStamp stamp;
    stamp.time_startup_ns = nanosFromSeconds(sample.time);
    ++stats.imu;
    const auto result = pipeline.addImuSample(sample, stamp, stamp.time_startup_ns / 1000);
    if (!result.ins_state || nav_out == nullptr || !pipeline.solution().valid) continue;
    const nav::NavSolution* out = &pipeline.solution();
    if (smoother != nullptr) {
      solution = pipeline.solution();
      if (smoother->correct(solution) && finiteSolution(solution)) {
        out = &solution;
        if (smoothing != nullptr) ++smoothing->corrected;
      }
    }
    writeI2navNav(*nav_out, navRecordFromSolution(*out, week));
    ++stats.records_written;
  }
  if (nav_out != nullptr && !*nav_out) return Status::Error("writing the .nav output failed (disk full?)");
  return stats;
}

// Runs `pass` twice: recording, then (after the backward pass) following.
template <typename Pass>
auto smoothedRuns(const EstimatorConfig& config, const nav::MagneticModel* wmm, SmoothingStats* smoothing,
                  const nav::RtsSmootherOptions& options, Pass pass) -> decltype(pass(std::declval<EstimatorPipeline&>(), nullptr)) {
  nav::RtsSmoother smoother(options);
  {
    auto pipeline = EstimatorPipeline::create(config, wmm);
    if (!pipeline) return pipeline.status();
    (*pipeline)->setFilterObserver(&smoother);
    auto forward = pass(**pipeline, nullptr);
    (*pipeline)->setFilterObserver(nullptr);
    if (!forward) return forward;
  }
  if (Status s = smoother.smooth(); !s) return s;
  auto pipeline = EstimatorPipeline::create(config, wmm);
  if (!pipeline) return pipeline.status();
  (*pipeline)->setFilterObserver(&smoother);
  auto result = pass(**pipeline, &smoother);
  (*pipeline)->setFilterObserver(nullptr);
  if (!result) return result;
  if (smoother.diverged()) {
    return Status::Error("--smooth: the second forward run did not repeat the first (the smoother's epochs differ)");
  }
  if (smoothing != nullptr) {
    smoothing->epochs = smoother.epochs();
    smoothing->recorded_bytes = smoother.recordedBytes();
  }
  return result;
}

}  // namespace

Result<LogProcessingStats> processLog(const std::string& in_path, const std::string& out_path,
                                      const ChannelNames& channels, EstimatorPipeline& pipeline) {
  return processLogImpl(in_path, out_path, channels, pipeline, nullptr, nullptr);
}

Result<LogProcessingStats> processLogSmoothed(const std::string& in_path, const std::string& out_path,
                                              const ChannelNames& channels, const EstimatorConfig& config,
                                              const nav::MagneticModel* wmm, SmoothingStats* smoothing,
                                              const nav::RtsSmootherOptions& options) {
  if (smoothing != nullptr) *smoothing = SmoothingStats{};
  return smoothedRuns(config, wmm, smoothing, options, [&](EstimatorPipeline& p, const nav::RtsSmoother* s) {
    // The recording run writes nothing.
    return processLogImpl(in_path, s == nullptr ? std::string() : out_path, channels, p, s, smoothing);
  });
}

Result<I2navProcessingStats> processI2navSmoothed(const std::vector<nav::ImuSample>& imu,
                                                  const std::vector<nav::GnssSample>& gnss,
                                                  const EstimatorConfig& config, const nav::MagneticModel* wmm,
                                                  std::ostream& nav_out, SmoothingStats* smoothing,
                                                  const nav::RtsSmootherOptions& options) {
  if (smoothing != nullptr) *smoothing = SmoothingStats{};
  return smoothedRuns(config, wmm, smoothing, options, [&](EstimatorPipeline& p, const nav::RtsSmoother* s) {
    // The recording run writes nothing.
    return processI2navImpl(imu, gnss, p, s == nullptr ? nullptr : &nav_out, s, smoothing);
  });
}

Result<I2navProcessingStats> processI2nav(const std::vector<nav::ImuSample>& imu,
                                          const std::vector<nav::GnssSample>& gnss, EstimatorPipeline& pipeline,
                                          std::ostream& nav_out) {
  return processI2navImpl(imu, gnss, pipeline, &nav_out, nullptr, nullptr);
}

}  // namespace vn::estimator
