// vn-estimator: the host INS/heave process.  Flags, LCM wiring and signals
// only; everything else is vn::estimator::EstimatorPipeline and its offline
// front ends (log_processing.h).
#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "vn/protocol/cli_checks.h"
#include "vn/protocol/partial_on_signal.h"
#include "vn/protocol/stderr_log.h"
#include "vn/estimator/estimator_config.h"
#include "vn/estimator/estimator_pipeline.h"
#include "vn/protocol/file_replacement.h"
#include "vn/estimator/i2nav_format.h"
#include "vn/estimator/log_processing.h"
#include "vn/lcm_log_io.h"
#include "vn/nav/wmm.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitConfig = 1;
constexpr int kExitRuntime = 2;

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

std::int64_t nowMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void logStats(const vn::estimator::PipelineStats& s) {
  spdlog::info(
      "imu {} accepted, {} duplicate, {} out of order, {} rejected; gnss {} accepted, {} duplicate, {} out of order, "
      "{} rejected, {} other time base; {} device restarts, {} navigator resets; {} IMU gaps bridged ({:.3f} s of "
      "device time lost upstream); {} INS_STATE, {} HEAVE{}{}",
      s.imu_accepted, s.imu_duplicates, s.imu_out_of_order, s.imu_rejected, s.gnss_accepted, s.gnss_duplicates,
      s.gnss_out_of_order, s.gnss_rejected, s.gnss_other_time_base, s.device_restarts, s.navigator_resets,
      s.imu_gaps_bridged, s.imu_bridged_s, s.ins_state_outputs, s.heave_outputs,
      s.last_error.empty() ? "" : "; last error: ", s.last_error);
}

// The LCM URL to open: --lcm-url, else $LCM_DEFAULT_URL, else LCM's default,
// with a kernel receive buffer of `bytes` for udpm (the default 208 KiB holds
// ~50 ms of the bus at 10x: every message on the group lands in it, not only
// the subscribed channels).  A URL that sets recv_buf_size keeps its own.
std::string liveLcmUrl(std::string url, long bytes) {
  if (url.empty()) {
    const char* env = std::getenv("LCM_DEFAULT_URL");
    url = env != nullptr && *env != '\0' ? env : "udpm://239.255.76.67:7667?ttl=0";
  }
  if (bytes <= 0 || url.rfind("udpm://", 0) != 0 || url.find("recv_buf_size=") != std::string::npos) return url;
  return url + (url.find('?') == std::string::npos ? "?" : "&") + "recv_buf_size=" + std::to_string(bytes);
}

// Why `path` is not an LCM log to read, or empty when it starts like one:
// the log reader stops quietly at the first bytes without the event sync
// word (a log cut short by a crash ends that way), so a file of something
// else would "process" into an empty result and exit 0.
std::string notAnLcmLog(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[4] = {};
  if (!in.read(reinterpret_cast<char*>(head), sizeof head))
    return path + " is empty or shorter than one LCM event: give a log lcm-logger or --record wrote";
  if (head[0] != 0xED || head[1] != 0xA1 || head[2] != 0xDA || head[3] != 0x01)
    return path + " is not an LCM log (no event sync word 0xEDA1DA01 at its start): give a log lcm-logger or "
                  "--record wrote";
  return {};
}

// Live: decodes into kept messages and publishes from a kept buffer, so a
// message costs no allocation beyond LCM's own.
class LiveNode {
 public:
  LiveNode(lcm::LCM& lcm, vn::estimator::EstimatorPipeline& pipeline, vn::estimator::ChannelNames channels,
           vn::lcmlog::LcmLogWriter* record)
      : lcm_(lcm), pipeline_(pipeline), channels_(std::move(channels)), record_(record), buffer_(4096) {}

  void subscribe() {
    // LCM queues at most 30 messages per subscription between its receive
    // thread and handle() and drops the rest: 7.5 ms of IMU at 10x (4000/s),
    // less than one scheduling delay on a loaded machine - in the 10x demo
    // that dropped about one IMU message in seven.  A lost increment is lost
    // motion, so the queue holds a second of IMU (LCM's ring buffer, not
    // this process, bounds the memory).
    lcm_.subscribe(channels_.imu, &LiveNode::onImu, this)->setQueueCapacity(kImuQueueCapacity);
    lcm_.subscribe(channels_.gnss, &LiveNode::onGnss, this)->setQueueCapacity(kOtherQueueCapacity);
    lcm_.subscribe(channels_.reg_request, &LiveNode::onRegRequest, this)->setQueueCapacity(kOtherQueueCapacity);
  }
  static constexpr int kImuQueueCapacity = 4000;
  static constexpr int kOtherQueueCapacity = 200;

