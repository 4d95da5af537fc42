// The GNSS receiver as the VN-200 sees it: PVT fixes at a fixed rate (5 Hz)
// of the antenna, not the IMU: the antenna sits at the lever arm l_b of the
// GNSS Antenna A Offset register (57) in body axes.  Position errors are
// first-order Gauss-Markov per NED axis (the slowly wandering error of a
// code solution), velocity errors white.  A fix measured at t is delivered at
// t + latency.  Scheduled outages report No fix.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vn/protocol/status.h"
#include "vn/sim/gauss_markov.h"
#include "vn/sim/time_window.h"
#include "vn/sim/truth_state.h"

namespace vn::sim {

using vn::protocol::Result;
using vn::protocol::Status;

// The manual's GNSS fix types (GNSS Solution register 58, table GNSS FIX).
enum class GnssFixType : std::uint8_t { kNoFix = 0, kTimeOnly = 1, k2D = 2, k3D = 3, kSbas = 4 };

// No fix from start for duration seconds ("start:duration", time_window.h).
using GnssOutage = TimeWindow;

struct GnssOptions {
  double rate = 5.0;                         // Hz (manual: GNSS 5 Hz)
  double horizontal_sigma = 1.5;             // m, 1 sigma of the N and E position errors
  double vertical_sigma = 2.5;               // m, 1 sigma of the D position error
  double position_correlation_time = 60.0;   // s, of the Gauss-Markov position error
  double velocity_noise = 0.05;              // m/s rms per axis, white
  double latency = 0.05;                     // s from measurement to delivery, >= 0, < 1
  int fix_type = 3;                          // GnssFixType reported while tracking (2, 3 or 4)
  int num_sats = 12;                         // satellites used, nominal; wanders +-3 (>= 4)
  std::vector<GnssOutage> outages;           // YAML: ["start:duration", ...]
  Eigen::Vector3d antenna_offset = Eigen::Vector3d::Zero();  // m, body frame (register 57)
};

// Reads the `gnss` mapping with the keys above.
Result<GnssOptions> gnssOptionsFromYaml(const YAML::Node& node, const std::string& path = "gnss");
Status validate(const GnssOptions& options);

struct GnssFix {
  double time = 0.0;           // s since start at which the fix is valid (measurement epoch)
  double delivery_time = 0.0;  // s since start at which the receiver hands it over
  GnssFixType fix = GnssFixType::kNoFix;
  int num_sats = 0;
  double latitude = 0.0, longitude = 0.0, height = 0.0;      // rad, rad, m (antenna); 0 without fix
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();    // m/s (antenna); 0 without fix
  Eigen::Vector3d position_sigma_ned = Eigen::Vector3d::Zero();  // m, the receiver's claim
  double speed_sigma = 0.0;    // m/s
  double time_sigma = 2e-8;    // s
  // The errors in this fix (measured - true antenna), for SIM_TRUTH.
  Eigen::Vector3d position_error_ned = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d velocity_error_ned = Eigen::Vector3d::Zero();  // m/s
};

class GnssModel {
 public:
  static Result<GnssModel> create(const GnssOptions& options, std::uint64_t seed);

  // Feed every truth sample in time order (800 Hz).  Returns the fix the
  // receiver delivers at this sample, if any.  Allocation-free.
  std::optional<GnssFix> update(const TruthState& truth);

  bool inOutage(double t) const;
  // The current Gauss-Markov position error (NED, m), for SIM_TRUTH.
  Eigen::Vector3d positionError() const;
  const GnssOptions& options() const { return options_; }

 private:
  GnssModel(const GnssOptions& options, std::uint64_t seed);
  GnssFix measure(const TruthState& truth);

  GnssOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  GaussMarkov position_error_[3];
  long next_epoch_ = 0;   // index of the next measurement epoch (time = index / rate)
  int sats_offset_ = 0;   // wandering offset from num_sats
  // Fixes measured but not yet delivered (latency < 1 s, rate <= 50 Hz).
  std::array<GnssFix, 64> pending_{};
  std::size_t pending_head_ = 0, pending_count_ = 0;
};

}  // namespace vn::sim
