#include "vn/sim/sim_config.h"

#include <limits>

#include "vn/sim/yaml_options.h"

namespace vn::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct NumberField {
  const char* key;
  double* value;
  double min, max;
};

Status readFields(const YAML::Node& node, const std::string& path,
                  std::initializer_list<NumberField> fields) {
  for (const NumberField& f : fields) {
    if (Status s = yaml::readNumber(node, path, f.key, *f.value, f.min, f.max); !s.ok()) return s;
  }
  return Status::Ok();
}

Status readScenario(const YAML::Node& node, SimConfig& c) {
  const std::string path = "scenario";
  if (Status s = yaml::checkKeys(node, path,
                                 {"name", "latitude", "longitude", "height", "decimal_year",
                                  "duration", "start_temperature", "warmup_rise", "warmup_time",
                                  "substeps", "static", "drive", "flight", "ship", "calibration",
                                  "replay"});
      !s.ok())
    return s;
  if (const YAML::Node name = yaml::child(node, "name"); !name.IsNull()) {
    const std::string allowed = "static, drive, flight, ship, calibration, replay";
    if (!name.IsScalar()) return Status::Error("scenario.name: expected one of " + allowed);
    c.scenario = name.Scalar();
    if (c.scenario != "static" && c.scenario != "drive" && c.scenario != "flight" &&
        c.scenario != "ship" && c.scenario != "calibration" && c.scenario != "replay") {
      return Status::Error("scenario.name: '" + c.scenario + "' is unknown; allowed: " + allowed);
    }
  }
  ScenarioOptions& o = c.scenario_options;
  if (Status s = readFields(node, path,
                            {{"latitude", &o.latitude_deg, -89.0, 89.0},
                             {"longitude", &o.longitude_deg, -180.0, 180.0},
                             {"height", &o.height, -1000.0, 30000.0},
                             {"decimal_year", &o.decimal_year, 2025.0, 2030.0},
                             {"duration", &o.duration, 1e-3, kInf},
                             {"start_temperature", &o.start_temperature, -40.0, 85.0},
                             {"warmup_rise", &o.warmup_rise, -50.0, 50.0},
                             {"warmup_time", &o.warmup_time, 1e-3, kInf}});
      !s.ok())
    return s;
  if (Status s = yaml::readInteger(node, path, "substeps", o.substeps, 1, 64); !s.ok()) return s;

  const YAML::Node st = yaml::child(node, "static");
  if (Status s = yaml::checkKeys(st, "scenario.static", {"heading", "pitch", "roll"}); !s.ok()) return s;
  if (Status s = readFields(st, "scenario.static",
                            {{"heading", &c.static_options.heading_deg, -360.0, 360.0},
                             {"pitch", &c.static_options.pitch_deg, -90.0, 90.0},
                             {"roll", &c.static_options.roll_deg, -180.0, 180.0}});
      !s.ok())
    return s;

  const YAML::Node d = yaml::child(node, "drive");
  if (Status s = yaml::checkKeys(d, "scenario.drive",
                                 {"heading", "max_speed", "max_lateral_accel", "max_acceleration",
                                  "max_grade", "vibration_scale"});
      !s.ok())
    return s;
  if (Status s = readFields(d, "scenario.drive",
                            {{"heading", &c.drive.heading_deg, -360.0, 360.0},
                             {"max_speed", &c.drive.max_speed, 9.0, 70.0},
                             {"max_lateral_accel", &c.drive.max_lateral_accel, 1.0, 9.0},
                             {"max_acceleration", &c.drive.max_acceleration, 0.5, 9.0},
                             {"max_grade", &c.drive.max_grade_deg, 1.0, 20.0},
                             {"vibration_scale", &c.drive.vibration_scale, 0.0, 10.0}});
      !s.ok())
    return s;

  const YAML::Node f = yaml::child(node, "flight");
  if (Status s = yaml::checkKeys(f, "scenario.flight",
                                 {"heading", "cruise_speed", "climb_angle", "descent_angle",
                                  "max_bank", "cruise_height"});
      !s.ok())
    return s;
  if (Status s = readFields(f, "scenario.flight",
                            {{"heading", &c.flight.heading_deg, -360.0, 360.0},
                             {"cruise_speed", &c.flight.cruise_speed, 40.0, 300.0},
                             {"climb_angle", &c.flight.climb_angle_deg, 1.0, 20.0},
                             {"descent_angle", &c.flight.descent_angle_deg, 1.0, 20.0},
                             {"max_bank", &c.flight.max_bank_deg, 15.0, 60.0},
                             {"cruise_height", &c.flight.cruise_height, 400.0, 10000.0}});
      !s.ok())
    return s;

  const YAML::Node sh = yaml::child(node, "ship");
  if (Status s = yaml::checkKeys(sh, "scenario.ship",
                                 {"significant_wave_height", "peak_period", "gamma", "speed",
                                  "heading", "roll_rms", "roll_period", "pitch_rms", "yaw_rms"});
      !s.ok())
    return s;
  if (Status s = readFields(sh, "scenario.ship",
                            {{"significant_wave_height", &c.ship.significant_wave_height, 0.0, 20.0},
                             {"peak_period", &c.ship.peak_period, 2.0, 25.0},
                             {"gamma", &c.ship.gamma, 1.0, 7.0},
                             {"speed", &c.ship.speed, 0.0, 15.0},
                             {"heading", &c.ship.heading_deg, -360.0, 360.0},
                             {"roll_rms", &c.ship.roll_rms_deg, 0.0, 20.0},
                             {"roll_period", &c.ship.roll_period, 2.0, 40.0},
                             {"pitch_rms", &c.ship.pitch_rms_deg, 0.0, 10.0},
                             {"yaw_rms", &c.ship.yaw_rms_deg, 0.0, 10.0}});
      !s.ok())
    return s;

  const YAML::Node ca = yaml::child(node, "calibration");
  if (Status s = yaml::checkKeys(ca, "scenario.calibration",
                                 {"hold_time", "move_time", "tumble_time", "tumble_rate"});
      !s.ok())
    return s;
  if (Status s = readFields(ca, "scenario.calibration",
                            {{"hold_time", &c.calibration.hold_time, 3.0, 600.0},
                             {"move_time", &c.calibration.move_time, 0.5, 60.0},
                             {"tumble_time", &c.calibration.tumble_time, 10.0, 3600.0},
                             {"tumble_rate", &c.calibration.tumble_rate_deg, 1.0, 90.0}});
      !s.ok())
    return s;

  const YAML::Node r = yaml::child(node, "replay");
  if (Status s = yaml::checkKeys(r, "scenario.replay", {"imu", "gnss"}); !s.ok()) return s;
  {
    for (auto [key, out] : std::initializer_list<std::pair<const char*, std::string*>>{
             {"imu", &c.replay_imu_path}, {"gnss", &c.replay_gnss_path}}) {
      const YAML::Node v = yaml::child(r, key);
      if (v.IsNull()) continue;
      if (!v.IsScalar()) return Status::Error(std::string("scenario.replay.") + key + ": expected a file path");
      *out = v.Scalar();
    }
  }
  if (c.scenario == "replay" && c.replay_imu_path.empty()) {
    return Status::Error("scenario.replay.imu: required for the replay scenario (path of the IMU text file)");
  }
  return Status::Ok();
}

}  // namespace

