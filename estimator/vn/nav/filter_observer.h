// What a smoother needs to see of the navigator's error-state EKF: every
// covariance prediction with its transition matrix, every measurement update
// with the correction fed back into the nominal state, and every point where
// the chain of predictions and updates is broken (a start, a reset, a
// re-initialisation that sets P directly).  The navigator calls these only
// while an observer is set (Navigator::setFilterObserver); they cost it
// nothing otherwise.
#pragma once

#include "vn/nav/ins_state.h"

namespace vn::nav {

class FilterObserver {
 public:
  virtual ~FilterObserver() = default;
  // What follows is not linked to what came before (P was set, not propagated).
  virtual void onRestart() = 0;
  // P = Phi P Phi^T + Q, ending at device time `time` [s].
  virtual void onPredict(double time, const ErrorMatrix& Phi, const ErrorMatrix& P) = 0;
  // A measurement update at `time`: `dx` was fed back into the nominal state
  // (the error estimate is zero again) and P is the posterior covariance.
  virtual void onUpdate(double time, const ErrorVector& dx, const ErrorMatrix& P) = 0;
};

}  // namespace vn::nav
