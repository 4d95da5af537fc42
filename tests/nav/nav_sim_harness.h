// Runs vn-sim's physics in-process and feeds a Navigator, scoring the
// solution against the simulation's truth (which the navigator never sees).
#pragma once
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vn/nav/gnss_update.h"
#include "vn/nav/navigator.h"
#include "vn/nav/rotations.h"
#include "vn/nav/wmm.h"
#include "vn/sim/physics.h"
#include "vn/sim/gnss_sample.h"

namespace vn::nav::testing {

inline constexpr double kDeg = std::numbers::pi / 180.0;

struct HarnessOptions {
  int imu_decimation = 1;      // 4: 200 Hz increments formed from the 800 Hz ones
  bool gnss_velocity = true;   // false: positions only
  bool use_mag = true;
  bool use_baro = true;
  double score_after = 60.0;   // s
  double nees_interval = 0.1;  // s between consistency samples
  double start_after = 0.0;    // s: the navigator sees nothing before (a start while moving)
};

// One scored epoch.
struct Epoch {
  double time = 0.0;
  Eigen::Vector3d pos_err = Eigen::Vector3d::Zero();  // m NED, estimate - truth
  Eigen::Vector3d vel_err = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d att_err = Eigen::Vector3d::Zero();  // rad: yaw, pitch, roll differences
  double nees_pos = 0.0, nees_vel = 0.0, nees_att = 0.0;
  InsMode mode = InsMode::kNotTracking;
  bool in_outage = false;
  bool valid = false;
  bool ahrs = false;
};

struct RunResult {
  std::vector<Epoch> epochs;  // every nees_interval after score_after... and all of the run (see time)
  int invalid_samples = 0;
  bool any_nan = false;
};

inline double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

// Combines consecutive increments into one: rotations compose, the velocity
// increments are resolved in the frame at the start of the combined interval.
struct IncrementCombiner {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();
  double dt = 0.0;
  int n = 0;
  void add(const Eigen::Vector3d& dtheta, const Eigen::Vector3d& dvi, double dti) {
    dv += q * dvi;
    q = (q * quaternionFromRotationVector(dtheta)).normalized();
    dt += dti;
    ++n;
  }
  Eigen::Vector3d dtheta() const { return rotationVectorFromQuaternion(q); }
  void clear() { *this = IncrementCombiner{}; }
};

inline RunResult runNavigator(const vn::sim::SimConfig& config, const NavigatorOptions& nav_options,
                              const HarnessOptions& h) {
  RunResult result;
  auto sim = vn::sim::PhysicsSimulation::create(config, VN_DATA_DIR);
  if (!sim.ok()) {
    ADD_FAILURE() << sim.message();
    return result;
  }
  auto wmm = MagneticModel::load(std::string(VN_DATA_DIR) + "/wmm/WMM2025.COF");
  if (!wmm.ok()) {
    ADD_FAILURE() << wmm.message();
    return result;
  }
  auto nav = Navigator::create(nav_options, h.use_mag ? &*wmm : nullptr);
  if (!nav.ok()) {
    ADD_FAILURE() << nav.message();
    return result;
  }
  // The device's magnetometer compensation (register 23) as vn-calib would set it.
  const Eigen::Matrix3d mag_C = config.mag.soft_iron.inverse();
  const Eigen::Vector3d mag_B = config.mag.hard_iron;
  IncrementCombiner comb;
  double next_score = 0.0;
  while (!sim->done()) {
    const vn::sim::PhysicsSample& s = sim->step();
    comb.add(s.imu.delta_theta, s.imu.delta_v, s.imu.dt);
    const vn::sim::TruthState& t = s.truth.truth;
    if (t.time < h.start_after) {
      comb.clear();
      continue;
    }
    if (comb.n >= h.imu_decimation) {
      ImuSample imu;
      imu.time = t.time;
      imu.dt = comb.dt;
      imu.delta_theta = comb.dtheta();
      imu.delta_v = comb.dv;
      if (h.use_mag) {
        imu.has_mag = true;
        imu.mag = mag_C * (s.mag - mag_B);
      }
      if (h.use_baro) {
        imu.has_pressure = true;
        imu.pressure = s.baro.pressure;
      }
      comb.clear();
      (*nav)->addImu(imu);
      const NavSolution& sol = (*nav)->solution();
      if (sol.valid && !(sol.q_nb.coeffs().allFinite() && std::isfinite(sol.latitude) &&
                         sol.velocity_ned.allFinite() && sol.position_sigma.allFinite())) {
        result.any_nan = true;
      }
      if (t.time >= next_score - 1e-9) {
        next_score = t.time + h.nees_interval;
        Epoch e;
        e.time = t.time;
        e.mode = sol.mode;
        e.valid = sol.valid;
        e.ahrs = sol.ahrs;
        e.in_outage = false;
        for (const auto& o : config.gnss.outages) {
          if (t.time >= o.start && t.time < o.start + o.duration) e.in_outage = true;
        }
        if (!sol.valid) {
          ++result.invalid_samples;
        } else {
          e.pos_err = nedDifference(Eigen::Vector3d(t.latitude, t.longitude, t.height),
                                    Eigen::Vector3d(sol.latitude, sol.longitude, sol.height));
          e.vel_err = sol.velocity_ned - t.velocity_ned;
          const Eigen::Vector3d ypr_t = yprFromQuaternion(t.q_nb);
          e.att_err = Eigen::Vector3d(wrapPi(sol.ypr.x() - ypr_t.x()), sol.ypr.y() - ypr_t.y(),
                                      wrapPi(sol.ypr.z() - ypr_t.z()));
          const Eigen::MatrixXd P = (*nav)->covariance();
          if (P.rows() >= 9) {
            // phi: C_true = (I + [phi x]) C_est, i.e. q_true = q(phi) q_est.
            const Eigen::Vector3d phi = rotationVectorFromQuaternion(t.q_nb * sol.q_nb.conjugate());
            e.nees_pos = e.pos_err.dot(P.block(0, 0, 3, 3).ldlt().solve(e.pos_err));
            e.nees_vel = e.vel_err.dot(P.block(3, 3, 3, 3).ldlt().solve(e.vel_err));
            e.nees_att = phi.dot(P.block(6, 6, 3, 3).ldlt().solve(phi));
          }
        }
        result.epochs.push_back(e);
      }
    }
    if (s.gnss) {
      const vn::sim::GnssFix& f = *s.gnss;
      // The receiver states a 3-D speed sigma: per axis it is that over sqrt(3).
      const GnssSample g = vn::sim::gnssSampleFromFix(
          f, h.gnss_velocity ? std::optional<double>(f.speed_sigma / std::sqrt(3.0)) : std::nullopt);
      (*nav)->addGnss(g);
    }
  }
  return result;
}

// The drive with the GNSS: white noise 1.5 m horizontal, 3 m vertical, 0.05 m/s.
inline std::string driveYaml(double duration, std::uint64_t seed, const std::string& extra_gnss = "") {
  return "seed: " + std::to_string(seed) + "\nscenario: {name: drive, duration: " + std::to_string(duration) +
         "}\ngnss: {horizontal_sigma: 1.5, vertical_sigma: 3.0, position_correlation_time: 0.001, "
         "velocity_noise: 0.05" + extra_gnss + "}\n";
}

}  // namespace vn::nav::testing
