#include "vn/estimator/estimator_config.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace vn::estimator {
namespace {

constexpr const char* kKeys[] = {"navigator",          "heave",
                                 "heave_enabled",      "output_divisor",
                                 "publish_invalid",    "restart_backward_s",
                                 "navigator_reset_gap_s", "heave_reset_gap_s",
                                 "gnss_max_latency_s", "gnss_time_window_s",
                                 "i2nav_gps_week",     "i2nav_num_sats"};

std::string knownKeys() {
  std::string s;
  for (const char* k : kKeys) s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}

template <typename T>
Status read(const YAML::Node& doc, const char* key, T& value, const char* expected) {
  const YAML::Node node = doc[key];
  if (!node) return Status::Ok();
  try {
    value = node.as<T>();
  } catch (const YAML::Exception&) {
    return Status::Error(std::string(key) + ": '" + YAML::Dump(node) + "' is not " + expected);
  }
  return Status::Ok();
}

}  // namespace

Status validate(const EstimatorConfig& c) {
  if (c.output_divisor < 1 || c.output_divisor > 800) {
    return Status::Error("output_divisor: " + std::to_string(c.output_divisor) +
                         " is out of range; expected 1-800 (1 = every IMU sample)");
  }
  auto positive = [](double v, const char* key) {
    return std::isfinite(v) && v > 0.0
               ? Status::Ok()
               : Status::Error(std::string(key) + ": " + std::to_string(v) + " must be a finite number > 0 s");
  };
  for (auto [v, key] : {std::pair{c.restart_backward_s, "restart_backward_s"},
                        std::pair{c.navigator_reset_gap_s, "navigator_reset_gap_s"},
                        std::pair{c.heave_reset_gap_s, "heave_reset_gap_s"},
                        std::pair{c.gnss_max_latency_s, "gnss_max_latency_s"},
                        std::pair{c.gnss_time_window_s, "gnss_time_window_s"}}) {
    if (Status s = positive(v, key); !s) return s;
  }
  if (c.i2nav_gps_week < 0 || c.i2nav_gps_week > 10000) {
    return Status::Error("i2nav_gps_week: " + std::to_string(c.i2nav_gps_week) + " is out of range; expected 0-10000");
  }
  if (c.i2nav_num_sats < 0 || c.i2nav_num_sats > 255) {
    return Status::Error("i2nav_num_sats: " + std::to_string(c.i2nav_num_sats) + " is out of range; expected 0-255");
  }
  if (c.heave_enabled) {
    if (Status s = nav::validate(c.heave); !s) return Status::Error("heave: " + s.message());
  }
  return Status::Ok();
}

Result<EstimatorConfig> estimatorConfigFromYaml(const YAML::Node& doc) {
  EstimatorConfig c;
  if (!doc || doc.IsNull()) return c;
  if (!doc.IsMap()) {
    return Status::Error("the estimator configuration must be a YAML mapping of keys (" + knownKeys() + ")");
  }
  for (const auto& entry : doc) {
    const std::string key = entry.first.as<std::string>();
    bool known = false;
    for (const char* k : kKeys) known = known || key == k;
    if (!known) return Status::Error("unknown key '" + key + "'; expected one of: " + knownKeys());
  }
  if (doc["navigator"]) {
    auto nav = nav::navigatorOptionsFromYaml(doc["navigator"]);
    if (!nav) return Status::Error("navigator: " + nav.message());
    c.navigator = *nav;
  }
  if (doc["heave"]) {
    auto heave = nav::heaveOptionsFromYaml(doc["heave"]);
    if (!heave) return Status::Error("heave: " + heave.message());
    c.heave = *heave;
  }
  Status s = read(doc, "heave_enabled", c.heave_enabled, "true or false");
  if (s) s = read(doc, "output_divisor", c.output_divisor, "an integer 1-800");
  if (s) s = read(doc, "publish_invalid", c.publish_invalid, "true or false");
  if (s) s = read(doc, "restart_backward_s", c.restart_backward_s, "a number of seconds");
  if (s) s = read(doc, "navigator_reset_gap_s", c.navigator_reset_gap_s, "a number of seconds");
  if (s) s = read(doc, "heave_reset_gap_s", c.heave_reset_gap_s, "a number of seconds");
  if (s) s = read(doc, "gnss_max_latency_s", c.gnss_max_latency_s, "a number of seconds");
  if (s) s = read(doc, "gnss_time_window_s", c.gnss_time_window_s, "a number of seconds");
  if (s) s = read(doc, "i2nav_gps_week", c.i2nav_gps_week, "an integer GPS week");
  if (s) s = read(doc, "i2nav_num_sats", c.i2nav_num_sats, "an integer 0-255");
  if (!s) return s;
  if (Status v = validate(c); !v) return v;
  return c;
}

Result<EstimatorConfig> estimatorConfigFromYamlText(const std::string& text) {
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::Error("YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return estimatorConfigFromYaml(doc);
}

Result<EstimatorConfig> loadEstimatorConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open the configuration file");
  std::stringstream text;
  text << in.rdbuf();
  auto config = estimatorConfigFromYamlText(text.str());
  if (!config) return Status::Error(path + ": " + config.message());
  return config;
}

}  // namespace vn::estimator
