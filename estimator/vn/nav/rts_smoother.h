// Rauch-Tung-Striebel (forward-backward) smoothing of the navigator's
// closed-loop error-state EKF, for offline processing.
//
// Forward run: the smoother observes the navigator (FilterObserver) and keeps,
// per epoch only, the prior and posterior covariance, the correction dx fed
// back there and the transition Phi accumulated since the previous epoch.  An
// epoch is a measurement update (updates without a prediction between them
// are one epoch), and a prediction when max_epoch_interval has passed without
// one, so GNSS outages are cut into short spans too.  Nothing is kept per IMU
// sample.
//
// Backward pass (smooth()): the error relative to the forward posterior at
// epoch k, with the forward estimate zero after feedback,
//   e_k = C_k (e_{k+1} + dx_{k+1}),   C_k = P_k+ Phi_k^T (P_{k+1}-)^-1,
//   P_k^s = P_k+ + C_k (P_{k+1}^s - P_{k+1}-) C_k^T,
// starting from e = 0, P^s = P+ at the last epoch of each chain (a restart
// of the filter ends one chain and starts another).
//
// Output: the forward run is repeated on the same inputs (the navigator is
// deterministic) with the smoother observing again; it follows the epochs and
// correct() moves each solution by the smoothed error, linearly interpolated
// in time between the posterior side of the epoch before and the prior side
// of the epoch after (the forward trajectory is continuous there).  Solutions
// without the INS (alignment, AHRS) are left as they are.
//
//   RtsSmoother smoother;  nav->setFilterObserver(&smoother);  ... forward run ...
//   smoother.smooth();     nav2->setFilterObserver(&smoother); ... same inputs:
//   NavSolution s = nav2->solution();  smoother.correct(s);
#pragma once

#include <cstddef>
#include <deque>
#include <vector>

#include "vn/nav/filter_observer.h"
#include "vn/nav/nav_types.h"
#include "vn/nav/status.h"

namespace vn::nav {

struct RtsSmootherOptions {
  // s: longest span between two stored epochs without a measurement.  The
  // correction is interpolated linearly inside a span; 0.2 s (the 5 Hz GNSS
  // interval) keeps that within millimetres in a 30 s outage.  One epoch
  // keeps 3 25 x 25 matrices (15 kB).
  double max_epoch_interval = 0.2;
};

class RtsSmoother final : public FilterObserver {
 public:
  explicit RtsSmoother(const RtsSmootherOptions& options = {});

  // FilterObserver: records the epochs (before smooth()) or follows them
  // (after: the repeated forward run).
  void onRestart() override;
  void onPredict(double time, const ErrorMatrix& Phi, const ErrorMatrix& P) override;
  void onUpdate(double time, const ErrorVector& dx, const ErrorMatrix& P) override;

  // The backward pass; frees the recorded matrices and makes the smoother
  // follow the next run.  Errors: called twice, a covariance that is not
  // positive definite (the epoch's time in the message).
  Status smooth();

  // In the repeated run, after each IMU sample: applies the smoothed
  // correction for solution.time.  False (solution unchanged) before
  // smooth(), for a solution without the INS, or once the run diverged.
  bool correct(NavSolution& solution) const;

  // The repeated run did not meet the recorded epochs (other inputs or options).
  bool diverged() const { return diverged_; }
  std::size_t epochs() const { return times_.size(); }
  // Bytes the forward run's records took at their largest (freed by smooth()).
  std::size_t recordedBytes() const { return recorded_bytes_; }

 private:
  struct Record {
    ErrorVector dx;
    ErrorMatrix Phi, P_prior, P_post;
  };
  struct Smoothed {
    ErrorVector e_post;   // smoothed error relative to the forward posterior nominal state
    ErrorVector e_prior;  // ... relative to the prior (before this epoch's correction)
    ErrorVector variance; // diagonal of the smoothed covariance
    double att_ne = 0.0;  // its north-east attitude covariance (for the tilt sigmas)
  };

  // An epoch opens: recording stores it, following checks it is the recorded one.
  void newEpoch(double time, bool chain_start, const ErrorVector& dx, const ErrorMatrix& P_prior,
                const ErrorMatrix& P_post);
  void mergeIntoEpoch(const ErrorVector& dx, const ErrorMatrix& P_post);

  RtsSmootherOptions options_;
  bool smoothed_ = false;
  // Epoch bookkeeping (both phases).
  bool chain_open_ = false;      // an epoch of the current chain exists
  bool predicted_since_ = false; // a prediction since the newest epoch
  double epoch_time_ = 0.0;      // the newest epoch's time
  std::size_t cursor_ = 0;       // epochs passed so far
  bool diverged_ = false;
  // Recording.
  ErrorMatrix phi_acc_ = ErrorMatrix::Identity();
  ErrorMatrix P_current_ = ErrorMatrix::Identity();
  std::deque<Record> records_;  // no reallocation copies, no doubling of the largest block
  std::size_t recorded_bytes_ = 0;
  // Both: per epoch.
  std::vector<double> times_;
  std::vector<bool> chain_start_;
  std::vector<double> prior_traces_;
  std::vector<Smoothed> smoothed_epochs_;
};

// Moves a solution by the error estimate dx (the navigator's feedback: the
// same conventions, ins_state.h) and recomputes what derives from it; the
// sigmas come from `variance` / `att_ne` (diagonal and north-east attitude
// covariance).
void applyErrorCorrection(const ErrorVector& dx, const ErrorVector& variance, double att_ne, NavSolution& s);

}  // namespace vn::nav
