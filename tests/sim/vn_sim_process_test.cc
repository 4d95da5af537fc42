// vn-sim as a process, seen through its pty exactly as a serial program
// sees a real VN-200: termios raw mode, bytes in, bytes out.  Each test has
// its own pty path and LCM URL, bounds every wait and stops its process.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "../ctl/run_program.h"
#include "vn/protocol/ascii_command.h"
#include "vn/protocol/binary_output.h"
#include "vn/protocol/stream_parser.h"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::string uniquePath(const std::string& tag) { return "/tmp/vn_sim_test_" + tag + "_" + std::to_string(::getpid()); }
// The port scheme of tests/driver/sim_process.h (uniqueLcmPort), inside the
// offsets 350-399 it leaves to this file, so that the two never collide.
std::string uniqueLcm(int offset) {
  const int port = 10000 + (static_cast<int>(::getpid()) % 56) * 400 + 350 + offset % 50;
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

class SimProcess {
 public:
  explicit SimProcess(std::vector<std::string> args) {
    pid_ = ::fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      std::string exe = VN_BINARY_DIR "/tools/vn-sim";
      argv.push_back(exe.data());
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      int devnull = ::open("/dev/null", O_WRONLY);
      ::dup2(devnull, 1);
      ::execv(exe.c_str(), argv.data());
      ::_exit(127);
    }
  }
  ~SimProcess() { stop(); }
  // Waits for the process to end by itself; -1 if it is still running then.
  int waitExit(std::chrono::milliseconds timeout) {
    auto deadline = Clock::now() + timeout;
    int status = 0;
    while (Clock::now() < deadline) {
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        status_ = status;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(10ms);
    }
    return -1;
  }
  int stop() {
    if (pid_ <= 0) return status_;
    ::kill(pid_, SIGTERM);
    auto deadline = Clock::now() + 5s;
    int status = 0;
    while (::waitpid(pid_, &status, WNOHANG) == 0) {
      if (Clock::now() > deadline) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(10ms);
    }
    pid_ = -1;
    status_ = status;
    return status;
  }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
};

// A serial client: open the link like /dev/ttyUSB0, raw, at a baud.
class Client {
 public:
  Client(const std::string& path, speed_t speed) {
    auto deadline = Clock::now() + 10s;
    while ((fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK)) < 0 && Clock::now() < deadline)
      std::this_thread::sleep_for(20ms);
    if (fd_ >= 0) setSpeed(speed);
  }
  ~Client() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return fd_ >= 0; }
  void setSpeed(speed_t speed) {
    termios tio{};
    ::tcgetattr(fd_, &tio);
    ::cfmakeraw(&tio);
    ::cfsetspeed(&tio, speed);
    ::tcsetattr(fd_, TCSANOW, &tio);
  }
  void send(const std::string& text) { ASSERT_EQ(::write(fd_, text.data(), text.size()), ssize_t(text.size())); }
  std::vector<std::uint8_t> readFor(std::chrono::milliseconds d) {
    std::vector<std::uint8_t> got;
    auto deadline = Clock::now() + d;
    while (Clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 10) > 0) {
        std::uint8_t buf[4096];
        ssize_t n = ::read(fd_, buf, sizeof buf);
        if (n > 0) got.insert(got.end(), buf, buf + n);
      }
    }
    return got;
  }
  // The first ASCII line (from `$` to CR LF) starting with `prefix` within `timeout`.
  std::string awaitLine(const std::string& prefix, std::chrono::milliseconds timeout) {
    std::string text;
    auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      auto bytes = readFor(50ms);
      text.append(bytes.begin(), bytes.end());
      for (std::size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at + 1)) {
        std::size_t end = text.find("\r\n", at);
        if (end != std::string::npos) return text.substr(at, end + 2 - at);
      }
    }
    return {};
  }

 private:
  int fd_ = -1;
};

std::vector<std::string> baseArgs(const std::string& port, int lcm_offset) {
  return {"--port", port, "--scenario", "static", "--lcm-url", uniqueLcm(lcm_offset), "--duration", "120"};
}

