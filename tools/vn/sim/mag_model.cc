#include "vn/sim/mag_model.h"

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "vn/sim/yaml_options.h"

namespace vn::sim {

Result<MagOptions> magOptionsFromYaml(const YAML::Node& node, const std::string& path) {
  MagOptions o;
  if (Status s = yaml::checkKeys(node, path, {"noise", "hard_iron", "soft_iron"}); !s.ok()) return s;
  if (Status s = yaml::readNumber(node, path, "noise", o.noise, 0.0,
                                  std::numeric_limits<double>::infinity());
      !s.ok())
    return s;
  if (Status s = yaml::readVector3(node, path, "hard_iron", o.hard_iron); !s.ok()) return s;
  if (Status s = yaml::readMatrix3(node, path, "soft_iron", o.soft_iron); !s.ok()) return s;
  if (Status s = validate(o); !s.ok()) return Status::Error(path + "." + s.message());
  return o;
}

Status validate(const MagOptions& o) {
  if (!(o.noise >= 0.0)) return Status::Error("noise: must be >= 0 Gauss");
  if (!o.hard_iron.allFinite()) return Status::Error("hard_iron: must be finite (Gauss)");
  // A soft-iron matrix far from identity or near singular is not a
  // magnetometer installation; C = S^-1 would amplify the noise without bound.
  const double det = o.soft_iron.determinant();
  if (!o.soft_iron.allFinite() || !(det > 0.1)) {
    return Status::Error("soft_iron: must be invertible with a positive determinant > 0.1 "
                         "(a near-identity distortion)");
  }
  return Status::Ok();
}

Result<MagModel> MagModel::create(const MagOptions& options, std::uint64_t seed) {
  if (Status s = validate(options); !s.ok()) return Status::Error("mag." + s.message());
  return MagModel(options, seed);
}

MagModel::MagModel(const MagOptions& options, std::uint64_t seed)
    : options_(options), compensation_(options.soft_iron.inverse()) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    0x3A6u};
  rng_.seed(seq);
}

Eigen::Vector3d MagModel::measure(const Eigen::Vector3d& m_b) {
  const Eigen::Vector3d noise(normal_(rng_), normal_(rng_), normal_(rng_));
  return options_.soft_iron * m_b + options_.hard_iron + options_.noise * noise;
}

}  // namespace vn::sim
