// vn-driver: owns the VN-200's serial port, configures it, streams its
// output and serves register requests.  Flags, LCM, signals and the
// connection state machine; the device logic is libvn_driver's.
#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <vector>
#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <optional>
#include <string>
#include <thread>

#include "vn/driver/device_session.h"
#include "vn/driver/driver_config.h"
#include "vn/driver/message_builder.h"
#include "vn/driver/rate_meter.h"
#include "vn/driver/register_service.h"
#include "vn/driver/startup.h"
#include "vn/protocol/binary_output.h"
#include "vn/protocol/error_code.h"
#include "vn/status_t.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using vn::driver::hostMicros;

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

// Exit codes, as --help documents them.
constexpr int kExitOk = 0;
constexpr int kExitUsage = 1;
constexpr int kExitLcm = 2;
constexpr int kExitConfig = 3;

struct Driver {
  vn::driver::DriverConfig config;
  std::vector<vn::driver::OutputRequest> outputs;
  lcm::LCM* lcm = nullptr;
  std::string status_channel, reply_channel, request_channel;
  std::ofstream raw_log;
  vn::driver::RegisterService service;
  vn::status_t status{};
  bool reset_seen = false;
  // A tool turned ASCII output on (register 6): its lines no longer mean a reset.
  bool ascii_output_expected = false;
  vn::protocol::binary::BinaryOutput decoded;
  Clock::time_point last_status{};
  // Data messages: one per channel a packet has fields for (docs/channels.md),
  // encoded into a kept buffer so publishing does not allocate per packet.
  vn::driver::MessageBuilder builder;
  vn::driver::ChannelRates rates;
  int packets_rate = -1;
  std::array<std::string, 6> channels;
  std::array<int, 6> channel_rate{};
  std::vector<std::uint8_t> encoded = std::vector<std::uint8_t>(65536);

  template <typename M>
  void publishData(int index, const M& msg, std::int64_t now) {
    int size = msg.getEncodedSize();
    if (static_cast<std::size_t>(size) > encoded.size()) encoded.resize(static_cast<std::size_t>(size));
    if (msg.encode(encoded.data(), 0, size) != size || lcm->publish(channels[index], encoded.data(), static_cast<unsigned>(size)) != 0) {
      ++status.publish_failures;
      return;
    }
    rates.count(channel_rate[index], now);
  }
  void publishPacket(std::int64_t now) {
    using vn::driver::Message;
    auto set = builder.build(decoded, now);
    if (set.has(Message::kImu)) publishData(0, builder.imu(), now);
    if (set.has(Message::kGnss)) publishData(1, builder.gnss(), now);
    if (set.has(Message::kGnssSatInfo)) publishData(2, builder.gnssSatInfo(), now);
    if (set.has(Message::kGnssRaw)) publishData(3, builder.gnssRaw(), now);
    if (set.has(Message::kIns)) publishData(4, builder.ins(), now);
    if (set.has(Message::kTiming)) publishData(5, builder.timing(), now);
  }

