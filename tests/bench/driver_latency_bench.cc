// vn-driver end to end: serial byte written to the driver's pty -> the LCM
// message observed on the bus, and the driver's CPU, at 800 Hz IMU + 5 Hz
// GNSS + 50 Hz INS at 921600 baud.
//
//   vn-sim (pty A) <-> this proxy <-> pty B <-> vn-driver --> LCM --> this proxy
//
// The proxy forwards both directions (mirroring the baud the driver sets on
// B to A, as vn-sim garbles bytes at a mismatched rate), time-stamps each
// chunk it writes to B, and parses it with the StreamParser to learn which
// packet (its TimeStartup) ended in that chunk.  Both ends on the host's
// realtime clock:
//   start = just before write() of the chunk holding the packet's last byte
//           to the driver's pty (the proxy's own read of vn-sim's pty is not
//           counted, the pty write is);
//   end   = LCM's recv_utime of the IMU message: the kernel's SO_TIMESTAMP
//           of the datagram reaching this process's socket, i.e. when the
//           driver's publish was complete.  The proxy's own wake-up after
//           that is reported apart (handled_*), as it is the proxy's, not
//           the driver's.
// CPU = the driver's utime + stime (/proc/PID/stat) over the measured span;
// wake-ups = its voluntary + involuntary context switches (/proc/PID/task/*/status,
// every thread: the driver's reader thread and its main thread).
//
//   build/tests/driver_latency_bench      (env VN_LATENCY_SECONDS, default 20)
//   VN_LATENCY_CALLGRIND=1 ...: the driver runs under valgrind --tool=callgrind,
//     its counters are zeroed when measuring starts and dumped when it ends:
//     instr_per_imu = user-space instructions / IMU messages received in the
//     span (repeatable on a loaded machine; latency figures are then meaningless).
//     The dump is left in /tmp/vn_latency_cg.<pid>.* for callgrind_annotate.
//   VN_LATENCY_DRIVER=PATH ...: measure that vn-driver binary (e.g. an older build) instead.
//   VN_LATENCY_REALTIME=1 ...: run the driver with --realtime (SCHED_FIFO when allowed).
//   VN_LATENCY_PERF=1 ...: `perf stat` counts the driver's system calls
//     (tracepoints; needs root or perf_event_paranoid <= -1) and context
//     switches over the span: <name>_per_imu = count / IMU messages received.
//     Counts, unlike times, do not depend on the machine's load.
//
// BM_PtyUdpFloor (`--benchmark_filter=Floor`): the floor under the driver on
// this machine.  Same vn-sim + proxy set-up; the driver configures vn-sim
// (921600, the three outputs), is measured as above, then SIGKILLed, and this
// program re-executes itself as a minimal forwarder (floorChild below: no
// driver code, no LCM library) on the same pty, one variant after the other,
// each measured the same way for VN_LATENCY_SECONDS:
//   lcm_way   poll + read, then one sendto(address) per complete binary
//             packet in the read (framed with scanPacket: no CRC, no decode)
//             of an LCM-framed datagram at least the size of a VN200_IMU
//             message, on a socket like
//             LCM's; a second socket joined to the group with a drop-all BPF
//             filter stands for the driver's own (filtered) LCM socket;
//   connected the same with connect() + send() (no address per datagram);
//   no_own    the same as lcm_way without the second socket (only the bench
//             subscribes: one loopback delivery per datagram instead of two);
//   no_poll   blocking read() (VMIN=1) instead of poll + read;
//   vmin      lcm_way with VMIN = one IMU packet (68 bytes), VTIME 0;
//   no_loop   IP_MULTICAST_LOOP off: no local delivery at all (no latency,
//             only CPU and counts).
// Latency of a floor datagram = the same write -> SO_TIMESTAMP span as the
// driver's IMU message (the bench parses the forwarded bytes to find the
// IMU packet's TimeStartup).  Counters: <variant>_<figure>; per_pkt = per IMU
// packet the proxy wrote in the span.  runq_us_per_wake = time the process
// waited runnable for a CPU (/proc/PID/task/*/schedstat) per context switch:
// the load's share of the latency.
//   VN_LATENCY_PERF=1: system calls per packet as above;
//   VN_LATENCY_REALTIME=1: the driver with --realtime, the floor SCHED_FIFO 10 too;
//   VN_LATENCY_RECORD=1: `perf record -e cpu-clock -g` of each phase instead,
//     into /tmp/vn_floor_<phase>.perf.data (kernel call graphs; this VM has
//     no hardware counters, so software cpu-clock sampling):
//     perf report -i /tmp/vn_floor_lcm_way.perf.data --no-children --sort sym
#define VN_SIM_PROCESS_NO_GTEST
#include <benchmark/benchmark.h>
#include <arpa/inet.h>
#include <fcntl.h>
#include <lcm/lcm-cpp.hpp>
#include <linux/filter.h>
#include <netinet/in.h>
#include <poll.h>
#include <sched.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "../driver/sim_process.h"
#include "vn/imu_t.hpp"
#include "vn/protocol/binary_layout.h"
#include "vn/protocol/binary_output.h"
#include "vn/protocol/stream_parser.h"

namespace {

using namespace std::chrono_literals;
using vn::driver::testing::Process;

std::int64_t nowUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

long cpuTicks(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto close = text.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stol(field);
    if (i == 15) stime = std::stol(field);
  }
  return utime + stime;
}

