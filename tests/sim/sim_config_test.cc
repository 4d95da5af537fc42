// YAML configuration: defaults, values landing where they belong, and errors
// that name the key and what is allowed.
#include <gtest/gtest.h>

#include <string>

#include "vn/sim/sim_config.h"

namespace vn::sim {
namespace {

void expectError(const std::string& yaml, const std::string& must_contain1, const std::string& must_contain2) {
  auto c = simConfigFromYamlText(yaml);
  ASSERT_FALSE(c.ok()) << yaml;
  EXPECT_NE(c.message().find(must_contain1), std::string::npos) << c.message();
  EXPECT_NE(c.message().find(must_contain2), std::string::npos) << c.message();
}

TEST(SimConfig, EmptyDocumentGivesTheDocumentedDefaults) {
  auto c = simConfigFromYamlText("");
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->scenario, "static");
  EXPECT_DOUBLE_EQ(c->imu.gyro.noise_density, 0.0035);
  EXPECT_DOUBLE_EQ(c->imu.gyro.bias_instability, 10.0);
  EXPECT_DOUBLE_EQ(c->imu.accel.noise_density, 0.14);
  EXPECT_DOUBLE_EQ(c->imu.accel.bias_instability, 0.04);
  EXPECT_DOUBLE_EQ(c->imu.rate, 800.0);
  EXPECT_DOUBLE_EQ(c->mag.noise, 0.0015);
  EXPECT_DOUBLE_EQ(c->gnss.rate, 5.0);
  EXPECT_DOUBLE_EQ(c->ship.gamma, 3.3);
}

TEST(SimConfig, ValuesLandInTheirOptions) {
  auto c = simConfigFromYamlText(R"(
seed: 77
scenario:
  name: ship
  latitude: 59.9
  longitude: 10.7
  height: 20
  decimal_year: 2027.25
  duration: 1800
  ship: {significant_wave_height: 3.5, peak_period: 11, gamma: 2.0}
imu:
  gyro: {noise_density: 0.005, bias_correlation_time: 300, turn_on_bias: [0.1, -0.2, 0.3]}
  accel: {scale_misalignment: [1, 0, 0, 0, 1.001, 0, 0, 0, 0.999]}
mag: {noise: 0.002, hard_iron: [0.1, 0.2, -0.1]}
baro: {bias: -0.05}
gnss: {latency: 0.1, outages: ["100:20", "500:5.5"], antenna_offset: [2.5, 0, -2.0], fix_type: 4}
)");
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->scenario_options.seed, 77u);
  EXPECT_EQ(c->scenario, "ship");
  EXPECT_DOUBLE_EQ(c->scenario_options.latitude_deg, 59.9);
  EXPECT_DOUBLE_EQ(c->scenario_options.decimal_year, 2027.25);
  EXPECT_DOUBLE_EQ(c->scenario_options.duration, 1800.0);
  EXPECT_DOUBLE_EQ(c->ship.significant_wave_height, 3.5);
  EXPECT_DOUBLE_EQ(c->ship.peak_period, 11.0);
  EXPECT_DOUBLE_EQ(c->imu.gyro.noise_density, 0.005);
  ASSERT_TRUE(c->imu.gyro.turn_on_bias.has_value());
  EXPECT_DOUBLE_EQ(c->imu.gyro.turn_on_bias->y(), -0.2);
  ASSERT_TRUE(c->imu.accel.scale_misalignment.has_value());
  EXPECT_DOUBLE_EQ((*c->imu.accel.scale_misalignment)(1, 1), 1.001);
  EXPECT_DOUBLE_EQ(c->mag.hard_iron.z(), -0.1);
  EXPECT_DOUBLE_EQ(c->baro.bias, -0.05);
  ASSERT_EQ(c->gnss.outages.size(), 2u);
  EXPECT_DOUBLE_EQ(c->gnss.outages[1].start, 500.0);
  EXPECT_DOUBLE_EQ(c->gnss.outages[1].duration, 5.5);
  EXPECT_DOUBLE_EQ(c->gnss.antenna_offset.x(), 2.5);
  EXPECT_EQ(c->gnss.fix_type, 4);
  auto motion = makeMotion(*c);
  EXPECT_TRUE(motion.ok()) << motion.message();
}

TEST(SimConfig, UnknownKeysAreNamedWithTheAllowedOnes) {
  expectError("imu:\n  gyro:\n    noise_densty: 0.1\n", "imu.gyro.noise_densty", "noise_density");
  expectError("imu:\n  gyros: {}\n", "imu.gyros", "allowed here: gyro, accel");
  expectError("sed: 3\n", "sed", "allowed here");
  expectError("scenario:\n  ship: {hs: 2}\n", "scenario.ship.hs", "significant_wave_height");
}

