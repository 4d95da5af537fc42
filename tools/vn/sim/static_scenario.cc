#include "vn/sim/static_scenario.h"

namespace vn::sim {
namespace {

constexpr double kDeg = 0.017453292519943295;

class StaticMotion final : public Motion {
 public:
  explicit StaticMotion(const StaticOptions& o) {
    attitudeFromEuler(o.heading_deg * kDeg, o.pitch_deg * kDeg, o.roll_deg * kDeg, 0.0, 0.0, 0.0,
                      sample_.q_nb, sample_.w_nb_b);
  }
  MotionSample at(double) const override { return sample_; }

 private:
  MotionSample sample_;
};

}  // namespace

std::shared_ptr<const Motion> makeStaticMotion(const ScenarioOptions&, const StaticOptions& o) {
  return std::make_shared<StaticMotion>(o);
}

}  // namespace vn::sim
