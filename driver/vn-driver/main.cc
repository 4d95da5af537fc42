// vn-driver: owns the VN-200's serial port, configures it, streams its
// output and serves register requests; or decodes a raw capture.  Flags,
// LCM and signals; the state machine is DriverRuntime's, the decoding
// CaptureDecoder's (libvn_driver).
#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include <sched.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>

#include "vn/driver/capture_decoder.h"
#include "vn/protocol/cli_checks.h"
#include "vn/protocol/file_replacement.h"
#include "vn/protocol/partial_on_signal.h"
#include "vn/protocol/stderr_log.h"
#include "vn/driver/channel_filter.h"
#include "vn/driver/driver_config.h"
#include "vn/driver/driver_runtime.h"
#include "vn/reg_request_t.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

// Exit codes, as --help documents them.
constexpr int kExitOk = 0;
constexpr int kExitUsage = 1;
constexpr int kExitLcm = 2;
constexpr int kExitConfig = 3;
constexpr int kExitDecode = 4;

class LcmTransport : public vn::driver::Transport {
 public:
  explicit LcmTransport(lcm::LCM& lcm) : lcm_(lcm) {}
  void bind(vn::driver::DriverRuntime& runtime) {
    runtime_ = &runtime;
    lcm_.subscribe(runtime.requestChannel(), &LcmTransport::onRequest, this);
  }
  bool publish(const std::string& channel, std::span<const std::uint8_t> bytes) override {
    return lcm_.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size())) == 0;
  }
  void poll(std::chrono::milliseconds timeout) override { lcm_.handleTimeout(static_cast<int>(timeout.count())); }

 private:
  void onRequest(const lcm::ReceiveBuffer*, const std::string&, const vn::reg_request_t* request) {
    spdlog::info("register request {} from '{}': op {} register {}", request->request_id, request->client,
                 static_cast<int>(request->op), request->register_id);
    if (runtime_ != nullptr) runtime_->submit(*request);
  }
  lcm::LCM& lcm_;
  vn::driver::DriverRuntime* runtime_ = nullptr;
};

