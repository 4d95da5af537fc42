// DriverRuntime (driver_runtime.h) in-process against vn-sim on a pty, seen
// through a recording Transport instead of LCM: the state sequence of a
// start-up, the clock-offset mapping against the receive jitter, a port that
// appears late, an unplugged cable (vn-sim --unplug), a factory restore
// mid-stream, corrupted bytes (vn-sim --corrupt) and an accelerated soak
// (vn-sim --speed).  No packet that failed its check may be published: every
// published IMU sample must sit on the output's time grid and read what a
// static device measures, and every gap in the grid must be explained by a
// corruption the parser counted.
#include "vn/driver/driver_runtime.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <mutex>
#include <thread>

#include "sim_process.h"
#include "vn/driver/device_session.h"
#include "vn/driver/driver_config.h"
#include "vn/protocol/binary_output.h"
#include "vn/protocol/stream_parser.h"
#include "vn/imu_t.hpp"
#include "vn/reg_reply_t.hpp"

namespace vn::driver {
namespace {

using namespace std::chrono_literals;
using testing::Process;
using Clock = testing::Clock;

const std::string kSim = VN_BINARY_DIR "/tools/vn-sim";

// Default IMU output: 400 Hz (RateDivisor 2 of 800 Hz) -> 2.5 ms between TimeStartups.
constexpr std::int64_t kImuPeriodNs = 2'500'000;

struct ImuSample {
  std::int64_t utime = 0;
  std::int64_t startup_ns = 0;
  bool has_host_time = false;
  std::int64_t host_time_us = 0;
  float accel[3] = {0, 0, 0};
  float gyro[3] = {0, 0, 0};
};

// Decodes what the runtime publishes; feeds it requests from the test.
class Recorder : public Transport {
 public:
  // Room for a 10-minute soak: growing the vector would stall the driver's thread.
  Recorder() { imu_.reserve(300'000); }
  bool publish(const std::string& channel, std::span<const std::uint8_t> bytes) override {
    // Checked outside mutex_: a second publish() while one is running.
    if (in_publish_.exchange(true)) ++overlaps_;
    struct Leave {
      std::atomic<bool>& flag;
      ~Leave() { flag = false; }
    } leave{in_publish_};
    const int n = static_cast<int>(bytes.size());
    std::lock_guard lock(mutex_);
    if (channel.ends_with("_STATUS")) {
      status_t s;
      if (s.decode(bytes.data(), 0, n) != n) return false;
      statuses_.push_back(s);
    } else if (channel.ends_with("_IMU")) {
      imu_t m;
      if (m.decode(bytes.data(), 0, n) != n) return false;
      ImuSample x;
      x.utime = m.utime;
      x.startup_ns = m.time.time_startup_ns;
      x.has_host_time = m.time.has_host_time;
      x.host_time_us = m.time.host_time_us;
      for (int i = 0; i < 3; ++i) {
        x.accel[i] = m.accel_mps2[i];
        x.gyro[i] = m.angular_rate_radps[i];
      }
      imu_.push_back(x);
    } else if (channel.ends_with("_TIME")) {
      ++time_messages_;
    } else if (channel.ends_with("_REG_REPLY")) {
      reg_reply_t r;
      if (r.decode(bytes.data(), 0, n) != n) return false;
      replies_[r.request_id] = r;
    }
    changed_.notify_all();
    return true;
  }
  void poll(std::chrono::milliseconds timeout) override {
    ++polls_;
    std::unique_lock lock(mutex_);
    if (requests_.empty() && timeout.count() > 0) wakeup_.wait_for(lock, timeout);
    while (!requests_.empty()) {
      reg_request_t r = requests_.front();
      requests_.pop_front();
      lock.unlock();
      runtime_->submit(r);
      lock.lock();
    }
  }
  void bind(DriverRuntime* runtime) { runtime_ = runtime; }
  void request(const reg_request_t& r) {
    std::lock_guard lock(mutex_);
    requests_.push_back(r);
    wakeup_.notify_all();
  }
  // Calls of poll(): the runtime's own wake-ups, apart from the reader's.
  std::size_t polls() const { return polls_.load(); }
  // Publishes that overlapped another one (the runtime promises none).
  int overlaps() const { return overlaps_.load(); }
  std::size_t timeCount() {
    std::lock_guard lock(mutex_);
    return time_messages_;
  }
  // Waits until `pred` holds, at most `timeout`.  `pred` runs with the lock
  // held: it reads the members directly, never through the locking getters.
  bool await(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, pred);
  }
  bool awaitLink(std::int8_t state, std::size_t after, std::chrono::milliseconds timeout) {
    return await(
        [&] {
          for (std::size_t i = after; i < statuses_.size(); ++i)
            if (statuses_[i].link_state == state) return true;
          return false;
        },
        timeout);
  }
  bool awaitImu(std::size_t count, std::chrono::milliseconds timeout) {
    return await([&] { return imu_.size() >= count; }, timeout);
  }
  bool awaitReply(std::int64_t id, std::chrono::milliseconds timeout) {
    return await([&] { return replies_.count(id) > 0; }, timeout);
  }
  std::size_t statusCount() {
    std::lock_guard lock(mutex_);
    return statuses_.size();
  }
  std::vector<status_t> statuses() {
    std::lock_guard lock(mutex_);
    return statuses_;
  }
  status_t lastStatus() {
    std::lock_guard lock(mutex_);
    return statuses_.empty() ? status_t{} : statuses_.back();
  }
  std::vector<ImuSample> imu() {
    std::lock_guard lock(mutex_);
    return imu_;
  }
  std::size_t imuCount() {
    std::lock_guard lock(mutex_);
    return imu_.size();
  }
  std::optional<reg_reply_t> reply(std::int64_t id) {
    std::lock_guard lock(mutex_);
    auto it = replies_.find(id);
    if (it == replies_.end()) return std::nullopt;
    return it->second;
  }


 private:
  std::mutex mutex_;
  std::condition_variable changed_, wakeup_;
  std::vector<status_t> statuses_;
  std::vector<ImuSample> imu_;
  std::map<std::int64_t, reg_reply_t> replies_;
  std::deque<reg_request_t> requests_;
  std::size_t time_messages_ = 0;
  std::atomic<std::size_t> polls_{0};
  std::atomic<bool> in_publish_{false};
  std::atomic<int> overlaps_{0};
  DriverRuntime* runtime_ = nullptr;
};

// The runtime on its own thread; stopped and joined when the object goes,
// also when an ASSERT returned early.
class RuntimeThread {
 public:
  RuntimeThread(DriverRuntimeOptions options, Recorder& recorder) {
    auto created = DriverRuntime::create(std::move(options), recorder);
    if (!created) {
      error_ = created.message();
      return;
    }
    runtime_.emplace(std::move(*created));
    recorder.bind(&*runtime_);
    thread_ = std::thread([this] { runtime_->run(stop_); });
  }
  ~RuntimeThread() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  bool ok() const { return runtime_.has_value(); }
  const std::string& error() const { return error_; }

