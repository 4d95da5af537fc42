// vn-driver end to end: serial byte written to the driver's pty -> the LCM
// message observed on the bus, and the driver's CPU, at 800 Hz IMU + 5 Hz
// GNSS + 50 Hz INS at 921600 baud.
//
//   vn-sim (pty A) <-> this proxy <-> pty B <-> vn-driver --> LCM --> this proxy
//
// The proxy forwards both directions (mirroring the baud the driver sets on
// B to A, as vn-sim garbles bytes at a mismatched rate), time-stamps each
// chunk it writes to B, and parses it with the StreamParser to learn which
// packet (its TimeStartup) ended in that chunk.  Latency of an IMU message =
// its arrival on the bus - the write of its packet's last byte.  CPU = the
// driver's utime + stime (/proc/PID/stat) over the measured span.
//
//   build/tests/driver_latency_bench [--benchmark_min_time=...]   (env VN_LATENCY_SECONDS, default 20)
#define VN_SIM_PROCESS_NO_GTEST
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <lcm/lcm-cpp.hpp>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "../driver/sim_process.h"
#include "vn/imu_t.hpp"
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

struct Proxy {
  int a = -1;          // vn-sim's pty, opened as a host would
  int b_master = -1;   // the driver's pty, master side
  speed_t b_speed = 0;
  vn::protocol::StreamParser parser;
  vn::protocol::binary::BinaryOutput decoded;
  std::unordered_map<std::int64_t, std::int64_t> written_us;  // TimeStartup -> write time
  std::vector<double> latency_us;
  bool measuring = false;
  std::size_t imu_seen = 0;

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
  void forwardToDriver(const std::uint8_t* data, std::size_t n) {
    std::size_t done = 0;
    while (done < n) {
      ssize_t w = ::write(b_master, data + done, n - done);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
    const std::int64_t t = nowUs();
    std::span<const std::uint8_t> rest(data, n);
    while (auto m = parser.next(rest)) {
      if (m->kind != vn::protocol::MessageKind::kBinary) continue;
      if (!vn::protocol::binary::decodePacket(m->bytes, decoded).ok()) continue;
      if (decoded.present.has(vn::protocol::binary::Group::kTime, vn::protocol::binary::time::kTimeStartup))
        written_us[static_cast<std::int64_t>(decoded.time.startup_ns)] = t;
    }
  }
  void onImu(const lcm::ReceiveBuffer*, const std::string&, const vn::imu_t* m) {
    const std::int64_t t = nowUs();
    ++imu_seen;
    auto it = written_us.find(m->time.time_startup_ns);
    if (it == written_us.end()) return;
    if (measuring) latency_us.push_back(static_cast<double>(t - it->second));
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
  std::ofstream(cfg) << "outputs:\n"
                        "  - name: imu\n    rate_hz: 800\n"
                        "    fields: [Time.TimeStartup, Imu.Accel, Imu.AngularRate, Imu.DeltaTheta, Imu.DeltaVel]\n"
                        "  - name: gnss\n    rate_hz: 5\n"
                        "    fields: [Time.TimeStartup, Gnss.Utc, Gnss.Tow, Gnss.Week, Gnss.NumSats, Gnss.Fix,\n"
                        "             Gnss.PosLla, Gnss.PosEcef, Gnss.VelNed, Gnss.VelEcef, Gnss.PosU, Gnss.VelU]\n"
                        "  - name: ins\n    rate_hz: 50\n"
                        "    fields: [Time.TimeStartup, Time.TimeGps, Attitude.YawPitchRoll, Attitude.Quaternion,\n"
                        "             Ins.InsStatus, Ins.PosLla, Ins.VelNed]\n";
  for (auto _ : state) {
    Process sim(VN_BINARY_DIR "/tools/vn-sim",
                {"--port", sim_port, "--scenario", "static", "--lcm-url", url, "--duration", "600"});
    if (!vn::driver::testing::waitForPath(sim_port, 10s)) {
      state.SkipWithError("vn-sim did not start");
      break;
    }
    Proxy proxy;
    proxy.a = ::open(sim_port.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    proxy.b_master = ::posix_openpt(O_RDWR | O_NOCTTY);
    ::grantpt(proxy.b_master);
    ::unlockpt(proxy.b_master);
    ::fcntl(proxy.b_master, F_SETFL, O_NONBLOCK);
    ::unlink(drv_port.c_str());
    if (proxy.a < 0 || proxy.b_master < 0 || ::symlink(::ptsname(proxy.b_master), drv_port.c_str()) != 0) {
      state.SkipWithError("cannot set up the ptys");
      break;
    }
    termios ta{};
    ::tcgetattr(proxy.a, &ta);
    ::cfmakeraw(&ta);
    ::tcsetattr(proxy.a, TCSANOW, &ta);
    lcm::LCM lcm(url);
    lcm.subscribe("VN200_IMU", &Proxy::onImu, &proxy);
    Process driver(VN_BINARY_DIR "/driver/vn-driver",
                   {"--port", drv_port, "--lcm-url", url, "--config", cfg}, std::getenv("VN_LATENCY_VERBOSE") == nullptr);

    std::array<std::uint8_t, 65536> buf{};
    auto step = [&](int timeout_ms) {
      pollfd fds[3] = {{proxy.a, POLLIN, 0}, {proxy.b_master, POLLIN, 0}, {lcm.getFileno(), POLLIN, 0}};
      if (::poll(fds, 3, timeout_ms) <= 0) return;
      if (fds[1].revents & POLLIN) {
        ssize_t n = ::read(proxy.b_master, buf.data(), buf.size());
        if (n > 0) {
          proxy.mirrorBaud();
          [[maybe_unused]] ssize_t w = ::write(proxy.a, buf.data(), static_cast<std::size_t>(n));
        }
      }
      if (fds[0].revents & POLLIN) {
        proxy.mirrorBaud();
        ssize_t n = ::read(proxy.a, buf.data(), buf.size());
        if (n > 0) proxy.forwardToDriver(buf.data(), static_cast<std::size_t>(n));
      }
      if (fds[2].revents & POLLIN) lcm.handle();
      proxy.mirrorBaud();
    };
    // Until the IMU flows, then a settling second.
    auto until = vn::driver::testing::Clock::now() + 30s;
    while (proxy.imu_seen < 800 && vn::driver::testing::Clock::now() < until) step(5);
    if (proxy.imu_seen < 800) {
      state.SkipWithError("the driver never streamed IMU through the proxy");
      break;
    }
    const long ticks0 = cpuTicks(driver.pid());
    const auto t0 = vn::driver::testing::Clock::now();
    proxy.measuring = true;
    while (vn::driver::testing::Clock::now() - t0 < std::chrono::duration<double>(seconds)) step(5);
    proxy.measuring = false;
    const double span = std::chrono::duration<double>(vn::driver::testing::Clock::now() - t0).count();
    const long ticks1 = cpuTicks(driver.pid());
    const double cpu = static_cast<double>(ticks1 - ticks0) / static_cast<double>(::sysconf(_SC_CLK_TCK)) / span;
    state.counters["imu_msgs"] = static_cast<double>(proxy.latency_us.size());
    state.counters["imu_hz"] = static_cast<double>(proxy.latency_us.size()) / span;
    state.counters["median_us"] = percentile(proxy.latency_us, 0.5);
    state.counters["p99_us"] = percentile(proxy.latency_us, 0.99);
    state.counters["max_us"] = percentile(proxy.latency_us, 1.0);
    state.counters["driver_cpu_pct"] = 100.0 * cpu;
    ::close(proxy.a);
    ::close(proxy.b_master);
    ::unlink(drv_port.c_str());
  }
  std::remove(cfg.c_str());
}
BENCHMARK(BM_DriverSerialToLcmLatency)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
