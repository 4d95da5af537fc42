#include "vn/sim/serial_link.h"

#include <algorithm>

namespace vn::sim {

SerialLink::SerialLink(PtyPort port, int baud) : port_(std::move(port)), baud_(baud), pacer_(baud) {
  chunk_.reserve(4096);
  drain_.resize(16384);
}

bool SerialLink::send(std::span<const std::uint8_t> bytes) {
  if (!queue_.empty() && queue_.size() + bytes.size() > kQueueCapacity) {
    ++dropped_;
    return false;
  }
  queue_.insert(queue_.end(), bytes.begin(), bytes.end());
  bytes_queued_ += bytes.size();
  return true;
}

bool SerialLink::send(std::string_view text) {
  return send(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

void SerialLink::switchBaudAfterQueued(int baud) { pending_baud_ = std::make_pair(bytes_queued_, baud); }

void SerialLink::clearOutput() {
  bytes_queued_ -= queue_.size();
  queue_.clear();
  // A switch waiting for bytes that are gone happens now.
  if (pending_baud_ && pending_baud_->first > bytes_queued_) pending_baud_->first = bytes_queued_;
}

bool SerialLink::hostBaudMatches() const { return port_.hostBaud() == baud_; }

std::uint8_t SerialLink::garble(std::uint8_t byte) {
  // A receiver sampling at the wrong rate sees framing errors and other
  // bytes; xorshift noise mixed with the byte is as good as any model.
  noise_ ^= noise_ << 13;
  noise_ ^= noise_ >> 17;
  noise_ ^= noise_ << 5;
  return static_cast<std::uint8_t>(byte ^ (noise_ | 1u));
}

void SerialLink::setCorruption(double rate, std::uint64_t seed) {
  corrupt_rate_ = rate;
  fault_state_ = seed | 1u;
}

namespace {
// splitmix64: a small deterministic generator for the fault pattern.
std::uint64_t nextRandom(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
}  // namespace

std::size_t SerialLink::hostBufferFor(double speed) {
  if (speed <= 0) return 64 * kHostTtyBuffer;
  return static_cast<std::size_t>(static_cast<double>(kHostTtyBuffer) * std::max(1.0, speed));
}

void SerialLink::drainHost(double now) {
  if (!port_.hostOpen()) {
    // A closed port receives nothing: what waited for the host that closed
    // it is lost with it.
    undeliver(host_.size(), now);
    host_.clear();
    return;
  }
  while (!host_.empty()) {
    const std::size_t n = std::min(host_.size(), drain_.size());
    std::copy_n(host_.begin(), n, drain_.begin());
    const std::size_t taken = port_.write(std::span(drain_.data(), n));
    host_.erase(host_.begin(), host_.begin() + static_cast<std::ptrdiff_t>(taken));
    if (taken < n) return;  // the pty is full: the host program has not read
  }
}

void SerialLink::deliver(std::span<const std::uint8_t> bytes, double now) {
  drainHost(now);
  if (!port_.hostOpen()) {  // a closed port receives nothing
    undeliver(bytes.size(), now);
    return;
  }
  // In order: nothing may overtake the bytes still waiting.
  if (host_.empty()) bytes = bytes.subspan(port_.write(bytes));
  if (bytes.empty()) {
    if (host_.empty()) overrunning_ = false;
    return;
  }
  const std::size_t room = host_capacity_ > host_.size() ? host_capacity_ - host_.size() : 0;
  const std::size_t kept = std::min(room, bytes.size());
  host_.insert(host_.end(), bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(kept));
  host_peak_ = std::max(host_peak_, host_.size());
  if (kept < bytes.size()) undeliver(bytes.size() - kept, now);  // an overrun: nobody reads in time
}

void SerialLink::undeliver(std::uint64_t lost, double now) {
  if (lost == 0) return;
  undelivered_ += lost;
  if (!overrunning_) {
    ++overruns_;
    if (overrun_log_.size() < kMaxOverrunLog) overrun_log_.push_back({now, 0});
  }
  if (overruns_ <= kMaxOverrunLog) overrun_log_.back().bytes += lost;
  overrunning_ = true;
}

void SerialLink::flush(double now) {
  drainHost(now);
  if (host_.empty() && port_.hostOpen()) overrunning_ = false;  // a closed port is one long overrun
  // A switch whose earlier bytes have all left applies to everything queued
  // after it (a reset's first message goes out at the stored baud).
  applyPendingBaud();
  bool matches = hostBaudMatches();
  while (!queue_.empty()) {
    std::size_t n = std::min(pacer_.allowance(now), queue_.size());
    if (pending_baud_ && pending_baud_->first > bytes_sent_)
      n = std::min<std::size_t>(n, pending_baud_->first - bytes_sent_);
    if (n == 0) break;
    chunk_.assign(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(n));
    if (!matches)
      for (auto& b : chunk_) b = garble(b);
    if (corrupt_rate_ > 0) {
      faulty_.clear();
      for (std::uint8_t b : chunk_) {
        double u = static_cast<double>(nextRandom(fault_state_) >> 11) * 0x1.0p-53;
        if (u < corrupt_rate_) {  // flip one bit
          faulty_.push_back(static_cast<std::uint8_t>(b ^ (1u << (nextRandom(fault_state_) % 8))));
          ++corrupted_;
        } else if (u < 2 * corrupt_rate_) {  // drop
          ++corrupted_;
        } else if (u < 3 * corrupt_rate_) {  // duplicate
          faulty_.push_back(b);
          faulty_.push_back(b);
          ++corrupted_;
        } else {
          faulty_.push_back(b);
        }
      }
      chunk_.swap(faulty_);
    }
    deliver(chunk_, now);
    queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(n));
    bytes_sent_ += n;
    pacer_.consume(now, n, !queue_.empty());
    if (applyPendingBaud()) matches = hostBaudMatches();
  }
  applyPendingBaud();  // a switch asked for with nothing queued before it
}

bool SerialLink::applyPendingBaud() {
  if (!pending_baud_ || bytes_sent_ < pending_baud_->first) return false;
  baud_ = pending_baud_->second;
  pacer_.setBaud(baud_);
  pending_baud_.reset();
  return true;
}

std::size_t SerialLink::receive(std::span<std::uint8_t> out) {
  std::size_t n = port_.read(out);
  if (n > 0 && !hostBaudMatches())
    for (std::size_t i = 0; i < n; ++i) out[i] = garble(out[i]);
  return n;
}

}  // namespace vn::sim
