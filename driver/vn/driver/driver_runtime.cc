#include "vn/driver/driver_runtime.h"

#include <pthread.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <optional>
#include <string_view>
#include <thread>
#include <vector>

#include "vn/driver/device_session.h"
#include "vn/driver/message_builder.h"
#include "vn/driver/rate_meter.h"
#include "vn/driver/register_service.h"
#include "vn/driver/retry_log.h"
#include "vn/driver/serial_port.h"
#include "vn/driver/startup.h"
#include "vn/driver/stream_health.h"
#include "vn/protocol/binary_output.h"
#include "vn/protocol/error_code.h"
#include "vn/protocol/stream_parser.h"

namespace vn::driver {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

Backoff::Backoff(milliseconds initial, milliseconds max)
    : initial_(initial), max_(std::max(initial, max)), current_(initial) {}

milliseconds Backoff::next() {
  const milliseconds now = current_;
  current_ = std::min(current_ * 2, max_);
  return now;
}

namespace {

constexpr std::array<const char*, 6> kDataChannels = {"IMU", "GNSS", "GNSS_SATINFO", "GNSS_RAW", "INS", "TIME"};

}  // namespace

struct DriverRuntime::State {
  DriverRuntimeOptions options;
  Transport* transport = nullptr;
  std::vector<OutputRequest> outputs;
  std::string status_channel, reply_channel, request_channel;
  std::array<std::string, kDataChannels.size()> channels;
  std::array<int, kDataChannels.size()> channel_rate{};
  int packets_rate = -1;
  RegisterService service;
  MessageBuilder builder;
  PacketGate gate;
  ChannelRates rates;
  ClockOffset clock;
  vn::status_t status{};
  protocol::binary::BinaryOutput decoded;
  protocol::StreamStats totals;  // parser counters of earlier sessions
  // Encoded messages: grows to the largest message once, then reused.
  std::vector<std::uint8_t> encoded = std::vector<std::uint8_t>(65536);
  Clock::time_point last_status{};
  bool reset_seen = false;
  // A tool turned ASCII output on (register 6): its lines no longer mean a reset.
  bool ascii_output_expected = false;
  const std::atomic<bool>* stop = nullptr;
  RetryLog retry_log{std::chrono::seconds(60)};  // create() sets options.retry_log_interval
  // While streaming: the session's mutex, held by the reader thread while it
  // parses and publishes one read.  The main thread takes it for everything
  // the reader also touches (status, outputs, the gate, publishing), so the
  // Transport sees one publish at a time.  Null: no reader thread.
  std::mutex* live = nullptr;
  std::atomic<bool> reader_stop{false};

  std::unique_lock<std::mutex> guard() const {
    return live != nullptr ? std::unique_lock<std::mutex>(*live) : std::unique_lock<std::mutex>();
  }

  bool stopping() const { return stop != nullptr && stop->load(std::memory_order_relaxed); }

  template <typename M>
  bool encodeAndPublish(const std::string& channel, const M& msg) {
    const int size = msg.getEncodedSize();
    if (static_cast<std::size_t>(size) > encoded.size()) encoded.resize(static_cast<std::size_t>(size));
    if (msg.encode(encoded.data(), 0, size) != size ||
        !transport->publish(channel, std::span<const std::uint8_t>(encoded.data(), static_cast<std::size_t>(size)))) {
      ++status.publish_failures;
      return false;
    }
    return true;
  }
  template <typename M>
  void publishData(std::size_t index, const M& msg, std::int64_t now) {
    if (encodeAndPublish(channels[index], msg)) rates.count(channel_rate[index], now);
  }

  void setLink(std::int8_t state) {
    if (status.link_state == state) return;
    status.link_state = state;
    publishStatus();
  }
  void error(std::string message) {
    if (options.on_event) options.on_event(EventLevel::kWarn, message);
    status.last_error = std::move(message);
    status.last_error_utime = hostMicros();
  }
  // A port that cannot be opened or a device that does not start: in
  // last_error every time, in the log as RetryLog decides.
  void connectionFailed(std::string message) {
    if (std::string line = retry_log.failed(message, Clock::now()); !line.empty() && options.on_event)
      options.on_event(EventLevel::kWarn, line);
    status.last_error = std::move(message);
    status.last_error_utime = hostMicros();
  }
  void event(const std::string& message) {
    if (options.on_event) options.on_event(EventLevel::kInfo, message);
  }
  void publishStatus() {
    status.utime = hostMicros();
    status.requests_handled = static_cast<std::int64_t>(service.handled());
    status.requests_failed = static_cast<std::int64_t>(service.failed());
    status.n_rates = static_cast<std::int16_t>(status.rate_names.size());
    encodeAndPublish(status_channel, status);
    last_status = Clock::now();
  }
  void publishReply(vn::reg_reply_t& reply) {
    if (reply.result == vn::reg_reply_t::RESULT_DEVICE_ERROR) {  // the session consumed this $VNERR as the answer
      ++status.device_errors;
      status.last_device_error_code = reply.error_code;
      status.last_device_error_name = reply.error_name;
    }
    encodeAndPublish(reply_channel, reply);
  }
  // On the main thread, without the lock: a command waits for the reader.
  void serve(DeviceSession* session) {
    while (auto reply = service.serveOne(session)) {
      auto lock = guard();
      if (const int polled = service.takeSentBinaryPoll()) gate.plausibility().expectPolled(polled - 1);
      publishReply(*reply);
    }
  }

