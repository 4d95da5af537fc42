// Offline speed of the host INS: 800 Hz IMU + 5 Hz GNSS from vn-sim's drive,
// recorded first so only the navigator is timed.  Target: >= 1000x real time
// on one core, i.e. <= 1.25 us per IMU sample.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "vn/nav/navigator.h"
#include "vn/sim/physics.h"
#include "vn/sim/gnss_sample.h"

namespace {

struct Recording {
  std::vector<vn::nav::ImuSample> imu;
  std::vector<vn::nav::GnssSample> gnss;
  std::vector<std::size_t> gnss_after;  // index of the IMU sample each fix follows
  std::vector<vn::sim::TruthState> truth;  // at each IMU sample
  double duration = 0.0;
};

const Recording& recording() {
  static const Recording r = [] {
    Recording rec;
    auto c = vn::sim::simConfigFromYamlText(
        "seed: 1\nscenario: {name: drive, duration: 120}\n"
        "gnss: {horizontal_sigma: 1.5, vertical_sigma: 3.0, position_correlation_time: 0.001}\n");
    auto sim = vn::sim::PhysicsSimulation::create(*c, VN_DATA_DIR);
    const Eigen::Matrix3d C = c->mag.soft_iron.inverse();
    while (!sim->done()) {
      const auto& s = sim->step();
      vn::nav::ImuSample imu;
      imu.time = s.truth.truth.time;
      imu.dt = s.imu.dt;
      imu.delta_theta = s.imu.delta_theta;
      imu.delta_v = s.imu.delta_v;
      imu.has_mag = true;
      imu.mag = C * (s.mag - c->mag.hard_iron);
      imu.has_pressure = true;
      imu.pressure = s.baro.pressure;
      rec.imu.push_back(imu);
      rec.truth.push_back(s.truth.truth);
      if (s.gnss) {
        rec.gnss.push_back(vn::sim::gnssSampleFromFix(*s.gnss, 0.05));
        rec.gnss_after.push_back(rec.imu.size() - 1);
      }
    }
    rec.duration = rec.imu.back().time;
    return rec;
  }();
  return r;
}

// The options of a run with `state.range(0)` IMU samples per covariance step.
vn::nav::NavigatorOptions optionsFor(const benchmark::State& state) {
  vn::nav::NavigatorOptions o;
  o.decimal_year = 2026.0;
  o.covariance_interval = static_cast<double>(state.range(0)) / 800.0;
  return o;
}

// One Navigator through the recording: each IMU sample, then the fixes due
// after it, then after(i, navigator).
template <typename AfterSample>
void replay(const Recording& rec, const vn::nav::NavigatorOptions& o, const vn::nav::MagneticModel& wmm,
            AfterSample after) {
  auto nav = vn::nav::Navigator::create(o, &wmm);
  std::size_t g = 0;
  for (std::size_t i = 0; i < rec.imu.size(); ++i) {
    (*nav)->addImu(rec.imu[i]);
    while (g < rec.gnss.size() && rec.gnss_after[g] == i) (*nav)->addGnss(rec.gnss[g++]);
    after(i, **nav);
  }
  benchmark::DoNotOptimize((*nav)->solution());
}

void BM_NavigatorOffline(benchmark::State& state) {
  const Recording& rec = recording();
  auto wmm = vn::nav::MagneticModel::load(std::string(VN_DATA_DIR) + "/wmm/WMM2025.COF");
  const vn::nav::NavigatorOptions o = optionsFor(state);
  for (auto _ : state) replay(rec, o, *wmm, [](std::size_t, const vn::nav::Navigator&) {});
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * rec.imu.size()));
  state.counters["us_per_imu"] = benchmark::Counter(
      static_cast<double>(state.iterations() * rec.imu.size()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
  state.counters["x_realtime"] = benchmark::Counter(static_cast<double>(state.iterations()) * rec.duration,
                                                    benchmark::Counter::kIsRate);
}
// Argument: IMU samples per covariance propagation (32 = the default 40 ms).
BENCHMARK(BM_NavigatorOffline)->Arg(8)->Arg(16)->Arg(32)->Arg(80)->Unit(benchmark::kMillisecond);

// Not a speed figure: what the covariance step interval costs in accuracy.
// One run per interval (argument: IMU samples per step; 32 = the default
// 40 ms), scored against the simulation's truth every 0.1 s after 60 s: RMS
// horizontal / vertical position, horizontal velocity, heading, pitch, roll.
void BM_CovarianceIntervalAccuracy(benchmark::State& state) {
  const Recording& rec = recording();
  auto wmm = vn::nav::MagneticModel::load(std::string(VN_DATA_DIR) + "/wmm/WMM2025.COF");
  const vn::nav::NavigatorOptions o = optionsFor(state);
  double sum[6] = {0, 0, 0, 0, 0, 0};
  int n = 0;
  for (auto _ : state) {
    replay(rec, o, *wmm, [&](std::size_t i, const vn::nav::Navigator& nav) {
      const vn::sim::TruthState& t = rec.truth[i];
      if (t.time < 60.0 || i % 80 != 0) return;
      const vn::nav::NavSolution& sol = nav.solution();
      if (!sol.valid) return;
      const double r = 6378137.0;  // scale of the difference only
      const double dn = (sol.latitude - t.latitude) * r, de = (sol.longitude - t.longitude) * r * std::cos(t.latitude);
      Eigen::Quaterniond dq = t.q_nb.conjugate() * sol.q_nb;
      if (dq.w() < 0.0) dq.coeffs() *= -1.0;
      const Eigen::Vector3d e_b = 2.0 * dq.vec();  // small rotation, body axes
      const Eigen::Vector3d e_n = t.q_nb * e_b;
      sum[0] += dn * dn + de * de;
      sum[1] += (sol.height - t.height) * (sol.height - t.height);
      sum[2] += (sol.velocity_ned - t.velocity_ned).head<2>().squaredNorm();
      sum[3] += e_n.z() * e_n.z();
      sum[4] += e_b.y() * e_b.y();
      sum[5] += e_b.x() * e_b.x();
      ++n;
    });
  }
  const double deg = 180.0 / 3.14159265358979323846;
  auto rms = [&](int k) { return n > 0 ? std::sqrt(sum[k] / n) : 0.0; };
  state.counters["horiz_m"] = rms(0);
  state.counters["vert_m"] = rms(1);
  state.counters["hvel_mps"] = rms(2);
  state.counters["heading_deg"] = rms(3) * deg;
  state.counters["pitch_deg"] = rms(4) * deg;
  state.counters["roll_deg"] = rms(5) * deg;
}
BENCHMARK(BM_CovarianceIntervalAccuracy)->Arg(16)->Arg(32)->Arg(80)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