  void setLink(std::int8_t state) {
    if (status.link_state == state) return;
    status.link_state = state;
    publishStatus();
  }
  void error(const std::string& message) {
    spdlog::warn("{}", message);
    status.last_error = message;
    status.last_error_utime = hostMicros();
  }
  void publishStatus() {
    status.utime = hostMicros();
    status.requests_handled = static_cast<std::int64_t>(service.handled());
    status.requests_failed = static_cast<std::int64_t>(service.failed());
    status.n_rates = static_cast<std::int16_t>(status.rate_names.size());
    if (lcm->publish(status_channel, &status) != 0) ++status.publish_failures;
    last_status = Clock::now();
  }
  void onMessage(const vn::protocol::Message& m) {
    status.last_packet_utime = hostMicros();
    if (raw_log.is_open()) raw_log.write(reinterpret_cast<const char*>(m.bytes.data()), static_cast<std::streamsize>(m.bytes.size()));
    if (m.kind == vn::protocol::MessageKind::kBinary) {
      ++status.packets_binary;
      const std::int64_t now = status.last_packet_utime;
      rates.count(packets_rate, now);
      if (!vn::protocol::binary::decodePacket(m.bytes, decoded).ok()) return;
      if (decoded.present.has(vn::protocol::binary::Group::kTime, vn::protocol::binary::time::kTimeStartup)) {
        status.has_device_time = true;
        status.time_startup_ns = static_cast<std::int64_t>(decoded.time.startup_ns);
      }
      publishPacket(now);
      return;
    }
    if (m.kind == vn::protocol::MessageKind::kAsciiVn) {
      ++status.packets_ascii;
      std::string_view text(reinterpret_cast<const char*>(m.bytes.data()), m.bytes.size());
      std::string_view header = text.substr(1, text.find_first_of(",*") - 1);
      if (header == "VNERR") {
        ++status.device_errors;
        unsigned code = 0;
        auto comma = text.find(',');
        if (comma != std::string_view::npos) code = static_cast<unsigned>(std::strtoul(std::string(text.substr(comma + 1, 2)).c_str(), nullptr, 16));
        status.last_device_error_code = static_cast<std::int16_t>(code);
        status.last_device_error_name = std::string(vn::protocol::errorName(static_cast<std::uint8_t>(code)));
      } else if (!ascii_output_expected && vn::driver::isAsyncAsciiHeader(header)) {
        // ASCII async output is off in our configuration: the device reset
        // (or was restored to factory settings) and needs configuring again.
        reset_seen = true;
      }
    }
  }
  void fillCounters(const vn::driver::DeviceSession& session, const vn::protocol::StreamStats& base) {
    const auto& s = session.parser().stats();
    status.bytes_received = static_cast<std::int64_t>(base.bytes_received + s.bytes_received);
    status.bytes_discarded = static_cast<std::int64_t>(base.bytes_discarded + s.bytes_discarded);
    status.crc_failures = static_cast<std::int64_t>(base.binary_crc_failures + s.binary_crc_failures);
    status.checksum_failures = static_cast<std::int64_t>(base.ascii_checksum_failures + s.ascii_checksum_failures);
    status.resyncs = static_cast<std::int64_t>(base.resyncs + s.resyncs);
  }
  void handleRequest(const lcm::ReceiveBuffer*, const std::string&, const vn::reg_request_t* request) {
    spdlog::info("register request {} from '{}': op {} register {}", request->request_id, request->client,
                 static_cast<int>(request->op), request->register_id);
    if (auto full = service.submit(*request)) publishReply(*full);
  }
  void publishReply(vn::reg_reply_t& reply) {
    if (!reply.ok) spdlog::info("request {}: {}", reply.request_id, reply.message);
    if (reply.result == vn::reg_reply_t::RESULT_DEVICE_ERROR) {  // the session consumed this $VNERR as the answer
      ++status.device_errors;
      status.last_device_error_code = reply.error_code;
      status.last_device_error_name = reply.error_name;
    }
    if (lcm->publish(reply_channel, &reply) != 0) ++status.publish_failures;
  }
  // Serves queued requests; the device link may be absent.
  void serve(vn::driver::DeviceSession* session) {
    while (auto reply = service.serveOne(session)) publishReply(*reply);
  }
  // Waits `d`, still answering requests (as not connected) and stopping on a signal.
  void idle(std::chrono::milliseconds d) {
    auto end = Clock::now() + d;
    while (!g_stop && Clock::now() < end) {
      lcm->handleTimeout(20);
      serve(nullptr);
      if (Clock::now() - last_status >= 1s) publishStatus();
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vn-driver: talks to a VectorNav VN-200 on a serial port, configures its binary outputs, publishes\n"
      "what it sends on <prefix>_IMU, _GNSS, _GNSS_SATINFO, _GNSS_RAW, _INS and _TIME, its health on\n"
      "<prefix>_STATUS (1 Hz) and serves <prefix>_REG_REQ -> <prefix>_REG_REPLY.  Reconnects with back-off\n"
      "when the port vanishes and reconfigures after a device reset.\n\n"
      "Exit codes: 0 stopped by SIGINT/SIGTERM; 1 bad flags; 2 cannot reach LCM; 3 bad configuration\n"
      "(config file, rates, or outputs the baud cannot carry)."};
  std::string config_path, port, prefix, lcm_url, raw_log;
  std::uint32_t baud = 0;
  bool allow_writes = false;
  app.add_option("--port", port, "Serial port of the VN-200 (e.g. /dev/ttyUSB0 or a vn-sim pty)");
  app.add_option("--baud", baud, "Baud rate to run the link at (default: config, 921600)");
  app.add_option("--config", config_path, "Driver YAML (port, baud, prefix, outputs, timeouts)")
      ->check(CLI::ExistingFile);
  app.add_option("--prefix", prefix, "Channel prefix (default: config, VN200): <prefix>_STATUS, ...");
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or LCM's default)");
  app.add_flag("--allow-writes", allow_writes, "Accept register writes and state-changing commands");
  app.add_option("--raw-log", raw_log, "Append every intact message's bytes to this file");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }

