#include "vn/sim/increment_accumulator.h"

#include "vn/nav/rotations.h"

namespace vn::sim {

void IncrementAccumulator::add(const Eigen::Vector3d& delta_theta, const Eigen::Vector3d& delta_v,
                               double dt) {
  // The new step's velocity increment is in the body frame at its own start,
  // which is where the accumulated rotation has got to.
  delta_v_ += rotation_ * delta_v;
  rotation_ = (rotation_ * vn::nav::quaternionFromRotationVector(delta_theta)).normalized();
  dt_ += dt;
  ++count_;
}

ImuIncrement IncrementAccumulator::total() const {
  ImuIncrement out;
  out.delta_theta = vn::nav::rotationVectorFromQuaternion(rotation_);
  out.delta_v = delta_v_;
  out.dt = dt_;
  return out;
}

void IncrementAccumulator::reset() { *this = IncrementAccumulator{}; }

}  // namespace vn::sim
