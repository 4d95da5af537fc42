// tests/driver/sim_process.h: no child outlives its test - neither after
// stop()/the destructor (also when the child ignores SIGTERM, and its own
// children), nor when the Process is leaked (the listener), nor when the test
// process itself dies (PR_SET_PDEATHSIG).
#include "sim_process.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>

namespace vn::driver::testing {
namespace {

using namespace std::chrono_literals;

// True once no process `pid` exists (or only its zombie), within `timeout`.
bool goneWithin(pid_t pid, std::chrono::milliseconds timeout) {
  auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (::kill(pid, 0) == -1 && errno == ESRCH) return true;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string field;
    stat >> field >> field >> field;  // pid (comm) state
    if (field == "Z") return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

pid_t readPid(const std::string& path, std::chrono::milliseconds timeout) {
  auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    pid_t pid = 0;
    if (std::ifstream(path) >> pid && pid > 0) return pid;
    std::this_thread::sleep_for(10ms);
  }
  return -1;
}

TEST(SimProcess, StopEscalatesToSigkillWhenSigtermIsIgnored) {
  Process p("/bin/sh", {"-c", "trap '' TERM; while :; do sleep 1; done"});
  ASSERT_GT(p.pid(), 0);
  const pid_t pid = p.pid();
  std::this_thread::sleep_for(100ms);  // let the shell install its trap
  auto start = Clock::now();
  EXPECT_EQ(p.stop(300ms), 137);
  EXPECT_LT(Clock::now() - start, 3s);
  EXPECT_TRUE(goneWithin(pid, 1s));
  EXPECT_EQ(p.pid(), -1);
}

TEST(SimProcess, DestructorEndsTheChildAndItsChildren) {
  const std::string file = uniquePath("grandchild");
  std::filesystem::remove(file);
  pid_t child = -1;
  {
    Process p("/bin/sh", {"-c", "sleep 100 & echo $! > " + file + "; wait"});
    child = p.pid();
    ASSERT_GT(child, 0);
    const pid_t grandchild = readPid(file, 5s);
    ASSERT_GT(grandchild, 0);
    EXPECT_EQ(::getpgid(grandchild), child) << "the grandchild is in the child's process group";
    std::ofstream(file) << grandchild;
  }
  const pid_t grandchild = readPid(file, 1s);
  EXPECT_TRUE(goneWithin(child, 1s));
  EXPECT_TRUE(goneWithin(grandchild, 2s)) << "the grandchild outlived the Process";
  std::filesystem::remove(file);
}

TEST(SimProcess, ExitCodeOfAChildThatEndsOnItsOwn) {
  Process p("/bin/sh", {"-c", "exit 7"});
  EXPECT_EQ(p.waitExit(5s), 7);
  EXPECT_EQ(p.stop(), 7) << "stop() after the exit returns the same code";
  Process missing("/nonexistent/program", {});
  EXPECT_EQ(missing.waitExit(5s), 127);
}

TEST(SimProcess, ChildDiesWithTheTestProcess) {
  const std::string file = uniquePath("orphan");
  std::filesystem::remove(file);
  // A stand-in for a test process that crashes: it starts a child and is
  // SIGKILLed, so no destructor or listener runs.
  pid_t test_process = ::fork();
  ASSERT_GE(test_process, 0);
  if (test_process == 0) {
    auto* leaked = new Process("/bin/sleep", {"100"});
    std::ofstream(file) << leaked->pid();
    ::raise(SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(test_process, &status, 0), test_process);
  EXPECT_TRUE(WIFSIGNALED(status));
  const pid_t orphan = readPid(file, 2s);
  ASSERT_GT(orphan, 0);
  EXPECT_TRUE(goneWithin(orphan, 2s)) << "the child outlived the test process";
  std::filesystem::remove(file);
}

// The listener acts between tests of one program, and ctest runs each test
// in a program of its own: the two tests below run together in a child run
// of this binary (VN_SIM_PROCESS_INNER set), started by the third.
pid_t g_leaked = -1;
bool inner() { return std::getenv("VN_SIM_PROCESS_INNER") != nullptr; }

TEST(SimProcessInner, LeaksAProcess) {
  if (!inner()) GTEST_SKIP() << "runs inside ListenerKillsWhatATestLeaked";
  auto* leaked = new Process("/bin/sleep", {"100"});  // never deleted, on purpose
  g_leaked = leaked->pid();
  ASSERT_GT(g_leaked, 0);
  EXPECT_FALSE(goneWithin(g_leaked, 50ms)) << "running while its test runs";
}

TEST(SimProcessInner, TheLeakedProcessIsGoneInTheNextTest) {
  if (!inner()) GTEST_SKIP() << "runs inside ListenerKillsWhatATestLeaked";
  ASSERT_GT(g_leaked, 0);
  EXPECT_TRUE(goneWithin(g_leaked, 100ms)) << "the listener did not kill it at the end of its test";
}

TEST(SimProcess, ListenerKillsWhatATestLeaked) {
  ASSERT_EQ(::setenv("VN_SIM_PROCESS_INNER", "1", 1), 0);
  Process run("/proc/self/exe", {"--gtest_filter=SimProcessInner.*"});
  ::unsetenv("VN_SIM_PROCESS_INNER");
  EXPECT_EQ(run.waitExit(20s), 0) << "the inner run failed (its output is above)";
}

}  // namespace
}  // namespace vn::driver::testing
