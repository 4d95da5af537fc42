// Logging and playback with LCM's tools: lcm-logger records vn-driver's
// channels, lcm-logplayer replays them into a live vn-estimator, and its
// INS_STATE sequence equals `vn-estimator --log` on the same recording
// (the estimator runs on device time, so replay and offline agree).
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "ops_support.h"
#include "vn/ins_state_t.hpp"

namespace {
using namespace vn::ops::testing;
namespace fs = std::filesystem;

std::vector<vn::ins_state_t> insStates(const std::vector<Event>& events) {
  std::vector<vn::ins_state_t> out;
  for (const Event& e : events) {
    if (e.channel != "INS_STATE") continue;
    vn::ins_state_t m;
    if (m.decode(e.data.data(), 0, static_cast<int>(e.data.size())) >= 0) out.push_back(m);
  }
  return out;
}

// Everything but utime (the host's publication time) must agree.
::testing::AssertionResult sameState(const vn::ins_state_t& a, const vn::ins_state_t& b) {
  vn::ins_state_t x = a, y = b;
  x.utime = y.utime = 0;
  std::vector<uint8_t> ex(static_cast<size_t>(x.getEncodedSize())), ey(static_cast<size_t>(y.getEncodedSize()));
  x.encode(ex.data(), 0, static_cast<int>(ex.size()));
  y.encode(ey.data(), 0, static_cast<int>(ey.size()));
  if (ex == ey) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "states at time_startup_ns " << a.time_startup_ns << " / "
                                       << b.time_startup_ns << " differ (lat " << a.lat_deg << " vs " << b.lat_deg
                                       << ", yaw " << a.ypr_deg[0] << " vs " << b.ypr_deg[0] << ")";
}

TEST(LoggingPlayback, ReplayIntoEstimatorEqualsOfflineProcessing) {
  if (!fs::exists(kEstimator)) GTEST_SKIP() << "vn-estimator is not built (" << kEstimator << ")";
  const fs::path dir = tempDir("logging");
  const std::string port = uniquePath("ops_log");
  const std::string live_url = uniqueLcm(62), replay_url = uniqueLcm(63);
  const std::string recorded = (dir / "driver.lcm").string();

  {  // 1. Record the driver's channels while vn-sim drives.
    Process sim(kSim, {"--port", port, "--scenario", "drive", "--speed", "1", "--lcm-url", live_url, "--duration",
                       "300"});
    ASSERT_TRUE(waitForPath(port, std::chrono::seconds(10)));
    Process driver(kDriver, {"--port", port, "--lcm-url", live_url});
    // A 4 MiB socket buffer (scripts/setup raises net.core.rmem_max to it): with
    // the default 208 KiB a logger on a busy machine drops messages.
    Process logger("/usr/bin/lcm-logger", {"--lcm-url=" + live_url + "&recv_buf_size=4194304", "-q", "-c", "VN200_.*",
                                           recorded});
    std::this_thread::sleep_for(std::chrono::seconds(12));
    logger.stop();
  }
  const auto rec = countByChannel(readEvents(recorded));
  ASSERT_GT(rec.count("VN200_IMU") ? rec.at("VN200_IMU") : 0, 1000) << describe(rec);
  ASSERT_GT(rec.count("VN200_GNSS") ? rec.at("VN200_GNSS") : 0, 20) << describe(rec);
  EXPECT_EQ(rec.count("SIM_TRUTH"), 0u) << "-c VN200_.* records only the driver's channels";

  // 2. Offline.
  const std::string offline = (dir / "offline.lcm").string();
  int status = -1;
  const std::string out = run(quote(kEstimator) + " --log " + quote(recorded) + " --out " + quote(offline), &status);
  ASSERT_EQ(status, 0) << out;
  const auto expected = insStates(readEvents(offline));
  ASSERT_GT(expected.size(), 10u) << "vn-estimator --log made no INS_STATE: " << out;

  // 3. Replay at recorded speed into a live estimator.  What it published is
  // compared from its own --record (every message it published, written in
  // the process), because lcm-logger's subscription queue holds 30 messages:
  // on a loaded machine it drops some of the ~240 INS_STATE/s it is sent
  // (seen: 2603 of 2866 at load 8-10), which says nothing of the estimator.
  // lcm-logger's copy from the bus is then checked message by message.
  const std::string replayed = (dir / "replayed.lcm").string();
  const std::string published = (dir / "published.lcm").string();
  {
    Process estimator(kEstimator, {"--lcm-url", replay_url, "--record", published});
    Process logger("/usr/bin/lcm-logger",
                   {"--lcm-url=" + replay_url + "&recv_buf_size=4194304", "-q", "-c", "INS_STATE", replayed});
    std::this_thread::sleep_for(std::chrono::seconds(2));  // both subscribed before the first message
    Process player("/usr/bin/lcm-logplayer", {"--lcm-url=" + replay_url, recorded});
    EXPECT_EQ(player.waitExit(std::chrono::seconds(60)), 0) << "lcm-logplayer did not finish the log";
    std::this_thread::sleep_for(std::chrono::seconds(1));
    estimator.stop();
    logger.stop();
  }
  const auto got = insStates(readEvents(published));
  ASSERT_EQ(got.size(), expected.size()) << "replay and offline gave different numbers of INS_STATE";
  for (size_t i = 0; i < got.size(); ++i) ASSERT_TRUE(sameState(got[i], expected[i])) << "message " << i;

  // What reached the bus is what was published: each INS_STATE lcm-logger
  // caught equals the published one of the same device time.
  const auto on_bus = insStates(readEvents(replayed));
  ASSERT_GT(on_bus.size(), expected.size() / 2) << "lcm-logger caught few INS_STATE from the bus";
  size_t j = 0;
  for (const vn::ins_state_t& m : on_bus) {
    while (j < got.size() && got[j].time_startup_ns != m.time_startup_ns) ++j;
    ASSERT_LT(j, got.size()) << "an INS_STATE on the bus at " << m.time_startup_ns << " was not published, or out of order";
    ASSERT_TRUE(sameState(m, got[j]));
  }
}

}  // namespace
