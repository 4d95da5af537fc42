// Host-clock estimate of the device's TimeStartup: a filtered estimate of
// host_time - device_time from (host receive time, device TimeStartup) pairs.
//
// Serial transmission, USB polling and scheduling only ever delay a packet's
// receipt, so every sample's offset is the true offset plus a delay >= 0; the
// least-delayed samples carry the information.  The estimator keeps the
// minimum offset of each device-time bucket and takes the line below all of
// the last buckets' minima that is highest at their mean time (an edge of
// their lower convex hull: the minimum-delay envelope).  Its value is the
// offset, its slope the relative drift of the two oscillators (the VN-200's
// MCU TCXO is +/-20 ppm, manual 4.4.1).  Buckets of only late packets lie
// above the hull and do not move it.
//
// Discontinuities re-initialise the estimate:
// - device reset: TimeStartup runs backwards;
// - host clock stepped back: a sample arrives earlier than the envelope by
//   more than step_back_us, which no delay can explain;
// - host clock stepped forward: every sample stays later than the envelope
//   by more than step_forward_us for step_confirm_ns of device time (a single
//   late burst is scheduling, not a step).
// Fixed-size storage: adding a sample never allocates.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

namespace vn::driver {

struct ClockOffsetOptions {
  // Device time covered by one envelope bucket.  Each bucket contributes one
  // point (its least-delayed sample), so a bucket should hold several
  // packets: 0.5 s is 400 packets at 800 Hz, 25 at 50 Hz.
  std::int64_t bucket_ns = 500'000'000;
  // Buckets in the fit (at most kMaxBuckets).  32 x 0.5 s = 16 s: over that
  // span a 20 ppm drift is 320 us, so the slope is well determined, while
  // temperature-driven drift changes are followed within a window.
  int buckets = 32;
  // Buckets (the one being filled included) needed before a slope is
  // fitted; with fewer the offset is their lowest minimum and the drift 0.
  int min_buckets_for_drift = 4;
  // The fitted drift is clamped to +/- this; two healthy oscillators never
  // differ by more.
  double max_drift_ppm = 200.0;
  // Earlier than the envelope by more than this: the host clock stepped back.
  std::int64_t step_back_us = 20'000;
  // Later than the envelope by more than this for step_confirm_ns of device
  // time: the host clock stepped forward.
  std::int64_t step_forward_us = 200'000;
  std::int64_t step_confirm_ns = 2'000'000'000;
  // TimeStartup running back by more than this is a device reset (several
  // binary outputs may carry equal or slightly out-of-order stamps).
  std::int64_t reset_tolerance_ns = 1'000'000;
  // Irreducible latency subtracted by map(): e.g. the packet's transmission
  // time at the baud rate, so map() gives the host time of the device
  // instant instead of the earliest possible arrival.  0 keeps the envelope.
  double fixed_latency_us = 0.0;
};

enum class ClockEvent : std::uint8_t {
  kSample,            // used to refine the estimate
  kInitialised,       // the first sample
  kDeviceReset,       // TimeStartup ran back: estimate restarted from this sample
  kHostStepBack,      // host clock stepped back: restarted from this sample
  kHostStepForward,   // host clock stepped forward: restarted from this sample
};

class ClockOffset {
 public:
  static constexpr int kMaxBuckets = 128;

  explicit ClockOffset(ClockOffsetOptions options = {});

  // One packet: `host_us` its receive time (µs since the epoch), `device_ns`
  // its TimeStartup.
  ClockEvent add(std::int64_t host_us, std::int64_t device_ns);

  // True once a sample has been added.
  bool valid() const { return initialised_; }
  // The host time (µs since the epoch) of device instant `device_ns` (a
  // TimeStartup of the current device epoch); empty before the first sample.
  std::optional<std::int64_t> map(std::int64_t device_ns) const;
  // host_time - device_time at `device_ns` [µs], including the fixed latency.
  std::optional<double> offsetUs(std::int64_t device_ns) const;
  // Host clock rate minus device clock rate [ppm]; 0 until it can be fitted.
  double driftPpm() const { return slope_; }
  // Re-initialisations after the first (device resets and host steps).
  int restarts() const { return restarts_; }
  void reset();

  const ClockOffsetOptions& options() const { return options_; }

 private:
  struct Point {
    double x_s = 0;    // device time since the epoch sample [s]
    double y_us = 0;   // offset minus the epoch offset [µs]
  };
  struct Bucket {
    std::int64_t index = 0;
    Point min;
  };

  void start(std::int64_t host_us, std::int64_t device_ns);
  Point point(std::int64_t host_us, std::int64_t device_ns) const;
  double envelope(double x_s) const;  // fitted y at x
  void fit();

  ClockOffsetOptions options_;
  bool initialised_ = false;
  int restarts_ = 0;
  std::int64_t epoch_host_us_ = 0;
  std::int64_t epoch_device_ns_ = 0;
  std::int64_t last_device_ns_ = 0;
  // Completed buckets, a ring of the newest options_.buckets.
  std::array<Point, kMaxBuckets> ring_{};
  int ring_size_ = 0;
  int ring_next_ = 0;
  Bucket current_;
  // Envelope y = intercept_ + slope_ * (x - x_ref_).
  double x_ref_ = 0;
  double intercept_ = 0;
  double slope_ = 0;
  // Forward-step detection: device time since which every sample was late.
  std::optional<std::int64_t> late_since_ns_;
};

}  // namespace vn::driver