  // Puts what --record buffered on disk (the main loop: once a second).
  void flushRecord() {
    if (record_ != nullptr && !record_failed_ && !record_->flushNow()) recordFailed();
  }
  // Flushes and closes the --record log; false when any of it could not be written.
  bool closeRecord() {
    if (record_ == nullptr) return true;
    if (!record_->close() && !record_failed_) recordFailed();
    return !record_failed_;
  }

 private:
  void onImu(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    record(channel, rbuf->recv_utime, rbuf->data, rbuf->data_size);
    if (imu_.decode(rbuf->data, 0, rbuf->data_size) < 0) return;
    const auto out = pipeline_.addImu(imu_, nowMicros());
    if (out.ins_state) publish(channels_.ins_state, pipeline_.insState());
    if (out.heave) publish(channels_.heave, pipeline_.heave());
  }
  void onGnss(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    record(channel, rbuf->recv_utime, rbuf->data, rbuf->data_size);
    if (gnss_.decode(rbuf->data, 0, rbuf->data_size) >= 0) pipeline_.addGnss(gnss_);
  }
  void onRegRequest(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    record(channel, rbuf->recv_utime, rbuf->data, rbuf->data_size);
    if (request_.decode(rbuf->data, 0, rbuf->data_size) >= 0) pipeline_.addRegRequest(request_);
  }
  template <typename Msg>
  void publish(const std::string& channel, const Msg& msg) {
    const int size = msg.getEncodedSize();
    if (buffer_.size() < static_cast<std::size_t>(size)) buffer_.resize(static_cast<std::size_t>(size));
    if (msg.encode(buffer_.data(), 0, size) != size) return;
    lcm_.publish(channel, buffer_.data(), static_cast<unsigned>(size));
    record(channel, msg.utime, buffer_.data(), static_cast<unsigned>(size));
  }
  // --record: exactly what this process received and published, for a
  // --log replay on the very same inputs; the same writer as --log --out
  // (lcm-logger's format: event number, receive/publish time, channel, bytes).
  void record(const std::string& channel, std::int64_t utime, const void* data, unsigned size) {
    if (record_ == nullptr || record_failed_) return;
    if (!record_->write(channel, utime, data, static_cast<std::int32_t>(size))) recordFailed();
  }

  void recordFailed() {
    record_failed_ = true;
    spdlog::error("--record: writing the log failed (disk full?); recording stops, estimation goes on");
  }

