#include "vn/calib/mag_online.h"

#include <limits>

namespace vn::calib {

Result<MagOnlineCalibrator> MagOnlineCalibrator::create(const MagOnlineOptions& options) {
  if (!(options.calibration.reference_norm > 0.0)) {
    return Status::Error("online magnetometer calibration: reference_norm must be the local field strength > 0");
  }
  if (options.samples_per_cell < 1 || options.update_every < 1) {
    return Status::Error("online magnetometer calibration: samples_per_cell and update_every must be >= 1");
  }
  if (!(options.convergence > 0.0 && options.convergence <= 1.0)) {
    return Status::Error("online magnetometer calibration: convergence " + std::to_string(options.convergence) +
                         " must be in (0, 1]");
  }
  return MagOnlineCalibrator(options);
}

MagOnlineCalibrator::MagOnlineCalibrator(const MagOnlineOptions& options)
    : options_(options), grid_(options.calibration.coverage) {
  const auto cells = static_cast<std::size_t>(grid_.cells());
  store_.resize(cells * static_cast<std::size_t>(options_.samples_per_cell));
  fill_.assign(cells, 0);
  next_.assign(cells, 0);
  scratch_.reserve(store_.size());
  min_.setConstant(std::numeric_limits<double>::infinity());
  max_.setConstant(-std::numeric_limits<double>::infinity());
}

Eigen::Vector3d MagOnlineCalibrator::direction(const Eigen::Vector3d& m) const {
  if (estimate_) return estimate_->result.C * (m - estimate_->result.B);
  // Before a fit: about the centre of the range seen so far (the hard iron to first order).
  return m - 0.5 * (min_ + max_);
}

bool MagOnlineCalibrator::add(const Eigen::Vector3d& m) {
  if (!m.allFinite()) return false;
  ++seen_;
  min_ = min_.cwiseMin(m);
  max_ = max_.cwiseMax(m);
  const int cell = grid_.cellOf(direction(m));
  if (cell >= 0) {
    const auto c = static_cast<std::size_t>(cell);
    const auto per = static_cast<std::size_t>(options_.samples_per_cell);
    store_[c * per + static_cast<std::size_t>(next_[c])] = m;
    next_[c] = (next_[c] + 1) % options_.samples_per_cell;
    if (fill_[c] < options_.samples_per_cell) {
      ++fill_[c];
      ++held_count_;
    }
  }
  if (++since_update_ < options_.update_every) return false;
  since_update_ = 0;
  if (static_cast<int>(held_count_) < options_.calibration.min_samples) return false;
  refit();
  return true;
}

void MagOnlineCalibrator::refit() {
  scratch_.clear();
  const auto per = static_cast<std::size_t>(options_.samples_per_cell);
  for (std::size_t c = 0; c < fill_.size(); ++c) {
    for (int k = 0; k < fill_[c]; ++k) scratch_.push_back(store_[c * per + static_cast<std::size_t>(k)]);
  }
  // The held samples are grouped by sphere cell, not in time order: block
  // means of consecutive samples (the pre-averaging) would mix passes.
  MagCalibrationOptions calibration = options_.calibration;
  calibration.samples_per_block = 1;
  auto fit = calibrateMagnetometer(scratch_, calibration);
  if (!fit) return;  // only for unusable input, which add() keeps out
  ++updates_;
  if (estimate_ && fit->result.verdict != Verdict::kReject) {
    const double a = options_.convergence;
    MagCalibration blended = *fit;
    blended.result.C = estimate_->result.C + a * (fit->result.C - estimate_->result.C);
    blended.result.B = estimate_->result.B + a * (fit->result.B - estimate_->result.B);
    const NormResiduals after = normResiduals(scratch_, blended.result.C, blended.result.B,
                                              options_.calibration.reference_norm);
    blended.result.residual_rms_after = after.rms;
    blended.result.residual_max_after = after.max;
    blended.residual_percent_after = 100.0 * after.rms / options_.calibration.reference_norm;
    blended.result.coverage = sphereCoverage(scratch_, blended.result.C, blended.result.B,
                                             options_.calibration.coverage);
    estimate_ = std::move(blended);
  } else if (!estimate_ || estimate_->result.verdict == Verdict::kReject) {
    // Nothing good to blend with: the fit itself (a rejected one is still
    // shown, with its reason, until a better one comes).
    estimate_ = std::move(*fit);
  }
}

double MagOnlineCalibrator::coverage() const {
  CoverageGrid grid(options_.calibration.coverage);
  const auto per = static_cast<std::size_t>(options_.samples_per_cell);
  for (std::size_t c = 0; c < fill_.size(); ++c) {
    for (int k = 0; k < fill_[c]; ++k) grid.add(direction(store_[c * per + static_cast<std::size_t>(k)]));
  }
  return grid.coverage();
}

}  // namespace vn::calib
