#include "vn/sim/delta_integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "vn/nav/rotations.h"
#include "vn/nav/wgs84.h"
#include "vn/protocol/async_ascii.h"
#include "vn/protocol/binary_layout.h"
#include "vn/protocol/register_value.h"
#include "vn/sim/output_generator.h"

namespace vn::sim {
namespace {

namespace ascii = protocol::ascii;
namespace bin = protocol::binary;
constexpr double kDt = 1.0 / 800.0;
constexpr double kDeg = 180.0 / std::numbers::pi;

// Sums of one consumer's outputs, in double so the test adds no rounding.
struct Sum {
  Eigen::Vector3d theta_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();
  double dt = 0;
  int outputs = 0;
  void add(float dt_s, const Eigen::Vector3f& th, const Eigen::Vector3f& v) {
    dt += dt_s;
    theta_deg += th.cast<double>();
    dv += v.cast<double>();
    ++outputs;
  }
};

void write(RegisterFile& regs, int id, const std::string& params, SerialPort port = SerialPort::kOne) {
  auto r = regs.write(id, params, port);
  ASSERT_TRUE(r.ok()) << id << "," << params << ": " << r.message();
}

// Every kind of consumer at once, each at its own rate: binary outputs 1-3
// on port 1 (divisors d1-d3), DTV async on port 2 at `dtv_hz`, register 80
// read every `poll_every` ticks and after the last tick.  `step(k, s)` fills
// tick k's snapshot.
struct Consumers {
  std::array<Sum, 3> binary;
  Sum dtv, poll;
  std::array<std::int64_t, 3> last_binary_tick{};
  std::int64_t last_dtv_tick = 0;
};

template <class Step>
void runInto(Consumers& c, std::int64_t ticks, std::array<int, 3> divisors, int dtv_hz, int poll_every,
             const std::string& reg82, Step step) {
  auto regs = std::make_unique<RegisterFile>();
  write(*regs, 6, "0", SerialPort::kOne);
  write(*regs, 6, "30", SerialPort::kTwo);
  write(*regs, 7, std::to_string(dtv_hz), SerialPort::kTwo);
  write(*regs, 82, reg82);
  bin::OutputSelection sel;
  sel.set(bin::Group::kCommon, bin::common::kDeltaThetaVel);
  for (int n = 1; n <= 3; ++n) {
    regs->set(protocol::binaryOutputValue(
        *protocol::findRegister(74 + n),
        bin::BinaryOutputConfig{1, static_cast<std::uint16_t>(divisors[static_cast<std::size_t>(n - 1)]), sel}));
  }
  auto snapshot = std::make_unique<DeviceSnapshot>();
  auto out = std::make_unique<PortOutputs>();
  auto gen = std::make_unique<OutputGenerator>();
  auto decoded = std::make_unique<bin::BinaryOutput>();
  for (std::int64_t k = 0; k < ticks; ++k) {
    snapshot->tick = k;
    step(k, *snapshot);
    out->clear();
    gen->tick(*snapshot, *regs, *out);
    // Port 1: the binary packets of this tick, in register order.
    auto bytes = out->port(SerialPort::kOne).bytes();
    for (int i = 0; i < 3; ++i) {
      if (k % divisors[static_cast<std::size_t>(i)] != 0) continue;
      auto scan = bin::scanPacket(bytes);
      ASSERT_EQ(scan.state, bin::Scan::kComplete);
      ASSERT_TRUE(bin::decodePacket(bytes.first(scan.length), *decoded).ok());
      c.binary[static_cast<std::size_t>(i)].add(decoded->imu.delta_time, decoded->imu.delta_theta,
                                                decoded->imu.delta_vel);
      c.last_binary_tick[static_cast<std::size_t>(i)] = k;
      bytes = bytes.subspan(scan.length);
    }
    ASSERT_TRUE(bytes.empty()) << "unexpected bytes on port 1 at tick " << k;
    // Port 2: the DTV line, if any.
    auto text = out->port(SerialPort::kTwo).text();
    if (!text.empty()) {
      // Full precision is not printed: DTV fields have 6/3 decimals, so the
      // test reads the integral through the binary outputs and checks only
      // that the ASCII consumer's intervals tile time.
      auto msg = ascii::parseAsync(text);
      ASSERT_TRUE(msg.ok()) << text << msg.message();
      const auto& d = std::get<ascii::DeltaThetaVelocity>(msg->payload);
      c.dtv.add(d.delta_time, Eigen::Vector3f(d.delta_theta[0], d.delta_theta[1], d.delta_theta[2]),
                Eigen::Vector3f(d.delta_velocity[0], d.delta_velocity[1], d.delta_velocity[2]));
      c.last_dtv_tick = k;
    }
    if ((k + 1) % poll_every == 0 || k + 1 == ticks) {
      // Register 80 straight from the integral (its ASCII form is checked in
      // output_generator_test): value, then the read that resets it.
      const DeltaOutput v = gen->registerIntegral().value(DeltaConfig::fromRegister(regs->get(82)));
      c.poll.add(v.delta_time, v.delta_theta, v.delta_velocity);
      std::array<char, 256> buf{};
      ascii::LineWriter w(buf);
      w.header("VNRRG");
      ASSERT_TRUE(gen->writeRegisterFields(80, w));
      EXPECT_EQ(gen->registerIntegral().count(), 0);
    }
  }
}

template <class Step>
Consumers runConsumers(std::int64_t ticks, std::array<int, 3> divisors, int dtv_hz, int poll_every,
                       const std::string& reg82, Step step) {
  Consumers c;
  runInto(c, ticks, divisors, dtv_hz, poll_every, reg82, step);
  return c;
}

// Float outputs summed: each output carries < 1e-7 relative rounding.
constexpr double kThetaTolDeg = 2e-5;
constexpr double kDvTol = 2e-5;

TEST(DeltaIntegrals, ConstantRateRotationSumsToTheTotalRotationAtAnyRate) {
  const Eigen::Vector3d omega(0.3, -0.2, 0.5);  // rad/s, fixed axis: rotation vectors add
  const std::int64_t ticks = 1601;
  auto c = runConsumers(ticks, {1, 7, 80}, 25, 123, "0,0,0,0,0",
                        [&](std::int64_t, DeviceSnapshot& s) { s.tick_delta_theta = omega * kDt; });
  for (int i = 0; i < 3; ++i) {
    const auto& sum = c.binary[static_cast<std::size_t>(i)];
    const double covered = static_cast<double>(c.last_binary_tick[static_cast<std::size_t>(i)] + 1) * kDt;
    EXPECT_NEAR(sum.dt, covered, 1e-6) << "binary output " << i + 1;
    const Eigen::Vector3d truth = omega * covered * kDeg;
    EXPECT_LT((sum.theta_deg - truth).cwiseAbs().maxCoeff(), kThetaTolDeg) << "binary output " << i + 1;
  }
  EXPECT_EQ(c.binary[0].outputs, 1601);
  EXPECT_EQ(c.binary[2].outputs, 21);
  // Register 80 read after the last tick covers all of it.
  EXPECT_NEAR(c.poll.dt, ticks * kDt, 1e-6);
  EXPECT_LT((c.poll.theta_deg - omega * ticks * kDt * kDeg).cwiseAbs().maxCoeff(), kThetaTolDeg);
  // DTV at 25 Hz: 51 outputs tiling ticks 0..1600; the printed 3 decimals
  // limit each output to 5e-4 deg.
  EXPECT_EQ(c.dtv.outputs, 51);
  EXPECT_NEAR(c.dtv.dt, static_cast<double>(c.last_dtv_tick + 1) * kDt, 51 * 5e-7);
  EXPECT_LT((c.dtv.theta_deg - omega * static_cast<double>(c.last_dtv_tick + 1) * kDt * kDeg).cwiseAbs().maxCoeff(), 51 * 5e-4);
}

TEST(DeltaIntegrals, ConstantAccelerationSumsToTheTotalVelocityChange) {
  const Eigen::Vector3d a(0.7, -1.1, -9.8);
  const std::int64_t ticks = 1600;
  auto c = runConsumers(ticks, {3, 16, 160}, 50, 77, "0,0,0,0,0",
                        [&](std::int64_t, DeviceSnapshot& s) { s.tick_delta_v = a * kDt; });
  for (int i = 0; i < 3; ++i) {
    const auto& sum = c.binary[static_cast<std::size_t>(i)];
    const double covered = static_cast<double>(c.last_binary_tick[static_cast<std::size_t>(i)] + 1) * kDt;
    EXPECT_LT((sum.dv - a * covered).cwiseAbs().maxCoeff(), kDvTol) << "binary output " << i + 1;
  }
  EXPECT_LT((c.poll.dv - a * ticks * kDt).cwiseAbs().maxCoeff(), kDvTol);
}

// Rotating about down at a constant rate under a constant NED specific
// force: tick k's body increment is C_bn(t_k) f dt (start-of-tick attitude),
// the snapshot's attitude the one after the tick.  In the NED frame every
// output rate sums to f T; in ECEF to C_en f T.
auto spinningUnderForce(const Eigen::Vector3d& f_n, double rate) {
  return [f_n, rate](std::int64_t k, DeviceSnapshot& s) {
    const Eigen::Vector3d dtheta(0, 0, rate * kDt);
    const Eigen::Quaterniond q_start = nav::quaternionFromRotationVector(Eigen::Vector3d(0, 0, rate * kDt * static_cast<double>(k)));
    s.tick_delta_theta = dtheta;
    s.tick_delta_v = q_start.conjugate() * (f_n * kDt);
    s.q_nb = q_start * nav::quaternionFromRotationVector(dtheta);
    s.latitude = 0.5;
    s.longitude = -1.2;
  };
}

TEST(DeltaIntegrals, NedFrameSumsToTheNedVelocityChange) {
  const Eigen::Vector3d f_n(1.0, 0.0, -9.8);
  const std::int64_t ticks = 1600;
  auto c = runConsumers(ticks, {5, 40, 400}, 20, 200, "1,0,0,0,0", spinningUnderForce(f_n, 1.0));
  for (int i = 0; i < 3; ++i) {
    const double covered = static_cast<double>(c.last_binary_tick[static_cast<std::size_t>(i)] + 1) * kDt;
    EXPECT_LT((c.binary[static_cast<std::size_t>(i)].dv - f_n * covered).cwiseAbs().maxCoeff(), kDvTol)
        << "binary output " << i + 1;
    // About down, so the NED rotation is the body one: rate x time.
    EXPECT_NEAR(c.binary[static_cast<std::size_t>(i)].theta_deg.z(), 1.0 * covered * kDeg, kThetaTolDeg);
  }
  // In the body frame the same motion does not sum to f T (the frame turns
  // 1 rad over the run): the frame choice is really applied.
  auto body = runConsumers(ticks, {5, 40, 400}, 20, 200, "0,0,0,0,0", spinningUnderForce(f_n, 1.0));
  EXPECT_GT((body.binary[1].dv - f_n * 1600 * kDt).norm(), 0.1);
}

TEST(DeltaIntegrals, EcefFrameIsTheNedResultRotatedToEcef) {
  const Eigen::Vector3d f_n(1.0, 0.5, -9.8);
  const std::int64_t ticks = 800;
  auto c = runConsumers(ticks, {4, 80, 800}, 10, 100, "2,0,0,0,0", spinningUnderForce(f_n, -0.5));
  const Eigen::Matrix3d c_ne = nav::rotationNedToEcef(0.5, -1.2);
  for (int i = 0; i < 3; ++i) {
    const double covered = static_cast<double>(c.last_binary_tick[static_cast<std::size_t>(i)] + 1) * kDt;
    EXPECT_LT((c.binary[static_cast<std::size_t>(i)].dv - c_ne * f_n * covered).cwiseAbs().maxCoeff(), kDvTol)
        << "binary output " << i + 1;
  }
}

TEST(DeltaIntegrals, BiasCompensationRemovesTheFilterBiases) {
  const Eigen::Vector3d omega(0.0, 0.1, 0.0), bg(0.01, -0.02, 0.005);
  // Specific force along the rotation axis, so it is the same in every
  // start-of-interval body frame.
  const Eigen::Vector3d a(0.0, -9.8, 0.0), ba(0.05, 0.1, -0.2);
  auto step = [&](std::int64_t, DeviceSnapshot& s) {
    s.tick_delta_theta = (omega + bg) * kDt;
    s.tick_delta_v = (a + ba) * kDt;
    s.gyro_bias = bg;
    s.accel_bias = ba;
  };
  auto c = runConsumers(800, {1, 8, 800}, 1, 800, "0,1,1,0,0", step);
  EXPECT_LT((c.poll.theta_deg - omega * 800 * kDt * kDeg).cwiseAbs().maxCoeff(), kThetaTolDeg);
  EXPECT_LT((c.poll.dv - a * 800 * kDt).cwiseAbs().maxCoeff(), kDvTol);
  // Without compensation the biases stay in.
  auto raw = runConsumers(800, {1, 8, 800}, 1, 800, "0,0,0,0,0", step);
  EXPECT_NEAR(raw.poll.theta_deg.x(), bg.x() * 800 * kDt * kDeg, kThetaTolDeg);
}

TEST(DeltaIntegrals, ConingMotionKeepsTheExactRotation) {
  // Classic coning: the rotation vector theta (cos wt, sin wt, 0) of
  // constant size, its axis sweeping a cone.  Per-tick increments are the
  // exact relative rotations; a 0.1 s output must give the exact relative
  // rotation of the interval, while summing the tick vectors (no coning
  // correction) drifts about the cone axis by ~theta^2 w T / 2.
  const double theta = 0.1, w = 2 * std::numbers::pi * 5.0;
  auto q = [&](std::int64_t k) {
    const double t = static_cast<double>(k) * kDt;
    return nav::quaternionFromRotationVector(theta * Eigen::Vector3d(std::cos(w * t), std::sin(w * t), 0));
  };
  auto s = std::make_unique<DeviceSnapshot>();
  DeltaIntegrator integrator;
  const DeltaConfig body;
  Eigen::Vector3d naive = Eigen::Vector3d::Zero();
  for (std::int64_t k = 0; k < 80; ++k) {
    s->tick_delta_theta = nav::rotationVectorFromQuaternion(q(k).conjugate() * q(k + 1));
    naive += s->tick_delta_theta;
    integrator.add(*s, body);
  }
  const Eigen::Vector3d truth = nav::rotationVectorFromQuaternion(q(0).conjugate() * q(80)) * kDeg;
  const DeltaOutput out = integrator.take(body);
  EXPECT_LT((out.delta_theta.cast<double>() - truth).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_GT((naive * kDeg - truth).norm(), 0.5);  // the coning term the integrator captured, deg
  EXPECT_EQ(integrator.count(), 0);
}

TEST(DeltaIntegrals, ConfigFromRegister82) {
  RegisterFile regs;
  auto d = DeltaConfig::fromRegister(regs.get(82));  // factory default 0,0,0,0,0
  EXPECT_EQ(d.frame, DeltaConfig::Frame::kBody);
  EXPECT_FALSE(d.gyro_bias);
  EXPECT_FALSE(d.accel_bias);
  write(regs, 82, "2,1,0,0,0");
  d = DeltaConfig::fromRegister(regs.get(82));
  EXPECT_EQ(d.frame, DeltaConfig::Frame::kEcef);
  EXPECT_TRUE(d.gyro_bias);
  EXPECT_FALSE(d.accel_bias);
}

}  // namespace
}  // namespace vn::sim
