#include "vn/nav/boxcar.h"

#include <algorithm>

namespace vn::nav {

template <int Dim>
void Boxcar<Dim>::configure(int window) {
  window_ = std::max(window, 1);
  if (static_cast<int>(buffer_.size()) < window_) buffer_.resize(static_cast<std::size_t>(window_));
  clear();
}

template <int Dim>
void Boxcar<Dim>::clear() {
  next_ = 0;
  count_ = 0;
  sum_.setZero();
}

template <int Dim>
typename Boxcar<Dim>::Vec Boxcar<Dim>::add(const Vec& x) {
  if (window_ <= 1) {
    count_ = 1;  // full(): one sample is the whole window
    return x;
  }
  const auto slot = static_cast<std::size_t>(next_);
  if (count_ == window_) {
    sum_ -= buffer_[slot];
  } else {
    ++count_;
  }
  buffer_[slot] = x;
  sum_ += x;
  if (++next_ == window_) {
    next_ = 0;
    // Once per window: the exact sum, so the running sum never drifts.
    sum_.setZero();
    for (int i = 0; i < count_; ++i) sum_ += buffer_[static_cast<std::size_t>(i)];
  }
  return sum_ / static_cast<double>(count_);
}

template class Boxcar<1>;
template class Boxcar<2>;
template class Boxcar<3>;

}  // namespace vn::nav