  lcm::LCM& lcm_;
  vn::estimator::EstimatorPipeline& pipeline_;
  vn::estimator::ChannelNames channels_;
  vn::lcmlog::LcmLogWriter* record_;
  std::vector<std::uint8_t> buffer_;
  vn::imu_t imu_;
  vn::gnss_t gnss_;
  vn::reg_request_t request_;
  bool record_failed_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  vn::cli::logToStderr();  // errors and logs apart from the data on stdout
  CLI::App app{
      "vn-estimator: the host GNSS/INS filter and heave filter for the VN-200.\n"
      "Live (default): subscribes <prefix>_IMU, <prefix>_GNSS and <prefix>_REG_REQ (KMD/KAD requests), publishes\n"
      "INS_STATE and HEAVE (or <output-prefix>_INS_STATE, <output-prefix>_HEAVE).\n"
      "--log IN.lcm [--out OUT.lcm]: the same from an LCM log, as fast as the CPU allows; OUT has the inputs and\n"
      "the outputs.  --imu FILE.txt --gnss FILE.pos --out FILE.nav: the i2Nav/KF-GINS text formats.\n\n"
      "Exit codes: 0 finished, or stopped by SIGINT/SIGTERM; 1 bad flags, configuration or input files;\n"
      "2 runtime error (LCM unavailable, an output that cannot be written)."};
  std::string prefix = "VN200", output_prefix, lcm_url, config_path, data_dir = VN_DATA_DIR;
  std::string log_path, out_path, imu_path, gnss_path, record_path;
  double stats_interval = 10.0;
  bool smooth = false;
  long recv_buffer = 4L << 20;
  app.add_option("--prefix", prefix, "Input channel prefix: <prefix>_IMU, <prefix>_GNSS, <prefix>_REG_REQ")
      ->capture_default_str();
  app.add_option("--output-prefix", output_prefix,
                 "Output channel prefix: <P>_INS_STATE, <P>_HEAVE (default none: INS_STATE, HEAVE)");
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or LCM's default)");
  app.add_option("--config", config_path, "Estimator YAML (docs/vn-estimator-example.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--data-dir", data_dir, "Folder with wmm/WMM2025.COF (magnetometer reference field)")
      ->capture_default_str();
  auto* log_opt = app.add_option("--log", log_path, "Process this LCM log instead of the live bus")
                      ->check(CLI::ExistingFile);
  app.add_option("--out", out_path, "With --log: output LCM log; with --imu/--gnss: the .nav result (required)");
  auto* imu_opt = app.add_option("--imu", imu_path, "i2Nav IMU increments file (t dtheta[3] rad dv[3] m/s)")
                      ->check(CLI::ExistingFile);
  auto* gnss_opt = app.add_option("--gnss", gnss_path, "i2Nav GNSS .pos file (t lat lon h sigmaN sigmaE sigmaD)")
                       ->check(CLI::ExistingFile);
  auto* record_opt = app.add_option("--record", record_path,
                                    "Live: also write every input received and output published to this LCM log "
                                    "(replay it with --log for the same results)");
  auto* smooth_opt = app.add_flag(
      "--smooth", smooth,
      "With --log/--out or --imu/--gnss/--out: forward-backward (RTS) smoothed solution in the output (two forward "
      "runs and a backward pass; HEAVE stays the forward one)");
  app.add_option("--stats-interval", stats_interval, "Live: seconds between statistics log lines (0: never)")
      ->capture_default_str()->check(vn::cli::NonNegative());
  app.add_option("--recv-buffer", recv_buffer,
                 "Live, udpm: kernel receive buffer in bytes (recv_buf_size; the kernel caps it at "
                 "net.core.rmem_max); 0 keeps the system default; a URL with recv_buf_size keeps its own")
      ->capture_default_str()->check(vn::cli::NonNegative());
  log_opt->excludes(imu_opt)->excludes(gnss_opt)->excludes(record_opt);
  imu_opt->excludes(record_opt);
  imu_opt->needs(gnss_opt);
  gnss_opt->needs(imu_opt);
  smooth_opt->excludes(record_opt);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitConfig;  // --help is 0; every flag error is 1
  }
  const bool i2nav = !imu_path.empty();
  if (i2nav && out_path.empty()) {
    spdlog::error("--imu/--gnss need --out FILE.nav for the result");
    return kExitConfig;
  }
  if (smooth && out_path.empty()) {
    spdlog::error("--smooth needs --log IN.lcm --out OUT.lcm or --imu/--gnss --out FILE.nav (offline only)");
    return kExitConfig;
  }
  if (!log_path.empty() && !out_path.empty()) {
    std::error_code ec;
    if (std::filesystem::equivalent(log_path, out_path, ec)) {
      spdlog::error("--out {} is the --log file itself: give another path (the output holds the inputs and the "
                    "outputs, so it would replace the recording)", out_path);
      return kExitConfig;
    }
  }
  if (!log_path.empty()) {
    if (auto bad = notAnLcmLog(log_path); !bad.empty()) {
      spdlog::error("{}", bad);
      return kExitConfig;
    }
  }
  if (!i2nav && log_path.empty() && !out_path.empty()) {
    spdlog::error("--out needs --log (an LCM log) or --imu/--gnss (i2Nav files)");
    return kExitConfig;
  }

  auto config = config_path.empty() ? vn::estimator::estimatorConfigFromYamlText("{}")
                                    : vn::estimator::loadEstimatorConfig(config_path);
  if (!config) {
    spdlog::error("{}", config.message());
    return kExitConfig;
  }
  auto wmm = vn::nav::MagneticModel::load(data_dir + "/wmm/WMM2025.COF");
  if (!wmm) {
    spdlog::error("{} (set --data-dir to the folder holding wmm/)", wmm.message());
    return kExitConfig;
  }
  auto pipeline = vn::estimator::EstimatorPipeline::create(*config, &*wmm);
  if (!pipeline) {
    spdlog::error("{}", pipeline.message());
    return kExitConfig;
  }
  const auto channels = vn::estimator::channelNames(prefix, output_prefix);

  if (i2nav) {
    auto imu = vn::estimator::readI2navImuFile(imu_path);
    if (!imu) {
      spdlog::error("{}", imu.message());
      return kExitConfig;
    }
    auto gnss = vn::estimator::readI2navGnssFile(gnss_path, config->i2nav_num_sats);
    if (!gnss) {
      spdlog::error("{}", gnss.message());
      return kExitConfig;
    }
    vn::protocol::FileReplacement nav_file(out_path);  // out_path is replaced only by a complete result
    if (auto folder = nav_file.checkFolder(); !folder.ok()) {
      spdlog::error("{}", folder.message());
      return kExitRuntime;
    }
    vn::cli::removePartialOnSignal(nav_file);
    std::ofstream nav(nav_file.partialPath());
    if (!nav) {
      spdlog::error("{}: cannot open for writing", nav_file.partialPath());
      return kExitRuntime;
    }
    const auto start = std::chrono::steady_clock::now();
    vn::estimator::SmoothingStats smoothing;
    auto stats = smooth ? vn::estimator::processI2navSmoothed(*imu, *gnss, *config, &*wmm, nav, &smoothing)
                        : vn::estimator::processI2nav(*imu, *gnss, **pipeline, nav);
    nav.close();
    if (!stats || !nav) {
      spdlog::error("{}: {}", out_path, stats ? "writing failed" : stats.message());
      return kExitRuntime;
    }
    if (auto committed = nav_file.commit(); !committed.ok()) {
      spdlog::error("{}", committed.message());
      return kExitRuntime;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    spdlog::info("{} IMU records, {} fixes -> {} .nav lines in {:.2f} s", stats->imu, stats->gnss,
                 stats->records_written, seconds);
    if (smooth) {
      spdlog::info("--smooth: {} epochs ({:.1f} MB), {} lines smoothed", smoothing.epochs,
                   static_cast<double>(smoothing.recorded_bytes) / 1e6, smoothing.corrected);
    } else {
      logStats((*pipeline)->stats());
    }
    return kExitOk;
  }

  if (!log_path.empty()) {
    // processLog writes OUT.partial and renames it when complete (FileReplacement); a signal must not
    // leave the partial file behind.
    if (!out_path.empty()) vn::cli::removePartialOnSignal(vn::protocol::FileReplacement(out_path));
    const auto start = std::chrono::steady_clock::now();
    vn::estimator::SmoothingStats smoothing;
    auto stats = smooth ? vn::estimator::processLogSmoothed(log_path, out_path, channels, *config, &*wmm, &smoothing)
                        : vn::estimator::processLog(log_path, out_path, channels, **pipeline);
    if (!stats) {
      spdlog::error("{}", stats.message());
      return stats.message().rfind(log_path, 0) == 0 ? kExitConfig : kExitRuntime;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    spdlog::info("{}: {} events ({} IMU, {} GNSS, {} requests, {} undecodable) -> {} INS_STATE, {} HEAVE in {:.2f} s",
                 log_path, stats->events, stats->imu, stats->gnss, stats->reg_requests, stats->decode_errors,
                 stats->ins_state_written, stats->heave_written, seconds);
    if (smooth) {
      spdlog::info("--smooth: {} epochs ({:.1f} MB), {} INS_STATE smoothed", smoothing.epochs,
                   static_cast<double>(smoothing.recorded_bytes) / 1e6, smoothing.corrected);
    } else {
      logStats((*pipeline)->stats());
    }
    return kExitOk;
  }

  const std::string url = liveLcmUrl(lcm_url, recv_buffer);
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    spdlog::error("cannot open LCM at {}: {}", url, vn::cli::kLcmUrlHint);
    return kExitRuntime;
  }
  std::unique_ptr<vn::lcmlog::LcmLogWriter> record;
  if (!record_path.empty()) {
    auto created = vn::lcmlog::LcmLogWriter::create(record_path);
    if (!created) {
      spdlog::error("--record {}", created.message());
      return kExitRuntime;
    }
    record = std::move(*created);
  }
  LiveNode node(lcm, **pipeline, channels, record.get());
  node.subscribe();
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  spdlog::info("vn-estimator: {} -> {}, {}", channels.imu, channels.ins_state, channels.heave);
  auto next_stats = std::chrono::steady_clock::now() + std::chrono::duration<double>(stats_interval);
  // --record reaches the disk at least once a second (a reader of the growing
  // file, or a kill -9, loses at most that much), not only when its 128 KiB
  // buffer fills.
  auto next_flush = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (!g_stop) {
    // Bounded wait: the loop notices a signal within 100 ms and never spins.
    if (lcm.handleTimeout(100) < 0) {
      if (g_stop) break;  // the signal interrupted the wait
      spdlog::error("LCM receive failed");
      return kExitRuntime;
    }
    if (record && std::chrono::steady_clock::now() >= next_flush) {
      node.flushRecord();
      next_flush = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    }
    if (stats_interval > 0 && std::chrono::steady_clock::now() >= next_stats) {
      logStats((*pipeline)->stats());
      next_stats += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(stats_interval));
    }
  }
  logStats((*pipeline)->stats());
  if (!node.closeRecord()) {
    spdlog::error("--record {}: the log is incomplete (a write failed)", record_path);
    return kExitRuntime;
  }
  spdlog::info("vn-estimator: stopped");
  return kExitOk;
}