TEST(VnSimProcess, AnswersCommandsAsTheManualsDevice) {
  std::string port = uniquePath("conv");
  SimProcess sim(baseArgs(port, 1));
  Client host(port, B115200);
  ASSERT_TRUE(host.ok());
  host.send("$VNASY,0*XX\r\n");
  EXPECT_EQ(host.awaitLine("$VNASY", 2s), "$VNASY,0*4F\r\n");
  // Manual 5.1.2 writes 9600 and expects the echo; at 115200 the same form:
  host.send("$VNRRG,5*46\r\n");
  EXPECT_EQ(host.awaitLine("$VNRRG,5", 2s), "$VNRRG,5,115200*6D\r\n");
  host.send("$VNRRG,1*XX\r\n");
  std::string model = host.awaitLine("$VNRRG,1", 2s);
  auto reply = vn::protocol::ascii::parseResponse(std::string_view(model).substr(0, model.size() - 2));
  ASSERT_TRUE(reply.ok()) << model << ": " << reply.message();
  host.send("$VNRRG,250*XX\r\n");
  EXPECT_EQ(host.awaitLine("$VNERR", 2s), "$VNERR,08*79\r\n");  // Invalid Register
  host.send("$VNWRG,01,X*XX\r\n");
  EXPECT_EQ(host.awaitLine("$VNERR", 2s), "$VNERR,09*78\r\n");  // Unauthorized Access
  host.send("$VNRRG,5*47\r\n");
  EXPECT_EQ(host.awaitLine("$VNERR", 2s), "$VNERR,03*72\r\n");  // Invalid Checksum
  EXPECT_EQ(sim.stop(), 0);
}

TEST(VnSimProcess, BinaryOutputArrivesAtItsRateAndDecodes) {
  std::string port = uniquePath("rate");
  SimProcess sim(baseArgs(port, 2));
  Client host(port, B115200);
  ASSERT_TRUE(host.ok());
  host.send("$VNWRG,06,0*XX\r\n");  // no ASCII
  ASSERT_FALSE(host.awaitLine("$VNWRG,06", 2s).empty());
  // 800/16 = 50 Hz: TimeStartup + YawPitchRoll + AngularRate (manual 4.2.4 on port 1).
  host.send("$VNWRG,75,1,16,01,0029*XX\r\n");
  ASSERT_FALSE(host.awaitLine("$VNWRG,75", 2s).empty());
  host.readFor(300ms);  // settle
  auto bytes = host.readFor(2000ms);
  auto parser = vn::protocol::StreamParser();
  std::span<const std::uint8_t> rest(bytes);
  std::vector<std::uint64_t> times;
  vn::protocol::binary::BinaryOutput out;
  while (auto m = parser.next(rest)) {
    if (m->kind != vn::protocol::MessageKind::kBinary) continue;
    ASSERT_TRUE(vn::protocol::binary::decodePacket(m->bytes, out).ok());
    times.push_back(out.time.startup_ns);
  }
  ASSERT_GT(times.size(), 80u);
  EXPECT_LT(times.size(), 120u);  // 2 s at 50 Hz, give or take scheduling
  for (std::size_t i = 1; i < times.size(); ++i) EXPECT_EQ(times[i] - times[i - 1], 20'000'000u) << i;
  EXPECT_EQ(parser.stats().binary_crc_failures, 0u);
}

TEST(VnSimProcess, BaudChangeAnswersFirstThenSwitches) {
  std::string port = uniquePath("baud");
  SimProcess sim(baseArgs(port, 3));
  Client host(port, B115200);
  ASSERT_TRUE(host.ok());
  host.send("$VNASY,0*XX\r\n");
  ASSERT_FALSE(host.awaitLine("$VNASY", 2s).empty());
  host.send("$VNWRG,05,921600*XX\r\n");
  EXPECT_FALSE(host.awaitLine("$VNWRG,05,921600", 2s).empty());  // the reply at the old rate
  // Still at 115200 on our side: what comes back is garbage.
  host.send("$VNRRG,1*XX\r\n");
  EXPECT_TRUE(host.awaitLine("$VNRRG,1", 500ms).empty());
  host.setSpeed(B921600);
  host.send("$VNRRG,05*XX\r\n");
  EXPECT_EQ(host.awaitLine("$VNRRG,05", 2s), "$VNRRG,05,921600*56\r\n");
}