// Voluntary + involuntary context switches of every thread of `pid` (the
// counts in /proc/PID/status are the main thread's alone; the driver's
// reader thread is another task): one per wake-up at least.
long contextSwitches(pid_t pid) {
  long total = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    std::ifstream in(e.path() / "status");
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("voluntary_ctxt_switches:", 0) == 0 || line.rfind("nonvoluntary_ctxt_switches:", 0) == 0)
        total += std::stol(line.substr(line.find(':') + 1));
    }
  }
  return total;
}

// Nanoseconds every thread of `pid` spent on a CPU and waiting runnable for one.
std::pair<double, double> schedStat(pid_t pid) {
  double run = 0, wait = 0;
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    std::ifstream in(e.path() / "schedstat");
    double r = 0, w = 0;
    if (in >> r >> w) {
      run += r;
      wait += w;
    }
  }
  return {run, wait};
}

double loadAverage() {
  std::ifstream in("/proc/loadavg");
  double one = 0;
  in >> one;
  return one;
}

// The "totals:" (or "summary:") line of the newest callgrind dump named prefix.*; -1 if none.
double callgrindTotal(const std::string& prefix) {
  namespace fs = std::filesystem;
  const fs::path base(prefix);
  fs::path newest;
  fs::file_time_type newest_time{};
  for (const auto& e : fs::directory_iterator(base.parent_path())) {
    const std::string name = e.path().filename().string();
    if (name.rfind(base.filename().string() + ".", 0) != 0) continue;
    if (newest.empty() || e.last_write_time() > newest_time) {
      newest = e.path();
      newest_time = e.last_write_time();
    }
  }
  if (newest.empty()) return -1;
  std::ifstream in(newest);
  std::string line;
  double total = -1;
  while (std::getline(in, line)) {
    if (line.rfind("totals:", 0) == 0 || line.rfind("summary:", 0) == 0) total = std::stod(line.substr(line.find(':') + 1));
  }
  return total;
}

// `perf stat -x,` output: event name -> count.
std::unordered_map<std::string, double> perfCounts(const std::string& path) {
  std::unordered_map<std::string, double> counts;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string col; std::getline(ss, col, ',');) cols.push_back(col);
    if (cols.size() < 3 || cols[0].empty() || cols[0][0] == '<') continue;  // <not counted>
    counts[cols[2]] = std::atof(cols[0].c_str());
  }
  return counts;
}

// Event -> counter name of the perf mode.
const std::vector<std::pair<std::string, std::string>> kPerfEvents = {
    {"raw_syscalls:sys_enter", "syscalls"},        {"syscalls:sys_enter_sendmsg", "sendmsg"},
    {"syscalls:sys_enter_recvmsg", "recvmsg"},     {"syscalls:sys_enter_poll", "poll"},
    {"syscalls:sys_enter_pselect6", "select"},     {"syscalls:sys_enter_read", "read"},
    {"syscalls:sys_enter_sendto", "sendto"},       {"context-switches", "ctxsw"}};

