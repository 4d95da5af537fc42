// Offline processing speed of vn-estimator: 800 Hz IMU + 5 Hz GNSS from
// vn-sim's drive (60 s), through the EstimatorPipeline as decoded messages,
// and through processLog from an LCM log file (decode included) as
// `vn-estimator --log` does, with and without the output log, and smoothed.  The counter x_real_time is simulated seconds
// per CPU second; the issue's target is >= 1000.
#include <benchmark/benchmark.h>

#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <limits>
#include <string>
#include <sys/resource.h>
#include <unistd.h>
#include <utility>
#include <vector>

#include "../support/estimator_inputs.h"
#include "vn/lcm_log_io.h"
#include "vn/estimator/log_processing.h"

namespace {

constexpr double kSeconds = 60.0;

// The drive of the long-log benchmarks: the heave filter's 30 s time-varying
// start-up (a covariance step per sample) and the INS alignment are half of
// the 60 s log, an eighth of this one.
constexpr double kLongSeconds = 240.0;

std::vector<std::pair<double, std::string>> g_logs_made;

// The process's kernel (system) CPU time so far [s]: the counter sys_ms of
// the log benchmarks is the part of their CPU time spent in the kernel
// (reading and writing the logs, the page cache), which callgrind does not see.
double systemSeconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_stime.tv_usec);
}  // (seconds, path), removed at exit

// VN_OFFLINE_BENCH_KEEP=DIR keeps the input logs (DIR/drive60.lcm, ...) and
// logFileWithOutput's output (DIR/drive60.out.lcm) and logFileWithOutputDivisor8's
// (DIR/drive60.div8.out.lcm), to compare the output of
// two builds event by event.
const char* keepDir() { return std::getenv("VN_OFFLINE_BENCH_KEEP"); }
std::string keptPath(double seconds, const char* suffix) {
  return std::string(keepDir()) + "/drive" + std::to_string(static_cast<int>(seconds)) + suffix;
}

struct Inputs {
  double seconds = 0.0;
  std::vector<vn::imu_t> imu;
  std::vector<std::pair<std::size_t, vn::gnss_t>> gnss;  // delivered before imu[first]
  std::string log_path;
};

Inputs makeInputs(double seconds) {
  Inputs r;
  r.seconds = seconds;
  auto sim = vn::sim::PhysicsSimulation::create(vn::estimator::testing::issueConfig("drive", seconds, 1),
                                                VN_DATA_DIR);
  if (!sim) {
    std::fprintf(stderr, "%s\n", sim.message().c_str());
    std::abort();
  }
  while (!sim->done()) {
    const auto& s = sim->step();
    if (s.gnss) {
      vn::gnss_t g{};  // value-initialised: toGnssMessage leaves fields unset (bytes differed run to run)
      vn::estimator::testing::toGnssMessage(s, *s.gnss, g);
      r.gnss.emplace_back(r.imu.size(), g);
    }
    if (s.imu.dt <= 0.0) continue;
    vn::imu_t m{};
    vn::estimator::testing::toImuMessage(s, m);
    r.imu.push_back(m);
  }
  r.log_path = "/tmp/vn_estimator_offline_bench_" + std::to_string(::getpid()) + "_" +
               std::to_string(static_cast<int>(seconds)) + ".lcm";
  g_logs_made.emplace_back(seconds, r.log_path);
  lcm::LogFile log(r.log_path, "w");
  std::vector<std::uint8_t> buf(4096);
  auto write = [&](const std::string& channel, const auto& msg) {
    const int n = msg.getEncodedSize();
    msg.encode(buf.data(), 0, n);
    lcm::LogEvent e{};
    e.timestamp = msg.utime;
    e.channel = channel;
    e.datalen = n;
    e.data = buf.data();
    log.writeEvent(&e);
  };
  std::size_t g = 0;
  for (std::size_t i = 0; i < r.imu.size(); ++i) {
    while (g < r.gnss.size() && r.gnss[g].first == i) write("VN200_GNSS", r.gnss[g++].second);
    write("VN200_IMU", r.imu[i]);
  }
  return r;
}

const Inputs& inputs() {
  static const Inputs in = makeInputs(kSeconds);
  return in;
}