TEST(VnSimProcess, WriteSettingsSurvivesReset) {
  std::string port = uniquePath("nvm");
  std::string nvm = uniquePath("nvm_file");
  std::filesystem::remove(nvm);
  {
    SimProcess sim([&] { auto a = baseArgs(port, 4); a.insert(a.end(), {"--nvm", nvm}); return a; }());
    Client host(port, B115200);
    ASSERT_TRUE(host.ok());
    host.send("$VNASY,0*XX\r\n");
    host.send("$VNWRG,00,TRUCK_7*XX\r\n");
    ASSERT_FALSE(host.awaitLine("$VNWRG,00", 2s).empty());
    host.send("$VNWNV*57\r\n");
    EXPECT_EQ(host.awaitLine("$VNWNV", 3s), "$VNWNV*57\r\n");
    host.send("$VNRST*4D\r\n");
    EXPECT_EQ(host.awaitLine("$VNRST", 3s), "$VNRST*4D\r\n");
    host.send("$VNASY,0*XX\r\n");
    host.send("$VNRRG,00*XX\r\n");
    EXPECT_NE(host.awaitLine("$VNRRG,00", 3s).find("TRUCK_7"), std::string::npos);
    host.send("$VNRFS*5F\r\n");
    EXPECT_EQ(host.awaitLine("$VNRFS", 3s), "$VNRFS*5F\r\n");
    host.send("$VNASY,0*XX\r\n");
    host.send("$VNRRG,00*XX\r\n");
    std::string tag = host.awaitLine("$VNRRG,00", 3s);
    EXPECT_EQ(tag.find("TRUCK_7"), std::string::npos) << tag;
  }
  std::filesystem::remove(nvm);
}

TEST(VnSimProcess, BadFlagsExitNonZeroWithAMessage) {
  SimProcess bad_scenario({"--scenario", "underwater"});
  EXPECT_EQ(bad_scenario.waitExit(5s), 1);
  SimProcess bad_config({"--port", uniquePath("badcfg"), "--config", "/nonexistent.yaml"});
  EXPECT_EQ(bad_config.waitExit(5s), 1);
  SimProcess bad_fault({"--port", uniquePath("badfault"), "--fault", "meltdown:3"});
  EXPECT_EQ(bad_fault.waitExit(5s), 1);
  // Trailing text after START:DURATION (sscanf read "4:2s" as 4:2 before).
  SimProcess bad_unplug({"--port", uniquePath("badunplug"), "--unplug", "4:2s"});
  EXPECT_EQ(bad_unplug.waitExit(5s), 1);
}

// Each refused before the simulation starts, in one line naming the flag (or
// file) and what would be accepted: no pty, nothing written.
TEST(VnSimProcess, RefusedValuesSayWhatIsAcceptedBeforeAnythingRuns) {
  using vn::ctl::testing::runProgram;
  const std::string exe = VN_BINARY_DIR "/tools/vn-sim";
  const std::string port = uniquePath("refused"), lcm = uniqueLcm(40);
  const std::string dir = uniquePath("refused_dir");
  std::filesystem::create_directories(dir);
  auto refused = [&](std::vector<std::string> args, const std::string& message) {
    args.insert(args.end(), {"--port", port, "--lcm-url", lcm, "--duration", "600", "--speed", "1"});
    const auto r = runProgram(exe, args, 10s);
    EXPECT_EQ(r.exit, 1) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args[0] << ": " << r.err;
    EXPECT_LT(r.err.size(), 400u) << "one short line, not CLI11's DBL_MAX in full: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(port)) << "no pty was made for " << args[0];
  };
  refused({"--speed", "-1"}, "--speed: -1 is negative; give a number >= 0");
  refused({"--wave-height", "0"}, "--wave-height: 0 is not positive; give a number > 0");
  // The NVM file is written at $VNWNV, the stats file at exit: a folder was
  // accepted (NVM: silently never saved; stats: refused after the whole run).
  refused({"--nvm", dir}, "--nvm: " + dir + " is a folder; give a file name");
  refused({"--stats-file", dir + "/no/stats.txt"}, "its folder " + dir + "/no does not exist");
  refused({"--scenario", "replay"}, "the replay scenario needs --replay-imu FILE and --replay-gnss FILE");
  const std::string yaml = dir + "/bad.yaml";
  std::ofstream(yaml) << "imu:\n  gyro:\n    noise_densty: 1\n";
  refused({"--config", yaml}, yaml + ": ");  // the file named, not only the key
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

TEST(VnSimProcess, WritesTheTruthFileAndPublishesAtTheSameRate) {
  std::string port = uniquePath("truth");
  std::string truth = uniquePath("truth_csv");
  {
    SimProcess sim({"--port", port, "--scenario", "drive", "--duration", "2", "--speed", "0", "--lcm-url",
                    uniqueLcm(5), "--truth-file", truth, "--truth-divisor", "80"});
    ASSERT_EQ(sim.waitExit(30s), 0);
  }
  std::FILE* f = std::fopen(truth.c_str(), "r");
  ASSERT_NE(f, nullptr);
  char line[2048];
  int lines = 0;
  double last_time = -1;
  while (std::fgets(line, sizeof line, f)) {
    if (lines++ == 0) {
      EXPECT_EQ(std::string(line).rfind("time_s,time_startup_ns,lat_deg", 0), 0u);
      continue;
    }
    double t = std::atof(line);
    EXPECT_GT(t, last_time);
    last_time = t;
  }
  std::fclose(f);
  EXPECT_EQ(lines, 1 + 20);  // 2 s at 800/80 = 10 Hz
  std::filesystem::remove(truth);
}

}  // namespace

