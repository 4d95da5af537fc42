#include "vn/sim/ship_scenario.h"

#include <cmath>
#include <vector>

#include "vn/sim/jonswap.h"

namespace vn::sim {
namespace {

constexpr double kDeg = 0.017453292519943295;

struct Sum {
  std::vector<WaveComponent> parts;
  // value, first and second derivative of sum a cos(w t + phi)
  void eval(double t, double& x, double& x1, double& x2) const {
    x = x1 = x2 = 0.0;
    for (const WaveComponent& c : parts) {
      const double arg = c.omega * t + c.phase;
      const double s = std::sin(arg), co = std::cos(arg);
      x += c.amplitude * co;
      x1 -= c.amplitude * c.omega * s;
      x2 -= c.amplitude * c.omega * c.omega * co;
    }
  }
};

// Angle components: the wave components through |H(w)|, rescaled to an rms (rad).
Sum responseSum(const std::vector<WaveComponent>& waves, double rms, double natural_omega,
                double damping) {
  Sum out;
  double power = 0.0;
  for (const WaveComponent& c : waves) {
    double gain = 1.0;
    if (natural_omega > 0.0) {
      const double r = c.omega / natural_omega;
      gain = 1.0 / std::sqrt((1.0 - r * r) * (1.0 - r * r) + (2.0 * damping * r) * (2.0 * damping * r));
    }
    out.parts.push_back({c.amplitude * gain, c.omega, c.phase});
    power += 0.5 * c.amplitude * gain * c.amplitude * gain;
  }
  const double scale = power > 0.0 ? rms / std::sqrt(power) : 0.0;
  for (WaveComponent& c : out.parts) c.amplitude *= scale;
  return out;
}

class ShipMotion final : public Motion {
 public:
  ShipMotion(const ScenarioOptions& so, const ShipOptions& o) : o_(o) {
    const std::uint64_t seed = so.seed * 0x9E3779B97F4A7C15ull;
    heave_.parts = jonswapComponents(o.significant_wave_height, o.peak_period, o.gamma,
                                     o.heave_components, seed + 1);
    const double hs_scale = o.significant_wave_height / 2.0;  // angles scale with the sea state
    roll_ = responseSum(jonswapComponents(1.0, o.peak_period, o.gamma, 40, seed + 2),
                        o.roll_rms_deg * kDeg * hs_scale, 2.0 * 3.141592653589793 / o.roll_period,
                        o.roll_damping);
    pitch_ = responseSum(jonswapComponents(1.0, o.peak_period, o.gamma, 40, seed + 3),
                         o.pitch_rms_deg * kDeg * hs_scale, 0.0, 0.0);
    yaw_ = responseSum(jonswapComponents(1.0, o.peak_period, o.gamma, 12, seed + 4),
                       o.yaw_rms_deg * kDeg * hs_scale, 0.0, 0.0);
    course_ = o.heading_deg * kDeg;
  }

  // The configured height is the mean: start displaced by the initial heave.
  double startOffsetDown() const override { return at(0.0).heave; }

  MotionSample at(double t) const override {
    MotionSample m;
    double z, z1, z2, r, r1, r2, p, p1, p2, y, y1, y2;
    heave_.eval(t, z, z1, z2);
    roll_.eval(t, r, r1, r2);
    pitch_.eval(t, p, p1, p2);
    yaw_.eval(t, y, y1, y2);
    (void)r2; (void)p2; (void)y2;
    m.heave = z;
    m.heave_rate = z1;
    m.velocity_ned = {o_.speed * std::cos(course_), o_.speed * std::sin(course_), z1};
    m.acceleration_ned = {0.0, 0.0, z2};
    attitudeFromEuler(course_ + y, p, r, y1, p1, r1, m.q_nb, m.w_nb_b);
    return m;
  }

 private:
  ShipOptions o_;
  Sum heave_, roll_, pitch_, yaw_;
  double course_ = 0.0;
};

}  // namespace

std::shared_ptr<const Motion> makeShipMotion(const ScenarioOptions& options, const ShipOptions& o) {
  return std::make_shared<ShipMotion>(options, o);
}

}  // namespace vn::sim
