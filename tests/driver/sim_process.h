// Child processes (vn-sim, vn-driver, ...) for multi-process tests, with
// their own pty path and LCM URL, that never outlive the test:
//
// - ~Process() stops the child: SIGTERM to its process group, SIGKILL to the
//   group after a bound (default 5 s), then reaps it.  So an ASSERT_* that
//   returns early from a test still ends every child it owns.
// - Every child leads its own process group (its own children die with it)
//   and is registered with the scope it was started in: a test, a test suite
//   (SetUpTestSuite) or the program.  A GoogleTest listener SIGKILLs the
//   groups still alive at the end of their scope - a Process that was leaked,
//   or held somewhere that outlives the test - and says so on stderr.
// - The child asks the kernel for SIGKILL when the test process dies
//   (prctl(PR_SET_PDEATHSIG)), so a crash, abort() or ctest's timeout kill
//   leaves no orphan holding ctest's output pipe open.  The kernel ties this
//   to the forking *thread*: start Processes from the test's own thread, not
//   from a std::thread that ends before the child should.
//
// Without GoogleTest (a benchmark), define VN_SIM_PROCESS_NO_GTEST before
// including: everything but the listener remains.
#pragma once
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#ifndef VN_SIM_PROCESS_NO_GTEST
#include <gtest/gtest.h>
#endif

