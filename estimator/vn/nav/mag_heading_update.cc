#include "vn/nav/mag_heading_update.h"

#include <cmath>

#include "vn/nav/rotations.h"

namespace vn::nav {

bool magHeadingMeasurement(const InsState& s, const Eigen::Vector3d& mag_b, const Eigen::Vector3d& ref,
                           double sigma, Measurement<1>& out) {
  const Eigen::Vector3d m_n = s.q_nb * mag_b;
  const double h2 = ref.x() * ref.x() + ref.y() * ref.y();
  if (!(h2 > 1e-12) || !(m_n.head<2>().squaredNorm() > 1e-12)) return false;
  out = Measurement<1>{};
  out.dz(0) = wrapPi(std::atan2(m_n.y(), m_n.x()) - std::atan2(ref.y(), ref.x()));
  // m_hat = (I - [phi x]) m = m + m x phi; d(azimuth) of that.
  out.H(0, ekf::kAtt + 0) = ref.x() * ref.z() / h2;
  out.H(0, ekf::kAtt + 1) = ref.y() * ref.z() / h2;
  out.H(0, ekf::kAtt + 2) = -1.0;
  out.R(0, 0) = sigma * sigma;
  return true;
}

}  // namespace vn::nav
