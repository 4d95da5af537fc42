// The estimator's YAML: documented defaults, overrides, and refusals that
// name the key and what would be right.
#include <gtest/gtest.h>

#include <fstream>

#include "vn/estimator/estimator_config.h"

namespace vn::estimator {
namespace {

TEST(EstimatorConfig, EmptyDocumentGivesTheDocumentedDefaults) {
  for (const char* text : {"", "{}", "~"}) {
    auto c = estimatorConfigFromYamlText(text);
    ASSERT_TRUE(c) << c.message();
    EXPECT_TRUE(c->heave_enabled);
    EXPECT_EQ(c->output_divisor, 1);
    EXPECT_TRUE(c->publish_invalid);
    EXPECT_DOUBLE_EQ(c->restart_backward_s, 0.5);
    EXPECT_DOUBLE_EQ(c->navigator_reset_gap_s, 5.0);
    EXPECT_DOUBLE_EQ(c->heave_reset_gap_s, 0.5);
    EXPECT_DOUBLE_EQ(c->gnss_max_latency_s, 2.0);
    EXPECT_DOUBLE_EQ(c->gnss_time_window_s, 2.0);
    EXPECT_EQ(c->i2nav_gps_week, 0);
    EXPECT_EQ(c->i2nav_num_sats, 0);
    // The manual: Loss of GNSS after 45 s without fixes.
    EXPECT_DOUBLE_EQ(c->navigator.gnss_loss_timeout, 45.0);
  }
}

TEST(EstimatorConfig, KeysOverrideTheDefaults) {
  auto c = estimatorConfigFromYamlText(
      "output_divisor: 8\nheave_enabled: false\npublish_invalid: false\nrestart_backward_s: 2\n"
      "navigator_reset_gap_s: 10\nheave_reset_gap_s: 1\ngnss_max_latency_s: 0.5\ngnss_time_window_s: 3\n"
      "i2nav_gps_week: 2400\ni2nav_num_sats: 9\n");
  ASSERT_TRUE(c) << c.message();
  EXPECT_EQ(c->output_divisor, 8);
  EXPECT_FALSE(c->heave_enabled);
  EXPECT_FALSE(c->publish_invalid);
  EXPECT_DOUBLE_EQ(c->restart_backward_s, 2.0);
  EXPECT_DOUBLE_EQ(c->navigator_reset_gap_s, 10.0);
  EXPECT_DOUBLE_EQ(c->heave_reset_gap_s, 1.0);
  EXPECT_DOUBLE_EQ(c->gnss_max_latency_s, 0.5);
  EXPECT_DOUBLE_EQ(c->gnss_time_window_s, 3.0);
  EXPECT_EQ(c->i2nav_gps_week, 2400);
  EXPECT_EQ(c->i2nav_num_sats, 9);
}

void expectError(const std::string& text, const std::string& needle) {
  auto c = estimatorConfigFromYamlText(text);
  ASSERT_FALSE(c) << "accepted: " << text;
  EXPECT_NE(c.message().find(needle), std::string::npos) << c.message();
}

TEST(EstimatorConfig, UnknownKeyIsAnErrorNamingIt) {
  expectError("output_divisr: 4\n", "output_divisr");
  expectError("output_divisr: 4\n", "output_divisor");  // lists what is known
}

TEST(EstimatorConfig, OutOfRangeAndWrongTypesNameTheKey) {
  expectError("output_divisor: 0\n", "output_divisor");
  expectError("output_divisor: 801\n", "1-800");
  expectError("output_divisor: two\n", "output_divisor");
  expectError("heave_enabled: maybe\n", "heave_enabled");
  expectError("restart_backward_s: -1\n", "restart_backward_s");
  expectError("gnss_max_latency_s: .nan\n", "gnss_max_latency_s");
  expectError("i2nav_gps_week: -3\n", "i2nav_gps_week");
  expectError("i2nav_num_sats: 300\n", "i2nav_num_sats");
  expectError("[1, 2]\n", "mapping");
}

TEST(EstimatorConfig, SyntaxErrorNamesTheLine) { expectError("output_divisor: 2\nheave: {delay: [\n", "line"); }

// The navigator's and heave filter's own readers refuse unknown keys
// (navigator.h, heave_filter.h); the estimator says in which section.
TEST(EstimatorConfig, UnknownKeyInTheNavigatorSectionIsAnError) {
  expectError("navigator: {no_such_option: 1}\n", "no_such_option");
  expectError("navigator: {no_such_option: 1}\n", "navigator:");
}
// (Passes once the real HeaveFilter replaces the placeholder.)
TEST(EstimatorConfig, UnknownKeyInTheHeaveSectionIsAnError) {
  expectError("heave: {no_such_option: 1}\n", "no_such_option");
}

TEST(EstimatorConfig, FileErrorsNameTheFile) {
  auto missing = loadEstimatorConfig("/nonexistent/estimator.yaml");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.message().find("/nonexistent/estimator.yaml"), std::string::npos);
  const std::string path = testing::TempDir() + "/estimator_config_test.yaml";
  std::ofstream(path) << "bogus: 1\n";
  auto bad = loadEstimatorConfig(path);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.message().find(path), std::string::npos);
  EXPECT_NE(bad.message().find("bogus"), std::string::npos);
}

// docs/vn-estimator-example.yaml states every pipeline key with its default.
TEST(EstimatorConfig, ExampleFileParsesAndStatesTheDefaults) {
  auto c = loadEstimatorConfig(VN_SOURCE_DIR "/docs/vn-estimator-example.yaml");
  ASSERT_TRUE(c) << c.message();
  const EstimatorConfig d;
  EXPECT_EQ(c->heave_enabled, d.heave_enabled);
  EXPECT_EQ(c->output_divisor, d.output_divisor);
  EXPECT_EQ(c->publish_invalid, d.publish_invalid);
  EXPECT_DOUBLE_EQ(c->restart_backward_s, d.restart_backward_s);
  EXPECT_DOUBLE_EQ(c->navigator_reset_gap_s, d.navigator_reset_gap_s);
  EXPECT_DOUBLE_EQ(c->heave_reset_gap_s, d.heave_reset_gap_s);
  EXPECT_DOUBLE_EQ(c->gnss_max_latency_s, d.gnss_max_latency_s);
  EXPECT_DOUBLE_EQ(c->gnss_time_window_s, d.gnss_time_window_s);
  EXPECT_EQ(c->i2nav_gps_week, d.i2nav_gps_week);
  EXPECT_EQ(c->i2nav_num_sats, d.i2nav_num_sats);
  EXPECT_DOUBLE_EQ(c->navigator.gnss_loss_timeout, 45.0);
  EXPECT_EQ(c->navigator.antenna_offset, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace vn::estimator
