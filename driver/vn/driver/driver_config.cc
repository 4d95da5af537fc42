#include "vn/driver/driver_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace vn::driver {

namespace binary = protocol::binary;

std::vector<OutputSpec> DriverConfig::defaultOutputs() {
  return {
      {"imu", 400,
       {"Time.TimeStartup", "Time.TimeGps", "Time.TimeStatus", "Imu.ImuStatus", "Imu.UncompMag", "Imu.UncompAccel",
        "Imu.UncompGyro", "Imu.Temp", "Imu.Pres", "Imu.DeltaTheta", "Imu.DeltaVel", "Imu.Mag", "Imu.Accel",
        "Imu.AngularRate"}},
      {"gnss", 5,
       {"Time.TimeStartup", "Gnss.Utc", "Gnss.Tow", "Gnss.Week", "Gnss.NumSats", "Gnss.Fix", "Gnss.PosLla",
        "Gnss.PosEcef", "Gnss.VelNed", "Gnss.VelEcef", "Gnss.PosU", "Gnss.VelU", "Gnss.TimeU", "Gnss.Dop"}},
      {"ins", 50,
       {"Time.TimeStartup", "Time.TimeGps", "Attitude.YawPitchRoll", "Attitude.Quaternion", "Attitude.YprU",
        "Ins.InsStatus", "Ins.PosLla", "Ins.PosEcef", "Ins.VelBody", "Ins.VelNed", "Ins.PosU", "Ins.VelU"}},
  };
}

namespace {

Status refuseUnknown(const YAML::Node& map, const std::set<std::string>& known, const std::string& where) {
  for (const auto& kv : map) {
    std::string key = kv.first.as<std::string>();
    if (known.count(key) == 0) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      return Status::Error(where + "unknown key '" + key + "'; accepted keys: " + list);
    }
  }
  return Status::Ok();
}

template <typename T>
Status readScalar(const YAML::Node& map, const char* key, T& out, const std::string& where, const char* expected) {
  if (!map[key]) return Status::Ok();
  try {
    out = map[key].as<T>();
  } catch (const YAML::Exception&) {
    return Status::Error(where + "'" + key + "' must be " + expected);
  }
  return Status::Ok();
}

}  // namespace

Result<DriverConfig> driverConfigFromYaml(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::Error(std::string("driver config is not valid YAML: ") + e.what());
  }
  DriverConfig config;
  if (root.IsNull()) return config;
  if (!root.IsMap()) return Status::Error("driver config must be a mapping of keys (port, baud, prefix, outputs, ...)");
  if (Status s = refuseUnknown(root,
                               {"port", "baud", "prefix", "device_port", "response_timeout_ms", "retries",
                                "stall_timeout_ms", "max_backoff_ms", "outputs"},
                               "driver config: ");
      !s)
    return s;
  const std::string w = "driver config: ";
  for (Status s : {readScalar(root, "port", config.port, w, "a path"),
                   readScalar(root, "baud", config.baud, w, "a baud rate, e.g. 921600"),
                   readScalar(root, "prefix", config.prefix, w, "text"),
                   readScalar(root, "device_port", config.device_port, w, "1 or 2"),
                   readScalar(root, "response_timeout_ms", config.response_timeout_ms, w, "milliseconds"),
                   readScalar(root, "retries", config.retries, w, "a count"),
                   readScalar(root, "stall_timeout_ms", config.stall_timeout_ms, w, "milliseconds"),
                   readScalar(root, "max_backoff_ms", config.max_backoff_ms, w, "milliseconds")}) {
    if (!s) return s;
  }
  if (const YAML::Node outputs = root["outputs"]) {
    if (!outputs.IsSequence()) return Status::Error(w + "'outputs' must be a list of {name, rate_hz, fields}");
    config.outputs.clear();
    int index = 0;
    for (const auto& o : outputs) {
      std::string where = w + "outputs[" + std::to_string(index++) + "]: ";
      if (!o.IsMap()) return Status::Error(where + "must be a mapping with name, rate_hz, fields");
      if (Status s = refuseUnknown(o, {"name", "rate_hz", "fields"}, where); !s) return s;
      OutputSpec spec;
      if (Status s = readScalar(o, "name", spec.name, where, "text"); !s) return s;
      if (Status s = readScalar(o, "rate_hz", spec.rate_hz, where, "a number of Hz dividing 800"); !s) return s;
      if (Status s = readScalar(o, "fields", spec.fields, where, "a list of Group.Field names"); !s) return s;
      config.outputs.push_back(std::move(spec));
    }
  }
  if (auto r = outputRequests(config); !r) return r.status();
  return config;
}

Result<DriverConfig> loadDriverConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::Error("cannot read driver config " + path);
  std::stringstream text;
  text << in.rdbuf();
  auto config = driverConfigFromYaml(text.str());
  if (!config) return Status::Error(path + ": " + config.message());
  return config;
}

Result<std::vector<OutputRequest>> outputRequests(const DriverConfig& config) {
  if (std::find(binary::kBaudRates.begin(), binary::kBaudRates.end(), config.baud) == binary::kBaudRates.end())
    return Status::Error("baud " + std::to_string(config.baud) +
                         " is not accepted by register 5; use 9600, 19200, 38400, 57600, 115200, 128000, 230400, "
                         "460800 or 921600");
  if (config.device_port != 1 && config.device_port != 2)
    return Status::Error("device_port " + std::to_string(config.device_port) + " must be 1 or 2");
  if (config.response_timeout_ms <= 0 || config.retries < 0 || config.stall_timeout_ms <= 0 ||
      config.max_backoff_ms <= 0)
    return Status::Error("response_timeout_ms, stall_timeout_ms and max_backoff_ms must be > 0, retries >= 0");
  if (config.outputs.size() > binary::kBinaryOutputRegisters.size())
    return Status::Error(std::to_string(config.outputs.size()) +
                         " outputs given; the device has three Binary Output Registers (75-77)");
  std::vector<OutputRequest> requests;
  for (std::size_t i = 0; i < config.outputs.size(); ++i) {
    const OutputSpec& o = config.outputs[i];
    std::string where = "output '" + o.name + "': ";
    double divisor = binary::kImuRateHz / o.rate_hz;
    if (!(o.rate_hz > 0) || divisor != std::floor(divisor) || divisor > 65535)
      return Status::Error(where + "rate_hz " + std::to_string(o.rate_hz) +
                           " does not divide 800 Hz; use 800/N Hz, e.g. 400, 200, 100, 50, 40, 20, 10, 5, 1");
    std::vector<std::string_view> names(o.fields.begin(), o.fields.end());
    auto selection = binary::selectionFromNames(names);
    if (!selection) return Status::Error(where + selection.message());
    if (selection->empty()) return Status::Error(where + "no fields; list at least one Group.Field");
    OutputRequest r;
    r.register_id = binary::kBinaryOutputRegisters[i];
    r.config.async_mode = static_cast<std::uint16_t>(config.device_port);
    r.config.rate_divisor = static_cast<std::uint16_t>(divisor);
    r.config.selection = *selection;
    if (Status s = binary::validate(r.config); !s) return Status::Error(where + s.message());
    requests.push_back(r);
  }
  return requests;
}

SessionOptions sessionOptions(const DriverConfig& config) {
  SessionOptions o;
  o.response_timeout = std::chrono::milliseconds(config.response_timeout_ms);
  o.retries = config.retries;
  o.device_port = config.device_port;
  return o;
}

}  // namespace vn::driver
