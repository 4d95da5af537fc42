// scripts/launch: starts a set, restarts what dies with growing back-off,
// shows the state, stops everything on SIGTERM; refuses bad set files before
// starting anything; runs the real sim-drive set over LCM.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "ops_support.h"
#include "vn/status_t.hpp"

namespace {
using namespace vn::ops::testing;
namespace fs = std::filesystem;

const std::string kLaunch = kSrc + "/scripts/launch";

struct ProcState {
  std::string state;
  int pid = 0;
  int restarts = -1;
};

// Parses `scripts/launch SET --status` rows: "  name state pid restarts detail".
std::map<std::string, ProcState> status(const std::string& set, const fs::path& run_dir, std::string* text = nullptr) {
  std::map<std::string, ProcState> m;
  const std::string out = run(quote(kLaunch) + " " + set + " --status --run-dir " + quote(run_dir.string()));
  if (text) *text = out;
  std::istringstream in(out);
  std::string line;
  const std::regex row(R"(^  (\S+)\s+(running|backoff|stopped)\s+(\S+)\s+(\d+))");
  std::smatch m_;
  while (std::getline(in, line))
    if (std::regex_search(line, m_, row)) {
      ProcState p;
      p.state = m_[2];
      p.pid = m_[3] == "-" ? 0 : std::stoi(m_[3]);
      p.restarts = std::stoi(m_[4]);
      m[m_[1]] = p;
    }
  return m;
}

bool alive(int pid) { return pid > 0 && ::kill(pid, 0) == 0; }

TEST(Launch, RestartsWithBackoffAndStopsAll) {
  const fs::path dir = tempDir("launch_backoff");
  std::ofstream(dir / "t.yaml") << "# a test set\nstay: sleep 300\nflap: false\n";
  Process launcher(kLaunch, {"t", "--config", (dir / "t.yaml").string(), "--run-dir", (dir / "run").string()});
  std::this_thread::sleep_for(std::chrono::milliseconds(4500));
  std::string text;
  auto st = status("t", dir / "run", &text);
  ASSERT_EQ(st.count("stay"), 1u) << text;
  ASSERT_EQ(st.count("flap"), 1u) << text;
  EXPECT_EQ(st["stay"].state, "running") << text;
  EXPECT_EQ(st["stay"].restarts, 0) << text;
  EXPECT_TRUE(alive(st["stay"].pid)) << text;
  // Back-off 1 s, 2 s, 4 s: three starts in 4.5 s (at 0, 1 and 3 s), not a tight loop.
  EXPECT_GE(st["flap"].restarts, 2) << text;
  EXPECT_LE(st["flap"].restarts, 4) << text;
  std::ifstream log(dir / "run" / "flap.log");
  const std::string flap_log((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(flap_log.find("exited with code 1"), std::string::npos) << flap_log;

  const int stay_pid = st["stay"].pid;
  launcher.signal(SIGTERM);
  EXPECT_EQ(launcher.waitExit(std::chrono::seconds(10)), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_FALSE(alive(stay_pid)) << "the launcher left a process running";
  EXPECT_TRUE(status("t", dir / "run", &text).empty()) << text;
  EXPECT_NE(text.find("not running"), std::string::npos) << text;
}

TEST(Launch, BadSetFilesStartNothing) {
  const fs::path dir = tempDir("launch_bad");
  std::ofstream(dir / "typo.yaml") << "a: sleep 300\nb: ${VN_BINN}/x\n";
  int code = -1;
  std::string out = run(quote(kLaunch) + " typo --config " + quote((dir / "typo.yaml").string()) + " --run-dir " +
                            quote((dir / "run").string()),
                        &code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("unknown variable ${VN_BINN}"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "run" / "a.state")) << "process a was started although b's line is bad";

  std::ofstream(dir / "missing.yaml") << "a: /nonexistent/vn-thing --x\n";
  out = run(quote(kLaunch) + " missing --config " + quote((dir / "missing.yaml").string()), &code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("--without a"), std::string::npos) << out;

  std::ofstream(dir / "junk.yaml") << "this line has no colon\n";
  out = run(quote(kLaunch) + " junk --config " + quote((dir / "junk.yaml").string()), &code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("junk.yaml:1: expected 'name: command'"), std::string::npos) << out;

  out = run(quote(kLaunch) + " no-such-set", &code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("sim-drive"), std::string::npos) << "lists the sets there are: " << out;

  out = run(quote(kLaunch) + " vehicle", &code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("--port /dev/ttyUSB0"), std::string::npos) << out;
}

// --help printed lines 2-21 of the script, which had become three lines of
// code after the usage; a missing option value was bash's own
// "line 39: 2: --config needs a file"; a --speed vn-sim refuses started the
// set and restarted vn-sim with back-off for ever.
TEST(Launch, HelpIsTheUsageAndBadValuesStartNothing) {
  int code = -1;
  std::string out = run(quote(kLaunch) + " --help", &code);
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("Exit codes: 0 stopped"), std::string::npos) << out;
  EXPECT_NE(out.find("3 (--status) SET not running"), std::string::npos) << out;
  EXPECT_EQ(out.find("set -uo pipefail"), std::string::npos) << out;
  EXPECT_EQ(out.find("root=$("), std::string::npos) << out;

  const fs::path dir = tempDir("launch_values");
  out = run(quote(kLaunch) + " sim-drive --run-dir " + quote((dir / "run").string()) + " --config", &code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("launch: --config needs a file (try --help)"), std::string::npos) << out;
  out = run(quote(kLaunch) + " sim-drive --port --speed 3", &code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("launch: --port needs a path"), std::string::npos) << out;
  out = run(quote(kLaunch) + " sim-drive --speed fast --run-dir " + quote((dir / "run").string()), &code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("--speed (or VN_SPEED) wants a number >= 0, e.g. 10; got 'fast'"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "run" / "vn-sim.state")) << "vn-sim was started";
  fs::remove_all(dir);
}

TEST(Launch, ListsTheShippedSets) {
  const std::string out = run(quote(kLaunch) + " --list");
  EXPECT_NE(out.find("sim-drive    vn-sim vn-driver vn-estimator"), std::string::npos) << out;
  EXPECT_NE(out.find("sim-ship     vn-sim vn-driver vn-estimator"), std::string::npos) << out;
  EXPECT_NE(out.find("vehicle      vn-driver vn-estimator"), std::string::npos) << out;
}

// Counts VN200_STATUS messages in STREAMING state.
struct StatusWatch {
  void on(const lcm::ReceiveBuffer*, const std::string&, const vn::status_t* m) {
    if (m->link_state == vn::status_t::LINK_STREAMING) ++streaming;
    reconnects = m->reconnects;
  }
  int streaming = 0;
  int64_t reconnects = 0;
};

bool waitStreaming(lcm::LCM& lcm, StatusWatch& w, int count, std::chrono::seconds timeout) {
  const auto until = Clock::now() + timeout;
  const int target = w.streaming + count;
  while (Clock::now() < until && w.streaming < target) lcm.handleTimeout(100);
  return w.streaming >= target;
}

TEST(Launch, SimDriveSetStreamsAndADriverKilledComesBack) {
  const fs::path dir = tempDir("launch_sim");
  const std::string url = uniqueLcm(66), port = uniquePath("ops_launch");
  std::vector<std::string> args = {"sim-drive", "--lcm-url", url, "--port", port, "--run-dir", (dir / "run").string()};
  if (!fs::exists(kEstimator)) args.insert(args.end(), {"--without", "vn-estimator"});
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  StatusWatch watch;
  lcm.subscribe("VN200_STATUS", &StatusWatch::on, &watch);
  Process launcher(kLaunch, args);
  ASSERT_TRUE(waitStreaming(lcm, watch, 2, std::chrono::seconds(30))) << "no STREAMING VN200_STATUS";

  std::string text;
  auto st = status("sim-drive", dir / "run", &text);
  ASSERT_EQ(st["vn-driver"].state, "running") << text;
  ASSERT_EQ(st["vn-sim"].state, "running") << text;
  const int driver_pid = st["vn-driver"].pid;
  ::kill(driver_pid, SIGKILL);
  // Restarted after 1 s, reconfigures the device, streams again.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_TRUE(waitStreaming(lcm, watch, 2, std::chrono::seconds(30))) << "the driver did not come back";
  st = status("sim-drive", dir / "run", &text);
  EXPECT_EQ(st["vn-driver"].restarts, 1) << text;
  EXPECT_NE(st["vn-driver"].pid, driver_pid) << text;
  EXPECT_EQ(st["vn-sim"].restarts, 0) << text;

  std::vector<int> pids;
  for (auto& [name, p] : st) pids.push_back(p.pid);
  launcher.signal(SIGINT);
  EXPECT_EQ(launcher.waitExit(std::chrono::seconds(15)), 0);
  for (int pid : pids) EXPECT_FALSE(alive(pid)) << "pid " << pid << " still runs after the launcher stopped";
}

}  // namespace
