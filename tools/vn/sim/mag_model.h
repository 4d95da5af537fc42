// The magnetometer as installed: the true body field distorted by soft iron S
// and hard iron B, plus white noise,
//
//   M = S m_b + B + n.
//
// The device's user compensation (Magnetometer Compensation, register 23)
// computes X = C (M - B) with C = S^-1, which returns m_b + C n: these C and
// B are what a hard/soft-iron calibration (vn-calib) must recover.  Gauss.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include <yaml-cpp/yaml.h>

#include "vn/protocol/status.h"

namespace vn::sim {

using vn::protocol::Result;
using vn::protocol::Status;

struct MagOptions {
  double noise = 0.0015;  // Gauss rms per axis (datasheet ~1.5 mGauss)
  // A mild installation distortion by default, so the calibration has work;
  // set hard_iron to 0 and soft_iron to identity for a clean installation.
  Eigen::Vector3d hard_iron{0.02, -0.015, 0.01};  // Gauss, B
  Eigen::Matrix3d soft_iron = (Eigen::Matrix3d() << 1.03, 0.02, -0.01,
                                                     0.02, 0.97, 0.015,
                                                     -0.01, 0.015, 1.01).finished();  // S
};

// Reads the `mag` mapping: noise, hard_iron [3], soft_iron [9, row-major].
Result<MagOptions> magOptionsFromYaml(const YAML::Node& node, const std::string& path = "mag");
Status validate(const MagOptions& options);

class MagModel {
 public:
  static Result<MagModel> create(const MagOptions& options, std::uint64_t seed);

  // Uncompensated measurement (Gauss) of the true body field m_b (Gauss).
  Eigen::Vector3d measure(const Eigen::Vector3d& m_b);

  const Eigen::Vector3d& hardIron() const { return options_.hard_iron; }
  const Eigen::Matrix3d& softIron() const { return options_.soft_iron; }
  // C = S^-1: the matrix the device's compensation register needs.
  const Eigen::Matrix3d& compensationMatrix() const { return compensation_; }

 private:
  MagModel(const MagOptions& options, std::uint64_t seed);
  MagOptions options_;
  Eigen::Matrix3d compensation_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace vn::sim
