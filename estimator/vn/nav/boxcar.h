// Uniformly weighted moving window over the last `window` samples of a
// Dim-vector (while fewer have arrived, the mean of those).  The running sum
// is recomputed from the buffer once per window so rounding cannot build up.
// vn-sim's IMU filtering (register 85) and the heave filter's sea detection
// use it.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace vn::nav {

template <int Dim>
class Boxcar {
 public:
  using Vec = Eigen::Matrix<double, Dim, 1>;
  // Clears the history; allocates only when the window grows beyond the buffer.
  void configure(int window);
  int window() const { return window_; }
  // True once `window` samples have arrived since the last clear.
  bool full() const { return count_ == window_; }
  Vec add(const Vec& x);
  void clear();

 private:
  int window_ = 1;
  std::vector<Vec> buffer_;
  int next_ = 0, count_ = 0;
  Vec sum_ = Vec::Zero();
};

}  // namespace vn::nav