const Inputs& longInputs() {
  static const Inputs in = makeInputs(kLongSeconds);
  return in;
}

void pipelineMessages(benchmark::State& state) {
  const Inputs& in = inputs();
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  for (auto _ : state) {
    auto pipeline = vn::estimator::EstimatorPipeline::create({}, &*wmm);
    std::size_t g = 0;
    for (std::size_t i = 0; i < in.imu.size(); ++i) {
      while (g < in.gnss.size() && in.gnss[g].first == i) (*pipeline)->addGnss(in.gnss[g++].second);
      benchmark::DoNotOptimize((*pipeline)->addImu(in.imu[i], 0));
    }
  }
  state.counters["x_real_time"] = benchmark::Counter(kSeconds * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
  state.counters["ns_per_imu"] = benchmark::Counter(
      static_cast<double>(state.iterations() * in.imu.size()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
}
BENCHMARK(pipelineMessages)->Unit(benchmark::kMillisecond);

// The same without the heave filter (heave_enabled: false): its share of the pipeline's cost.
void pipelineMessagesNoHeave(benchmark::State& state) {
  const Inputs& in = inputs();
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  vn::estimator::EstimatorConfig config;
  config.heave_enabled = false;
  for (auto _ : state) {
    auto pipeline = vn::estimator::EstimatorPipeline::create(config, &*wmm);
    std::size_t g = 0;
    for (std::size_t i = 0; i < in.imu.size(); ++i) {
      while (g < in.gnss.size() && in.gnss[g].first == i) (*pipeline)->addGnss(in.gnss[g++].second);
      benchmark::DoNotOptimize((*pipeline)->addImu(in.imu[i], 0));
    }
  }
  state.counters["x_real_time"] = benchmark::Counter(kSeconds * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(pipelineMessagesNoHeave)->Unit(benchmark::kMillisecond);

// The navigator alone on the same samples (converted once, outside the
// timing): what of pipelineMessages is the filter's own cost.
void navigatorOnly(benchmark::State& state) {
  const Inputs& in = inputs();
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  std::vector<vn::nav::ImuSample> imu;
  std::vector<std::pair<std::size_t, vn::nav::GnssSample>> gnss;
  for (std::size_t i = 0; i < in.imu.size(); ++i) imu.push_back(*vn::estimator::imuSampleFromMessage(in.imu[i], 0.00125));
  const std::int64_t offset = in.imu.front().time.time_gps_ns - in.imu.front().time.time_startup_ns;
  for (const auto& [at, g] : in.gnss) gnss.emplace_back(at, *vn::estimator::gnssSampleFromMessage(g, offset));
  for (auto _ : state) {
    auto nav = vn::nav::Navigator::create({}, &*wmm);
    std::size_t g = 0;
    for (std::size_t i = 0; i < imu.size(); ++i) {
      while (g < gnss.size() && gnss[g].first == i) (*nav)->addGnss(gnss[g++].second);
      benchmark::DoNotOptimize((*nav)->addImu(imu[i]));
    }
  }
  state.counters["x_real_time"] = benchmark::Counter(kSeconds * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(navigatorOnly)->Unit(benchmark::kMillisecond);

// `vn-estimator --log IN [--out OUT]` on `in` as a whole, once per iteration:
// reading, decoding, the pipeline and, with the output, encoding and writing
// every input event and every INS_STATE/HEAVE (a run that wrote more than
// max_ins_state INS_STATE is an error too).
void processLogRuns(benchmark::State& state, const Inputs& in, bool with_output,
                    const vn::estimator::EstimatorConfig& config = {},
                    std::size_t max_ins_state = std::numeric_limits<std::size_t>::max(),
                    const char* keep_suffix = nullptr) {
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  const auto channels = vn::estimator::channelNames("VN200", "");
  const std::string out = with_output ? in.log_path + ".out" : std::string();
  const double sys_before = systemSeconds();
  for (auto _ : state) {
    auto pipeline = vn::estimator::EstimatorPipeline::create(config, &*wmm);
    auto stats = vn::estimator::processLog(in.log_path, out, channels, **pipeline);
    if (!stats || stats->imu != in.imu.size() || stats->ins_state_written > max_ins_state)
      state.SkipWithError("processLog failed");
  }
  state.counters["sys_ms"] = benchmark::Counter(1e3 * (systemSeconds() - sys_before) /
                                                std::max<double>(1.0, static_cast<double>(state.iterations())));
  if (with_output && keep_suffix != nullptr && keepDir() != nullptr) {
    std::rename(out.c_str(), keptPath(in.seconds, keep_suffix).c_str());
  } else if (with_output) {
    std::remove(out.c_str());
  }
  state.counters["x_real_time"] = benchmark::Counter(in.seconds * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}

void logFile(benchmark::State& state) { processLogRuns(state, inputs(), false); }
BENCHMARK(logFile)->Unit(benchmark::kMillisecond);

// `--log` and `--log --out` with the covariance propagated every 40 ms / 100 ms
// (navigator.covariance_interval; the default was 40 ms, 200 ms since
// session 10): the accuracy cost of the coarser step is in
// docs/estimator-speed.md (session 5) and docs/ins-accuracy.md (session 10).
void logFileCovarianceInterval(benchmark::State& state) {
  vn::estimator::EstimatorConfig config;
  config.navigator.covariance_interval = static_cast<double>(state.range(0)) * 1e-3;
  processLogRuns(state, inputs(), state.range(1) != 0, config);
}
// Arguments: covariance interval [ms], with the output log (1) or without (0).
BENCHMARK(logFileCovarianceInterval)->Args({40, 0})->Args({100, 0})->Args({40, 1})->Args({100, 1})
    ->Unit(benchmark::kMillisecond);

// Reading and decoding the IMU/GNSS events alone: LCM's lcm::LogFile (what
// --log used before) against the buffered reader (lcm_log_io.h).
void readDecodeLcmLogFile(benchmark::State& state) {
  const Inputs& in = inputs();
  vn::imu_t imu;
  vn::gnss_t gnss;
  for (auto _ : state) {
    lcm::LogFile log(in.log_path, "r");
    std::size_t n = 0;
    while (const lcm::LogEvent* e = log.readNextEvent()) {
      if (e->channel == "VN200_IMU") n += imu.decode(e->data, 0, e->datalen) > 0;
      else if (e->channel == "VN200_GNSS") n += gnss.decode(e->data, 0, e->datalen) > 0;
    }
    if (n != in.imu.size() + in.gnss.size()) state.SkipWithError("lcm::LogFile read fewer events");
  }
  state.counters["x_real_time"] = benchmark::Counter(kSeconds * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(readDecodeLcmLogFile)->Unit(benchmark::kMillisecond);

void readDecodeBuffered(benchmark::State& state) {
  const Inputs& in = inputs();
  vn::imu_t imu;
  vn::gnss_t gnss;
  for (auto _ : state) {
    auto log = vn::lcmlog::LcmLogReader::open(in.log_path);
    std::size_t n = 0;
    while (const vn::lcmlog::LcmLogEvent* e = (*log)->next()) {
      if (e->channel == "VN200_IMU") n += imu.decode(e->data, 0, e->datalen) > 0;
      else if (e->channel == "VN200_GNSS") n += gnss.decode(e->data, 0, e->datalen) > 0;
    }
    if (n != in.imu.size() + in.gnss.size()) state.SkipWithError("LcmLogReader read fewer events");
  }
  state.counters["x_real_time"] = benchmark::Counter(kSeconds * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(readDecodeBuffered)->Unit(benchmark::kMillisecond);

// `vn-estimator --log IN --out OUT` as a whole: reading, decoding, the
// pipeline, encoding and writing every input event and every INS_STATE/HEAVE.
void logFileWithOutput(benchmark::State& state) {
  processLogRuns(state, inputs(), true, {}, std::numeric_limits<std::size_t>::max(), ".out.lcm");
}
BENCHMARK(logFileWithOutput)->Unit(benchmark::kMillisecond);

// `vn-estimator --log` and `--log --out` on the 240 s drive: the cost per
// second of a log past the start-up (x_real_time over the whole log).
void logFile240s(benchmark::State& state) { processLogRuns(state, longInputs(), false); }
void logFileWithOutput240s(benchmark::State& state) { processLogRuns(state, longInputs(), true); }
BENCHMARK(logFile240s)->Unit(benchmark::kMillisecond);
BENCHMARK(logFileWithOutput240s)->Unit(benchmark::kMillisecond);

// What writing logFileWithOutput's output costs on its own: the same bytes
// (one run's output log, read into memory first), handed to the kernel in
// blocks (128 KiB, the writer's default, and others; processLog's is 1 MiB)
// into a truncated file, without the writer's fallocate ahead and without
// the rename over the previous output (both in processLog's output).
// CPU time here is almost all the kernel's (page cache).
void writeOutputBytesOnly(benchmark::State& state) {
  const Inputs& in = inputs();
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  const std::string made = in.log_path + ".made";
  {
    auto pipeline = vn::estimator::EstimatorPipeline::create({}, &*wmm);
    if (!vn::estimator::processLog(in.log_path, made, vn::estimator::channelNames("VN200", ""), **pipeline)) {
      state.SkipWithError("processLog failed");
      return;
    }
  }
  std::vector<std::uint8_t> bytes;
  {
    const int fd = ::open(made.c_str(), O_RDONLY);
    std::uint8_t block[65536];
    for (ssize_t n; fd >= 0 && (n = ::read(fd, block, sizeof block)) > 0;) bytes.insert(bytes.end(), block, block + n);
    if (fd >= 0) ::close(fd);
  }
  std::remove(made.c_str());
  const std::string out = in.log_path + ".bytes";
  const auto block = static_cast<std::size_t>(state.range(0)) * 1024;
  for (auto _ : state) {
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    for (std::size_t done = 0; fd >= 0 && done < bytes.size();) {
      const ssize_t n = ::write(fd, bytes.data() + done, std::min(block, bytes.size() - done));
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    if (fd < 0 || ::close(fd) != 0) state.SkipWithError("writing failed");
  }
  std::remove(out.c_str());
  state.counters["MB"] = static_cast<double>(bytes.size()) / 1e6;
}
// Argument: the block [KiB] (the writer's is 128).
BENCHMARK(writeOutputBytesOnly)->Arg(128)->Arg(16)->Arg(1024)->Arg(8192)->Unit(benchmark::kMillisecond);

// `--log IN --out OUT` with output_divisor 8 (INS_STATE and HEAVE at 100 Hz,
// the heave filter still at 800 Hz): the solution is assembled only for the
// published samples.
void logFileWithOutputDivisor8(benchmark::State& state) {
  vn::estimator::EstimatorConfig config;
  config.output_divisor = 8;
  processLogRuns(state, inputs(), true, config, inputs().imu.size() / 8 + 1, ".div8.out.lcm");
}
BENCHMARK(logFileWithOutputDivisor8)->Unit(benchmark::kMillisecond);

// `--log IN --out OUT --smooth`: two forward runs, the RTS backward pass, the output.
void logFileSmoothed(benchmark::State& state) {
  const Inputs& in = inputs();
  auto wmm = vn::nav::MagneticModel::load(VN_DATA_DIR "/wmm/WMM2025.COF");
  const auto channels = vn::estimator::channelNames("VN200", "");
  const std::string out = in.log_path + ".smoothed";
  vn::estimator::SmoothingStats smoothing;
  for (auto _ : state) {
    auto stats = vn::estimator::processLogSmoothed(in.log_path, out, channels, {}, &*wmm, &smoothing);
    if (!stats || stats->imu != in.imu.size()) state.SkipWithError("processLogSmoothed failed");
  }
  std::remove(out.c_str());
  state.counters["x_real_time"] = benchmark::Counter(kSeconds * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
  state.counters["epochs"] = static_cast<double>(smoothing.epochs);
  state.counters["recorded_MB"] = static_cast<double>(smoothing.recorded_bytes) / 1e6;
}
BENCHMARK(logFileSmoothed)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  for (const auto& [seconds, path] : g_logs_made) {
    if (keepDir() != nullptr) {
      std::rename(path.c_str(), keptPath(seconds, ".lcm").c_str());
    } else {
      std::remove(path.c_str());
    }
  }
  return 0;
}
