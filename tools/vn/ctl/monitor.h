// The live view of `vnctl monitor`: subscribes to a driver's channels and
// renders one plain-text frame (the program adds the ANSI screen clearing).
#pragma once
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "vn/gnss_t.hpp"
#include "vn/imu_t.hpp"
#include "vn/ins_t.hpp"
#include "vn/status_t.hpp"

namespace lcm {
class LCM;
}

namespace vn::ctl {

class Monitor {
 public:
  // Subscribes to <prefix>_STATUS, _IMU, _GNSS and _INS on `lcm` (which must outlive the monitor).
  Monitor(lcm::LCM& lcm, const std::string& prefix);
  ~Monitor();
  Monitor(const Monitor&) = delete;
  Monitor& operator=(const Monitor&) = delete;

  // Handles what arrives for up to `timeout`.
  void poll(std::chrono::milliseconds timeout);
  bool hasStatus() const { return status_.has_value(); }
  // Data messages received so far, all channels.
  std::uint64_t messages() const { return imu_count_ + gnss_count_ + ins_count_; }

  // The driver's state, the stream counters and device errors, then one line
  // per channel with the driver-measured rate and the latest values.
  // `now_utime` is the host time the ages are measured from [us since epoch].
  std::string frame(std::int64_t now_utime) const;

 private:
  std::string prefix_;
  lcm::LCM& lcm_;
  std::optional<status_t> status_;
  std::optional<imu_t> imu_;
  std::optional<gnss_t> gnss_;
  std::optional<ins_t> ins_;
  std::uint64_t imu_count_ = 0, gnss_count_ = 0, ins_count_ = 0;
  void* subscriptions_[4] = {};
};

}  // namespace vn::ctl