  void onBinary(const protocol::Message& m, std::int64_t now) {
    ++status.packets_binary;
    rates.count(packets_rate, now);
    const PacketVerdict verdict = gate.admit(m, outputs, decoded);
    if (verdict != PacketVerdict::kPublish) {
      countVerdict(verdict, status);
      return;
    }
    std::optional<std::int64_t> device_host;
    if (decoded.present.has(protocol::binary::Group::kTime, protocol::binary::time::kTimeStartup)) {
      const auto startup = static_cast<std::int64_t>(decoded.time.startup_ns);
      status.has_device_time = true;
      status.time_startup_ns = startup;
      clock.add(now, startup);
      device_host = clock.map(startup);
    }
    const MessageSet set = builder.build(decoded, now, device_host);
    if (set.has(Message::kImu)) publishData(0, builder.imu(), now);
    if (set.has(Message::kGnss)) publishData(1, builder.gnss(), now);
    if (set.has(Message::kGnssSatInfo)) publishData(2, builder.gnssSatInfo(), now);
    if (set.has(Message::kGnssRaw)) publishData(3, builder.gnssRaw(), now);
    if (set.has(Message::kIns)) publishData(4, builder.ins(), now);
    if (set.has(Message::kTiming) && (options.time_for_every_packet || set == MessageSet{}.add(Message::kTiming)))
      publishData(5, builder.timing(), now);
  }
  void onAscii(const protocol::Message& m) {
    ++status.packets_ascii;
    std::string_view text(reinterpret_cast<const char*>(m.bytes.data()), m.bytes.size());
    std::string_view header = text.substr(1, text.find_first_of(",*") - 1);
    if (header == "VNERR") {
      ++status.device_errors;
      unsigned code = 0;
      const auto comma = text.find(',');
      if (comma != std::string_view::npos && comma + 1 < text.size()) {
        char digits[3] = {text[comma + 1], comma + 2 < text.size() ? text[comma + 2] : '\0', '\0'};
        code = static_cast<unsigned>(std::strtoul(digits, nullptr, 16));
      }
      status.last_device_error_code = static_cast<std::int16_t>(code);
      status.last_device_error_name = std::string(protocol::errorName(static_cast<std::uint8_t>(code)));
    } else if (!ascii_output_expected && isAsyncAsciiHeader(header)) {
      // ASCII async output is off in our configuration: the device reset
      // (or was restored to factory settings) and needs configuring again.
      reset_seen = true;
    }
  }
  void onMessage(const protocol::Message& m) {
    const std::int64_t now = hostMicros();
    status.last_packet_utime = now;
    if (m.kind == protocol::MessageKind::kBinary) onBinary(m, now);
    else if (m.kind == protocol::MessageKind::kAsciiVn) onAscii(m);
  }
  void fillCounters(const DeviceSession& session) {
    fillStreamCounters(totals, session.parser().stats(), status);
  }
  // Waits `d`, still answering requests (as not connected) and stopping on request.
  void idle(milliseconds d) {
    const auto end = Clock::now() + d;
    while (!stopping() && Clock::now() < end) {
      const auto left = std::chrono::duration_cast<milliseconds>(end - Clock::now());
      transport->poll(std::clamp(left, 0ms, 20ms));
      serve(nullptr);
      if (Clock::now() - last_status >= options.status_period) publishStatus();
    }
  }
  void adoptWrite(int id, const std::vector<std::string>& values) {
    // What a tool changed becomes the configuration a reconfiguration re-applies.
    // The reader reads outputs and ascii_output_expected.
    auto lock = guard();
    if (id == 6) ascii_output_expected = !values.empty() && values[0].find_first_not_of("0 ") != std::string::npos;
    if (id == 5 && !values.empty()) options.config.baud = static_cast<std::uint32_t>(std::strtoul(values[0].c_str(), nullptr, 10));
    if (id >= 75 && id <= 77) {
      std::string joined;
      for (const auto& v : values) joined += (joined.empty() ? "" : ",") + v;
      auto parsed = protocol::binary::parseBinaryOutputConfig(joined);
      if (!parsed) return;
      auto it = std::find_if(outputs.begin(), outputs.end(), [id](const auto& o) { return o.register_id == id; });
      if (it != outputs.end()) it->config = *parsed;
      else outputs.push_back({static_cast<std::uint8_t>(id), *parsed});
      service.setOutputs(outputs);
    }
  }

