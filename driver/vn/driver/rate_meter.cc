#include "vn/driver/rate_meter.h"

#include <algorithm>

namespace vn::driver {
namespace {

std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

// Ring position of a slot id that may be negative (times before the epoch).
std::int64_t positiveMod(std::int64_t a, std::int64_t m) {
  const std::int64_t r = a % m;
  return r < 0 ? r + m : r;
}

}  // namespace

RateMeter::RateMeter(RateMeterOptions options) : options_(options) {
  options_.slots = std::clamp(options_.slots, 1, kMaxSlots);
  options_.window_us = std::max<std::int64_t>(options_.window_us, options_.slots);
  slot_us_ = options_.window_us / options_.slots;
  ring_size_ = options_.slots + 1;
}

void RateMeter::reset() {
  started_ = false;
  total_ = 0;
  ring_.fill(Slot{});
}

void RateMeter::count(std::int64_t host_us, int n) {
  const std::int64_t id = floorDiv(host_us, slot_us_);
  if (started_ && id < newest_slot_ - options_.slots) {
    // Older than anything the window keeps: the host clock stepped back.
    const std::int64_t total = total_;
    reset();
    total_ = total;
  }
  if (!started_) {
    started_ = true;
    first_us_ = host_us;
    newest_slot_ = id;
  }
  newest_slot_ = std::max(newest_slot_, id);
  Slot& s = ring_[static_cast<std::size_t>(positiveMod(id, ring_size_))];
  if (s.id != id) s = Slot{id, 0};
  s.count += n;
  total_ += n;
}

float RateMeter::rateHz(std::int64_t now_us) const {
  if (!started_) return 0.0f;
  const std::int64_t current = floorDiv(now_us, slot_us_);  // the slot being filled: not counted
  const std::int64_t oldest = current - options_.slots;
  std::int64_t sum = 0;
  for (const Slot& s : ring_)
    if (s.count != 0 && s.id >= oldest && s.id < current) sum += s.count;
  const std::int64_t end_us = current * slot_us_;
  const std::int64_t begin_us = std::max(oldest * slot_us_, first_us_);
  if (end_us <= begin_us) return 0.0f;
  return static_cast<float>(static_cast<double>(sum) * 1e6 / static_cast<double>(end_us - begin_us));
}

int ChannelRates::add(std::string_view name) {
  if (int i = find(name); i >= 0) return i;
  names_.emplace_back(name);
  meters_.emplace_back(options_);
  return size() - 1;
}

int ChannelRates::find(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  return -1;
}

void ChannelRates::count(int channel, std::int64_t host_us, int n) {
  if (channel < 0 || channel >= size()) return;
  meters_[static_cast<std::size_t>(channel)].count(host_us, n);
}

float ChannelRates::rateHz(int channel, std::int64_t now_us) const {
  if (channel < 0 || channel >= size()) return 0.0f;
  return meters_[static_cast<std::size_t>(channel)].rateHz(now_us);
}

void ChannelRates::fill(std::int64_t now_us, vn::status_t& status) const {
  status.n_rates = static_cast<std::int16_t>(names_.size());
  status.rate_names.resize(names_.size());
  status.rates_hz.resize(names_.size());
  for (std::size_t i = 0; i < names_.size(); ++i) {
    status.rate_names[i].assign(names_[i]);
    status.rates_hz[i] = meters_[i].rateHz(now_us);
  }
}

}  // namespace vn::driver
