// Shared by the operating tests: running a shell command, reading the events
// of an LCM log, and the programs' paths.  Processes and LCM URLs come from
// tests/driver/sim_process.h (offsets 60-79 are this area's).
#pragma once
#include <lcm/lcm-cpp.hpp>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "../driver/sim_process.h"

namespace vn::ops::testing {

using vn::driver::testing::Clock;
using vn::driver::testing::Process;
using vn::driver::testing::uniqueLcm;
using vn::driver::testing::uniquePath;
using vn::driver::testing::waitForPath;

inline const std::string kBin = VN_BINARY_DIR;
inline const std::string kSrc = VN_SOURCE_DIR;
inline const std::string kSim = kBin + "/tools/vn-sim";
inline const std::string kDriver = kBin + "/driver/vn-driver";
inline const std::string kEstimator = kBin + "/estimator/vn-estimator";

// Runs `command` through sh, stdout and stderr together; `status` gets the exit code.
inline std::string run(const std::string& command, int* status = nullptr) {
  std::string out;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  char buf[4096];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  const int rc = p ? ::pclose(p) : -1;
  if (status) *status = (rc != -1 && WIFEXITED(rc)) ? WEXITSTATUS(rc) : -1;
  return out;
}

inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct Event {
  std::string channel;
  std::vector<uint8_t> data;
};

// Every event of an LCM log (empty if the file is missing or not a log).
inline std::vector<Event> readEvents(const std::string& path) {
  std::vector<Event> events;
  if (!std::filesystem::exists(path)) return events;
  lcm::LogFile log(path, "r");
  if (!log.good()) return events;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    const auto* d = static_cast<const uint8_t*>(e->data);
    events.push_back({e->channel, std::vector<uint8_t>(d, d + e->datalen)});
  }
  return events;
}

inline std::map<std::string, int> countByChannel(const std::vector<Event>& events) {
  std::map<std::string, int> n;
  for (const Event& e : events) ++n[e.channel];
  return n;
}

inline std::string describe(const std::map<std::string, int>& counts) {
  std::string s;
  for (const auto& [c, n] : counts) s += c + "=" + std::to_string(n) + " ";
  return s.empty() ? "(no events)" : s;
}

// A fresh temporary folder for one test.
inline std::filesystem::path tempDir(const std::string& tag) {
  auto dir = std::filesystem::temp_directory_path() / ("vn_ops_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace vn::ops::testing
