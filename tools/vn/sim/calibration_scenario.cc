#include "vn/sim/calibration_scenario.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "vn/sim/smooth_profile.h"

namespace vn::sim {
namespace {

constexpr double kDeg = 0.017453292519943295;
constexpr double kTwoPi = 6.283185307179586;

// Each Euler angle = a held/moved part + the integral of a tumbling rate, and
// for pitch also an oscillation whose amplitude ramps in and out:
// pitch = base + amp(t) sin(w (t - t_start)).
class CalibrationMotion final : public Motion {
 public:
  CalibrationMotion(const ScenarioOptions& so, const CalibrationOptions& o) {
    std::mt19937_64 rng(so.seed * 0x9E3779B97F4A7C15ull + 0xCA11ull);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double horizon = so.duration + 30.0;
    const double hold = std::max(3.0, o.hold_time);
    const double ramp = 4.0;
    double t = 0.0;
    int block = 0;
    while (t < horizon) {
      // Holds: visit the 14 attitudes at a heading that advances per block.
      const double heading = 37.0 * block + 360.0 * u(rng);
      for (int i = 0; i < 14; ++i) {
        const auto& a = kCalibrationAttitudes[i];
        const double yaw = std::remainder(heading + 51.0 * i, 360.0) * kDeg - yaw_rate_.integral(t);
        const double pitch = a[1] * kDeg;
        const double roll = a[2] * kDeg - roll_rate_.integral(t);
        if (t > 0.0 || i > 0) {
          yaw_.moveTo(t, o.move_time, yaw);
          pitch_.moveTo(t, o.move_time, pitch);
          t = roll_.moveTo(t, o.move_time, roll);
        } else {
          yaw_ = SmoothProfile(yaw);
          pitch_ = SmoothProfile(pitch);
          roll_ = SmoothProfile(roll);
        }
        t += hold;
      }
      // Pitch back to zero, then tumble.
      yaw_.moveTo(t, o.move_time, yaw_.finalValue());
      pitch_.moveTo(t, o.move_time, 0.0);
      t = roll_.moveTo(t, o.move_time, roll_.finalValue());
      const double rate = o.tumble_rate_deg * kDeg;
      const double sign = u(rng) < 0.5 ? -1.0 : 1.0;
      const double start = t;
      yaw_rate_.moveTo(start, ramp, 0.55 * rate * sign);
      roll_rate_.moveTo(start, ramp, rate);
      amplitude_.moveTo(start, ramp, 80.0 * kDeg);
      const double end = start + std::max(2.0 * ramp + 1.0, o.tumble_time);
      yaw_rate_.moveTo(end - ramp, ramp, 0.0);
      roll_rate_.moveTo(end - ramp, ramp, 0.0);
      amplitude_.moveTo(end - ramp, ramp, 0.0);
      oscillation_omega_ = 0.8 * rate;
      oscillation_starts_.push_back(start);
      t = end;
      ++block;
    }
  }

  MotionSample at(double t) const override {
    // The oscillation's phase restarts with each tumbling block (its amplitude is
    // zero outside the blocks, so the restart is seamless).
    const auto next = std::upper_bound(oscillation_starts_.begin(), oscillation_starts_.end(), t);
    const double t0 = next == oscillation_starts_.begin() ? 0.0 : *(next - 1);
    const double w = oscillation_omega_;
    const double osc = std::sin(w * (t - t0)), osc1 = w * std::cos(w * (t - t0));
    const double amp = amplitude_.value(t), amp1 = amplitude_.rate(t);
    const double yaw = yaw_.value(t) + yaw_rate_.integral(t);
    const double yaw1 = yaw_.rate(t) + yaw_rate_.value(t);
    const double pitch = pitch_.value(t) + amp * osc;
    const double pitch1 = pitch_.rate(t) + amp1 * osc + amp * osc1;
    const double roll = roll_.value(t) + roll_rate_.integral(t);
    const double roll1 = roll_.rate(t) + roll_rate_.value(t);
    MotionSample m;
    attitudeFromEuler(yaw, pitch, roll, yaw1, pitch1, roll1, m.q_nb, m.w_nb_b);
    return m;
  }

 private:
  SmoothProfile yaw_, pitch_, roll_, yaw_rate_, roll_rate_, amplitude_;
  double oscillation_omega_ = 0.0;
  std::vector<double> oscillation_starts_;
};

}  // namespace

std::shared_ptr<const Motion> makeCalibrationMotion(const ScenarioOptions& options,
                                                    const CalibrationOptions& o) {
  return std::make_shared<CalibrationMotion>(options, o);
}

}  // namespace vn::sim
