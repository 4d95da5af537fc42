#include "vn/sim/flight_scenario.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "vn/sim/smooth_profile.h"

namespace vn::sim {
namespace {

constexpr double kDeg = 0.017453292519943295;
constexpr double kG = 9.80665;  // the turn relation uses standard gravity; the exact g does not matter

class FlightMotion final : public Motion {
 public:
  FlightMotion(const ScenarioOptions& so, const FlightOptions& o) {
    std::mt19937_64 rng(so.seed * 0x9E3779B97F4A7C15ull + 0xF1Full);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto uniform = [&](double a, double b) { return a + (b - a) * u(rng); };
    heading0_ = o.heading_deg * kDeg;
    const double horizon = so.duration + 30.0;
    const double climb = o.climb_angle_deg * kDeg;
    const double descent = -o.descent_angle_deg * kDeg;
    const double v = o.cruise_speed;

    // Take-off roll: 0 -> rotation speed at ~2 m/s^2 mean.
    double t = speed_.moveTo(5.0, o.rotation_speed, o.rotation_speed);
    // Rotate (angle of attack), lift off into the climb and accelerate to cruise.
    alpha_.moveTo(t - 2.0, 3.0, o.angle_of_attack_deg * kDeg);
    speed_.moveTo(t, 20.0, v);
    t = path_.moveTo(t, 6.0, climb);
    // Height gained while the path angle ramps is half the ramp time at full angle.
    double height = 0.0;  // above the start, a plan only (the generator integrates the truth)
    auto climbTo = [&](double target) {
      const double gamma = target > height ? climb : descent;
      const double ramp = 6.0;
      const double hold = std::max(0.0, std::abs(target - height) / (v * std::sin(std::abs(gamma))) - ramp);
      if (path_.finalValue() != gamma) t = path_.moveTo(t, ramp, gamma);
      t += hold;
      t = path_.moveTo(t, ramp, 0.0);
      height = target;
    };
    height = 3.0 * v * std::sin(climb) * 0.5;  // during the first ramp, roughly
    climbTo(o.cruise_height);
    t = std::max(t, speed_.endTime());

    bool turn_left = u(rng) < 0.5;
    while (t < horizon) {
      const double pick = u(rng);
      if (pick < 0.5) {
        turn_left = (u(rng) < 0.7) ? !turn_left : turn_left;
        const double bank = uniform(15.0, o.max_bank_deg) * kDeg;
        const double rate = kG * std::tan(bank) / v;
        const double angle = uniform(45.0, 270.0) * kDeg;
        const double ramp = std::min(4.0, angle / rate);
        const double hold = std::max(0.0, angle / rate - ramp);
        t = yaw_rate_.moveTo(t, ramp, turn_left ? -rate : rate);
        t = yaw_rate_.moveTo(t + hold, ramp, 0.0);
      } else if (pick < 0.75) {
        t += uniform(15.0, 60.0);  // cruise
      } else {
        // Descend a few hundred metres (never below 300 m above the start), or climb back.
        const double target = height > 0.6 * o.cruise_height
                                  ? std::max(300.0, height - uniform(200.0, 500.0))
                                  : o.cruise_height;
        climbTo(target);
      }
    }
  }

  MotionSample at(double t) const override {
    const double s = speed_.value(t), s1 = speed_.rate(t);
    const double r = yaw_rate_.value(t), r1 = yaw_rate_.rate(t);
    const double psi = heading0_ + yaw_rate_.integral(t);
    const double g = path_.value(t), g1 = path_.rate(t);
    const double cp = std::cos(psi), sp = std::sin(psi), cg = std::cos(g), sg = std::sin(g);
    MotionSample m;
    const Eigen::Vector3d dir(cp * cg, sp * cg, -sg);
    m.velocity_ned = s * dir;
    m.acceleration_ned = s1 * dir + s * (r * Eigen::Vector3d(-sp * cg, cp * cg, 0.0) +
                                         g1 * Eigen::Vector3d(-cp * sg, -sp * sg, -cg));
    // Coordinated turn: the lift tilts so the lateral acceleration V r is
    // produced with no sideslip, tan(bank) = V r / g.
    const double x = s * r / kG;
    const double bank = std::atan(x);
    const double bank1 = (s1 * r + s * r1) / kG / (1.0 + x * x);
    const double pitch = g + alpha_.value(t);
    const double pitch1 = g1 + alpha_.rate(t);
    attitudeFromEuler(psi, pitch, bank, r, pitch1, bank1, m.q_nb, m.w_nb_b);
    return m;
  }

 private:
  SmoothProfile speed_, yaw_rate_, path_, alpha_;
  double heading0_ = 0.0;
};

}  // namespace

std::shared_ptr<const Motion> makeFlightMotion(const ScenarioOptions& options, const FlightOptions& o) {
  return std::make_shared<FlightMotion>(options, o);
}

}  // namespace vn::sim
