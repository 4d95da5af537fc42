// vn-estimator as a process: live behind vn-sim (drive) + vn-driver, its
// INS_STATE against SIM_TRUTH, the inputs it received recorded with
// --record (read back here with lcm::LogFile) and replayed with --log (bit-identical INS_STATE),
// KMD/KAD over REG_REQ, and the command line (help, exit codes, signals,
// prefixes).
#include <lcm/lcm-cpp.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <numbers>
#include <thread>

#include "../ctl/run_program.h"
#include "../driver/sim_process.h"
#include "../support/bus_recorder.h"
#include "../support/estimator_inputs.h"
#include "vn/estimator/i2nav_format.h"
#include "vn/heave_t.hpp"
#include "vn/ins_state_t.hpp"
#include "vn/nav/wgs84.h"
#include "vn/reg_request_t.hpp"
#include "vn/sim_truth_t.hpp"

namespace vn::estimator {
namespace {

using namespace std::chrono_literals;
using vn::driver::testing::Clock;
using vn::driver::testing::Process;
using vn::driver::testing::uniqueLcm;
using vn::driver::testing::uniquePath;
using vn::driver::testing::waitUntil;
using vn::driver::testing::waitForPath;

const std::string kSim = VN_BINARY_DIR "/tools/vn-sim";
const std::string kDriver = VN_BINARY_DIR "/driver/vn-driver";
const std::string kEstimator = VN_BINARY_DIR "/estimator/vn-estimator";
constexpr double kDegToRad = std::numbers::pi / 180.0;

struct Recording {
  std::vector<vn::ins_state_t> ins;
  std::vector<vn::sim_truth_t> truth;
  std::vector<std::int64_t> imu_times;
};

Recording readRecording(const std::string& path) {
  Recording r;
  lcm::LogFile log(path, "r");
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    if (e->channel == "INS_STATE") {
      vn::ins_state_t m;
      if (m.decode(e->data, 0, e->datalen) >= 0) r.ins.push_back(m);
    } else if (e->channel == "SIM_TRUTH") {
      vn::sim_truth_t m;
      if (m.decode(e->data, 0, e->datalen) >= 0) r.truth.push_back(m);
    } else if (e->channel == "VN200_IMU") {
      vn::imu_t m;
      if (m.decode(e->data, 0, e->datalen) >= 0) r.imu_times.push_back(m.time.time_startup_ns);
    }
  }
  return r;
}

// The INS_STATE bytes with utime zeroed: live publication time is the one
// field a replay cannot reproduce.
std::vector<std::uint8_t> bytesWithoutUtime(vn::ins_state_t m) {
  m.utime = 0;
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

// vn-sim's drive with the white GNSS noise, vn-driver with its
// default outputs (IMU 400 Hz, GNSS 5 Hz), vn-estimator live; the recorder
// runs first and the estimator starts before the device streams, so the log
// holds every input the estimator saw.
TEST(EstimatorProcess, LiveBehindDriverTracksTruthAndLogReplayIsBitIdentical) {
  const std::string port = uniquePath("est_live");
  const std::string url = uniqueLcm(100);
  const std::string dir = uniquePath("est_live_dir");
  std::filesystem::create_directories(dir);
  const std::string sim_yaml = dir + "/sim.yaml", live_log = dir + "/live.lcm", replay_log = dir + "/replay.lcm",
                    own_log = dir + "/estimator_record.lcm";
  std::ofstream(sim_yaml) << "gnss: {horizontal_sigma: 1.5, vertical_sigma: 3.0, position_correlation_time: 0.001, "
                             "velocity_noise: 0.05}\n";
  auto recorder = std::make_unique<vn::test_support::BusRecorder>(url, live_log);
  ASSERT_TRUE(recorder->good());
  auto estimator = std::make_unique<Process>(
      kEstimator, std::vector<std::string>{"--lcm-url", url + "&recv_buf_size=4194304", "--record", own_log}, true);
  std::this_thread::sleep_for(1s);  // subscribed before the first message
  Process sim(kSim, {"--port", port, "--scenario", "drive", "--config", sim_yaml, "--speed", "1", "--lcm-url", url,
                     "--duration", "300", "--seed", "5"});
  ASSERT_TRUE(waitForPath(port, 10s));
  auto driver = std::make_unique<Process>(kDriver, std::vector<std::string>{"--port", port, "--lcm-url", url}, true);
  ASSERT_TRUE(waitUntil([&] { return recorder->count("INS_STATE") > 0; }, 30s)) << "no INS_STATE within 30 s";
  // KMD then KAD as vnctl would send them to the driver (the estimator mirrors them).
  vn::reg_request_t req{};
  req.request_id = 1;
  req.client = "estimator_process_test";
  req.op = vn::reg_request_t::OP_KNOWN_MAG_DISTURBANCE;
  req.n_values = 1;
  req.values = {"1"};
  recorder->lcm().publish("VN200_REG_REQ", &req);
  req.request_id = 2;
  req.values = {"0"};
  recorder->lcm().publish("VN200_REG_REQ", &req);
  std::this_thread::sleep_for(50s);

  // Stop the stream first, let the estimator drain, then stop it: every input is answered.
  EXPECT_EQ(driver->stop(), 0);
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(estimator->stop(), 0) << "vn-estimator exits 0 on SIGTERM";
  std::this_thread::sleep_for(200ms);
  recorder->stop();

  EXPECT_GT(recorder->count("VN200_REG_REQ"), 0u);
  const Recording recording = readRecording(live_log);
  const auto& live = recording.ins;
  const auto& truth = recording.truth;
  const auto& imu_times = recording.imu_times;
  ASSERT_GT(live.size(), 15000u) << "INS_STATE at the IMU rate (400 Hz) for ~50 s";
  // The bit-identity check runs on the inputs the estimator itself received
  // (--record): UDP multicast may lose a datagram on any one socket on a
  // loaded machine, so the test's own recording can differ from what the
  // estimator saw.  How long the two agreed is printed for information.
  std::size_t upstream_gaps = 0;
  for (std::size_t i = 1; i < imu_times.size(); ++i) upstream_gaps += imu_times[i] - imu_times[i - 1] > 3'000'000;
  std::size_t same_inputs = 0;
  while (same_inputs < live.size() && same_inputs < imu_times.size() &&
         live[same_inputs].time_startup_ns == imu_times[same_inputs])
    ++same_inputs;
  const Recording own = readRecording(own_log);
  std::printf("test recorder: %zu IMU messages, %zu gaps upstream, %zu INS_STATE, the first %zu on the same inputs; "
              "estimator --record: %zu IMU, %zu INS_STATE\n",
              imu_times.size(), upstream_gaps, live.size(), same_inputs, own.imu_times.size(), own.ins.size());
  ASSERT_GT(own.ins.size(), 10000u);
  EXPECT_EQ(own.ins.size(), own.imu_times.size()) << "one INS_STATE per IMU message received (divisor 1)";

  // Replay the estimator's own recording.
  Process replay(kEstimator, {"--log", own_log, "--out", replay_log});
  ASSERT_EQ(replay.waitExit(120s), 0);
  lcm::LogFile out(replay_log, "r");
  ASSERT_TRUE(out.good());
  std::map<std::int64_t, std::vector<std::uint8_t>> replayed;
  std::size_t inputs_copied = 0;
  while (const lcm::LogEvent* e = out.readNextEvent()) {
    if (e->channel == "INS_STATE") {
      vn::ins_state_t m;
      ASSERT_GE(m.decode(e->data, 0, e->datalen), 0);
      replayed[m.time_startup_ns] = bytesWithoutUtime(m);
    } else if (e->channel == "VN200_IMU") {
      ++inputs_copied;
    }
  }
  EXPECT_EQ(inputs_copied, own.imu_times.size()) << "OUT.lcm holds the inputs too";
  EXPECT_EQ(replayed.size(), own.ins.size());
  std::size_t identical = 0;
  for (const auto& m : own.ins) {
    auto it = replayed.find(m.time_startup_ns);
    if (it != replayed.end() && it->second == bytesWithoutUtime(m)) ++identical;
  }
  std::printf("--log replay: %zu of %zu INS_STATE bit-identical (utime apart)\n", identical, own.ins.size());
  EXPECT_EQ(identical, own.ins.size()) << "log mode must reproduce every live INS_STATE bit for bit";

  // Tracking: the last 10 s of the live run against the truth at the same device time.
  std::map<std::int64_t, const vn::sim_truth_t*> by_time;
  for (const auto& t : truth) by_time[t.time_startup_ns] = &t;
  std::size_t tracking = 0, compared = 0;
  double worst_h = 0.0, worst_yaw = 0.0;
  for (const auto& m : live) {
    if (m.time_startup_ns < live.back().time_startup_ns - 10'000'000'000) continue;
    if ((m.ins_status & vn::ins_state_t::INS_MODE_MASK) != vn::ins_state_t::INS_MODE_TRACKING) continue;
    ++tracking;
    auto it = by_time.lower_bound(m.time_startup_ns - 1'300'000);
    if (it == by_time.end() || std::llabs(it->first - m.time_startup_ns) > 1'300'000) continue;
    const vn::sim_truth_t& t = *it->second;
    const double lat = t.lat_deg * kDegToRad;
    const double dn = (m.lat_deg - t.lat_deg) * kDegToRad * (nav::meridianRadius(lat) + t.alt_m);
    const double de = (m.lon_deg - t.lon_deg) * kDegToRad * (nav::primeVerticalRadius(lat) + t.alt_m) * std::cos(lat);
    worst_h = std::max(worst_h, std::hypot(dn, de));
    worst_yaw = std::max(worst_yaw, std::abs(std::remainder(m.ypr_deg[0] - t.ypr_deg[0], 360.0)));
    ++compared;
  }
  std::printf("last 10 s: %zu INS_STATE in Tracking, %zu compared with SIM_TRUTH: worst horizontal %.2f m, worst "
              "heading %.3f deg\n", tracking, compared, worst_h, worst_yaw);
  EXPECT_GT(tracking, 3000u) << "INS_STATE in mode Tracking for the last 10 s (needs the real Navigator)";
  EXPECT_GT(compared, 500u) << "truth at the INS_STATE times";
  EXPECT_LT(worst_h, 3.0) << "horizontal error while tracking [m]";
  EXPECT_LT(worst_yaw, 2.0) << "heading error while tracking [deg]";
  std::filesystem::remove_all(dir);
}

TEST(EstimatorProcess, HelpDocumentsEveryFlagAndTheExitCodes) {
  const std::string out = uniquePath("est_help") + ".txt";
  // Process sends stdout to /dev/null when quiet; run through a shell to capture it.
  const int rc = std::system((kEstimator + " --help > " + out).c_str());
  ASSERT_EQ(rc, 0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* flag : {"--prefix", "--output-prefix", "--lcm-url", "--config", "--data-dir", "--log", "--out",
                           "--imu", "--gnss", "--record", "--stats-interval", "Exit codes", "0 ", "1 ", "2 ", "SIGINT", "SIGTERM"}) {
    EXPECT_NE(text.find(flag), std::string::npos) << "--help lacks " << flag;
  }
  std::filesystem::remove(out);
}

TEST(EstimatorProcess, BadFlagsAndConfigurationExitOne) {
  const std::string dir = uniquePath("est_flags");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/bad.yaml") << "output_divisor: 0\n";
  std::ofstream(dir + "/imu.txt") << "1 0 0 0 0 0 0\n1.005 0 0 0 0 0 0\n";
  std::ofstream(dir + "/bad.pos") << "1 45 7 300 1 1\n";
  auto run = [](std::vector<std::string> args) {
    Process p(kEstimator, std::move(args));
    return p.waitExit(20s);
  };
  EXPECT_EQ(run({"--no-such-flag"}), 1);
  EXPECT_EQ(run({"--config", dir + "/bad.yaml", "--lcm-url", uniqueLcm(101)}), 1);
  EXPECT_EQ(run({"--config", dir + "/missing.yaml"}), 1);
  EXPECT_EQ(run({"--log", dir + "/missing.lcm"}), 1);
  EXPECT_EQ(run({"--imu", dir + "/imu.txt"}), 1);  // needs --gnss
  EXPECT_EQ(run({"--imu", dir + "/imu.txt", "--gnss", dir + "/bad.pos"}), 1);  // needs --out
  EXPECT_EQ(run({"--imu", dir + "/imu.txt", "--gnss", dir + "/bad.pos", "--out", dir + "/x.nav"}), 1);  // bad line
  EXPECT_EQ(run({"--out", dir + "/x.lcm"}), 1);  // --out without an input
  EXPECT_EQ(run({"--data-dir", dir, "--lcm-url", uniqueLcm(102)}), 1);  // no wmm/ there
  std::filesystem::remove_all(dir);
}

// --log read a file of anything else as a log that ends at once (the
// reader stops quietly at bytes without the sync word, as at a log cut
// short): exit 0 and an output with nothing in it.  --out naming the --log
// file replaced the recording with its own output.
TEST(EstimatorProcess, ALogThatIsNotAnLcmLogOrIsTheOutputItselfIsRefused) {
  using vn::ctl::testing::runProgram;
  const std::string dir = uniquePath("est_notlog");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/notes.txt") << "these are my notes, not an LCM log\n";
  auto r = runProgram(kEstimator, {"--log", dir + "/notes.txt", "--out", dir + "/out.lcm"}, 20s);
  EXPECT_EQ(r.exit, 1) << r.err;
  EXPECT_NE(r.err.find("is not an LCM log"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.lcm"));
  std::ofstream(dir + "/empty.lcm");
  r = runProgram(kEstimator, {"--log", dir + "/empty.lcm", "--out", dir + "/out.lcm"}, 20s);
  EXPECT_EQ(r.exit, 1) << r.err;
  EXPECT_NE(r.err.find("is empty or shorter than one LCM event"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.lcm"));

  // A real log (one LCM event) given as its own output, under another spelling.
  const std::string log = dir + "/run.lcm";
  {
    std::ofstream f(log, std::ios::binary);
    const unsigned char event[] = {0xED, 0xA1, 0xDA, 0x01, 0, 0, 0, 0, 0, 0, 0, 0,  // sync, event number
                                   0,    0,    0,    0,    0, 0, 0, 1,              // utime
                                   0,    0,    0,    1,    0, 0, 0, 1, 'X', 'y'};   // channel "X", 1 byte
    f.write(reinterpret_cast<const char*>(event), sizeof event);
  }
  const auto before = std::filesystem::file_size(log);
  r = runProgram(kEstimator, {"--log", log, "--out", dir + "/./run.lcm"}, 20s);
  EXPECT_EQ(r.exit, 1) << r.err;
  EXPECT_NE(r.err.find("is the --log file itself"), std::string::npos) << r.err;
  EXPECT_EQ(std::filesystem::file_size(log), before) << "the recording was replaced";
  r = runProgram(kEstimator, {"--log", log, "--out", dir + "/out.lcm"}, 20s);
  EXPECT_EQ(r.exit, 0) << "the same log to another file is fine: " << r.err;
  std::filesystem::remove_all(dir);
}

// A log of `events` events of 64 KiB on a channel nobody reads (copied to
// --out as they are): big enough that writing --out takes a while.
void writeBulkLog(const std::string& path, int events) {
  std::ofstream f(path, std::ios::binary);
  const std::string channel = "BULK";
  const std::vector<char> payload(64 * 1024, 'x');
  auto be = [&](std::uint64_t v, int bytes) {
    for (int i = bytes - 1; i >= 0; --i) f.put(static_cast<char>((v >> (8 * i)) & 0xFF));
  };
  for (int i = 0; i < events; ++i) {
    be(0xEDA1DA01u, 4);
    be(static_cast<std::uint64_t>(i), 8);
    be(1'000'000u + static_cast<std::uint64_t>(i) * 1000u, 8);
    be(channel.size(), 4);
    be(payload.size(), 4);
    f.write(channel.data(), static_cast<std::streamsize>(channel.size()));
    f.write(payload.data(), static_cast<std::streamsize>(payload.size()));
  }
}

// SIGINT/SIGTERM while --log --out writes: OUT.partial was left behind (the
// signal's default action runs no destructor); now removed, and the process
// still ends by the signal.
TEST(EstimatorProcess, ASignalWhileWritingTheOutputLeavesNoPartialFile) {
  const std::string dir = uniquePath("est_partial");
  std::filesystem::create_directories(dir);
  const std::string log = dir + "/bulk.lcm", out = dir + "/out.lcm";
  writeBulkLog(log, 1500);  // 98 MB
  for (int sig : {SIGTERM, SIGINT}) {
    // Signal it once it has started writing the output (the run lasts ~0.2 s;
    // on a machine that delays this test past its end, try again).
    int code = 0;
    for (int attempt = 0; attempt < 3 && code == 0; ++attempt) {
      std::filesystem::remove(out);
      Process p(kEstimator, {"--log", log, "--out", out});
      const auto until = std::chrono::steady_clock::now() + 20s;
      while (!std::filesystem::exists(out + ".partial") && std::chrono::steady_clock::now() < until &&
             p.waitExit(0ms) < 0)
        std::this_thread::sleep_for(1ms);
      p.signal(sig);
      code = p.waitExit(20s);
    }
    EXPECT_EQ(code, 128 + sig) << "ends by the signal, as before";
    EXPECT_FALSE(std::filesystem::exists(out + ".partial")) << "signal " << sig;
    EXPECT_FALSE(std::filesystem::exists(out)) << "signal " << sig;
  }
  std::filesystem::remove_all(dir);
}

TEST(EstimatorProcess, LiveStopsCleanlyOnSigintAndSigterm) {
  for (int sig : {SIGINT, SIGTERM}) {
    Process p(kEstimator, {"--lcm-url", uniqueLcm(103)});
    std::this_thread::sleep_for(500ms);
    ASSERT_EQ(p.waitExit(10ms), -1) << "still running before the signal";
    p.signal(sig);
    EXPECT_EQ(p.waitExit(3s), 0) << "signal " << sig;
  }
}

// The live process with no traffic waits in lcm.handleTimeout: it must not spin a core.
TEST(EstimatorProcess, IdleLiveProcessDoesNotSpin) {
  Process p(kEstimator, {"--lcm-url", uniqueLcm(104)});
  std::this_thread::sleep_for(500ms);
  auto cpuTicks = [&] {
    std::ifstream stat("/proc/" + std::to_string(p.pid()) + "/stat");
    std::string s((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const auto close = s.rfind(')');
    std::istringstream rest(s.substr(close + 2));
    std::string field;
    long utime = 0, stime = 0;
    for (int i = 3; i <= 15 && rest >> field; ++i) {
      if (i == 14) utime = std::stol(field);
      if (i == 15) stime = std::stol(field);
    }
    return utime + stime;
  };
  const long before = cpuTicks();
  std::this_thread::sleep_for(2s);
  const long used = cpuTicks() - before;
  EXPECT_LT(used, 20) << "CPU ticks (1/100 s) in 2 s idle: " << used;  // < 10 % of a core
  EXPECT_EQ(p.stop(), 0);
}

TEST(EstimatorProcess, OutputPrefixRenamesTheChannels) {
  const std::string url = uniqueLcm(105);
  lcm::LCM bus(url);
  ASSERT_TRUE(bus.good());
  std::atomic<int> prefixed{0}, plain{0};
  struct Counter {
    std::atomic<int>* n;
    void on(const lcm::ReceiveBuffer*, const std::string&) { ++*n; }
  } a{&prefixed}, b{&plain};
  bus.subscribe("P2_INS_STATE", &Counter::on, &a);
  bus.subscribe("INS_STATE", &Counter::on, &b);
  Process p(kEstimator, {"--lcm-url", url, "--prefix", "DEV2", "--output-prefix", "P2"});
  std::this_thread::sleep_for(700ms);
  vn::imu_t m{};
  m.time.has_time_startup = 1;
  m.has_delta_time = m.has_delta_theta = m.has_delta_vel = 1;
  m.delta_frame = vn::imu_t::DELTA_FRAME_BODY;
  m.delta_time_s = 0.0025f;
  for (int i = 0; i < 20; ++i) {
    m.time.time_startup_ns = 1'000'000'000 + i * 2'500'000;
    bus.publish("DEV2_IMU", &m);
    bus.publish("VN200_IMU", &m);  // not the configured prefix: ignored
    bus.handleTimeout(5);
  }
  waitUntil([&] {
    bus.handleTimeout(20);
    return prefixed >= 20;
  }, 3s);
  EXPECT_EQ(prefixed.load(), 20);
  EXPECT_EQ(plain.load(), 0);
  EXPECT_EQ(p.stop(), 0);
}

}  // namespace
}  // namespace vn::estimator