namespace {

TEST(VnSimProcess, UnplugRemovesThePortAndReplugBringsItBack) {
  std::string port = uniquePath("unplug");
  SimProcess sim({"--port", port, "--scenario", "static", "--duration", "60", "--lcm-url", uniqueLcm(6),
                  "--unplug", "1:1.5"});
  auto deadline = Clock::now() + 5s;
  while (!std::filesystem::exists(port) && Clock::now() < deadline) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(std::filesystem::exists(port));
  deadline = Clock::now() + 5s;
  while (std::filesystem::exists(std::filesystem::symlink_status(port)) && Clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(port))) << "not unplugged";
  deadline = Clock::now() + 5s;
  while (!std::filesystem::exists(port) && Clock::now() < deadline) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(std::filesystem::exists(port)) << "not replugged";
  Client host(port, B115200);
  ASSERT_TRUE(host.ok());
  host.send("$VNRRG,05*XX\r\n");
  EXPECT_EQ(host.awaitLine("$VNRRG,05", 2s), "$VNRRG,05,115200*5D\r\n");
}

TEST(VnSimProcess, CorruptionBreaksSomeMessagesAndTheParserRejectsThem) {
  std::string port = uniquePath("corrupt");
  SimProcess sim({"--port", port, "--scenario", "static", "--duration", "60", "--lcm-url", uniqueLcm(7),
                  "--corrupt", "0.001"});
  Client host(port, B115200);
  ASSERT_TRUE(host.ok());
  host.send("$VNWRG,75,1,8,01,0029*XX\r\n");  // 100 Hz binary next to the 40 Hz ASCII INS output
  auto bytes = host.readFor(3000ms);
  vn::protocol::StreamParser parser;
  std::span<const std::uint8_t> rest(bytes);
  std::size_t good = 0;
  vn::protocol::binary::BinaryOutput out;
  while (auto m = parser.next(rest)) {
    ++good;
    if (m->kind != vn::protocol::MessageKind::kBinary) continue;
    // Whatever passed its CRC is an intact packet: it decodes, and its time
    // stamp lies on the device's 800 Hz tick grid.
    ASSERT_TRUE(vn::protocol::binary::decodePacket(m->bytes, out).ok());
    EXPECT_EQ(out.time.startup_ns % 1'250'000u, 0u);
  }
  const auto& stats = parser.stats();
  EXPECT_GT(good, 100u);
  // ~0.3 % of bytes faulted: some messages must fail their checks, none may pass broken.
  EXPECT_GT(stats.binary_crc_failures + stats.ascii_checksum_failures + stats.bytes_discarded, 0u);
}

}  // namespace
