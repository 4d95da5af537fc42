#include "vn/estimator/log_processing.h"

#include <cmath>

#include "vn/estimator/lcm_log_io.h"

#include "vn/reg_request_t.hpp"

namespace vn::estimator {
namespace {

// Encodes `msg` into `buffer` (kept between calls) and writes it as one event.
template <typename Msg>
bool writeMessage(LcmLogWriter& log, const std::string& channel, std::int64_t timestamp, const Msg& msg,
                  std::vector<std::uint8_t>& buffer) {
  const int size = msg.getEncodedSize();
  if (buffer.size() < static_cast<std::size_t>(size)) buffer.resize(static_cast<std::size_t>(size));
  if (msg.encode(buffer.data(), 0, size) != size) return false;
  return log.write(channel, timestamp, buffer.data(), size);
}

}  // namespace

ChannelNames channelNames(const std::string& input_prefix, const std::string& output_prefix) {
  const std::string in = input_prefix.empty() ? "" : input_prefix + "_";
  const std::string out = output_prefix.empty() ? "" : output_prefix + "_";
  return {in + "IMU", in + "GNSS", in + "REG_REQ", out + "INS_STATE", out + "HEAVE"};
}

std::int64_t nanosFromSeconds(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * 1e9)); }

Result<LogProcessingStats> processLog(const std::string& in_path, const std::string& out_path,
                                      const ChannelNames& channels, EstimatorPipeline& pipeline) {
  auto in = LcmLogReader::open(in_path);
  if (!in) return in.status();
  std::unique_ptr<LcmLogWriter> out;
  if (!out_path.empty()) {
    auto created = LcmLogWriter::create(out_path);
    if (!created) return created.status();
    out = std::move(*created);
  }
  LogProcessingStats stats;
  vn::imu_t imu;
  vn::gnss_t gnss;
  vn::reg_request_t request;
  std::vector<std::uint8_t> buffer(4096);
  auto write_failed = [&] { return Status::Error(out_path + ": writing the output log failed (disk full?)"); };

  while (const LcmLogEvent* event = (*in)->next()) {
    ++stats.events;
    const std::string_view ch = event->channel;
    if (ch == channels.ins_state || ch == channels.heave) continue;  // replaced by this run's outputs
    if (out && !out->write(ch, event->timestamp, event->data, event->datalen)) return write_failed();
    if (ch == channels.imu) {
      if (imu.decode(event->data, 0, event->datalen) < 0) {
        ++stats.decode_errors;
        continue;
      }
      ++stats.imu;
      const auto result = pipeline.addImu(imu, event->timestamp);
      if (out && result.ins_state) {
        if (!writeMessage(*out, channels.ins_state, event->timestamp, pipeline.insState(), buffer))
          return write_failed();
        ++stats.ins_state_written;
      }
      if (out && result.heave) {
        if (!writeMessage(*out, channels.heave, event->timestamp, pipeline.heave(), buffer)) return write_failed();
        ++stats.heave_written;
      }
    } else if (ch == channels.gnss) {
      if (gnss.decode(event->data, 0, event->datalen) < 0) {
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
  return stats;
}

Result<I2navProcessingStats> processI2nav(const std::vector<nav::ImuSample>& imu,
                                          const std::vector<nav::GnssSample>& gnss, EstimatorPipeline& pipeline,
                                          std::ostream& nav_out) {
  I2navProcessingStats stats;
  std::size_t next_gnss = 0;
  const int week = pipeline.config().i2nav_gps_week;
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
    if (result.ins_state && pipeline.solution().valid) {
      writeI2navNav(nav_out, navRecordFromSolution(pipeline.solution(), week));
      ++stats.records_written;
    }
  }
  if (!nav_out) return Status::Error("writing the .nav output failed (disk full?)");
  return stats;
}

}  // namespace vn::estimator
