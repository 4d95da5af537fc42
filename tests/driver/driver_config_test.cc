// DriverConfig: the documented defaults, YAML overrides, and refusals that
// name the key and what is accepted.
#include "vn/driver/driver_config.h"

#include <gtest/gtest.h>

namespace vn::driver {
namespace {

namespace binary = protocol::binary;

TEST(DriverConfig, DefaultsAreTheBriefs) {
  auto config = driverConfigFromYaml("");
  ASSERT_TRUE(config.ok()) << config.message();
  EXPECT_EQ(config->baud, 921600u);
  EXPECT_EQ(config->prefix, "VN200");
  auto outputs = outputRequests(*config);
  ASSERT_TRUE(outputs.ok()) << outputs.message();
  ASSERT_EQ(outputs->size(), 3u);
  // Register 75-77 in order; RateDivisor = 800 Hz / rate: 400 Hz -> 2, 5 Hz -> 160, 50 Hz -> 16.
  EXPECT_EQ((*outputs)[0].register_id, 75);
  EXPECT_EQ((*outputs)[0].config.rate_divisor, 2);
  EXPECT_EQ((*outputs)[1].register_id, 76);
  EXPECT_EQ((*outputs)[1].config.rate_divisor, 160);
  EXPECT_EQ((*outputs)[2].register_id, 77);
  EXPECT_EQ((*outputs)[2].config.rate_divisor, 16);
  for (const auto& o : *outputs) EXPECT_EQ(o.config.async_mode, 1);  // serial port 1
  const auto& imu = (*outputs)[0].config.selection;
  for (int bit : {binary::imu::kUncompAccel, binary::imu::kUncompGyro, binary::imu::kUncompMag, binary::imu::kAccel,
                  binary::imu::kAngularRate, binary::imu::kMag, binary::imu::kDeltaTheta, binary::imu::kDeltaVel,
                  binary::imu::kTemp, binary::imu::kPres})
    EXPECT_TRUE(imu.has(binary::Group::kImu, bit)) << bit;
  EXPECT_TRUE(imu.has(binary::Group::kTime, binary::time::kTimeStartup));
  EXPECT_TRUE((*outputs)[1].config.selection.has(binary::Group::kGnss, binary::gnss::kPosLla));
  EXPECT_TRUE((*outputs)[2].config.selection.has(binary::Group::kIns, binary::ins::kInsStatus));
  // The defaults need the default baud, and no less: manual 4.2 sizes, 147 B at 400 Hz alone exceed 115200/10.
  std::vector<binary::BinaryOutputConfig> configs;
  for (const auto& o : *outputs) configs.push_back(o.config);
  auto minimum = binary::minimumBaudRate(configs, 1);
  ASSERT_TRUE(minimum.ok());
  EXPECT_EQ(*minimum, 921600u);
}

TEST(DriverConfig, ShippedExampleStatesTheDefaults) {
  auto config = loadDriverConfig(VN_SOURCE_DIR "/docs/vn-driver-example.yaml");
  ASSERT_TRUE(config.ok()) << config.message();
  EXPECT_EQ(config->port, "/dev/ttyUSB0");
  DriverConfig defaults;
  EXPECT_EQ(config->baud, defaults.baud);
  EXPECT_EQ(config->prefix, defaults.prefix);
  EXPECT_EQ(config->retries, defaults.retries);
  EXPECT_EQ(config->stall_timeout_ms, defaults.stall_timeout_ms);
  auto a = outputRequests(*config), b = outputRequests(defaults);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), b->size());
  for (std::size_t i = 0; i < a->size(); ++i) EXPECT_TRUE((*a)[i].config == (*b)[i].config) << i;
  EXPECT_FALSE(loadDriverConfig("/tmp/vn_no_such_driver_config.yaml").ok());
}

TEST(DriverConfig, YamlOverridesAndOutputs) {
  auto config = driverConfigFromYaml(
      "port: /dev/ttyUSB3\nbaud: 230400\nprefix: BOW\nretries: 4\n"
      "outputs:\n  - name: attitude\n    rate_hz: 100\n    fields: [Common.TimeStartup, Common.YawPitchRoll]\n");
  ASSERT_TRUE(config.ok()) << config.message();
  EXPECT_EQ(config->port, "/dev/ttyUSB3");
  EXPECT_EQ(config->baud, 230400u);
  EXPECT_EQ(config->prefix, "BOW");
  EXPECT_EQ(config->retries, 4);
  auto outputs = outputRequests(*config);
  ASSERT_TRUE(outputs.ok());
  ASSERT_EQ(outputs->size(), 1u);
  EXPECT_EQ((*outputs)[0].config.rate_divisor, 8);
  // Manual 4.2.2 group 1 bits: TimeStartup is bit 0, YawPitchRoll bit 3, so the word is 0x0009.
  EXPECT_EQ((*outputs)[0].config.selection.fields[0], 0x0009u);
}

TEST(DriverConfig, UnknownKeysAndBadValuesAreRefusedByName) {
  auto unknown = driverConfigFromYaml("baudrate: 9600\n");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.message().find("baudrate"), std::string::npos) << unknown.message();
  EXPECT_NE(unknown.message().find("baud"), std::string::npos);
  auto nested = driverConfigFromYaml("outputs:\n  - name: x\n    rate: 5\n    fields: [Imu.Temp]\n");
  ASSERT_FALSE(nested.ok());
  EXPECT_NE(nested.message().find("'rate'"), std::string::npos) << nested.message();
  auto baud = driverConfigFromYaml("baud: 100000\n");
  ASSERT_FALSE(baud.ok());
  EXPECT_NE(baud.message().find("921600"), std::string::npos) << baud.message();
  auto rate = driverConfigFromYaml("outputs:\n  - name: x\n    rate_hz: 300\n    fields: [Imu.Temp]\n");
  ASSERT_FALSE(rate.ok());
  EXPECT_NE(rate.message().find("800"), std::string::npos) << rate.message();
  auto field = driverConfigFromYaml("outputs:\n  - name: x\n    rate_hz: 10\n    fields: [Imu.Temperature]\n");
  ASSERT_FALSE(field.ok());
  EXPECT_NE(field.message().find("Temperature"), std::string::npos) << field.message();
  auto four = driverConfigFromYaml(
      std::string("outputs:\n") +
      "  - {name: a, rate_hz: 1, fields: [Imu.Temp]}\n  - {name: b, rate_hz: 1, fields: [Imu.Temp]}\n"
      "  - {name: c, rate_hz: 1, fields: [Imu.Temp]}\n  - {name: d, rate_hz: 1, fields: [Imu.Temp]}\n");
  ASSERT_FALSE(four.ok());
  EXPECT_NE(four.message().find("75-77"), std::string::npos) << four.message();
  auto type = driverConfigFromYaml("retries: many\n");
  ASSERT_FALSE(type.ok());
  EXPECT_NE(type.message().find("retries"), std::string::npos) << type.message();
  EXPECT_FALSE(driverConfigFromYaml("[1, 2]").ok());
  EXPECT_FALSE(driverConfigFromYaml("baud: [").ok());
}

}  // namespace
}  // namespace vn::driver
