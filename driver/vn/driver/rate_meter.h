// Measured message rates per channel over a sliding window, for the
// rates_hz of VN200_STATUS.
//
// The window is split into slots of equal host time; the rate is the count
// of the last `slots` complete slots over their duration (or over the time
// since the first count, while the meter is younger than a window), so a
// steady stream reads its exact rate, at most one slot late.  Fixed storage:
// counting never allocates.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "vn/status_t.hpp"

namespace vn::driver {

struct RateMeterOptions {
  // Span the rate is averaged over [µs]: VN200_STATUS reports "the last second".
  std::int64_t window_us = 1'000'000;
  // Slots per window (at most RateMeter::kMaxSlots); the reported rate lags
  // by at most window_us / slots.
  int slots = 10;
};

class RateMeter {
 public:
  static constexpr int kMaxSlots = 100;

  explicit RateMeter(RateMeterOptions options = {});

  // `n` messages at host time `host_us` [µs].  A time older than the window
  // (the host clock stepped back) restarts the meter there.
  void count(std::int64_t host_us, int n = 1);
  // Messages per second over the window ending at the last slot boundary
  // before `now_us`; 0 before any count or after a window of silence.
  float rateHz(std::int64_t now_us) const;
  // Every message counted since construction or reset().
  std::int64_t total() const { return total_; }
  void reset();

 private:
  struct Slot {
    std::int64_t id = 0;
    std::int64_t count = 0;
  };

  RateMeterOptions options_;
  std::int64_t slot_us_;
  std::int64_t ring_size_;  // slots + 1: the window plus the slot being filled
  std::array<Slot, kMaxSlots + 1> ring_{};
  bool started_ = false;
  std::int64_t first_us_ = 0;
  std::int64_t newest_slot_ = 0;
  std::int64_t total_ = 0;
};

// One RateMeter per named channel, filling status_t's rate list.
class ChannelRates {
 public:
  explicit ChannelRates(RateMeterOptions options = {}) : options_(options) {}

  // Registers a channel (setup time: allocates) and returns its index; an
  // already registered name returns its existing index.
  int add(std::string_view name);
  // The index of `name`, or -1.
  int find(std::string_view name) const;
  int size() const { return static_cast<int>(names_.size()); }
  const std::string& name(int channel) const { return names_[static_cast<std::size_t>(channel)]; }

  // Ignores an index that add() did not return.
  void count(int channel, std::int64_t host_us, int n = 1);
  float rateHz(int channel, std::int64_t now_us) const;

  // Sets n_rates, rate_names and rates_hz of `status` (in add() order).
  // Reusing one status_t keeps its strings' capacity, so after the first
  // call this allocates nothing.
  void fill(std::int64_t now_us, vn::status_t& status) const;

 private:
  RateMeterOptions options_;
  std::vector<std::string> names_;
  std::vector<RateMeter> meters_;
};

}  // namespace vn::driver