TEST(SimConfig, WrongTypesSayWhatWasExpected) {
  expectError("imu:\n  gyro:\n    noise_density: abc\n", "imu.gyro.noise_density", "expected a number, got 'abc'");
  expectError("mag:\n  hard_iron: [1, 2]\n", "mag.hard_iron", "a sequence of 3 numbers");
  expectError("mag:\n  soft_iron: [1, 0, 0, 0, 1, 0, 0, 0, x]\n", "mag.soft_iron[8]", "a number");
  expectError("gnss:\n  num_sats: 7.5\n", "gnss.num_sats", "an integer");
  expectError("gnss:\n  outages: \"100:20\"\n", "gnss.outages", "sequence");
  expectError("gnss:\n  outages: [\"100-20\"]\n", "gnss.outages[0]", "start:duration");
  expectError("seed: -4x\n", "seed", "non-negative integer");
  expectError("imu: 5\n", "imu", "a mapping");
}

TEST(SimConfig, OutOfRangeValuesGiveTheRange) {
  expectError("imu:\n  accel:\n    noise_density: -0.1\n", "imu.accel.noise_density", "allowed 0 to inf");
  expectError("mag:\n  noise: -1\n", "mag.noise", "out of range");
  expectError("gnss:\n  latency: 2\n", "gnss.latency", "allowed 0 to 0.999");
  expectError("scenario:\n  decimal_year: 2031\n", "scenario.decimal_year", "2025 to 2030");
  expectError("scenario:\n  name: boat\n", "scenario.name", "static, drive, flight, ship, calibration, replay");
  expectError("scenario:\n  name: replay\n", "scenario.replay.imu", "required");
  expectError("mag:\n  soft_iron: [0, 0, 0, 0, 0, 0, 0, 0, 0]\n", "mag.soft_iron", "invertible");
}

TEST(SimConfig, SyntaxErrorsAndMissingFilesAreReported) {
  auto syntax = simConfigFromYamlText("imu: [1, 2\n");
  ASSERT_FALSE(syntax.ok());
  EXPECT_NE(syntax.message().find("YAML syntax"), std::string::npos) << syntax.message();
  auto missing = loadSimConfig("/nonexistent/vn-sim.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("/nonexistent/vn-sim.yaml"), std::string::npos) << missing.message();
}

}  // namespace
}  // namespace vn::sim

namespace vn::sim {
namespace {

// The documented example lists every key with its default: it must parse and
// agree with the compiled defaults.
TEST(SimConfig, FaultsListTheDeviceFaultsAndNameABadEntry) {
  auto c = simConfigFromYamlText("faults: [\"hard:2\", \"error-overflow:5.5\"]\n");
  ASSERT_TRUE(c.ok()) << c.message();
  ASSERT_EQ(c->faults.size(), 2u);
  EXPECT_EQ(c->faults[0], (DeviceFault{FaultKind::kHardFault, 2.0}));
  EXPECT_EQ(c->faults[1], (DeviceFault{FaultKind::kErrorBufferOverflow, 5.5}));
  EXPECT_TRUE(simConfigFromYamlText("{}")->faults.empty());
  expectError("faults: [\"hard:2\", \"soft:3\"]\n", "faults[1]", "hard, watchdog or error-overflow");
  expectError("faults: hard:2\n", "faults", "sequence");
}

TEST(SimConfig, DocumentedExampleParsesToTheDefaults) {
  auto c = loadSimConfig(std::string(VN_SOURCE_DIR) + "/docs/vn-sim-example.yaml");
  ASSERT_TRUE(c.ok()) << c.message();
  const SimConfig d;
  EXPECT_EQ(c->scenario, "drive");
  EXPECT_EQ(c->imu.gyro.bias_correlation_time, d.imu.gyro.bias_correlation_time);
  EXPECT_EQ(c->imu.gyro.turn_on_bias_sigma, d.imu.gyro.turn_on_bias_sigma);
  EXPECT_EQ(c->imu.accel.temperature_sigma, d.imu.accel.temperature_sigma);
  EXPECT_EQ(c->mag.soft_iron, d.mag.soft_iron);
  EXPECT_EQ(c->mag.hard_iron, d.mag.hard_iron);
  EXPECT_TRUE(c->faults.empty()) << "the example lists faults: []";
  EXPECT_EQ(c->gnss.position_correlation_time, d.gnss.position_correlation_time);
  EXPECT_EQ(c->ship.roll_period, d.ship.roll_period);
  EXPECT_EQ(c->drive.max_lateral_accel, d.drive.max_lateral_accel);
  EXPECT_EQ(c->flight.cruise_height, d.flight.cruise_height);
  EXPECT_EQ(c->calibration.tumble_rate_deg, d.calibration.tumble_rate_deg);
  EXPECT_EQ(c->scenario_options.warmup_time, d.scenario_options.warmup_time);
  EXPECT_EQ(c->baro.temperature_noise, d.baro.temperature_noise);
}

}  // namespace
}  // namespace vn::sim
