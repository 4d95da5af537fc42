// PLACEHOLDER until the INS/AHRS implementation lands: never reports a
// solution.  Exists only so that users of navigator.h build.
#include "vn/nav/navigator.h"

namespace vn::nav {
namespace {
class PlaceholderNavigator final : public Navigator {
 public:
  bool addImu(const ImuSample& imu) override {
    solution_.time = imu.time;
    return true;
  }
  bool addGnss(const GnssSample&) override { return true; }
  void setKnownMagneticDisturbance(bool) override {}
  void setKnownAccelerationDisturbance(bool) override {}
  void reset() override { solution_ = NavSolution{}; }
  const NavSolution& solution() const override { return solution_; }

 private:
  NavSolution solution_;
};
}  // namespace

Result<NavigatorOptions> navigatorOptionsFromYaml(const YAML::Node&) { return NavigatorOptions{}; }

Result<std::unique_ptr<Navigator>> Navigator::create(const NavigatorOptions&, const MagneticModel*) {
  return std::unique_ptr<Navigator>(new PlaceholderNavigator());
}
}  // namespace vn::nav