int runQuiet(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

// The load: 800 Hz IMU + 5 Hz GNSS + 50 Hz INS, as a vn-driver --config.
void writeDriverConfig(const std::string& path) {
  std::ofstream(path) << "outputs:\n"
                         "  - name: imu\n    rate_hz: 800\n"
                         "    fields: [Time.TimeStartup, Imu.Accel, Imu.AngularRate, Imu.DeltaTheta, Imu.DeltaVel]\n"
                         "  - name: gnss\n    rate_hz: 5\n"
                         "    fields: [Time.TimeStartup, Gnss.Utc, Gnss.Tow, Gnss.Week, Gnss.NumSats, Gnss.Fix,\n"
                         "             Gnss.PosLla, Gnss.PosEcef, Gnss.VelNed, Gnss.VelEcef, Gnss.PosU, Gnss.VelU]\n"
                         "  - name: ins\n    rate_hz: 50\n"
                         "    fields: [Time.TimeStartup, Time.TimeGps, Attitude.YawPitchRoll, Attitude.Quaternion,\n"
                         "             Ins.InsStatus, Ins.PosLla, Ins.VelNed]\n";
}

struct Proxy {
  int a = -1;          // vn-sim's pty, opened as a host would
  int b_master = -1;   // the driver's pty, master side
  speed_t b_speed = 0;
  vn::protocol::StreamParser parser;
  vn::protocol::binary::BinaryOutput decoded;
  std::unordered_map<std::int64_t, std::int64_t> written_us;  // TimeStartup -> write time
  std::vector<double> latency_us;  // write -> recv_utime
  std::vector<double> handled_us;  // write -> this proxy's handler
  bool measuring = false;
  std::size_t imu_seen = 0;
  std::size_t imu_written = 0;  // IMU packets written to the driver's pty
  vn::protocol::StreamParser floor_parser;
  vn::protocol::binary::BinaryOutput floor_decoded;
  std::size_t floor_seen = 0;  // IMU packets that came back in floor datagrams

  // Opens vn-sim's pty at `sim_port` raw, as a host would, and creates the
  // driver's pty behind the link `drv_port`.  False when either fails.
  bool open(const std::string& sim_port, const std::string& drv_port) {
    a = ::open(sim_port.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    b_master = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (a < 0 || b_master < 0 || ::grantpt(b_master) != 0 || ::unlockpt(b_master) != 0) return false;
    ::fcntl(b_master, F_SETFL, O_NONBLOCK);
    ::unlink(drv_port.c_str());
    if (::symlink(::ptsname(b_master), drv_port.c_str()) != 0) return false;
    termios ta{};
    ::tcgetattr(a, &ta);
    ::cfmakeraw(&ta);
    ::tcsetattr(a, TCSANOW, &ta);
    return true;
  }
  void mirrorBaud() {
    termios tb{};
    if (::tcgetattr(b_master, &tb) != 0) return;
    const speed_t s = ::cfgetospeed(&tb);
    if (s == b_speed) return;
    b_speed = s;
    termios ta{};
    ::tcgetattr(a, &ta);
    ::cfmakeraw(&ta);
    ::cfsetispeed(&ta, s);
    ::cfsetospeed(&ta, s);
    ::tcsetattr(a, TCSANOW, &ta);
  }
  // One wait of at most `timeout_ms`: forwards what either pty has to the
  // other (the driver's writes to vn-sim, vn-sim's bytes to the driver, time
  // stamped) and handles what LCM received.
  void pump(lcm::LCM& lcm, int timeout_ms) {
    pollfd fds[3] = {{a, POLLIN, 0}, {b_master, POLLIN, 0}, {lcm.getFileno(), POLLIN, 0}};
    if (::poll(fds, 3, timeout_ms) <= 0) return;
    if (fds[1].revents & POLLIN) {
      ssize_t n = ::read(b_master, pump_buf.data(), pump_buf.size());
      if (n > 0) {
        mirrorBaud();
        [[maybe_unused]] ssize_t w = ::write(a, pump_buf.data(), static_cast<std::size_t>(n));
      }
    }
    if (fds[0].revents & POLLIN) {
      mirrorBaud();
      ssize_t n = ::read(a, pump_buf.data(), pump_buf.size());
      if (n > 0) forwardToDriver(pump_buf.data(), static_cast<std::size_t>(n));
    }
    if (fds[2].revents & POLLIN) lcm.handle();
    mirrorBaud();
  }
  std::array<std::uint8_t, 65536> pump_buf{};

  void forwardToDriver(const std::uint8_t* data, std::size_t n) {
    // Stamped before write(): a proxy preempted between write() and the
    // clock read (by the driver it just woke) would otherwise shorten the
    // latency; this way the pty write itself is counted, as it should be.
    const std::int64_t t = nowUs();
    std::size_t done = 0;
    while (done < n) {
      ssize_t w = ::write(b_master, data + done, n - done);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
    std::span<const std::uint8_t> rest(data, n);
    while (auto m = parser.next(rest)) {
      if (auto startup = imuStartup(m->kind, m->bytes, decoded)) {
        written_us[*startup] = t;
        ++imu_written;
      }
    }
  }
  // The TimeStartup of an IMU packet (the GNSS and INS packets share the
  // IMU's time stamps, and the latency measured is the IMU message's).
  static std::optional<std::int64_t> imuStartup(vn::protocol::MessageKind kind, std::span<const std::uint8_t> bytes,
                                                vn::protocol::binary::BinaryOutput& out) {
    using vn::protocol::binary::Group;
    if (kind != vn::protocol::MessageKind::kBinary) return std::nullopt;
    if (!vn::protocol::binary::decodePacket(bytes, out).ok()) return std::nullopt;
    if (!out.present.has(Group::kTime, vn::protocol::binary::time::kTimeStartup) ||
        !out.present.has(Group::kImu, vn::protocol::binary::imu::kAccel))
      return std::nullopt;
    return static_cast<std::int64_t>(out.time.startup_ns);
  }
  // A floor datagram: LCM framing around [u32 n][n bytes the floor read].
  void onFloor(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    std::uint32_t n = 0;
    if (rbuf->data_size < sizeof n) return;
    std::memcpy(&n, rbuf->data, sizeof n);
    if (n > rbuf->data_size - sizeof n) return;
    std::span<const std::uint8_t> rest(static_cast<const std::uint8_t*>(rbuf->data) + sizeof n, n);
    while (auto m = floor_parser.next(rest)) {
      auto startup = imuStartup(m->kind, m->bytes, floor_decoded);
      if (!startup) continue;
      ++floor_seen;
      auto it = written_us.find(*startup);
      if (it == written_us.end()) continue;
      if (measuring) latency_us.push_back(static_cast<double>(rbuf->recv_utime - it->second));
      written_us.erase(it);
    }
  }
  void onImu(const lcm::ReceiveBuffer* rbuf, const std::string&, const vn::imu_t* m) {
    const std::int64_t t = nowUs();
    ++imu_seen;
    auto it = written_us.find(m->time.time_startup_ns);
    if (it == written_us.end()) return;
    if (measuring) {
      latency_us.push_back(static_cast<double>(rbuf->recv_utime - it->second));
      handled_us.push_back(static_cast<double>(t - it->second));
    }
    written_us.erase(it);
  }
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

void BM_DriverSerialToLcmLatency(benchmark::State& state) {
  const double seconds = std::getenv("VN_LATENCY_SECONDS") ? std::atof(std::getenv("VN_LATENCY_SECONDS")) : 20.0;
  const std::string tag = std::to_string(::getpid());
  const std::string sim_port = "/tmp/vn_latency_sim_" + tag, drv_port = "/tmp/vn_latency_drv_" + tag;
  const std::string url = "udpm://239.255.76.67:7599?ttl=0";
  const std::string cfg = "/tmp/vn_latency_cfg_" + tag + ".yaml";
  writeDriverConfig(cfg);
  for (auto _ : state) {
    Process sim(VN_BINARY_DIR "/tools/vn-sim",
                {"--port", sim_port, "--scenario", "static", "--lcm-url", url, "--duration", "600"});
    if (!vn::driver::testing::waitForPath(sim_port, 10s)) {
      state.SkipWithError("vn-sim did not start");
      break;
    }
    Proxy proxy;
    if (!proxy.open(sim_port, drv_port)) {
      state.SkipWithError("cannot set up the ptys");
      break;
    }
    lcm::LCM lcm(url);
    lcm.subscribe("VN200_IMU", &Proxy::onImu, &proxy);
    const bool callgrind = std::getenv("VN_LATENCY_CALLGRIND") != nullptr;
    const std::string cg_prefix = "/tmp/vn_latency_cg." + tag;
    std::vector<std::string> driver_args = {"--port", drv_port, "--lcm-url", url, "--config", cfg};
    if (std::getenv("VN_LATENCY_REALTIME") != nullptr) driver_args.push_back("--realtime");
    std::string driver_exe = std::getenv("VN_LATENCY_DRIVER") ? std::getenv("VN_LATENCY_DRIVER") : VN_BINARY_DIR "/driver/vn-driver";
    if (callgrind) {
      driver_args.insert(driver_args.begin(), {"--tool=callgrind", "--callgrind-out-file=" + cg_prefix + ".final",
                                               driver_exe});
      driver_exe = "/usr/bin/valgrind";
    }
    Process driver(driver_exe, driver_args, std::getenv("VN_LATENCY_VERBOSE") == nullptr);

    auto step = [&](int timeout_ms) { proxy.pump(lcm, timeout_ms); };
    // Until the IMU flows, then a settling second.
    auto until = vn::driver::testing::Clock::now() + (callgrind ? 120s : 30s);
    while (proxy.imu_seen < 800 && vn::driver::testing::Clock::now() < until) step(5);
    if (proxy.imu_seen < 800) {
      state.SkipWithError("the driver never streamed IMU through the proxy");
      break;
    }
    const std::string pid_text = std::to_string(driver.pid());
    if (callgrind) runQuiet("callgrind_control -z " + pid_text);
    const bool perf = std::getenv("VN_LATENCY_PERF") != nullptr;
    const std::string perf_out = "/tmp/vn_latency_perf." + tag + ".csv";
    std::optional<Process> perf_stat;
    if (perf) {
      std::string events;
      for (const auto& [event, name] : kPerfEvents) events += (events.empty() ? "" : ",") + event;
      perf_stat.emplace("/usr/bin/perf", std::vector<std::string>{"stat", "-x,", "-e", events, "-o", perf_out, "-p", pid_text});
    }
    const long ticks0 = cpuTicks(driver.pid());
    const long switches0 = contextSwitches(driver.pid());
    const std::size_t seen0 = proxy.imu_seen;
    const auto t0 = vn::driver::testing::Clock::now();
    proxy.measuring = true;
    while (vn::driver::testing::Clock::now() - t0 < std::chrono::duration<double>(seconds)) step(5);
    proxy.measuring = false;
    const double span = std::chrono::duration<double>(vn::driver::testing::Clock::now() - t0).count();
    const long ticks1 = cpuTicks(driver.pid());
    const long switches1 = contextSwitches(driver.pid());
    const std::size_t seen = proxy.imu_seen - seen0;
    const double cpu = static_cast<double>(ticks1 - ticks0) / static_cast<double>(::sysconf(_SC_CLK_TCK)) / span;
    if (perf_stat) {
      perf_stat->signal(SIGINT);
      perf_stat->waitExit(5s);
      const auto counts = perfCounts(perf_out);
      for (const auto& [event, name] : kPerfEvents) {
        auto it = counts.find(event);
        state.counters[name + "_per_imu"] = it != counts.end() && seen > 0 ? it->second / static_cast<double>(seen) : -1;
      }
      std::remove(perf_out.c_str());
    }
    if (callgrind) {
      runQuiet("callgrind_control -d " + pid_text);
      const double total = callgrindTotal(cg_prefix + ".final");
      state.counters["instr_per_imu"] = seen > 0 && total > 0 ? total / static_cast<double>(seen) : -1;
    }
    state.counters["imu_msgs"] = static_cast<double>(proxy.latency_us.size());
    state.counters["imu_hz"] = static_cast<double>(seen) / span;
    state.counters["median_us"] = percentile(proxy.latency_us, 0.5);
    state.counters["p99_us"] = percentile(proxy.latency_us, 0.99);
    state.counters["max_us"] = percentile(proxy.latency_us, 1.0);
    state.counters["handled_median_us"] = percentile(proxy.handled_us, 0.5);
    state.counters["handled_p99_us"] = percentile(proxy.handled_us, 0.99);
    state.counters["driver_cpu_pct"] = 100.0 * cpu;
    state.counters["driver_wakeups_hz"] = static_cast<double>(switches1 - switches0) / span;
    state.counters["load1"] = loadAverage();
    ::close(proxy.a);
    ::close(proxy.b_master);
    ::unlink(drv_port.c_str());
  }
  std::remove(cfg.c_str());
}
BENCHMARK(BM_DriverSerialToLcmLatency)->Iterations(1)->Unit(benchmark::kSecond);

// ---- The floor: a minimal forwarder on the driver's pty (no driver code) ----

constexpr const char* kFloorChannel = "VN200_FLOOR";

// The bytes of one LCM datagram carrying a VN200_IMU message (LCM's short
// header: magic + sequence number, then the channel name and its NUL).
std::size_t imuDatagramSize() { return 8 + std::strlen("VN200_IMU") + 1 + static_cast<std::size_t>(vn::imu_t{}.getEncodedSize()); }

// argv: pty group port variant datagram_size.  Runs until killed.
int floorChild(const std::string& pty, const std::string& group, int port, const std::string& variant,
               std::size_t datagram_size, bool realtime) {
  if (realtime) {
    // As vn-driver --realtime does for its streaming thread.
    sched_param param{};
    param.sched_priority = 10;
    if (::sched_setscheduler(0, SCHED_FIFO, &param) != 0) return 9;
  }
  const bool block = variant == "no_poll", own = variant != "no_own", loop = variant != "no_loop",
             connected = variant == "connected";
  const int fd = ::open(pty.c_str(), O_RDWR | O_NOCTTY | (block ? 0 : O_NONBLOCK));
  if (fd < 0) return 2;
  termios t{};
  ::tcgetattr(fd, &t);
  ::cfmakeraw(&t);
  ::cfsetispeed(&t, B921600);
  ::cfsetospeed(&t, B921600);
  // vmin: poll() reports the pty readable only once VMIN bytes wait (VTIME 0),
  // here the 68 bytes of the IMU packet (Time.TimeStartup + Imu.Accel,
  // AngularRate, DeltaTheta, DeltaVel: 60 payload + 6 header + 2 CRC): does a
  // partial packet then still cost a wake-up?
  t.c_cc[VMIN] = variant == "vmin" ? 68 : 1;
  t.c_cc[VTIME] = 0;
  ::tcsetattr(fd, TCSANOW, &t);
  ::tcflush(fd, TCIFLUSH);

  sockaddr_in dest{};
  dest.sin_family = AF_INET;
  dest.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, group.c_str(), &dest.sin_addr) != 1) return 3;
  // As LCM's send socket: TTL 0, loopback on (unless no_loop).
  const int out = ::socket(AF_INET, SOCK_DGRAM, 0);
  const unsigned char ttl = 0, lp = loop ? 1 : 0;
  ::setsockopt(out, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  ::setsockopt(out, IPPROTO_IP, IP_MULTICAST_LOOP, &lp, sizeof lp);
  if (connected && ::connect(out, reinterpret_cast<const sockaddr*>(&dest), sizeof dest) != 0) return 4;
  if (own) {
    // Stands for the driver's own LCM receive socket: joined to the group,
    // a BPF filter that drops everything (the driver's passes REG_REQ only).
    const int in = ::socket(AF_INET, SOCK_DGRAM, 0);
    const int one = 1;
    ::setsockopt(in, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in any{};
    any.sin_family = AF_INET;
    any.sin_port = dest.sin_port;
    any.sin_addr.s_addr = htonl(INADDR_ANY);
    if (::bind(in, reinterpret_cast<const sockaddr*>(&any), sizeof any) != 0) return 5;
    ip_mreq mreq{};
    mreq.imr_multiaddr = dest.sin_addr;
    mreq.imr_interface.s_addr = htonl(INADDR_ANY);
    if (::setsockopt(in, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0) return 6;
    sock_filter drop[] = {BPF_STMT(BPF_RET | BPF_K, 0)};
    sock_fprog prog{1, drop};
    if (::setsockopt(in, SOL_SOCKET, SO_ATTACH_FILTER, &prog, sizeof prog) != 0) return 7;
  }

  std::array<std::uint8_t, 1400> dgram{};  // under LCM's 1400-byte fragmentation threshold
  const std::size_t channel_len = std::strlen(kFloorChannel) + 1;
  const std::size_t head = 8 + channel_len + sizeof(std::uint32_t);
  const std::uint32_t magic = htonl(0x4c433032);  // "LC02"
  std::memcpy(dgram.data(), &magic, 4);
  std::memcpy(dgram.data() + 8, kFloorChannel, channel_len);
  std::uint32_t seq = 0;
  auto publish = [&](const std::uint8_t* packet, std::size_t n) {
    const std::uint32_t seq_be = htonl(seq++), len = static_cast<std::uint32_t>(n);
    std::memcpy(dgram.data() + 4, &seq_be, 4);
    std::memcpy(dgram.data() + 8 + channel_len, &len, 4);
    std::memcpy(dgram.data() + head, packet, n);
    const std::size_t size = std::max(datagram_size, head + n);
    if (connected) ::send(out, dgram.data(), size, 0);
    else ::sendto(out, dgram.data(), size, 0, reinterpret_cast<const sockaddr*>(&dest), sizeof dest);
  };
  // One datagram per complete binary packet, as the driver publishes one
  // message per packet: framed by the protocol library's scanPacket (length
  // from the header; no CRC, no decode), the rest of a read kept for the next.
  std::array<std::uint8_t, 4096> pending{};
  std::size_t have = 0;
  for (;;) {
    if (!block) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, -1) <= 0) continue;
    }
    const ssize_t n = ::read(fd, pending.data() + have, pending.size() - have);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (n <= 0) return 8;
    have += static_cast<std::size_t>(n);
    std::size_t i = 0;
    while (i < have) {
      if (pending[i] != 0xFA) {
        ++i;
        continue;
      }
      const auto scan = vn::protocol::binary::scanPacket(std::span<const std::uint8_t>(pending.data() + i, have - i));
      if (scan.state == vn::protocol::binary::Scan::kNeedMore) break;
      if (scan.state == vn::protocol::binary::Scan::kInvalid || scan.length > dgram.size() - head) {
        ++i;
        continue;
      }
      publish(pending.data() + i, scan.length);
      i += scan.length;
    }
    std::memmove(pending.data(), pending.data() + i, have - i);
    have -= i;
    if (have == pending.size()) have = 0;  // no packet this long: drop
  }
}

struct PhaseFigures {
  double cpu_pct = 0, median_us = 0, p99_us = 0, max_us = 0, ctxsw_per_pkt = 0, runq_us_per_wake = 0, pkt_hz = 0;
  double received = 0;
  std::unordered_map<std::string, double> perf_per_pkt;
};

void BM_PtyUdpFloor(benchmark::State& state) {
  const double seconds = std::getenv("VN_LATENCY_SECONDS") ? std::atof(std::getenv("VN_LATENCY_SECONDS")) : 20.0;
  const std::string tag = std::to_string(::getpid());
  const std::string sim_port = "/tmp/vn_floor_sim_" + tag, drv_port = "/tmp/vn_floor_drv_" + tag;
  const std::string group = "239.255.76.67";
  const int lcm_port = 7598;
  const std::string url = "udpm://" + group + ":" + std::to_string(lcm_port) + "?ttl=0";
  const std::string cfg = "/tmp/vn_floor_cfg_" + tag + ".yaml";
  writeDriverConfig(cfg);
  const bool perf = std::getenv("VN_LATENCY_PERF") != nullptr;
  const bool record = !perf && std::getenv("VN_LATENCY_RECORD") != nullptr;
  const bool realtime = std::getenv("VN_LATENCY_REALTIME") != nullptr;
  std::vector<std::string> driver_args = {"--port", drv_port, "--lcm-url", url, "--config", cfg};
  if (realtime) driver_args.push_back("--realtime");
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  for (auto _ : state) {
    Process sim(VN_BINARY_DIR "/tools/vn-sim",
                {"--port", sim_port, "--scenario", "static", "--lcm-url", url, "--duration", "900"});
    if (!vn::driver::testing::waitForPath(sim_port, 10s)) {
      state.SkipWithError("vn-sim did not start");
      break;
    }
    Proxy proxy;
    if (!proxy.open(sim_port, drv_port)) {
      state.SkipWithError("cannot set up the ptys");
      break;
    }
    // Held open so that the driver's exit does not hang the pty up before the floor opens it.
    const int hold = ::open(::ptsname(proxy.b_master), O_RDWR | O_NOCTTY | O_NONBLOCK);
    lcm::LCM lcm(url);
    lcm.subscribe("VN200_IMU", &Proxy::onImu, &proxy);
    lcm.subscribe(kFloorChannel, &Proxy::onFloor, &proxy);

    auto step = [&](int timeout_ms) { proxy.pump(lcm, timeout_ms); };
    auto runFor = [&](std::chrono::duration<double> d) {
      const auto end = vn::driver::testing::Clock::now() + d;
      while (vn::driver::testing::Clock::now() < end) step(5);
    };
    auto measure = [&](pid_t pid, const std::string& phase) {
      PhaseFigures f;
      proxy.latency_us.clear();
      proxy.written_us.clear();
      std::optional<Process> perf_stat;
      const std::string perf_out = "/tmp/vn_floor_perf." + tag + ".csv";
      if (perf) {
        std::string events;
        for (const auto& [event, name] : kPerfEvents) events += (events.empty() ? "" : ",") + event;
        perf_stat.emplace("/usr/bin/perf", std::vector<std::string>{"stat", "-x,", "-e", events, "-o", perf_out, "-p",
                                                                    std::to_string(pid)});
        runFor(500ms);  // perf attached before counting starts
      } else if (record) {
        perf_stat.emplace("/usr/bin/perf", std::vector<std::string>{"record", "-q", "-e", "cpu-clock", "-g", "-o",
                                                                    "/tmp/vn_floor_" + phase + ".perf.data", "-p",
                                                                    std::to_string(pid)});
        runFor(500ms);
      }
      const auto [run0, wait0] = schedStat(pid);
      const long switches0 = contextSwitches(pid);
      const std::size_t written0 = proxy.imu_written;
      const auto t0 = vn::driver::testing::Clock::now();
      proxy.measuring = true;
      runFor(std::chrono::duration<double>(seconds));
      proxy.measuring = false;
      const double span = std::chrono::duration<double>(vn::driver::testing::Clock::now() - t0).count();
      const auto [run1, wait1] = schedStat(pid);
      const double switches = static_cast<double>(contextSwitches(pid) - switches0);
      const double pkts = static_cast<double>(proxy.imu_written - written0);
      if (perf_stat) {
        perf_stat->signal(SIGINT);
        perf_stat->waitExit(10s);
        for (const auto& [event, count] : perfCounts(perf_out)) {
          for (const auto& [e, name] : kPerfEvents)
            if (e == event && pkts > 0) f.perf_per_pkt[name] = count / pkts;
        }
        std::remove(perf_out.c_str());
      }
      f.cpu_pct = 100.0 * (run1 - run0) * 1e-9 / span;
      f.ctxsw_per_pkt = pkts > 0 ? switches / pkts : -1;
      f.runq_us_per_wake = switches > 0 ? (wait1 - wait0) * 1e-3 / switches : -1;
      f.pkt_hz = pkts / span;
      f.received = static_cast<double>(proxy.latency_us.size());
      f.median_us = percentile(proxy.latency_us, 0.5);
      f.p99_us = percentile(proxy.latency_us, 0.99);
      f.max_us = percentile(proxy.latency_us, 1.0);
      return f;
    };
    auto report = [&](const std::string& name, const PhaseFigures& f) {
      state.counters[name + "_cpu_pct"] = f.cpu_pct;
      state.counters[name + "_median_us"] = f.median_us;
      state.counters[name + "_p99_us"] = f.p99_us;
      state.counters[name + "_ctxsw_per_pkt"] = f.ctxsw_per_pkt;
      for (const auto& [counter, v] : f.perf_per_pkt) state.counters[name + "_" + counter + "_per_pkt"] = v;
      std::string perf_text;
      for (const auto& [e, counter] : kPerfEvents) {
        auto it = f.perf_per_pkt.find(counter);
        if (it != f.perf_per_pkt.end() && it->second > 0.005) perf_text += " " + counter + "=" + std::to_string(it->second).substr(0, 5);
      }
      std::printf("%-10s cpu %5.2f %%  median %7.1f us  p99 %8.1f us  max %8.1f us  received %6.0f  pkt %5.1f Hz  "
                  "ctxsw/pkt %.2f  runq %.1f us/wake  load %.1f%s\n",
                  name.c_str(), f.cpu_pct, f.median_us, f.p99_us, f.max_us, f.received, f.pkt_hz, f.ctxsw_per_pkt,
                  f.runq_us_per_wake, loadAverage(), perf_text.empty() ? "" : ("  per pkt:" + perf_text).c_str());
      std::fflush(stdout);
    };

    // The driver configures vn-sim (and is the first figure), then goes.
    {
      Process driver(VN_BINARY_DIR "/driver/vn-driver", driver_args, std::getenv("VN_LATENCY_VERBOSE") == nullptr);
      const auto until = vn::driver::testing::Clock::now() + 30s;
      while (proxy.imu_seen < 800 && vn::driver::testing::Clock::now() < until) step(5);
      if (proxy.imu_seen < 800) {
        state.SkipWithError("the driver never streamed IMU through the proxy");
        break;
      }
      runFor(1s);
      report("driver", measure(driver.pid(), "driver"));
      driver.signal(SIGKILL);  // no clean-up: vn-sim keeps streaming as configured
      driver.waitExit(5s);
    }
    const std::size_t size = imuDatagramSize();
    state.counters["datagram_bytes"] = static_cast<double>(size);
    for (const std::string variant : {"lcm_way", "connected", "no_own", "no_poll", "vmin", "no_loop"}) {
      std::vector<std::string> floor_args = {"--floor-child", drv_port, group, std::to_string(lcm_port), variant,
                                             std::to_string(size)};
      if (realtime) floor_args.push_back("--realtime");
      Process floor(self, floor_args);
      const std::size_t seen0 = proxy.floor_seen;
      const auto until = vn::driver::testing::Clock::now() + 10s;
      if (variant == "no_loop") runFor(1s);
      else
        while (proxy.floor_seen < seen0 + 800 && vn::driver::testing::Clock::now() < until) step(5);
      if (variant != "no_loop" && proxy.floor_seen < seen0 + 800) {
        std::printf("%-10s no datagram came back (exit %d)\n", variant.c_str(), floor.waitExit(0ms));
        continue;
      }
      report(variant, measure(floor.pid(), variant));
    }
    {
      // The driver once more, to bracket the floor runs in time (the load drifts).
      Process driver(VN_BINARY_DIR "/driver/vn-driver", driver_args, std::getenv("VN_LATENCY_VERBOSE") == nullptr);
      const std::size_t seen0 = proxy.imu_seen;
      const auto until = vn::driver::testing::Clock::now() + 30s;
      while (proxy.imu_seen < seen0 + 800 && vn::driver::testing::Clock::now() < until) step(5);
      if (proxy.imu_seen >= seen0 + 800) {
        runFor(1s);
        report("driver2", measure(driver.pid(), "driver2"));
      }
    }
    if (hold >= 0) ::close(hold);
    ::close(proxy.a);
    ::close(proxy.b_master);
    ::unlink(drv_port.c_str());
  }
  std::remove(cfg.c_str());
}
BENCHMARK(BM_PtyUdpFloor)->Iterations(1)->Unit(benchmark::kSecond);

// ---- What one system call costs on this machine (CPU time, no processes) ----
// The floor's parts one at a time, in this thread: the per-call CPU cost does
// not depend on the load as wall-clock latency does (the scheduler is not in
// it), so it says what a packet's system calls cost here at least.

// The cheapest system call: the entry/exit cost alone.
void BM_SyscallGetppid(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(::syscall(SYS_getppid));
}
BENCHMARK(BM_SyscallGetppid);

// poll() on a descriptor that is already readable (timeout 0): what the
// driver's poll costs apart from sleeping.
void BM_SyscallPollReady(benchmark::State& state) {
  int fds[2];
  if (::pipe(fds) != 0) {
    state.SkipWithError("pipe");
    return;
  }
  [[maybe_unused]] ssize_t w = ::write(fds[1], "x", 1);
  for (auto _ : state) {
    pollfd p{fds[0], POLLIN, 0};
    benchmark::DoNotOptimize(::poll(&p, 1, 0));
  }
  ::close(fds[0]);
  ::close(fds[1]);
}
BENCHMARK(BM_SyscallPollReady);

// sendto() of a VN200_IMU-sized datagram to the LCM group, TTL 0.
// Arg 0: IP_MULTICAST_LOOP off (nothing delivered locally); arg N > 0: loop
// on and N sockets joined to the group that drop everything with a BPF filter
// (the driver's own filtered LCM socket is one; the delivery work - a clone
// of the datagram per socket and the filter run - is done in the sender's
// system call, as loopback delivery runs in the sender's softirq).
void BM_MulticastSendto(benchmark::State& state) {
  const int receivers = static_cast<int>(state.range(0));
  const int port = 7597;
  sockaddr_in dest{};
  dest.sin_family = AF_INET;
  dest.sin_port = htons(port);
  ::inet_pton(AF_INET, "239.255.76.67", &dest.sin_addr);
  const int out = ::socket(AF_INET, SOCK_DGRAM, 0);
  const unsigned char ttl = 0, lp = receivers > 0 ? 1 : 0;
  ::setsockopt(out, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  ::setsockopt(out, IPPROTO_IP, IP_MULTICAST_LOOP, &lp, sizeof lp);
  std::vector<int> ins;
  for (int i = 0; i < receivers; ++i) {
    const int in = ::socket(AF_INET, SOCK_DGRAM, 0);
    const int one = 1;
    ::setsockopt(in, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in any{};
    any.sin_family = AF_INET;
    any.sin_port = dest.sin_port;
    any.sin_addr.s_addr = htonl(INADDR_ANY);
    ip_mreq mreq{};
    mreq.imr_multiaddr = dest.sin_addr;
    mreq.imr_interface.s_addr = htonl(INADDR_ANY);
    sock_filter drop[] = {BPF_STMT(BPF_RET | BPF_K, 0)};
    sock_fprog prog{1, drop};
    if (::bind(in, reinterpret_cast<const sockaddr*>(&any), sizeof any) != 0 ||
        ::setsockopt(in, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0 ||
        ::setsockopt(in, SOL_SOCKET, SO_ATTACH_FILTER, &prog, sizeof prog) != 0) {
      state.SkipWithError("cannot join the group");
      return;
    }
    ins.push_back(in);
  }
  std::vector<std::uint8_t> datagram(imuDatagramSize(), 0);
  for (auto _ : state)
    benchmark::DoNotOptimize(::sendto(out, datagram.data(), datagram.size(), 0,
                                      reinterpret_cast<const sockaddr*>(&dest), sizeof dest));
  for (int in : ins) ::close(in);
  ::close(out);
}
BENCHMARK(BM_MulticastSendto)->Arg(0)->Arg(1)->Arg(2);

// One wake-up of a sleeping thread by another: two threads ping-pong a byte
// over two pipes, each blocked in read() until the other writes.  Counter
// cpu_us_per_wakeup = the process's CPU time (both threads) per wake-up, i.e.
// one write + one read + the sleep/wake-up itself; what every packet costs
// the driver at least on top of its own system calls.
void BM_WakeUpPingPong(benchmark::State& state) {
  int ping[2], pong[2];
  if (::pipe(ping) != 0 || ::pipe(pong) != 0) {
    state.SkipWithError("pipe");
    return;
  }
  std::thread peer([&] {
    char c = 0;
    while (::read(ping[0], &c, 1) == 1 && c != 'q') {
      if (::write(pong[1], &c, 1) != 1) break;
    }
  });
  auto processCpuNs = [] {
    timespec ts{};
    ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
  };
  const double cpu0 = processCpuNs();
  std::int64_t trips = 0;
  for (auto _ : state) {
    char c = 'p';
    if (::write(ping[1], &c, 1) != 1 || ::read(pong[0], &c, 1) != 1) break;
    ++trips;
  }
  const double cpu = processCpuNs() - cpu0;
  [[maybe_unused]] ssize_t w = ::write(ping[1], "q", 1);
  peer.join();
  for (int fd : {ping[0], ping[1], pong[0], pong[1]}) ::close(fd);
  state.counters["cpu_us_per_wakeup"] = trips > 0 ? cpu * 1e-3 / (2.0 * static_cast<double>(trips)) : -1;
}
BENCHMARK(BM_WakeUpPingPong)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if ((argc == 7 || argc == 8) && std::string(argv[1]) == "--floor-child")
    return floorChild(argv[2], argv[3], std::atoi(argv[4]), argv[5], static_cast<std::size_t>(std::atol(argv[6])),
                      argc == 8 && std::string(argv[7]) == "--realtime");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
