// Offline front ends of the pipeline: an LCM log (vn/lcm_log_io.h), read as fast
// as the CPU allows, and the i2Nav text formats.  Both go through
// EstimatorPipeline exactly as the live process does, so the same inputs give
// the same INS_STATE bit for bit.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "vn/estimator/estimator_pipeline.h"
#include "vn/estimator/i2nav_format.h"
#include "vn/nav/rts_smoother.h"

namespace vn::estimator {

// Channel names: input_prefix "VN200" -> VN200_IMU, VN200_GNSS, VN200_REG_REQ
// (an empty prefix: IMU, ...); output_prefix "" -> INS_STATE, HEAVE, "P" ->
// P_INS_STATE, P_HEAVE.
struct ChannelNames {
  std::string imu, gnss, reg_request, ins_state, heave;
};
ChannelNames channelNames(const std::string& input_prefix, const std::string& output_prefix);

struct LogProcessingStats {
  std::uint64_t events = 0;          // events read from the input log
  std::uint64_t imu = 0, gnss = 0, reg_requests = 0;
  std::uint64_t decode_errors = 0;   // events on an input channel that did not decode
  std::uint64_t ins_state_written = 0, heave_written = 0;
};

// Feeds every IMU / GNSS / REG_REQ event of `in_path` in log order to
// `pipeline`.  With an `out_path`, writes a log with every input event
// (except earlier outputs on the output channels, which are replaced) and the
// new INS_STATE / HEAVE right after the IMU event they were computed from,
// with that event's log time stamp as event time and as utime (live, utime
// is the publication time: everything else is identical).  Errors: unreadable input, unwritable output.
Result<LogProcessingStats> processLog(const std::string& in_path, const std::string& out_path,
                                      const ChannelNames& channels, EstimatorPipeline& pipeline);

struct I2navProcessingStats {
  std::uint64_t imu = 0, gnss = 0;
  std::uint64_t records_written = 0;  // .nav lines (valid solutions only)
};

// Feeds the records in device-time order (a fix before the first IMU sample
// later than it, as KF-GINS does) and writes a .nav line for every output
// with a valid solution.  The .nav week column is config().i2nav_gps_week.
Result<I2navProcessingStats> processI2nav(const std::vector<nav::ImuSample>& imu,
                                          const std::vector<nav::GnssSample>& gnss, EstimatorPipeline& pipeline,
                                          std::ostream& nav_out);

// --smooth (offline only): a forward run recording the error filter's epochs
// (nothing written), the RTS backward pass (vn/nav/rts_smoother.h), then the
// same run again, written as processLog / processI2nav write it but with every
// INS_STATE / .nav line carrying the smoothed solution (HEAVE stays the
// forward one).  Each run has its own pipeline made from `config`.  Errors:
// those of the plain functions, a failed backward pass, a second run that did
// not repeat the first.
struct SmoothingStats {
  std::size_t epochs = 0;          // epochs the smoother kept
  std::size_t recorded_bytes = 0;  // their memory at the largest
  std::uint64_t corrected = 0;     // outputs that carry a smoothed solution
};
Result<LogProcessingStats> processLogSmoothed(const std::string& in_path, const std::string& out_path,
                                              const ChannelNames& channels, const EstimatorConfig& config,
                                              const nav::MagneticModel* wmm, SmoothingStats* smoothing = nullptr,
                                              const nav::RtsSmootherOptions& options = {});
Result<I2navProcessingStats> processI2navSmoothed(const std::vector<nav::ImuSample>& imu,
                                                  const std::vector<nav::GnssSample>& gnss,
                                                  const EstimatorConfig& config, const nav::MagneticModel* wmm,
                                                  std::ostream& nav_out, SmoothingStats* smoothing = nullptr,
                                                  const nav::RtsSmootherOptions& options = {});

// Device time [ns] of a time in seconds, rounded (the i2Nav formats' times).
std::int64_t nanosFromSeconds(double seconds);

}  // namespace vn::estimator
