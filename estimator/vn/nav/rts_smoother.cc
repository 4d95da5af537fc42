#include "vn/nav/rts_smoother.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"

namespace vn::nav {

RtsSmoother::RtsSmoother(const RtsSmootherOptions& options) : options_(options) {}

void RtsSmoother::newEpoch(double time, bool chain_start, const ErrorVector& dx, const ErrorMatrix& P_prior,
                           const ErrorMatrix& P_post) {
  chain_open_ = true;
  predicted_since_ = false;
  epoch_time_ = time;
  if (!smoothed_) {
    records_.push_back(Record{dx, phi_acc_, P_prior, P_post});
    times_.push_back(time);
    prior_traces_.push_back(P_prior.trace());
    chain_start_.push_back(chain_start);
    recorded_bytes_ = std::max(recorded_bytes_, records_.size() * sizeof(Record) +
                                                    times_.capacity() * 2 * sizeof(double) + chain_start_.capacity() / 8);
    phi_acc_.setIdentity();
  } else {
    // Following: the same event sequence must meet the same epochs.
    // Following: the same inputs give the same epochs, bit for bit (the trace
    // of P tells runs on other inputs apart even where the times agree).
    if (cursor_ >= times_.size() || times_[cursor_] != time || chain_start_[cursor_] != chain_start ||
        prior_traces_[cursor_] != P_prior.trace()) {
      diverged_ = true;
    }
  }
  ++cursor_;
}

void RtsSmoother::mergeIntoEpoch(const ErrorVector& dx, const ErrorMatrix& P_post) {
  if (smoothed_ || records_.empty()) return;
  records_.back().dx += dx;  // first order: the corrections of one epoch add
  records_.back().P_post = P_post;
}

void RtsSmoother::onRestart() {
  chain_open_ = false;
  predicted_since_ = false;
}

void RtsSmoother::onPredict(double time, const ErrorMatrix& Phi, const ErrorMatrix& P) {
  if (!chain_open_) {
    // A chain starts at its first prediction: P before it was set, not propagated.
    P_current_ = P;
    newEpoch(time, true, ErrorVector::Zero(), P, P);
    return;
  }
  if (!smoothed_) phi_acc_ = Phi * phi_acc_;
  P_current_ = P;
  predicted_since_ = true;
  if (time - epoch_time_ >= options_.max_epoch_interval) newEpoch(time, false, ErrorVector::Zero(), P, P);
}

void RtsSmoother::onUpdate(double time, const ErrorVector& dx, const ErrorMatrix& P) {
  if (!chain_open_) return;  // no prediction yet in this chain: nothing to link it to
  if (!predicted_since_) {
    mergeIntoEpoch(dx, P);
  } else {
    newEpoch(time, false, dx, P_current_, P);
  }
  P_current_ = P;
}

Status RtsSmoother::smooth() {
  if (smoothed_) return Status::Error("RtsSmoother::smooth: called twice; one smoother smooths one forward run");
  const std::size_t n = records_.size();
  smoothed_epochs_.assign(n, Smoothed{});
  ErrorMatrix Ps_next;  // smoothed covariance of epoch k + 1
  for (std::size_t idx = n; idx-- > 0;) {
    Smoothed& out = smoothed_epochs_[idx];
    const Record& r = records_[idx];
    const bool chain_end = idx + 1 == n || chain_start_[idx + 1];
    ErrorMatrix Ps;
    if (chain_end) {
      out.e_post.setZero();  // the forward filter's estimate is the smoothed one at the end
      Ps = r.P_post;
    } else {
      const Record& next = records_[idx + 1];
      // Jacobi scaling: the variances span 1e-16 (gyro bias) to 1e4 (position).
      const ErrorVector d = next.P_prior.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
      const ErrorMatrix M = d.asDiagonal() * next.P_prior * d.asDiagonal();
      const Eigen::LDLT<ErrorMatrix> ldlt(M);
      if (ldlt.info() != Eigen::Success || !(ldlt.isPositive())) {
        return Status::Error("RtsSmoother::smooth: prior covariance at t = " + std::to_string(times_[idx + 1]) +
                             " s is not positive definite; expected the navigator's P");
      }
      // C^T = P-^-1 Phi P+  (P- = D^-1 M D^-1, so P-^-1 = D M^-1 D).
      const ErrorMatrix PhiP = next.Phi * r.P_post;
      const ErrorMatrix Ct = d.asDiagonal() * ldlt.solve(d.asDiagonal() * PhiP);
      const ErrorMatrix C = Ct.transpose();
      out.e_post = C * smoothed_epochs_[idx + 1].e_prior;
      Ps = r.P_post + C * (Ps_next - next.P_prior) * Ct;
      Ps = 0.5 * (Ps + Ps.transpose()).eval();
    }
    out.e_prior = out.e_post + r.dx;
    out.variance = Ps.diagonal().cwiseMax(0.0);
    out.att_ne = Ps(ekf::kAtt, ekf::kAtt + 1);
    if (!out.e_post.allFinite()) {
      return Status::Error("RtsSmoother::smooth: non-finite smoothed error at t = " + std::to_string(times_[idx]) +
                           " s");
    }
    Ps_next = Ps;
  }
  std::deque<Record>().swap(records_);
  smoothed_ = true;
  chain_open_ = false;
  predicted_since_ = false;
  cursor_ = 0;
  return Status::Ok();
}

bool RtsSmoother::correct(NavSolution& s) const {
  if (!smoothed_ || diverged_ || !chain_open_ || cursor_ == 0 || !s.valid || s.ahrs) return false;
  const std::size_t k = cursor_ - 1;
  const Smoothed& a = smoothed_epochs_[k];
  if (cursor_ < times_.size() && !chain_start_[cursor_]) {
    const Smoothed& b = smoothed_epochs_[cursor_];
    const double span = times_[cursor_] - times_[k];
    const double u = span > 0.0 ? std::clamp((s.time - times_[k]) / span, 0.0, 1.0) : 0.0;
    const ErrorVector e = (1.0 - u) * a.e_post + u * b.e_prior;
    const ErrorVector var = (1.0 - u) * a.variance + u * b.variance;
    applyErrorCorrection(e, var, (1.0 - u) * a.att_ne + u * b.att_ne, s);
  } else {
    applyErrorCorrection(a.e_post, a.variance, a.att_ne, s);
  }
  return true;
}

void applyErrorCorrection(const ErrorVector& dx, const ErrorVector& variance, double att_ne, NavSolution& s) {
  using namespace ekf;
  const double rm = meridianRadius(s.latitude) + s.height;
  const double rn = (primeVerticalRadius(s.latitude) + s.height) * std::cos(s.latitude);
  s.latitude -= dx(kPos) / rm;
  s.longitude -= dx(kPos + 1) / rn;
  s.height += dx(kPos + 2);
  s.velocity_ned -= dx.segment<3>(kVel);
  s.q_nb = (quaternionFromRotationVector(dx.segment<3>(kAtt)) * s.q_nb).normalized();
  s.gyro_bias += dx.segment<3>(kGyroBias);
  s.accel_bias += dx.segment<3>(kAccelBias);
  s.baro_bias += dx(kBaroBias);
  // The readings corrected with the smoothed biases (the scale terms are left: second order).
  s.angular_rate -= dx.segment<3>(kGyroBias);
  s.accel_body -= dx.segment<3>(kAccelBias);
  const Eigen::Vector3d gravity = s.linear_accel_ned - s.accel_ned;
  s.C_bn = s.q_nb.toRotationMatrix().transpose();
  s.ypr = yprFromDcm(s.C_bn);
  s.position_ecef = ecefFromLla(Eigen::Vector3d(s.latitude, s.longitude, s.height));
  s.velocity_body = s.C_bn * s.velocity_ned;
  s.velocity_ecef = rotationNedToEcef(s.latitude, s.longitude) * s.velocity_ned;
  s.accel_ned = s.q_nb * s.accel_body;
  s.linear_accel_ned = s.accel_ned + gravity;
  s.linear_accel_body = s.C_bn * s.linear_accel_ned;
  s.position_sigma = variance.segment<3>(kPos).cwiseSqrt();
  s.velocity_sigma = variance.segment<3>(kVel).cwiseSqrt();
  // As the navigator: tilt about the body's forward / right directions (level approximation).
  const double yaw = s.ypr.x(), c = std::cos(yaw), sn = std::sin(yaw);
  Eigen::Matrix2d Pnh;
  Pnh << variance(kAtt), att_ne, att_ne, variance(kAtt + 1);
  const Eigen::Vector2d fwd(c, sn), right(-sn, c);
  s.attitude_sigma = Eigen::Vector3d(std::sqrt(variance(kAtt + 2)), std::sqrt(std::max(0.0, right.dot(Pnh * right))),
                                     std::sqrt(std::max(0.0, fwd.dot(Pnh * fwd))));
}

}  // namespace vn::nav
