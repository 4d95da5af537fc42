#include "vn/sim/drive_scenario.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "vn/sim/smooth_profile.h"

namespace vn::sim {
namespace {

constexpr double kDeg = 0.017453292519943295;
constexpr double kPi = 3.141592653589793;

// A small vibration term: amplitude * sin(w t + phase).
struct Vibration {
  double amplitude, omega, phase;
  double value(double t) const { return amplitude * std::sin(omega * t + phase); }
  double rate(double t) const { return amplitude * omega * std::cos(omega * t + phase); }
  double accel(double t) const { return -amplitude * omega * omega * std::sin(omega * t + phase); }
};

class DriveMotion final : public Motion {
 public:
  DriveMotion(const ScenarioOptions& so, const DriveOptions& o) : o_(o) {
    std::mt19937_64 rng(so.seed * 0x9E3779B97F4A7C15ull + 0xD21Eull);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto uniform = [&](double a, double b) { return a + (b - a) * u(rng); };
    const double a_max = o.max_acceleration;
    const double horizon = so.duration + 30.0;

    double t = 3.0;  // parked for a moment first
    double speed = 0.0;
    auto changeSpeed = [&](double target) {
      // Cycloidal: peak acceleration = 2 |dv| / T.
      const double duration = std::max(2.0, 2.0 * std::abs(target - speed) / uniform(0.6 * a_max, a_max));
      t = speed_.moveTo(t, duration, target);
      speed = target;
    };
    bool turn_left = u(rng) < 0.5;
    while (t < horizon) {
      if (speed < 3.0) {
        changeSpeed(uniform(8.0, o.max_speed));
        continue;
      }
      const double pick = u(rng);
      if (pick < 0.25) {
        changeSpeed(uniform(5.0, o.max_speed));
      } else if (pick < 0.40) {
        t += uniform(4.0, 15.0);  // cruise
      } else if (pick < 0.75) {
        // A turn at constant speed; alternate mostly, sometimes repeat a side.
        turn_left = (u(rng) < 0.75) ? !turn_left : turn_left;
        const double lateral = uniform(1.0, o.max_lateral_accel);
        const double rate = std::min(lateral / speed, o.max_yaw_rate_deg * kDeg);
        const double angle = uniform(30.0, 180.0) * kDeg;
        double ramp = std::min(uniform(1.5, 3.0), angle / rate);
        const double hold = std::max(0.0, angle / rate - ramp);
        const double signed_rate = turn_left ? -rate : rate;  // yaw positive = to the right
        t = yaw_rate_.moveTo(t, ramp, signed_rate);
        t = yaw_rate_.moveTo(t + hold, ramp, 0.0);
      } else if (pick < 0.87) {
        // A hill: up or down, then level again.
        const double grade = uniform(1.0, o.max_grade_deg) * kDeg * (u(rng) < 0.5 ? -1.0 : 1.0);
        t = grade_.moveTo(t, uniform(3.0, 6.0), grade);
        t = grade_.moveTo(t + uniform(4.0, 15.0), uniform(3.0, 6.0), 0.0);
      } else {
        changeSpeed(0.0);
        t += uniform(3.0, 15.0);  // stopped
      }
    }
    heading0_ = o.heading_deg * kDeg;
    const double vib = o.vibration_scale / o.max_speed;  // per m/s of speed
    roll_vib_ = {0.05 * kDeg * vib, 2.0 * kPi * 11.0, uniform(0.0, 2.0 * kPi)};
    pitch_vib_ = {0.05 * kDeg * vib, 2.0 * kPi * 14.0, uniform(0.0, 2.0 * kPi)};
    vertical_vib_ = {1e-4 * vib, 2.0 * kPi * 17.0, uniform(0.0, 2.0 * kPi)};
  }

  MotionSample at(double t) const override {
    const double s = speed_.value(t), s1 = speed_.rate(t), s2 = speed_.acceleration(t);
    const double r = yaw_rate_.value(t), r1 = yaw_rate_.rate(t);
    const double psi = heading0_ + yaw_rate_.integral(t);
    const double th = grade_.value(t), th1 = grade_.rate(t);
    const double cp = std::cos(psi), sp = std::sin(psi), ct = std::cos(th), st = std::sin(th);

    MotionSample m;
    const Eigen::Vector3d dir(cp * ct, sp * ct, -st);
    const Eigen::Vector3d ddir_dpsi(-sp * ct, cp * ct, 0.0);
    const Eigen::Vector3d ddir_dth(-cp * st, -sp * st, -ct);
    // Vibration grows with speed: amplitude (per m/s) * s.
    const double zv = vertical_vib_.value(t), zv1 = vertical_vib_.rate(t), zv2 = vertical_vib_.accel(t);
    m.velocity_ned = s * dir + Eigen::Vector3d(0.0, 0.0, s * zv1);
    m.acceleration_ned = s1 * dir + s * (r * ddir_dpsi + th1 * ddir_dth) +
                         Eigen::Vector3d(0.0, 0.0, s1 * zv1 + s * zv2);
    (void)zv;

    const double k_roll = o_.roll_per_lateral_accel_deg * kDeg;
    const double k_pitch = o_.pitch_per_accel_deg * kDeg;
    const double roll = -k_roll * s * r + s * roll_vib_.value(t);
    const double roll1 = -k_roll * (s1 * r + s * r1) + s1 * roll_vib_.value(t) + s * roll_vib_.rate(t);
    const double pitch = th + k_pitch * s1 + s * pitch_vib_.value(t);
    const double pitch1 = th1 + k_pitch * s2 + s1 * pitch_vib_.value(t) + s * pitch_vib_.rate(t);
    attitudeFromEuler(psi, pitch, roll, r, pitch1, roll1, m.q_nb, m.w_nb_b);
    return m;
  }

 private:
  DriveOptions o_;
  SmoothProfile speed_, yaw_rate_, grade_;
  double heading0_ = 0.0;
  Vibration roll_vib_{}, pitch_vib_{}, vertical_vib_{};
};

}  // namespace

std::shared_ptr<const Motion> makeDriveMotion(const ScenarioOptions& options, const DriveOptions& o) {
  return std::make_shared<DriveMotion>(options, o);
}

}  // namespace vn::sim