  // Streams until the link is lost (true), or a reset or stall asks for a
  // reconfiguration (false), or stop.  A reader thread sleeps in read() on
  // the port and parses, gates, builds and publishes each packet itself (one
  // system call per wake-up); this thread waits for register requests in
  // Transport::poll, serves them (their answers come from the reader),
  // and publishes STATUS.
  bool stream(DeviceSession& session) {
    setLink(vn::status_t::LINK_STREAMING);
    reset_seen = false;
    const std::int64_t stall_us = std::int64_t{options.config.stall_timeout_ms} * 1000;
    if (Status s = session.startReaderMode(options.reader_wake); !s) {
      error("cannot switch the port to blocking reads: " + s.message());
      return true;
    }
    live = &session.mutex();
    reader_stop = false;
    std::atomic<bool> reader_failed{false};
    Status reader_status = Status::Ok();  // written by the reader before reader_failed
    std::thread reader([&] {
      ::pthread_setname_np(::pthread_self(), "vn-reader");
      while (!reader_stop.load(std::memory_order_relaxed)) {
        Status pumped = session.pumpBlocking();
        if (!pumped) {
          reader_status = std::move(pumped);
          reader_failed.store(true, std::memory_order_release);
          return;
        }
      }
    });
    bool lost = false;
    while (!stopping()) {
      transport->poll(20ms);
      serve(&session);
      auto lock = guard();
      if (reader_failed.load(std::memory_order_acquire)) {
        error(reader_status.message());
        lost = true;
        break;
      }
      status.baud = static_cast<std::int32_t>(session.port().baud());
      if (reset_seen) {
        error("device reset detected (ASCII async output is back); reconfiguring");
        break;
      }
      const std::int64_t quiet = hostMicros() - std::max(session.lastMessageUtime(), status.last_packet_utime);
      if (quiet > stall_us) {
        setLink(vn::status_t::LINK_STALLED);
        error("no intact message for " + std::to_string(options.config.stall_timeout_ms) + " ms; reconfiguring");
        break;
      }
      if (Clock::now() - last_status >= options.status_period) {
        rates.fill(hostMicros(), status);
        fillCounters(session);
        publishStatus();
      }
    }
    // The reader wakes within reader_wake even on a silent line.
    reader_stop = true;
    reader.join();
    live = nullptr;
    session.stopReaderMode();
    return lost;
  }