Result<SimConfig> simConfigFromYaml(const YAML::Node& doc) {
  SimConfig c;
  if (Status s = yaml::checkKeys(doc, "", {"seed", "scenario", "imu", "mag", "baro", "gnss", "onboard_filter", "faults"});
      !s.ok())
    return s;
  if (const YAML::Node seed = yaml::child(doc, "seed"); !seed.IsNull()) {
    try {
      c.scenario_options.seed = seed.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      return Status::Error("seed: expected a non-negative integer, got '" +
                           (seed.IsScalar() ? seed.Scalar() : std::string("a non-scalar")) + "'");
    }
  }
  auto child = [&](const char* key) { return yaml::child(doc, key); };
  if (Status s = readScenario(child("scenario"), c); !s.ok()) return s;
  auto imu = imuErrorOptionsFromYaml(child("imu"));
  if (!imu) return imu.status();
  c.imu = *imu;
  auto mag = magOptionsFromYaml(child("mag"));
  if (!mag) return mag.status();
  c.mag = *mag;
  auto baro = baroOptionsFromYaml(child("baro"));
  if (!baro) return baro.status();
  c.baro = *baro;
  auto gnss = gnssOptionsFromYaml(child("gnss"));
  if (!gnss) return gnss.status();
  c.gnss = *gnss;
  if (const YAML::Node f = yaml::child(doc, "onboard_filter"); !f.IsNull()) {
    const std::string v = f.IsScalar() ? f.Scalar() : std::string("a non-scalar");
    if (v != "model" && v != "navigator")
      return Status::Error("onboard_filter: expected model or navigator, got '" + v + "'");
    c.onboard_navigator = v == "navigator";
  }
  if (Status s = yaml::readParsedList(doc, "", "faults", "\"kind:start\"", parseDeviceFault, c.faults); !s.ok())
    return s;
  return c;
}

Result<SimConfig> simConfigFromYamlText(const std::string& text) {
  try {
    return simConfigFromYaml(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    return Status::Error(std::string("YAML syntax: ") + e.what());
  }
}

Result<SimConfig> loadSimConfig(const std::string& path) {
  try {
    // A key or value error names the file too (the user may pass several YAMLs around).
    auto config = simConfigFromYaml(YAML::LoadFile(path));
    if (!config) return Status::Error(path + ": " + config.message());
    return config;
  } catch (const YAML::BadFile&) {
    return Status::Error(path + ": cannot open the configuration file");
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ": YAML syntax: " + e.what());
  }
}

Result<std::shared_ptr<const Motion>> makeMotion(const SimConfig& c) {
  if (Status s = validate(c.scenario_options); !s.ok()) return s;
  const ScenarioOptions& o = c.scenario_options;
  if (c.scenario == "static") return makeStaticMotion(o, c.static_options);
  if (c.scenario == "drive") return makeDriveMotion(o, c.drive);
  if (c.scenario == "flight") return makeFlightMotion(o, c.flight);
  if (c.scenario == "ship") return makeShipMotion(o, c.ship);
  if (c.scenario == "calibration") return makeCalibrationMotion(o, c.calibration);
  if (c.scenario == "replay") {
    return Status::Error("scenario 'replay' has no motion: play its records with replay.h");
  }
  return Status::Error("scenario '" + c.scenario + "' is unknown; allowed: static, drive, flight, ship, calibration, replay");
}

}  // namespace vn::sim