int decode(const std::string& capture, const std::string& out, bool text, bool stats, const std::string& prefix,
           bool time_every_packet) {
  vn::driver::CaptureDecoderOptions options;
  if (!prefix.empty()) options.prefix = prefix;
  options.time_for_every_packet = time_every_packet;
  vn::driver::CaptureDecoder decoder(options);
  // --out is replaced only by a complete log: OUT.partial until the capture
  // is decoded (a capture that fails half way, or Ctrl-C, leaves no half log).
  std::optional<vn::protocol::FileReplacement> out_file;
  if (!out.empty()) {
    out_file.emplace(out);
    if (auto folder = out_file->checkFolder(); !folder) {
      spdlog::error("{}", folder.message());
      return kExitDecode;
    }
    vn::cli::removePartialOnSignal(*out_file);
    if (auto opened = decoder.openLcmLog(out_file->partialPath()); !opened) {
      spdlog::error("{}", opened.message());
      return kExitDecode;
    }
  }
  if (text || out.empty()) decoder.setText(stdout);
  auto done = vn::driver::decodeCaptureFile(capture, decoder);
  if (stats) std::fputs(decoder.statsText().c_str(), stderr);
  if (!done) {
    spdlog::error("{}", done.message());
    return kExitDecode;
  }
  if (out_file) {
    decoder = vn::driver::CaptureDecoder();  // closes the LCM log before it takes its name
    if (auto committed = out_file->commit(); !committed) {
      spdlog::error("{}", committed.message());
      return kExitDecode;
    }
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  vn::cli::logToStderr();  // errors and logs apart from the data on stdout
  CLI::App app{
      "vn-driver: talks to a VectorNav VN-200 on a serial port, configures its binary outputs, publishes\n"
      "what it sends on <prefix>_IMU, _GNSS, _GNSS_SATINFO, _GNSS_RAW, _INS and _TIME (packets with only\n"
      "time fields; every packet with --time-every-packet), its health on\n"
      "<prefix>_STATUS (1 Hz) and serves <prefix>_REG_REQ -> <prefix>_REG_REPLY.  Reconnects with back-off\n"
      "(250 ms doubling to max_backoff_ms, 5 s) when the port vanishes and reconfigures after a device reset.\n"
      "A port that is missing or cannot be opened, or a device that does not start, is logged at warning level\n"
      "with the reason at the first failure, then only when the reason changes or once every 60 s while it\n"
      "lasts (VN200_STATUS's last_error has every one); getting the device back is logged once.\n"
      "With --decode it reads a --raw-log capture instead: text lines (--text, the default) or an LCM log\n"
      "(--out), and --stats counts messages, CRC/checksum failures and discarded bytes.\n\n"
      "Exit codes: 0 stopped by SIGINT/SIGTERM (or decode done); 1 bad flags (also a --config or --decode\n"
      "file that does not exist); 2 cannot reach LCM; 3 bad configuration (config file, rates, outputs the\n"
      "baud cannot carry, --raw-log not writable, a --port that is not a serial port);\n"
      "4 decode failed (capture unreadable, output not writable)."};
  std::string config_path, port, prefix, lcm_url, raw_log, capture, out;
  std::uint32_t baud = 0;
  bool allow_writes = false, text = false, stats = false, time_every_packet = false, realtime = false;
  app.add_option("--port", port, "Serial port of the VN-200 (e.g. /dev/ttyUSB0 or a vn-sim pty)");
  app.add_option("--baud", baud, "Baud rate to run the link at (default: config, 921600)");
  app.add_option("--config", config_path, "Driver YAML (port, baud, prefix, outputs, timeouts)")
      ->check(CLI::ExistingFile);
  app.add_option("--prefix", prefix, "Channel prefix (default: config, VN200): <prefix>_STATUS, ...");
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or LCM's default)");
  app.add_flag("--allow-writes", allow_writes, "Accept register writes and state-changing commands");
  app.add_flag("--time-every-packet", time_every_packet,
               "Publish <prefix>_TIME for every packet with a time field, not only for packets that make no "
               "IMU/GNSS/INS message (their time block is in those messages already); --decode follows the same rule");
  app.add_flag("--realtime", realtime,
               "Try to run the streaming threads SCHED_FIFO (priority 10; needs CAP_SYS_NICE or an rtprio limit); "
               "says so and carries on normally when the system refuses");
  app.add_option("--raw-log", raw_log, "Append every byte read from the port to this file (a raw capture)");
  auto* decode_opt = app.add_option("--decode", capture, "Decode this raw capture instead of running a port")
                         ->check(CLI::ExistingFile);
  app.add_option("--out", out, "--decode: write the LCM messages to this LCM log")->needs(decode_opt);
  app.add_flag("--text", text, "--decode: one text line per message on stdout (default without --out)")
      ->needs(decode_opt);
  app.add_flag("--stats", stats, "--decode: counts per message type, CRC/checksum failures, bytes discarded "
                                 "(on stderr)")
      ->needs(decode_opt);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }

  vn::driver::DriverRuntimeOptions options;
  if (!config_path.empty()) {
    auto loaded = vn::driver::loadDriverConfig(config_path);
    if (!loaded) {
      spdlog::error("{}", loaded.message());
      return kExitConfig;
    }
    options.config = *loaded;
  }
  if (!capture.empty()) return decode(capture, out, text, stats, prefix.empty() ? options.config.prefix : prefix, time_every_packet);

  if (!port.empty()) options.config.port = port;
  if (baud != 0) options.config.baud = baud;
  if (!prefix.empty()) options.config.prefix = prefix;
  if (options.config.port.empty()) {
    spdlog::error("no serial port: give --port or 'port:' in the config");
    return kExitUsage;
  }
  // A folder or a regular file never becomes a serial port: retrying it
  // with back-off (right for a port that is missing) would hide the typo.
  if (auto bad = vn::cli::notASerialPort(options.config.port); !bad.empty()) {
    spdlog::error("{}", bad);
    return kExitConfig;
  }
  std::ofstream raw;
  if (!raw_log.empty()) {
    raw.open(raw_log, std::ios::binary | std::ios::app);
    if (!raw) {
      spdlog::error("cannot open --raw-log {}: give a writable file", raw_log);
      return kExitConfig;
    }
    options.raw_log = &raw;
  }
  options.allow_writes = allow_writes;
  options.time_for_every_packet = time_every_packet;
  options.on_event = [](vn::driver::EventLevel level, const std::string& event) {
    if (level == vn::driver::EventLevel::kWarn) spdlog::warn("{}", event);
    else spdlog::info("{}", event);
  };

  // UDP sockets inherited from a parent are its own: the filter below must not touch them.
  const auto udp_port = vn::driver::lcmUdpPort(lcm_url);
  const auto inherited = udp_port ? vn::driver::udpSocketsBoundTo(*udp_port) : std::vector<std::uint64_t>{};
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    spdlog::error("cannot reach LCM at '{}': {}", lcm_url.empty() ? "default" : lcm_url, vn::cli::kLcmUrlHint);
    return kExitLcm;
  }
  LcmTransport transport(lcm);
  auto runtime = vn::driver::DriverRuntime::create(std::move(options), transport);
  if (!runtime) {
    spdlog::error("{}", runtime.message());
    return kExitConfig;
  }
  transport.bind(*runtime);
  // Only <prefix>_REG_REQ is for us: the kernel drops the rest of the bus
  // (our own IMU stream included) instead of waking LCM's receive thread.
  if (udp_port) {
    auto filtered = vn::driver::keepOnlyLcmChannel(*udp_port, runtime->requestChannel(), inherited);
    if (!filtered)
      spdlog::warn("receiving every LCM channel (costs CPU, works): {}", filtered.message());
  }
  if (realtime) {
    // This thread (set after LCM started its receive thread) and the reader
    // thread the runtime starts from it, which inherits the policy: the
    // serial read -> publish path, not the bus traffic LCM receives.
    sched_param param{};
    param.sched_priority = 10;
    if (::sched_setscheduler(0, SCHED_FIFO, &param) == 0)
      spdlog::info("--realtime: streaming threads run SCHED_FIFO priority 10");
    else
      spdlog::warn("--realtime: SCHED_FIFO refused ({}); running at normal priority", std::strerror(errno));
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGPIPE, SIG_IGN);
  spdlog::info("vn-driver on {}, status on {}", runtime->status().port, runtime->statusChannel());
  runtime->run(g_stop);
  spdlog::info("vn-driver stopped");
  return kExitOk;
}