  Driver d;
  if (!config_path.empty()) {
    auto loaded = vn::driver::loadDriverConfig(config_path);
    if (!loaded) {
      spdlog::error("{}", loaded.message());
      return kExitConfig;
    }
    d.config = *loaded;
  }
  if (!port.empty()) d.config.port = port;
  if (baud != 0) d.config.baud = baud;
  if (!prefix.empty()) d.config.prefix = prefix;
  if (d.config.port.empty()) {
    spdlog::error("no serial port: give --port or 'port:' in the config");
    return kExitUsage;
  }
  auto outputs = vn::driver::outputRequests(d.config);
  if (!outputs) {
    spdlog::error("{}", outputs.message());
    return kExitConfig;
  }
  d.outputs = *outputs;
  {
    std::vector<vn::protocol::binary::BinaryOutputConfig> configs;
    for (const auto& o : d.outputs) configs.push_back(o.config);
    auto minimum = vn::protocol::binary::minimumBaudRate(configs, d.config.device_port);
    if (!minimum || *minimum > d.config.baud) {
      spdlog::error("the configured outputs need at least {} baud; {} cannot carry them: raise --baud or lower "
                    "the rates",
                    minimum ? std::to_string(*minimum) : std::string("more than 921600"), d.config.baud);
      return kExitConfig;
    }
  }
  if (!raw_log.empty()) {
    d.raw_log.open(raw_log, std::ios::binary | std::ios::app);
    if (!d.raw_log) {
      spdlog::error("cannot open --raw-log {}", raw_log);
      return kExitConfig;
    }
  }

  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    spdlog::error("cannot reach LCM at '{}'", lcm_url.empty() ? "default" : lcm_url);
    return kExitLcm;
  }
  d.lcm = &lcm;
  const std::string p = d.config.prefix.empty() ? "" : d.config.prefix + "_";
  d.status_channel = p + "STATUS";
  d.reply_channel = p + "REG_REPLY";
  d.request_channel = p + "REG_REQ";
  vn::driver::RegisterServiceOptions service_options;
  service_options.allow_writes = allow_writes;
  service_options.default_timeout = std::chrono::milliseconds(d.config.response_timeout_ms);
  service_options.retries = d.config.retries;
  d.service = vn::driver::RegisterService(service_options);
  d.service.setOutputs(d.outputs);
  d.service.setWrittenHook([&d](int id, const std::vector<std::string>& values) {
    // Adopt what a tool changed, so a reconfiguration re-applies it.
    if (id == 6) d.ascii_output_expected = values.at(0).find_first_not_of("0 ") != std::string::npos;
    if (id == 5) d.config.baud = static_cast<std::uint32_t>(std::stoul(values.at(0)));
    if (id >= 75 && id <= 77) {
      std::string joined;
      for (const auto& v : values) joined += (joined.empty() ? "" : ",") + v;
      auto parsed = vn::protocol::binary::parseBinaryOutputConfig(joined);
      if (!parsed) return;
      auto it = std::find_if(d.outputs.begin(), d.outputs.end(),
                             [id](const auto& o) { return o.register_id == id; });
      if (it != d.outputs.end()) it->config = *parsed;
      else d.outputs.push_back({static_cast<std::uint8_t>(id), *parsed});
      d.service.setOutputs(d.outputs);
    }
  });
  lcm.subscribe(d.request_channel, &Driver::handleRequest, &d);

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGPIPE, SIG_IGN);

  d.status.channel_prefix = d.config.prefix;
  d.status.port = d.config.port;
  d.status.link_state = vn::status_t::LINK_DISCONNECTED;
  d.packets_rate = d.rates.add("binary packets");
  const char* data_channels[] = {"IMU", "GNSS", "GNSS_SATINFO", "GNSS_RAW", "INS", "TIME"};
  for (std::size_t i = 0; i < d.channels.size(); ++i) {
    d.channels[i] = p + data_channels[i];
    d.channel_rate[i] = d.rates.add(d.channels[i]);
  }
  d.rates.fill(hostMicros(), d.status);
  vn::protocol::StreamStats totals;  // counters of earlier sessions
  auto backoff = 250ms;
  bool first_connection = true;
  spdlog::info("vn-driver on {} at {} baud, channels {}*", d.config.port, d.config.baud, p);

  while (!g_stop) {
    d.setLink(vn::status_t::LINK_DISCONNECTED);
    auto opened = vn::driver::SerialPort::open(d.config.port, d.config.baud);
    if (!opened) {
      d.error(opened.message());
      d.idle(backoff);
      backoff = std::min(backoff * 2, std::chrono::milliseconds(d.config.max_backoff_ms));
      continue;
    }
    if (!first_connection) ++d.status.reconnects;
    first_connection = false;
    vn::driver::DeviceSession session(std::move(*opened), vn::driver::sessionOptions(d.config));
    session.setMessageHandler([&d](const vn::protocol::Message& m) { d.onMessage(m); });
    bool lost = false;
    while (!g_stop && !lost) {  // one configuration per pass
      d.setLink(vn::status_t::LINK_CONNECTING);
      d.reset_seen = false;
      d.ascii_output_expected = false;  // start-up writes register 6 = 0
      vn::driver::StartupPlan plan{d.config.baud, d.outputs};
      auto identity = vn::driver::startDevice(session, plan, [&d](std::string_view step) {
        if (step == "pause async output") d.setLink(vn::status_t::LINK_CONFIGURING);
        spdlog::debug("start-up: {}", step);
      });
      d.status.baud = static_cast<std::int32_t>(session.port().baud());
      if (!identity) {
        d.error("start-up failed: " + identity.message());
        lost = session.port().lost();
        d.fillCounters(session, totals);
        if (!lost) {
          d.idle(backoff);
          backoff = std::min(backoff * 2, std::chrono::milliseconds(d.config.max_backoff_ms));
          // Give the port back on a persistent failure, so a replaced device is found afresh.
          if (backoff.count() >= d.config.max_backoff_ms) lost = true;
        }
        continue;
      }
      backoff = 250ms;
      d.status.model = identity->model;
      d.status.hardware_revision = identity->hardware_revision;
      d.status.serial_number = identity->serial_number;
      d.status.firmware = identity->firmware;
      spdlog::info("configured {} (serial {}, firmware {}) at {} baud", identity->model, identity->serial_number,
                   identity->firmware, session.port().baud());
      d.setLink(vn::status_t::LINK_STREAMING);
      d.reset_seen = false;
      while (!g_stop) {
        lcm.handleTimeout(0);
        d.serve(&session);
        vn::protocol::Status pumped = session.pump(10ms);
        if (!pumped) {
          d.error(pumped.message());
          lost = true;
          break;
        }
        d.status.baud = static_cast<std::int32_t>(session.port().baud());
        if (d.reset_seen) {
          d.error("device reset detected (ASCII async output is back); reconfiguring");
          break;
        }
        auto now = Clock::now();
        auto quiet = std::chrono::microseconds(hostMicros() - std::max(session.lastMessageUtime(), d.status.last_packet_utime));
        if (quiet > std::chrono::milliseconds(d.config.stall_timeout_ms)) {
          d.setLink(vn::status_t::LINK_STALLED);
          d.error("no intact message for " + std::to_string(d.config.stall_timeout_ms) + " ms; reconfiguring");
          break;
        }
        if (now - d.last_status >= 1s) {
          d.rates.fill(hostMicros(), d.status);
          d.fillCounters(session, totals);
          d.publishStatus();
        }
      }
      d.fillCounters(session, totals);
    }
    const auto& s = session.parser().stats();
    totals.bytes_received += s.bytes_received;
    totals.bytes_discarded += s.bytes_discarded;
    totals.binary_crc_failures += s.binary_crc_failures;
    totals.ascii_checksum_failures += s.ascii_checksum_failures;
    totals.resyncs += s.resyncs;
    if (!g_stop) d.idle(backoff);
  }
  d.setLink(vn::status_t::LINK_DISCONNECTED);
  d.publishStatus();
  spdlog::info("vn-driver stopped");
  return kExitOk;
}