namespace vn::driver::testing {

using Clock = std::chrono::steady_clock;

inline std::string uniquePath(const std::string& tag) {
  return "/tmp/vn_drv_test_" + tag + "_" + std::to_string(::getpid());
}
// Each test program gets a block of kLcmPortsPerProgram ports chosen by its
// pid, and `offset` picks one inside it, so one program's URLs never collide
// and two programs running at once (ctest -j: pids close together) collide
// only when their pids differ by a multiple of kLcmPortBlocks.  Below 32768,
// clear of the kernel's ephemeral ports.  Offsets 350-399 belong to
// tests/sim/vn_sim_process_test.cc.
inline constexpr int kLcmPortBase = 10000, kLcmPortsPerProgram = 400, kLcmPortBlocks = 56;
inline int uniqueLcmPort(int offset) {
  return kLcmPortBase + (static_cast<int>(::getpid()) % kLcmPortBlocks) * kLcmPortsPerProgram +
         offset % kLcmPortsPerProgram;
}
inline std::string uniqueLcm(int offset) {
  return "udpm://239.255.76.67:" + std::to_string(uniqueLcmPort(offset)) + "?ttl=0";
}

namespace detail {

// Where a child was started: it is killed when that scope ends.
enum class Scope { kTest, kSuite, kProgram };

struct Child {
  Scope scope = Scope::kProgram;
  std::string owner;   // test or suite name, for the message
  bool reaped = false;  // the listener killed and reaped it
  int exit_code = 0;    // valid when reaped
};

inline std::mutex& childrenMutex() {
  static std::mutex m;
  return m;
}
// Keyed by pid (= process group id).  Entries leave when their Process goes.
inline std::map<pid_t, Child>& children() {
  static std::map<pid_t, Child> c;
  return c;
}

inline int decodeWait(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

// SIGKILLs and reaps every registered child of `scope` (and all of them for
// kProgram) that is still running.  Returns how many.
inline int killScope(Scope scope, const char* when) {
  std::lock_guard lock(childrenMutex());
  int killed = 0;
  for (auto& [pid, child] : children()) {
    if (child.reaped || (scope != Scope::kProgram && child.scope != scope)) continue;
    ::kill(-pid, SIGKILL);
    int status = 0;
    if (::waitpid(pid, &status, 0) == pid) child.exit_code = decodeWait(status);
    child.reaped = true;
    ++killed;
    std::fprintf(stderr, "sim_process.h: child %d (started by %s) was still running at the end of %s: killed\n",
                 static_cast<int>(pid), child.owner.c_str(), when);
  }
  return killed;
}

#ifndef VN_SIM_PROCESS_NO_GTEST
inline void currentScope(Scope& scope, std::string& owner) {
  const auto* unit = ::testing::UnitTest::GetInstance();
  if (const auto* test = unit->current_test_info()) {
    scope = Scope::kTest;
    owner = std::string(test->test_suite_name()) + "." + test->name();
  } else if (const auto* suite = unit->current_test_suite()) {
    scope = Scope::kSuite;
    owner = suite->name();
  } else {
    scope = Scope::kProgram;
    owner = "the test program";
  }
}

class ChildReaper : public ::testing::EmptyTestEventListener {
  void OnTestEnd(const ::testing::TestInfo& info) override {
    killScope(Scope::kTest, (std::string("test ") + info.test_suite_name() + "." + info.name()).c_str());
  }
  void OnTestSuiteEnd(const ::testing::TestSuite& suite) override {
    killScope(Scope::kSuite, (std::string("test suite ") + suite.name()).c_str());
  }
  void OnTestProgramEnd(const ::testing::UnitTest&) override { killScope(Scope::kProgram, "the test program"); }
};

// Registered once per program during static initialisation (before
// RUN_ALL_TESTS); GoogleTest owns and deletes the listener.
inline const bool kChildReaperRegistered =
    (::testing::UnitTest::GetInstance()->listeners().Append(new ChildReaper), true);
#else
inline void currentScope(Scope& scope, std::string& owner) {
  scope = Scope::kProgram;
  owner = "the program";
}
#endif

}  // namespace detail

class Process {
 public:
  // Starts `exe` with `args`; `quiet` sends its stdout to /dev/null (stderr
  // stays, for the test log).  pid() is -1 if fork failed.
  Process(const std::string& exe, std::vector<std::string> args, bool quiet = true) {
    // Built before fork: the child only calls async-signal-safe functions.
    std::vector<char*> argv;
    std::string program = exe;
    argv.push_back(program.data());
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    detail::Scope scope;
    std::string owner;
    detail::currentScope(scope, owner);
    const pid_t parent = ::getpid();

    std::lock_guard lock(detail::childrenMutex());
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      // The parent may have died before prctl: then nobody will send it.
      if (::getppid() != parent) ::_exit(126);
      if (quiet) {
        int devnull = ::open("/dev/null", O_WRONLY);
        if (devnull >= 0) ::dup2(devnull, 1);
      }
      ::execv(program.c_str(), argv.data());
      ::_exit(127);
    }
    if (pid_ > 0) {
      // Also from the parent, so the group exists before anyone signals it.
      ::setpgid(pid_, pid_);
      detail::children()[pid_] = detail::Child{scope, owner, false, 0};
      registered_pid_ = pid_;
    }
  }
  ~Process() {
    stop();
    if (registered_pid_ > 0) {
      std::lock_guard lock(detail::childrenMutex());
      detail::children().erase(registered_pid_);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  pid_t pid() const { return pid_; }
  // To the child itself (not its group): what a user's kill would do.
  void signal(int sig) {
    if (pid_ > 0 && !reapedByListener()) ::kill(pid_, sig);
  }
  // Exit code (128 + signal if killed) once it ended within `timeout`, -1 if
  // still running.
  int waitExit(std::chrono::milliseconds timeout) {
    if (pid_ <= 0) return exit_code_;
    auto deadline = Clock::now() + timeout;
    for (;;) {
      if (reapedByListener()) return exit_code_;
      // Peek without reaping: while the child is a zombie its pid cannot be
      // reused, so the group kill below cannot hit a stranger.
      siginfo_t info{};
      if (::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid_) {
        ::kill(-pid_, SIGKILL);  // whatever the child left behind in its group
        int status = 0;
        ::waitpid(pid_, &status, 0);
        finished(detail::decodeWait(status));
        return exit_code_;
      }
      if (Clock::now() >= deadline) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  // SIGTERM to the group; SIGKILL to the group after `grace`.  Returns the
  // child's exit code (137 when it had to be killed).
  int stop(std::chrono::milliseconds grace = std::chrono::seconds(5)) {
    if (pid_ <= 0) return exit_code_;
    if (reapedByListener()) return exit_code_;
    const pid_t group = pid_;
    ::kill(-group, SIGTERM);
    int code = waitExit(grace);
    if (code < 0) {
      ::kill(-group, SIGKILL);
      int status = 0;
      ::waitpid(group, &status, 0);
      finished(137);
      code = 137;
    }
    return code;
  }

 private:
  bool reapedByListener() {
    std::lock_guard lock(detail::childrenMutex());
    auto it = detail::children().find(pid_);
    if (it == detail::children().end() || !it->second.reaped) return false;
    exit_code_ = it->second.exit_code;
    pid_ = -1;
    return true;
  }
  void finished(int code) {
    exit_code_ = code;
    pid_ = -1;
  }

  pid_t pid_ = -1;
  pid_t registered_pid_ = -1;  // the registry entry to drop once pid_ is gone
  int exit_code_ = 0;
};

inline std::vector<std::string> simArgs(const std::string& port, int lcm_offset) {
  return {"--port", port, "--scenario", "static", "--speed", "1", "--lcm-url", uniqueLcm(lcm_offset),
          "--duration", "300"};
}

// Polls `pred` every `poll` until it holds or `timeout` has passed.
template <typename Pred>
bool waitUntil(Pred pred, std::chrono::milliseconds timeout,
               std::chrono::milliseconds poll = std::chrono::milliseconds(50)) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(poll);
  }
  return false;
}

// Waits until `path` exists (vn-sim creates the pty link at start).
inline bool waitForPath(const std::string& path, std::chrono::milliseconds timeout) {
  return waitUntil([&] { return std::filesystem::exists(path); }, timeout, std::chrono::milliseconds(20));
}

}  // namespace vn::driver::testing
