#include "vn/driver/clock_offset.h"

#include <algorithm>
#include <cmath>

namespace vn::driver {
namespace {

std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

}  // namespace

ClockOffset::ClockOffset(ClockOffsetOptions options) : options_(options) {
  options_.buckets = std::clamp(options_.buckets, 2, kMaxBuckets);
  options_.bucket_ns = std::max<std::int64_t>(options_.bucket_ns, 1);
  options_.min_buckets_for_drift = std::clamp(options_.min_buckets_for_drift, 2, options_.buckets);
}

void ClockOffset::reset() {
  initialised_ = false;
  restarts_ = 0;
  ring_size_ = 0;
  ring_next_ = 0;
  late_since_ns_.reset();
}

void ClockOffset::start(std::int64_t host_us, std::int64_t device_ns) {
  if (initialised_) ++restarts_;
  initialised_ = true;
  epoch_host_us_ = host_us;
  epoch_device_ns_ = device_ns;
  last_device_ns_ = device_ns;
  ring_size_ = 0;
  ring_next_ = 0;
  current_ = Bucket{};
  late_since_ns_.reset();
  fit();
}

ClockOffset::Point ClockOffset::point(std::int64_t host_us, std::int64_t device_ns) const {
  const std::int64_t dd = device_ns - epoch_device_ns_;
  return {static_cast<double>(dd) * 1e-9,
          static_cast<double>(host_us - epoch_host_us_) - static_cast<double>(dd) * 1e-3};
}

double ClockOffset::envelope(double x_s) const { return intercept_ + slope_ * (x_s - x_ref_); }

void ClockOffset::fit() {
  // The points in time order: completed buckets oldest first, then the
  // bucket being filled (its minimum so far already bounds the envelope).
  std::array<Point, kMaxBuckets + 1> pts;
  int n = 0;
  for (int i = 0; i < ring_size_; ++i)
    pts[static_cast<std::size_t>(n++)] =
        ring_[static_cast<std::size_t>((ring_next_ - ring_size_ + i + options_.buckets) % options_.buckets)];
  pts[static_cast<std::size_t>(n++)] = current_.min;

  double sx = 0;
  for (int i = 0; i < n; ++i) sx += pts[static_cast<std::size_t>(i)].x_s;
  const double xm = sx / n;
  x_ref_ = xm;

  // Delays are never negative, so the offset line lies on or below every
  // point.  Of those lines the one with the least total delay
  // sum(y_i - line(x_i)) is the one highest at the mean x: the edge of the
  // points' lower convex hull above xm (the linear-programming estimator of
  // clock synchronisation).  A bucket of only late packets lies above the
  // hull and has no influence, which a least-squares fit could not offer.
  auto below_all = [&](double slope) {
    double a = pts[0].y_us - slope * (pts[0].x_s - xm);
    for (int i = 1; i < n; ++i) {
      const Point& p = pts[static_cast<std::size_t>(i)];
      a = std::min(a, p.y_us - slope * (p.x_s - xm));
    }
    return a;
  };
  slope_ = 0;
  if (n < options_.min_buckets_for_drift) {
    intercept_ = below_all(0.0);
    return;
  }
  std::array<Point, kMaxBuckets + 1> hull;
  int h = 0;
  for (int i = 0; i < n; ++i) {
    const Point& p = pts[static_cast<std::size_t>(i)];
    while (h >= 2) {
      const Point& o = hull[static_cast<std::size_t>(h - 2)];
      const Point& a = hull[static_cast<std::size_t>(h - 1)];
      const double cross = (a.x_s - o.x_s) * (p.y_us - o.y_us) - (a.y_us - o.y_us) * (p.x_s - o.x_s);
      if (cross > 0) break;  // a left turn: a stays on the lower hull
      --h;
    }
    hull[static_cast<std::size_t>(h++)] = p;
  }
  double slope = 0;
  for (int j = 0; j + 1 < h; ++j) {
    const Point& a = hull[static_cast<std::size_t>(j)];
    const Point& b = hull[static_cast<std::size_t>(j + 1)];
    if (b.x_s >= xm || j + 2 == h) {
      if (b.x_s > a.x_s) slope = (b.y_us - a.y_us) / (b.x_s - a.x_s);
      break;
    }
  }
  // y is in µs and x in s, so the slope is directly in ppm.
  slope_ = std::clamp(slope, -options_.max_drift_ppm, options_.max_drift_ppm);
  intercept_ = below_all(slope_);
}

ClockEvent ClockOffset::add(std::int64_t host_us, std::int64_t device_ns) {
  if (!initialised_) {
    start(host_us, device_ns);
    return ClockEvent::kInitialised;
  }
  if (device_ns < last_device_ns_ - options_.reset_tolerance_ns) {
    start(host_us, device_ns);
    return ClockEvent::kDeviceReset;
  }
  const Point p = point(host_us, device_ns);
  const double residual = p.y_us - envelope(p.x_s);
  if (residual < -static_cast<double>(options_.step_back_us)) {
    start(host_us, device_ns);
    return ClockEvent::kHostStepBack;
  }
  if (residual > static_cast<double>(options_.step_forward_us)) {
    if (!late_since_ns_) {
      late_since_ns_ = device_ns;
    } else if (device_ns - *late_since_ns_ >= options_.step_confirm_ns) {
      start(host_us, device_ns);
      return ClockEvent::kHostStepForward;
    }
  } else {
    late_since_ns_.reset();
  }
  last_device_ns_ = std::max(last_device_ns_, device_ns);

  const std::int64_t index = floorDiv(device_ns - epoch_device_ns_, options_.bucket_ns);
  if (index == current_.index) {
    if (p.y_us < current_.min.y_us) {
      current_.min = p;
      fit();
    }
  } else if (index > current_.index) {
    ring_[static_cast<std::size_t>(ring_next_)] = current_.min;
    ring_next_ = (ring_next_ + 1) % options_.buckets;
    ring_size_ = std::min(ring_size_ + 1, options_.buckets);
    current_ = Bucket{index, p};
    fit();
  }
  // An index below the current bucket is a slightly out-of-order stamp
  // from another output: its bucket is closed, so it is not used.
  return ClockEvent::kSample;
}

std::optional<double> ClockOffset::offsetUs(std::int64_t device_ns) const {
  if (!initialised_) return std::nullopt;
  const double x = static_cast<double>(device_ns - epoch_device_ns_) * 1e-9;
  return static_cast<double>(epoch_host_us_) - static_cast<double>(epoch_device_ns_) * 1e-3 + envelope(x) -
         options_.fixed_latency_us;
}

std::optional<std::int64_t> ClockOffset::map(std::int64_t device_ns) const {
  if (!initialised_) return std::nullopt;
  const std::int64_t dd = device_ns - epoch_device_ns_;
  const double rel_us = static_cast<double>(dd) * 1e-3 + envelope(static_cast<double>(dd) * 1e-9) -
                        options_.fixed_latency_us;
  return epoch_host_us_ + std::llround(rel_us);
}

}  // namespace vn::driver
