// Records every message on an LCM bus into an LCM log (receive time as the
// event time) from a thread of its own, doing nothing else in the handler so
// it keeps up on a loaded machine: a 4 MiB socket buffer (scripts/setup
// raises net.core.rmem_max to it) and a queue of 100 000 messages instead of
// LCM's 30.  Decoding happens afterwards, from the file.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace vn::test_support {

class BusRecorder {
 public:
  BusRecorder(const std::string& url, const std::string& path)
      : lcm_(url + "&recv_buf_size=4194304"), log_(std::make_unique<lcm::LogFile>(path, "w")) {
    lcm_.subscribe(".*", &BusRecorder::onMessage, this)->setQueueCapacity(100000);
    thread_ = std::thread([this] {
      while (!stop_) lcm_.handleTimeout(50);
    });
  }
  ~BusRecorder() { stop(); }
  BusRecorder(const BusRecorder&) = delete;
  BusRecorder& operator=(const BusRecorder&) = delete;

  bool good() { return lcm_.good() && log_ && log_->good(); }
  // Ends recording; destroying the LogFile flushes and closes it before the file is read back.
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    log_.reset();
  }
  std::size_t count(const std::string& channel) {
    std::lock_guard lock(mutex_);
    return counts_[channel];
  }
  // For publishing on the same bus (LCM's publish is thread-safe).
  lcm::LCM& lcm() { return lcm_; }

 private:
  void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    lcm::LogEvent e;
    e.eventnum = 0;
    e.timestamp = rbuf->recv_utime;
    e.channel = channel;
    e.datalen = static_cast<std::int32_t>(rbuf->data_size);
    e.data = rbuf->data;
    log_->writeEvent(&e);
    std::lock_guard lock(mutex_);
    ++counts_[channel];
  }

  lcm::LCM lcm_;
  std::unique_ptr<lcm::LogFile> log_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::map<std::string, std::size_t> counts_;
};

}  // namespace vn::test_support