 private:
  std::atomic<bool> stop_{false};
  std::optional<DriverRuntime> runtime_;
  std::thread thread_;
  std::string error_;
};

DriverRuntimeOptions optionsFor(const std::string& port) {
  DriverRuntimeOptions o;
  o.config.port = port;
  o.status_period = 200ms;
  return o;
}

std::vector<std::string> simArgs(const std::string& port, int offset, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = testing::simArgs(port, offset);
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// vn-sim (static scenario, LCM offset `lcm`, `extra` flags) on a pty of its
// own and the runtime on it, streaming: the set-up most tests below share.
// Members stop in reverse order: the runtime, then vn-sim.
struct StreamingRig {
  std::string port;
  Process sim;
  Recorder rec;
  std::optional<RuntimeThread> rt;

  StreamingRig(const char* name, int lcm, std::vector<std::string> extra = {})
      : port(testing::uniquePath(name)), sim(kSim, simArgs(port, lcm, std::move(extra))) {}

  // Starts the runtime with `o` (optionsFor(port) if none) once vn-sim's pty
  // exists, and waits for STREAMING.
  ::testing::AssertionResult stream(std::optional<DriverRuntimeOptions> o = std::nullopt) {
    if (!testing::waitForPath(port, 10s)) return ::testing::AssertionFailure() << "vn-sim made no pty at " << port;
    rt.emplace(o ? std::move(*o) : optionsFor(port), rec);
    if (!rt->ok()) return ::testing::AssertionFailure() << rt->error();
    if (!rec.awaitLink(status_t::LINK_STREAMING, 0, 15s))
      return ::testing::AssertionFailure() << "not STREAMING within 15 s";
    return ::testing::AssertionSuccess();
  }
};

// What a static device measures: gravity (about 9.8 m/s^2) and nearly no rate.
// A packet corrupted yet accepted would read anything.
void expectPlausibleStatic(const std::vector<ImuSample>& imu) {
  int bad = 0;
  for (const auto& x : imu) {
    const double g = std::sqrt(double{x.accel[0]} * x.accel[0] + double{x.accel[1]} * x.accel[1] +
                               double{x.accel[2]} * x.accel[2]);
    const double w = std::sqrt(double{x.gyro[0]} * x.gyro[0] + double{x.gyro[1]} * x.gyro[1] +
                               double{x.gyro[2]} * x.gyro[2]);
    if (std::abs(g - 9.8) > 0.5 || w > 0.1) {
      if (++bad <= 5) ADD_FAILURE() << "implausible sample at " << x.startup_ns << " ns: |a| " << g << " |w| " << w;
    }
  }
  EXPECT_EQ(bad, 0);
}

struct GridCheck {
  std::int64_t missing = 0;      // grid slots without a sample
  std::int64_t gaps = 0;         // runs of missing slots
  std::int64_t longest_gap = 0;  // slots in the longest run
  std::int64_t off_grid = 0;     // samples not on the grid or not increasing
  std::int64_t device_resets = 0;
};
// Counts the 2.5 ms slots between consecutive samples that carry none.  A
// device reset (TimeStartup back near 0) starts a new grid.
GridCheck checkGrid(const std::vector<ImuSample>& imu) {
  GridCheck c;
  for (std::size_t i = 1; i < imu.size(); ++i) {
    const std::int64_t d = imu[i].startup_ns - imu[i - 1].startup_ns;
    if (d < 0) {
      ++c.device_resets;
      continue;
    }
    if (d == 0 || d % kImuPeriodNs != 0) {
      ++c.off_grid;
      continue;
    }
    const std::int64_t run = d / kImuPeriodNs - 1;
    c.missing += run;
    if (run > 0) ++c.gaps;
    c.longest_gap = std::max(c.longest_gap, run);
  }
  return c;
}

TEST(Backoff, DoublesUpToTheMaximumAndResets) {
  Backoff b(250ms, 2000ms);
  EXPECT_EQ(b.next(), 250ms);
  EXPECT_EQ(b.next(), 500ms);
  EXPECT_FALSE(b.atMax());
  EXPECT_EQ(b.next(), 1000ms);
  EXPECT_TRUE(b.atMax()) << "the next wait is the longest";
  EXPECT_EQ(b.next(), 2000ms);
  EXPECT_EQ(b.next(), 2000ms);
  b.reset();
  EXPECT_EQ(b.current(), 250ms);
  Backoff odd(300ms, 1000ms);
  odd.next();
  odd.next();
  EXPECT_EQ(odd.next(), 1000ms) << "capped, not 1200 ms";
}

TEST(DriverRuntime, CreateRefusesOutputsTheBaudCannotCarryNamingTheMinimum) {
  Recorder rec;
  auto o = optionsFor("/tmp/none");
  o.config.baud = 115200;
  auto r = DriverRuntime::create(o, rec);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("921600"), std::string::npos) << r.message();
  o.config.baud = 921600;
  o.config.port.clear();
  auto no_port = DriverRuntime::create(o, rec);
  ASSERT_FALSE(no_port.ok());
  EXPECT_NE(no_port.message().find("--port"), std::string::npos) << no_port.message();
}

// VN200_TIME: one per time-only packet by default (the time block of the
// others is in their data messages), one per packet with a time field when
// asked.  vn-sim sends 400 Hz IMU (with TimeStartup) and a 10 Hz time-only output.
TEST(DriverRuntime, TimeChannelCarriesTimeOnlyPacketsUnlessAskedForEveryPacket) {
  for (const bool every : {false, true}) {
    SCOPED_TRACE(every ? "time_for_every_packet" : "default");
    StreamingRig rig(every ? "rt_time_every" : "rt_time_only", every ? 31 : 30);
    auto o = optionsFor(rig.port);
    o.config.outputs = {DriverConfig::defaultOutputs()[0], {"time", 10, {"Time.TimeStartup", "Time.SyncInCnt"}}};
    o.time_for_every_packet = every;
    ASSERT_TRUE(rig.stream(o));
    ASSERT_TRUE(rig.rec.awaitImu(rig.rec.imuCount() + 400, 5s));
    const std::size_t imu0 = rig.rec.imuCount(), time0 = rig.rec.timeCount();
    std::this_thread::sleep_for(2s);
    const double imu = static_cast<double>(rig.rec.imuCount() - imu0), time = static_cast<double>(rig.rec.timeCount() - time0);
    EXPECT_NEAR(imu, 800, 160);
    if (every) EXPECT_NEAR(time, imu + 20, 10) << "one per IMU packet plus the 10 Hz time-only packets";
    else EXPECT_NEAR(time, 20, 6) << "only the 10 Hz time-only packets";
  }
}

// Requests are served on run()'s thread while the reader thread streams:
// each answer is bounded by the device's, not by wake-up periods piling up.
TEST(DriverRuntime, RequestsAreServedWhileTheReaderThreadStreams) {
  StreamingRig rig("rt_reqs", 32);
  ASSERT_TRUE(rig.stream());
  for (std::int64_t id = 1; id <= 3; ++id) {
    reg_request_t r{};
    r.request_id = id;
    r.client = "test";
    r.op = reg_request_t::OP_READ;
    r.register_id = 1;  // Model Number
    const auto asked = std::chrono::steady_clock::now();
    rig.rec.request(r);
    ASSERT_TRUE(rig.rec.awaitReply(id, 3s)) << "request " << id;
    EXPECT_LT(std::chrono::steady_clock::now() - asked, 1s);
    auto reply = rig.rec.reply(id);
    ASSERT_TRUE(reply);
    EXPECT_TRUE(reply->ok) << reply->message;
    ASSERT_FALSE(reply->values.empty());
    EXPECT_NE(reply->values[0].find("VN-200"), std::string::npos) << reply->values[0];
  }
  const std::size_t before = rig.rec.imuCount();
  EXPECT_TRUE(rig.rec.awaitImu(before + 200, 3s)) << "the stream goes on";
  EXPECT_EQ(rig.rec.overlaps(), 0) << "two publish() calls ran at once";
}

// A request that waits for its answer - Write Settings, which vn-sim
// answers only when its flash write is done, 0.5 s later (manual 5.1.3:
// ~500 ms) - waits on run()'s thread; meanwhile the reader thread keeps
// publishing at the output's rate (400 Hz), and run()'s thread wakes at
// most every 20 ms (Transport::poll), never per packet.
TEST(DriverRuntime, ARequestWaitingForItsAnswerNeverStallsTheStream) {
  StreamingRig rig("rt_wait", 33);
  auto o = optionsFor(rig.port);
  o.allow_writes = true;
  ASSERT_TRUE(rig.stream(o));
  ASSERT_TRUE(rig.rec.awaitImu(rig.rec.imuCount() + 100, 5s));
  reg_request_t r{};
  r.request_id = 7;
  r.client = "test";
  r.op = reg_request_t::OP_WRITE_SETTINGS;
  const std::size_t polls0 = rig.rec.polls();
  const std::int64_t t0 = hostMicros();
  const auto asked = std::chrono::steady_clock::now();
  rig.rec.request(r);
  ASSERT_TRUE(rig.rec.awaitReply(7, 10s));
  const auto answered = std::chrono::steady_clock::now();
  const std::int64_t t1 = hostMicros();
  const std::size_t polls = rig.rec.polls() - polls0;
  auto reply = rig.rec.reply(7);
  ASSERT_TRUE(reply);
  EXPECT_TRUE(reply->ok) << reply->message;
  const double waited = std::chrono::duration<double>(answered - asked).count();
  EXPECT_GE(waited, 0.45) << "vn-sim answers Write Settings after 0.5 s";
  // The IMU samples published while the request waited: their host receive
  // time lies inside the wait.  400 Hz; a stalled stream would publish none.
  std::size_t during = 0;
  for (const auto& x : rig.rec.imu())
    if (x.utime >= t0 && x.utime <= t1) ++during;
  EXPECT_GT(static_cast<double>(during), 0.8 * 400 * waited) << "over " << waited << " s";
  // Besides the wait for the answer, run()'s thread polled at most every 20 ms.
  EXPECT_LT(static_cast<double>(polls), 60 * (waited + 0.2) + 5) << "over " << waited << " s";
  EXPECT_EQ(rig.rec.overlaps(), 0);
}

// stop is seen within the main thread's 20 ms and the reader's 100 ms VTIME
// wake-up, also on a silent line (vn-sim's output paused).
TEST(DriverRuntime, StopsPromptlyWhileStreaming) {
  StreamingRig rig("rt_stop", 34);
  ASSERT_TRUE(rig.stream());
  ASSERT_TRUE(rig.rec.awaitImu(rig.rec.imuCount() + 100, 5s));
  const auto asked = std::chrono::steady_clock::now();
  rig.rt->stop();
  EXPECT_LT(std::chrono::steady_clock::now() - asked, 500ms);
  EXPECT_EQ(rig.rec.lastStatus().link_state, status_t::LINK_DISCONNECTED);
}

// --raw-log from the reader thread: every byte read lands in the capture, in
// order, so the capture parses (with the library's StreamParser, as
// `vn-driver --decode` does) into at least the IMU packets that were
// published, each intact (CRC-verified), with the published TimeStartups among them.
TEST(DriverRuntime, RawLogWrittenByTheReaderThreadHoldsEveryPublishedPacket) {
  StreamingRig rig("rt_rawlog", 35);
  std::ostringstream capture;
  auto o = optionsFor(rig.port);
  o.raw_log = &capture;
  ASSERT_TRUE(rig.stream(o));
  ASSERT_TRUE(rig.rec.awaitImu(rig.rec.imuCount() + 400, 5s));
  rig.rt.reset();  // stopped: the reader was joined and the log flushed
  const std::string bytes = capture.str();
  std::span<const std::uint8_t> rest(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  protocol::StreamParser parser;
  std::set<std::int64_t> captured;
  auto decoded = std::make_unique<protocol::binary::BinaryOutput>();
  while (auto m = parser.next(rest)) {
    if (m->kind != protocol::MessageKind::kBinary) continue;
    if (!protocol::binary::decodePacket(m->bytes, *decoded).ok()) continue;
    namespace bin = protocol::binary;
    if (decoded->present.has(bin::Group::kCommon, bin::common::kTimeStartup) ||
        decoded->present.has(bin::Group::kTime, bin::time::kTimeStartup))
      captured.insert(static_cast<std::int64_t>(decoded->time.startup_ns));
  }
  const auto imu = rig.rec.imu();
  ASSERT_GE(imu.size(), 400u);
  std::size_t missing = 0;
  for (const auto& x : imu) missing += captured.count(x.startup_ns) == 0 ? 1 : 0;
  EXPECT_EQ(missing, 0u) << "of " << imu.size() << " published IMU samples, not in the " << bytes.size()
                         << "-byte capture";
}

TEST(DriverRuntime, ConnectsConfiguresAndStreamsInThatOrder) {
  StreamingRig rig("rt_order", 20);
  ASSERT_TRUE(rig.stream());
  const std::size_t start = rig.rec.imuCount();
  std::this_thread::sleep_for(1s);
  const auto statuses = rig.rec.statuses();
  // The first appearance of each state, in order.
  std::vector<std::int8_t> order;
  for (const auto& s : statuses)
    if (order.empty() || order.back() != s.link_state) order.push_back(s.link_state);
  ASSERT_GE(order.size(), 4u);
  EXPECT_EQ(order[0], status_t::LINK_DISCONNECTED);
  EXPECT_EQ(order[1], status_t::LINK_CONNECTING);
  EXPECT_EQ(order[2], status_t::LINK_CONFIGURING);
  EXPECT_EQ(order[3], status_t::LINK_STREAMING);
  EXPECT_EQ(rig.rec.lastStatus().baud, 921600);
  EXPECT_NE(rig.rec.lastStatus().model.find("VN-200"), std::string::npos);
  // About a second of 400 Hz IMU, every sample with its mapped host time.
  const auto imu = rig.rec.imu();
  EXPECT_NEAR(static_cast<double>(imu.size() - start), 400, 80);
  for (std::size_t i = start; i < imu.size(); ++i) ASSERT_TRUE(imu[i].has_host_time) << i;
  expectPlausibleStatic(imu);
  EXPECT_EQ(checkGrid(imu).off_grid, 0);
}

// Residual RMS of y against device time after removing the best line (the
// oscillators' offset and drift): what is left is the scatter.
double detrendedRms(const std::vector<ImuSample>& imu, bool mapped) {
  const double n = static_cast<double>(imu.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double x0 = static_cast<double>(imu.front().startup_ns) * 1e-3;
  const double y0 = static_cast<double>(mapped ? imu.front().host_time_us : imu.front().utime);
  for (const auto& s : imu) {
    const double x = static_cast<double>(s.startup_ns) * 1e-3 - x0;
    const double y = static_cast<double>(mapped ? s.host_time_us : s.utime) - y0 - x;
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double intercept = (sy - slope * sx) / n;
  double ss = 0;
  for (const auto& s : imu) {
    const double x = static_cast<double>(s.startup_ns) * 1e-3 - x0;
    const double y = static_cast<double>(mapped ? s.host_time_us : s.utime) - y0 - x;
    const double r = y - (intercept + slope * x);
    ss += r * r;
  }
  return std::sqrt(ss / n);
}

TEST(DriverRuntime, MappedHostTimeScatterIsFarBelowTheReceiveJitter) {
  StreamingRig rig("rt_jitter", 21);
  ASSERT_TRUE(rig.stream());
  // Let the envelope fill (several 0.5 s buckets), then measure 8 s.
  std::this_thread::sleep_for(3s);
  const std::size_t from = rig.rec.imuCount();
  std::this_thread::sleep_for(8s);
  auto all = rig.rec.imu();
  ASSERT_GT(all.size(), from + 2000);
  std::vector<ImuSample> window(all.begin() + static_cast<std::ptrdiff_t>(from), all.end());
  for (const auto& s : window) ASSERT_TRUE(s.has_host_time);
  const double receive = detrendedRms(window, false);
  const double mapped = detrendedRms(window, true);
  std::printf("receive-time scatter %.1f us rms, mapped host-time scatter %.1f us rms over %zu samples\n", receive,
              mapped, window.size());
  ::testing::Test::RecordProperty("receive_scatter_us", std::to_string(receive));
  ::testing::Test::RecordProperty("mapped_scatter_us", std::to_string(mapped));
  EXPECT_GT(receive, 0.0);
  EXPECT_LT(mapped, receive / 5) << "receive " << receive << " us, mapped " << mapped << " us";
}

TEST(DriverRuntime, PortThatAppearsLateIsFound) {
  const std::string port = testing::uniquePath("rt_late");
  Recorder rec;
  RuntimeThread rt(optionsFor(port), rec);
  ASSERT_TRUE(rt.ok()) << rt.error();
  std::this_thread::sleep_for(1500ms);  // several attempts, backing off
  const status_t before = rec.lastStatus();
  EXPECT_EQ(before.link_state, status_t::LINK_DISCONNECTED);
  EXPECT_NE(before.last_error.find(port), std::string::npos) << before.last_error;
  Process sim(kSim, simArgs(port, 22));
  ASSERT_TRUE(testing::waitForPath(port, 10s));
  EXPECT_TRUE(rec.awaitLink(status_t::LINK_STREAMING, 0, 15s));
  EXPECT_EQ(rec.lastStatus().reconnects, 0) << "the first connection is not a reconnect";
}

// A missing port was logged at info on every try (one line per back-off,
// for as long as the device is unplugged).  Now: the first failure at
// warning level with its reason, then once per retry_log_interval (here 1 s,
// against tries every 100 ms or less), and the recovery once.
TEST(DriverRuntime, AMissingPortIsLoggedOnceThenOncePerIntervalAndItsRecoveryOnce) {
  const std::string port = testing::uniquePath("rt_quiet");
  struct Event {
    EventLevel level;
    std::string text;
  };
  std::mutex mutex;
  std::vector<Event> events;
  auto o = optionsFor(port);
  o.initial_backoff = 25ms;
  o.config.max_backoff_ms = 100;
  o.retry_log_interval = 1000ms;
  o.on_event = [&](EventLevel level, const std::string& text) {
    std::lock_guard lock(mutex);
    events.push_back({level, text});
  };
  auto copy = [&] {
    std::lock_guard lock(mutex);
    return events;
  };
  Recorder rec;
  RuntimeThread rt(std::move(o), rec);
  ASSERT_TRUE(rt.ok()) << rt.error();
  const auto start = Clock::now();
  std::this_thread::sleep_for(2500ms);  // about 25 tries
  const auto failing = copy();
  const double waited = std::chrono::duration<double>(Clock::now() - start).count();
  ASSERT_FALSE(failing.empty());
  EXPECT_EQ(failing.front().level, EventLevel::kWarn);
  EXPECT_EQ(failing.front().text.rfind("cannot open " + port + ": No such file or directory; retrying", 0), 0u)
      << failing.front().text;
  for (const auto& e : failing) EXPECT_EQ(e.level, EventLevel::kWarn) << e.text;
  // The first line and one per full second waited.
  EXPECT_GE(failing.size(), 2u) << "no line after the interval";
  EXPECT_LE(failing.size(), 1u + static_cast<std::size_t>(waited)) << failing.back().text;
  for (std::size_t i = 1; i < failing.size(); ++i)
    EXPECT_EQ(failing[i].text.rfind("still failing after ", 0), 0u) << failing[i].text;
  EXPECT_NE(rec.lastStatus().last_error.find(port), std::string::npos) << "STATUS still has every failure";

  Process sim(kSim, simArgs(port, 25));
  ASSERT_TRUE(testing::waitForPath(port, 10s));
  ASSERT_TRUE(rec.awaitLink(status_t::LINK_STREAMING, 0, 15s));
  const auto all = copy();
  int recovered = 0;
  std::size_t configured = all.size();
  for (std::size_t i = failing.size(); i < all.size(); ++i) {
    if (all[i].text.rfind("connected after ", 0) == 0) {
      ++recovered;
      EXPECT_EQ(all[i].level, EventLevel::kInfo) << all[i].text;
      EXPECT_NE(all[i].text.find("(the last: cannot open " + port), std::string::npos) << all[i].text;
    }
    if (all[i].text.rfind("configured ", 0) == 0 && configured == all.size()) configured = i;
  }
  EXPECT_EQ(recovered, 1);
  ASSERT_LT(configured, all.size()) << "no 'configured' event";
  EXPECT_EQ(all[configured - 1].text.rfind("connected after ", 0), 0u) << "the recovery comes just before it";
}

TEST(DriverRuntime, UnpluggedCableReconnectsReconfiguresAndStreamsAgain) {
  // The cable is out from 4 s to 6 s of simulated (= real) time.
  StreamingRig rig("rt_unplug", 23, {"--unplug", "4:2"});
  ASSERT_TRUE(rig.stream());
  const std::size_t streaming = rig.rec.statusCount();
  ASSERT_TRUE(rig.rec.awaitLink(status_t::LINK_DISCONNECTED, streaming, 10s)) << "the unplug was not noticed";
  const std::size_t gone = rig.rec.statusCount();
  EXPECT_FALSE(rig.rec.lastStatus().last_error.empty());
  ASSERT_TRUE(rig.rec.awaitLink(status_t::LINK_STREAMING, gone, 20s)) << "not streaming after the replug";
  const status_t back = rig.rec.lastStatus();
  EXPECT_GE(back.reconnects, 1);
  EXPECT_EQ(back.baud, 921600);
  const std::size_t n = rig.rec.imuCount();
  EXPECT_TRUE(rig.rec.awaitImu(n + 200, 3s)) << "IMU did not flow again";
}

TEST(DriverRuntime, FactoryRestoreMidStreamIsDetectedAndReconfigured) {
  StreamingRig rig("rt_factory", 24);
  auto o = optionsFor(rig.port);
  o.allow_writes = true;
  ASSERT_TRUE(rig.stream(o));
  const std::size_t streaming = rig.rec.statusCount();
  reg_request_t restore{};
  restore.request_id = 77;
  restore.op = reg_request_t::OP_RESTORE_FACTORY;
  restore.client = "driver_runtime_test";
  rig.rec.request(restore);
  ASSERT_TRUE(rig.rec.awaitReply(77, 10s));
  EXPECT_TRUE(rig.rec.reply(77)->ok) << rig.rec.reply(77)->message;
  // Factory settings: 115200 baud, ASCII output on, binary outputs off.
  ASSERT_TRUE(rig.rec.awaitLink(status_t::LINK_CONNECTING, streaming, 10s)) << "the restore was not noticed";
  const std::size_t left = rig.rec.statusCount();
  ASSERT_TRUE(rig.rec.awaitLink(status_t::LINK_STREAMING, left, 20s));
  EXPECT_EQ(rig.rec.lastStatus().baud, 921600);
  const std::size_t n = rig.rec.imuCount();
  EXPECT_TRUE(rig.rec.awaitImu(n + 200, 3s)) << "IMU did not flow again";
  expectPlausibleStatic(rig.rec.imu());
}

// Runs vn-sim (static scenario, `speed`, `corrupt` rate) until the IMU
// published since STREAMING covers `device_s` of device time (or `wall`
// passes), then checks every published sample: on the 2.5 ms grid, what a
// static device reads, and every missing slot explained by a corruption the
// parser counted (a corrupted packet fails its CRC or is discarded as
// garbage: at least one CRC failure or one resync per lost packet).
// vn-sim's --stats-file: "key: value" lines, and "overrun: START_S BYTES" ones.
struct SimStats {
  std::map<std::string, double> values;
  std::vector<std::pair<double, double>> overruns;  // (simulated start [s], bytes lost)
};
SimStats readSimStats(const std::string& path) {
  SimStats out;
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) return out;
  char line[256];
  while (std::fgets(line, sizeof line, f) != nullptr) {
    char key[64];
    double a = 0, b = 0;
    const int n = std::sscanf(line, " %63[^:]: %lf %lf", key, &a, &b);
    if (n == 3 && std::string(key) == "overrun") out.overruns.emplace_back(a, b);
    else if (n == 2) out.values[key] = a;
  }
  std::fclose(f);
  return out;
}

void soak(const std::string& tag, int offset, double speed, double corrupt, double device_s,
          std::chrono::seconds wall) {
  const std::string port = testing::uniquePath(tag);
  const std::string stats_path = port + ".stats";
  std::remove(stats_path.c_str());
  std::vector<std::string> args = {"--port", port, "--scenario", "static", "--speed", std::to_string(speed),
                                   "--lcm-url", testing::uniqueLcm(offset), "--duration",
                                   std::to_string(device_s + 60), "--seed", "7", "--stats-file", stats_path};
  if (corrupt > 0) args.insert(args.end(), {"--corrupt", std::to_string(corrupt)});
  Process sim(kSim, args);
  ASSERT_TRUE(testing::waitForPath(port, 10s));
  Recorder rec;
  auto o = optionsFor(port);
  o.status_period = 1000ms;
  // VN_SOAK_RAW_LOG=FILE keeps the bytes the driver read, for `vn-driver --decode`.
  std::ofstream raw_log;
  if (const char* raw_path = std::getenv("VN_SOAK_RAW_LOG")) {
    raw_log.open(raw_path, std::ios::binary);
    o.raw_log = &raw_log;
  }
  RuntimeThread rt(o, rec);
  ASSERT_TRUE(rt.ok()) << rt.error();
  ASSERT_TRUE(rec.awaitLink(status_t::LINK_STREAMING, 0, 15s));
  const std::size_t from = rec.imuCount();
  const auto covered = [&](const std::vector<ImuSample>& imu) {
    return imu.size() > from + 1 ? static_cast<double>(imu.back().startup_ns - imu[from].startup_ns) * 1e-9 : 0.0;
  };
  const auto deadline = Clock::now() + wall;
  while (Clock::now() < deadline && covered(rec.imu()) < device_s) std::this_thread::sleep_for(500ms);
  rt.stop();  // publishes the final counters
  sim.stop();  // writes its line counters
  SimStats line = readSimStats(stats_path);
  std::remove(stats_path.c_str());
  auto& sim_stats = line.values;
  ASSERT_TRUE(sim_stats.count("bytes_undelivered")) << "vn-sim wrote no " << stats_path;
  ASSERT_EQ(line.overruns.size(), static_cast<std::size_t>(sim_stats["overruns"]));
  // Only overruns that began inside the window count: before the driver
  // streams, nobody reads the port (or reads it at another baud).  TimeStartup
  // is vn-sim's simulated time (no reset in this run); one tick of margin.
  const double window_start_s = rec.imuCount() > from ? static_cast<double>(rec.imu()[from].startup_ns) * 1e-9 : 0.0;
  std::int64_t undelivered = 0, overruns = 0;
  for (const auto& [start_s, bytes] : line.overruns) {
    if (start_s < window_start_s - 0.00125) continue;
    undelivered += static_cast<std::int64_t>(bytes);
    ++overruns;
  }
  // Packets the sim could not deliver (the host's buffers overflowed while
  // the reader was starved) are no driver's loss: at most one IMU packet per
  // IMU packet's worth of undelivered bytes, plus the two each run cuts.
  auto outputs = outputRequests(o.config);
  ASSERT_TRUE(outputs.ok()) << outputs.message();
  std::size_t imu_packet = 0;
  for (const auto& out : *outputs)
    if (out.config.selection.fields[static_cast<int>(protocol::binary::Group::kImu)] != 0)
      imu_packet = protocol::binary::packetSize(out.config.selection);
  ASSERT_GT(imu_packet, 0u);
  const std::int64_t undeliverable = undelivered / static_cast<std::int64_t>(imu_packet) + 2 * overruns;
  const auto all = rec.imu();
  const status_t last = rec.lastStatus();
  std::vector<ImuSample> window(all.begin() + static_cast<std::ptrdiff_t>(from), all.end());
  const GridCheck grid = checkGrid(window);
  std::printf("%s: %.1f s of device time, %zu IMU samples published, %lld missing from the grid in %lld gaps (longest %lld); parser: %lld CRC "
              "failures, %lld resyncs, %lld bytes discarded of %lld\n",
              tag.c_str(), covered(all), window.size(), static_cast<long long>(grid.missing),
              static_cast<long long>(grid.gaps), static_cast<long long>(grid.longest_gap),
              static_cast<long long>(last.crc_failures), static_cast<long long>(last.resyncs),
              static_cast<long long>(last.bytes_discarded), static_cast<long long>(last.bytes_received));
  std::printf("%s: vn-sim sent %.0f bytes, %.0f never reached the driver in %.0f overruns of its %.0f-byte host "
              "buffer (peak use %.0f), of them %lld bytes in %lld overruns while streaming (<= %lld IMU packets); "
              "driver: %lld implausible, %lld unframed, %lld undecodable packets dropped\n",
              tag.c_str(), sim_stats["bytes_sent"], sim_stats["bytes_undelivered"], sim_stats["overruns"],
              sim_stats["host_buffer"], sim_stats["host_buffer_peak"], static_cast<long long>(undelivered),
              static_cast<long long>(overruns), static_cast<long long>(undeliverable),
              static_cast<long long>(last.packets_implausible), static_cast<long long>(last.packets_unframed),
              static_cast<long long>(last.packets_undecodable));
  // The parser frames packets by their header: an intact one always decodes.
  EXPECT_EQ(last.packets_undecodable, 0);
  EXPECT_GE(covered(all), device_s) << "the driver did not keep up";
  EXPECT_EQ(grid.off_grid, 0) << "a sample off the 2.5 ms grid: a bad packet was published";
  EXPECT_EQ(grid.device_resets, 0);
  expectPlausibleStatic(window);
  if (corrupt > 0) {
    EXPECT_GT(last.crc_failures, 0) << "no corruption reached the parser";
    EXPECT_LE(grid.missing, last.crc_failures + last.resyncs + undeliverable) << "intact packets were lost";
  } else {
    EXPECT_LE(grid.missing, undeliverable) << "intact packets were lost";
    EXPECT_EQ(last.crc_failures, 0);
  }
}

// With vn-sim's seeded corruption one packet at TimeStartup 7.49 s loses a
// byte inside its payload and the CRC-16 over the shifted bytes matches by
// chance (it was published once: |a| 4e-9, |w| 4.5e8).  The stream parser's
// framing rule (a packet that swallowed the next sync byte) and the driver's
// PlausibilityCheck (sensor ranges, TimeStartup grid) now keep it out.
TEST(DriverRuntime, CorruptedBytesAreSkippedAndNeverPublished) {
  soak("rt_corrupt", 25, 1, 0.0005, 8, 40s);
}

// Ten minutes of device time at five times real time (about 125 s wall on an
// idle machine), with rare corruption.  vn-sim keeps what the pty refuses in
// a host buffer of 64 KiB x speed and reports what overflows it, so bytes it
// could not deliver (a starved reader) are told from packets the driver lost.
// The wall budget (240 s) only bounds the wait: on a loaded machine vn-sim
// itself runs below 5x (one run at load 12-16 covered 590 s of device time in
// 145 s), which says nothing about the driver.  Idle run (load 1.4): 601.9 s
// of device time, 238 830 IMU samples, 1920 missing in 1904 gaps against 2120
// CRC failures, 0 bytes undelivered (host buffer peak 5 105 bytes), nothing
// implausible or off the grid published.
TEST(DriverRuntime, TenMinuteAcceleratedSoak) {
  soak("rt_soak", 26, 5, 0.00002, 600, 240s);
}

}  // namespace
}  // namespace vn::driver