  void run() {
    Backoff backoff(options.initial_backoff, milliseconds(options.config.max_backoff_ms));
    bool first_connection = true;
    publishStatus();  // DISCONNECTED, before the first attempt
    while (!stopping()) {
      setLink(vn::status_t::LINK_DISCONNECTED);
      auto opened = SerialPort::open(options.config.port, options.config.baud);
      if (!opened) {
        connectionFailed(opened.message());
        idle(backoff.next());
        continue;
      }
      if (!first_connection) ++status.reconnects;
      first_connection = false;
      DeviceSession session(std::move(*opened), sessionOptions(options.config));
      session.setMessageHandler([this](const protocol::Message& m) { onMessage(m); });
      if (options.raw_log != nullptr) {
        session.setRawHandler([this](std::span<const std::uint8_t> bytes) {
          options.raw_log->write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
        });
      }
      bool lost = false;
      while (!stopping() && !lost) {  // one configuration per pass
        setLink(vn::status_t::LINK_CONNECTING);
        reset_seen = false;
        ascii_output_expected = false;  // start-up writes register 6 = 0
        const StartupPlan plan{options.config.baud, outputs};
        auto identity = startDevice(session, plan, [this](std::string_view step) {
          if (step == "pause async output") setLink(vn::status_t::LINK_CONFIGURING);
        });
        status.baud = static_cast<std::int32_t>(session.port().baud());
        if (!identity) {
          connectionFailed("start-up failed: " + identity.message());
          lost = session.port().lost();
          fillCounters(session);
          if (!lost) {
            idle(backoff.next());
            // Give the port back on a persistent failure, so a replaced device is found afresh.
            if (backoff.atMax()) lost = true;
          }
          continue;
        }
        backoff.reset();
        gate.plausibility().reset();  // a new configuration starts new time lines
        status.model = identity->model;
        status.hardware_revision = identity->hardware_revision;
        status.serial_number = identity->serial_number;
        status.firmware = identity->firmware;
        if (std::string back = retry_log.succeeded(Clock::now()); !back.empty()) event(back);
        event("configured " + identity->model + " (serial " + identity->serial_number + ", firmware " +
              identity->firmware + ") at " + std::to_string(session.port().baud()) + " baud");
        lost = stream(session);
        fillCounters(session);
      }
      addStreamStats(totals, session.parser().stats());
      if (options.raw_log != nullptr) options.raw_log->flush();
      if (!stopping()) idle(backoff.next());
    }
    setLink(vn::status_t::LINK_DISCONNECTED);
    publishStatus();
  }
};

Result<DriverRuntime> DriverRuntime::create(DriverRuntimeOptions options, Transport& transport) {
  auto outputs = outputRequests(options.config);
  if (!outputs) return outputs.status();
  {
    std::vector<protocol::binary::BinaryOutputConfig> configs;
    for (const auto& o : *outputs) configs.push_back(o.config);
    auto minimum = protocol::binary::minimumBaudRate(configs, options.config.device_port);
    if (!minimum)
      return Status::Error(minimum.message() + "; lower the rates or drop fields");
    if (*minimum > options.config.baud)
      return Status::Error("the configured outputs need at least " + std::to_string(*minimum) + " baud; " +
                           std::to_string(options.config.baud) +
                           " cannot carry them: raise the baud or lower the rates");
  }
  if (options.config.port.empty()) return Status::Error("no serial port: give --port or 'port:' in the config");

  auto s = std::make_unique<State>();
  s->options = std::move(options);
  s->transport = &transport;
  s->outputs = std::move(*outputs);
  s->clock = ClockOffset(s->options.clock);
  s->retry_log = RetryLog(s->options.retry_log_interval);
  const DriverConfig& config = s->options.config;
  const std::string p = config.prefix.empty() ? "" : config.prefix + "_";
  s->status_channel = p + "STATUS";
  s->reply_channel = p + "REG_REPLY";
  s->request_channel = p + "REG_REQ";
  RegisterServiceOptions service_options;
  service_options.allow_writes = s->options.allow_writes;
  service_options.default_timeout = milliseconds(config.response_timeout_ms);
  service_options.retries = config.retries;
  s->service = RegisterService(service_options);
  s->service.setOutputs(s->outputs);
  State* state = s.get();
  s->service.setWrittenHook(
      [state](int id, const std::vector<std::string>& values) { state->adoptWrite(id, values); });

  s->status.channel_prefix = config.prefix;
  s->status.port = config.port;
  s->status.link_state = vn::status_t::LINK_DISCONNECTED;
  s->packets_rate = s->rates.add("binary packets");
  for (std::size_t i = 0; i < kDataChannels.size(); ++i) {
    s->channels[i] = p + kDataChannels[i];
    s->channel_rate[i] = s->rates.add(s->channels[i]);
  }
  s->rates.fill(hostMicros(), s->status);
  return DriverRuntime(std::move(s));
}

DriverRuntime::DriverRuntime(std::unique_ptr<State> state) : s_(std::move(state)) {}
DriverRuntime::DriverRuntime(DriverRuntime&&) noexcept = default;
DriverRuntime& DriverRuntime::operator=(DriverRuntime&&) noexcept = default;
DriverRuntime::~DriverRuntime() = default;

const std::string& DriverRuntime::requestChannel() const { return s_->request_channel; }
const std::string& DriverRuntime::statusChannel() const { return s_->status_channel; }
const std::string& DriverRuntime::replyChannel() const { return s_->reply_channel; }
const vn::status_t& DriverRuntime::status() const { return s_->status; }

void DriverRuntime::submit(const vn::reg_request_t& request) {
  if (auto full = s_->service.submit(request)) {
    auto lock = s_->guard();  // the reader may be publishing
    s_->publishReply(*full);
  }
}

void DriverRuntime::run(const std::atomic<bool>& stop) {
  s_->stop = &stop;
  s_->run();
  s_->stop = nullptr;
}

}  // namespace vn::driver
