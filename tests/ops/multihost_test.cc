// Two hosts on one vehicle network: two network namespaces joined by a veth
// pair, the multicast route 224.0.0.0/4 on the veth, LCM with ttl=1.  vn-sim
// and vn-driver run on "host A", vn-estimator on "host B"; a logger on B sees
// A's VN200_IMU and B's INS_STATE computed from it.  Needs root and `ip netns`
// (CI runs as root); skips with the reason otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <thread>

#include "ops_support.h"

namespace {
using namespace vn::ops::testing;

class TwoHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root to create network namespaces (run as root, as CI does)";
    if (run("ip netns list >/dev/null 2>&1 && echo ok").find("ok") == std::string::npos)
      GTEST_SKIP() << "`ip netns` is unavailable (apt-get install iproute2; a container may forbid it)";
    const std::string id = std::to_string(::getpid() % 100000);
    a_ = "vnops_a" + id;
    b_ = "vnops_b" + id;
    const std::string va = "vnoa" + id, vb = "vnob" + id;
    const std::string net = "10.231." + std::to_string(::getpid() % 250) + ".";
    const std::string script = "set -e; ip netns add " + a_ + "; ip netns add " + b_ + "; ip link add " + va +
                               " type veth peer name " + vb + "; ip link set " + va + " netns " + a_ +
                               "; ip link set " + vb + " netns " + b_ + "; ip -n " + a_ + " addr add " + net +
                               "1/24 dev " + va + "; ip -n " + b_ + " addr add " + net + "2/24 dev " + vb +
                               "; for n in " + a_ + " " + b_ + "; do ip -n $n link set lo up; done; ip -n " + a_ +
                               " link set " + va + " up; ip -n " + b_ + " link set " + vb + " up; ip -n " + a_ +
                               " route add 224.0.0.0/4 dev " + va + "; ip -n " + b_ + " route add 224.0.0.0/4 dev " +
                               vb;
    int status = -1;
    const std::string out = run("sh -c " + quote(script), &status);
    if (status != 0) {
      TearDown();
      GTEST_SKIP() << "could not build the two-namespace network (" << out << ")";
    }
    made_ = true;
  }
  void TearDown() override {
    if (!a_.empty()) run("ip netns del " + a_ + " 2>/dev/null; ip netns del " + b_ + " 2>/dev/null");
  }
  // A program run inside namespace `ns` (ip netns exec execs it: the pid is the program's).
  std::vector<std::string> in(const std::string& ns, const std::string& exe, std::vector<std::string> args) {
    std::vector<std::string> v = {"netns", "exec", ns, exe};
    v.insert(v.end(), args.begin(), args.end());
    return v;
  }
  std::string a_, b_;
  bool made_ = false;
};

TEST_F(TwoHosts, DriverOnOneHostEstimatorOnTheOther) {
  ASSERT_TRUE(made_);
  const bool estimator = std::filesystem::exists(kEstimator);
  const auto dir = tempDir("multihost");
  const std::string port = uniquePath("ops_mh");
  // ttl=1: one hop, onto the veth.  (ttl=0 would keep it on host A.)
  std::string url = uniqueLcm(64);
  url.replace(url.find("ttl=0"), 5, "ttl=1");
  const std::string on_b = (dir / "host_b.lcm").string(), on_a_only = (dir / "host_a_ttl0.lcm").string();

  Process sim("/usr/sbin/ip", in(a_, kSim, {"--port", port, "--scenario", "drive", "--speed", "1", "--lcm-url", url,
                                            "--duration", "300"}));
  ASSERT_TRUE(waitForPath(port, std::chrono::seconds(10)));
  Process driver("/usr/sbin/ip", in(a_, kDriver, {"--port", port, "--lcm-url", url}));
  std::unique_ptr<Process> est;
  if (estimator) est = std::make_unique<Process>("/usr/sbin/ip", in(b_, kEstimator, {"--lcm-url", url}));
  Process logger("/usr/sbin/ip", in(b_, "/usr/bin/lcm-logger", {"--lcm-url=" + url, "-q", on_b}));
  std::this_thread::sleep_for(std::chrono::seconds(12));
  logger.stop();
  if (est) est->stop();
  driver.stop();
  sim.stop();

  const auto counts = countByChannel(readEvents(on_b));
  auto n = [&](const char* c) { return counts.count(c) ? counts.at(c) : 0; };
  EXPECT_GT(n("VN200_IMU"), 1000) << "host A's IMU did not reach host B: " << describe(counts);
  EXPECT_GT(n("VN200_STATUS"), 3) << describe(counts);
  EXPECT_GT(n("SIM_TRUTH"), 100) << describe(counts);
  if (estimator)
    EXPECT_GT(n("INS_STATE"), 100) << "vn-estimator on host B published no INS_STATE from A's data: "
                                   << describe(counts);
  else
    std::printf("vn-estimator is not built: checked only that host A's channels reach host B\n");
}

// The control: with ttl=0 (LCM's default) nothing leaves host A.
TEST_F(TwoHosts, TtlZeroStaysOnTheHost) {
  ASSERT_TRUE(made_);
  const auto dir = tempDir("multihost0");
  const std::string port = uniquePath("ops_mh0");
  const std::string url = uniqueLcm(65);
  const std::string on_b = (dir / "host_b.lcm").string();
  Process sim("/usr/sbin/ip", in(a_, kSim, {"--port", port, "--scenario", "static", "--speed", "1", "--lcm-url", url,
                                            "--duration", "300"}));
  ASSERT_TRUE(waitForPath(port, std::chrono::seconds(10)));
  Process logger("/usr/sbin/ip", in(b_, "/usr/bin/lcm-logger", {"--lcm-url=" + url, "-q", on_b}));
  std::this_thread::sleep_for(std::chrono::seconds(4));
  logger.stop();
  const auto counts = countByChannel(readEvents(on_b));
  EXPECT_EQ(counts.count("SIM_TRUTH"), 0u) << describe(counts);
}

}  // namespace
