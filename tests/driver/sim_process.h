// A vn-sim process for driver tests: its own pty path and LCM URL, stopped
// (SIGTERM, then SIGKILL after 5 s) when the object goes.
#pragma once
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace vn::driver::testing {

using Clock = std::chrono::steady_clock;

inline std::string uniquePath(const std::string& tag) {
  return "/tmp/vn_drv_test_" + tag + "_" + std::to_string(::getpid());
}
inline std::string uniqueLcm(int offset) {
  return "udpm://239.255.76.67:" + std::to_string(7300 + (::getpid() * 7 + offset) % 300) + "?ttl=0";
}

class Process {
 public:
  Process(const std::string& exe, std::vector<std::string> args, bool quiet = true) {
    pid_ = ::fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      std::string program = exe;
      argv.push_back(program.data());
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      if (quiet) {
        int devnull = ::open("/dev/null", O_WRONLY);
        ::dup2(devnull, 1);
      }
      ::execv(program.c_str(), argv.data());
      ::_exit(127);
    }
  }
  ~Process() { stop(); }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  pid_t pid() const { return pid_; }
  void signal(int sig) {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  // Exit code once it ended within `timeout`, -1 if still running.
  int waitExit(std::chrono::milliseconds timeout) {
    auto deadline = Clock::now() + timeout;
    int status = 0;
    while (Clock::now() < deadline) {
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }
  int stop() {
    if (pid_ <= 0) return 0;
    ::kill(pid_, SIGTERM);
    int code = waitExit(std::chrono::seconds(5));
    if (code < 0) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
      pid_ = -1;
      code = 137;
    }
    return code;
  }

 private:
  pid_t pid_ = -1;
};

inline std::vector<std::string> simArgs(const std::string& port, int lcm_offset) {
  return {"--port", port, "--scenario", "static", "--speed", "1", "--lcm-url", uniqueLcm(lcm_offset),
          "--duration", "300"};
}

// Waits until `path` exists (vn-sim creates the pty link at start).
inline bool waitForPath(const std::string& path, std::chrono::milliseconds timeout) {
  auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (std::filesystem::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

}  // namespace vn::driver::testing
