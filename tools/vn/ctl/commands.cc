#include "vn/ctl/commands.h"

#include <array>
#include <cstdio>
#include <ctime>
#include <optional>

#include "vn/calib/calibration_result.h"
#include "vn/calib/register_client.h"
#include "vn/calib/register_value.h"
#include "vn/ctl/config_file.h"
#include "vn/ctl/register_lookup.h"

namespace vn::ctl {

namespace {

std::string padded(std::string s, std::size_t width) {
  if (s.size() < width) s.resize(width, ' ');
  return s;
}

Outcome simple(Client& client, std::int8_t op, const std::string& done, std::vector<std::string> values = {}) {
  auto reply = client.command(op, std::move(values));
  if (!reply) return Outcome::fail(reply.failure());
  return Outcome::done(done + "\n");
}

Outcome disturbance(Client& client, std::int8_t op, std::string_view name, std::string_view present) {
  if (present != "0" && present != "1")
    return Outcome::fail({Exit::kUsage, std::string(name) + " takes 1 (disturbance present) or 0 (gone); got '" +
                                            std::string(present) + "'"});
  return simple(client, op,
                std::string(name) + " " + std::string(present) + ": the device was told the disturbance is " +
                    (present == "1" ? "present" : "gone"),
                {std::string(present)});
}

std::string utcNow() {
  std::time_t t = std::time(nullptr);
  std::array<char, 32> buf{};
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf.data(), buf.size(), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf.data();
}

}  // namespace

Outcome listRegisters() {
  std::string s;
  for (const auto& r : protocol::allRegisters()) {
    std::string fields;
    for (const auto& f : r.fields) fields += (fields.empty() ? "" : " ") + std::string(f.name) + (f.optional ? "?" : "");
    if (r.repeats_last) fields += "...";
    std::array<char, 96> head{};
    std::snprintf(head.data(), head.size(), "%3d  %-44s %s  ", r.id, std::string(r.short_name).c_str(),
                  r.writable() ? "rw" : "ro");
    s += head.data() + fields + "\n";
  }
  return Outcome::done(s);
}

Outcome info(Client& client) {
  std::string s;
  auto line = [&s](const std::string& key, const std::string& value) { s += padded(key + ":", 24) + value + "\n"; };
  auto get = [&client](int id) { return client.read(*protocol::findRegister(id)); };
  // Stop at the first failure: with no driver each read would wait its timeout.
  auto model = get(1);
  if (!model) return Outcome::fail(model.failure());
  auto revision = get(2);
  if (!revision) return Outcome::fail(revision.failure());
  auto serial = get(3);
  if (!serial) return Outcome::fail(serial.failure());
  auto firmware = get(4);
  if (!firmware) return Outcome::fail(firmware.failure());
  line("Model", std::string(model->text()));
  line("Hardware revision", std::to_string(revision->integer(std::size_t{0})));
  line("Serial number", devicePrint(*serial));
  std::string fw;
  for (std::size_t i = 0; i < firmware->size(); ++i) fw += (i ? "." : "") + std::to_string(firmware->integer(i));
  line("Firmware", fw);
  line("Link", client.transport().describe());
  auto baud = get(5);
  if (!baud) return Outcome::fail(baud.failure());
  line("Baud (5)", std::to_string(baud->integer(std::size_t{0})));
  auto ador = get(6);
  if (!ador) return Outcome::fail(ador.failure());
  auto adof = get(7);
  if (!adof) return Outcome::fail(adof.failure());
  std::string ascii = outputSummary(*ador);
  if (ador->integer(std::size_t{0}) != 0) ascii += " at " + std::to_string(adof->integer(std::size_t{0})) + " Hz";
  line("ASCII output (6/7)", ascii);
  for (int id = 75; id <= 77; ++id) {
    auto v = get(id);
    if (!v) return Outcome::fail(v.failure());
    line("Binary output " + std::to_string(id - 74) + " (" + std::to_string(id) + ")",
         outputSummary(*v) + "   [" + devicePrint(*v) + "]");
  }
  return Outcome::done(s);
}

Outcome readRegister(Client& client, std::string_view reg) {
  auto spec = resolveRegister(reg);
  if (!spec) return Outcome::fail(spec.failure());
  auto value = client.read(**spec);
  if (!value) return Outcome::fail(value.failure());
  return Outcome::done(describe(*value));
}

Outcome writeRegister(Client& client, std::string_view reg, std::span<const std::string> values) {
  auto spec = resolveRegister(reg);
  if (!spec) return Outcome::fail(spec.failure());
  auto value = parseWriteValues(**spec, values);
  if (!value) return Outcome::fail(value.failure());
  auto back = client.write(*value);
  if (!back) return Outcome::fail(back.failure());
  return Outcome::done("written and read back:\n" + describe(*back));
}

Outcome dump(Client& client) {
  std::vector<RegisterValue> values;
  std::vector<std::string> header = {"vnctl dump, " + utcNow() + ", from " + client.transport().describe(),
                                     "`vnctl load FILE` writes back what differs under `registers`; `read_only` is for information."};
  Outcome outcome;
  for (const auto& spec : protocol::allRegisters()) {
    auto v = client.read(spec);
    if (!v) {
      // No driver or no device: nothing else will read either.
      if (v.failure().exit == Exit::kNoDevice) return Outcome::fail(v.failure());
      header.push_back("not read: " + v.failure().message);
      if (outcome.exit == Exit::kOk) outcome = Outcome::fail(v.failure());
      continue;
    }
    values.push_back(*v);
  }
  outcome.text = dumpYaml(values, header);
  return outcome;
}

Outcome load(Client& client, const std::string& path, const LoadOptions& options) {
  auto entries = readConfigFile(path);
  if (!entries) return Outcome::fail(entries.failure());
  struct Change {
    const ConfigEntry* entry;
    std::string what;
  };
  std::vector<Change> changes;
  std::size_t unchanged = 0;
  for (const auto& e : *entries) {
    auto current = client.read(e.value.spec());
    if (!current) return Outcome::fail(current.failure());
    if (devicePrint(*current) == devicePrint(e.value)) {
      ++unchanged;
      continue;
    }
    changes.push_back({&e, registerTitle(e.value.spec()) + ": " + fieldChanges(*current, e.value)});
  }
  std::string s;
  for (const auto& c : changes) s += (options.dry_run ? "would write " : "write ") + c.what + "\n";
  s += std::to_string(changes.size()) + " register" + (changes.size() == 1 ? "" : "s") + " differ, " +
       std::to_string(unchanged) + " unchanged";
  if (options.dry_run) return Outcome::done(s + "; dry run: nothing written\n");
  s += "\n";
  std::size_t written = 0;
  for (const auto& c : changes) {
    auto back = client.write(c.entry->value);
    if (!back) {
      Outcome o = Outcome::fail(back.failure());
      o.text = s;
      o.message += " (" + std::to_string(written) + " of " + std::to_string(changes.size()) + " written before it)";
      return o;
    }
    ++written;
  }
  return Outcome::done(s + std::to_string(written) + " written and read back\n");
}

Outcome save(Client& client) {
  return simple(client, reg_request_t::OP_WRITE_SETTINGS, "saved: the registers are in flash (Write Settings)");
}
Outcome reset(Client& client) { return simple(client, reg_request_t::OP_RESET, "reset: the device restarts"); }
Outcome factoryReset(Client& client) {
  return simple(client, reg_request_t::OP_RESTORE_FACTORY,
                "factory settings restored (and saved); the device restarts at 115200 baud");
}
Outcome knownMagneticDisturbance(Client& client, std::string_view present) {
  return disturbance(client, reg_request_t::OP_KNOWN_MAG_DISTURBANCE, "kmd", present);
}
Outcome knownAccelerationDisturbance(Client& client, std::string_view present) {
  return disturbance(client, reg_request_t::OP_KNOWN_ACCEL_DISTURBANCE, "kad", present);
}
Outcome setGyroBias(Client& client) {
  return simple(client, reg_request_t::OP_SET_GYRO_BIAS,
                "set-gyro-bias: the gyro bias estimate is copied to register 74 (save to keep it)");
}
Outcome setFilterBias(Client& client) {
  return simple(client, reg_request_t::OP_SET_FILTER_BIAS,
                "set-filter-bias: the filter bias estimates are copied to register 74 (save to keep them)");
}

namespace {
// The register as the device holds it, as the calibration library reads it.
Expected<calib::RecordingRegisters> readRecording(Client& client, calib::SensorKind kind) {
  auto comp = client.read(*protocol::findRegister(calib::compensationRegister(kind)));
  if (!comp) return comp.failure();
  auto rotation = client.read(*protocol::findRegister(26));
  if (!rotation) return rotation.failure();
  auto cb = calib::parseCompensationValues(fieldTexts(*comp));
  auto r = calib::parseRotationValues(fieldTexts(*rotation));
  if (!cb || !r) {
    return Failure{Exit::kDeviceError, "registers " + std::to_string(calib::compensationRegister(kind)) +
                                           "/26 as read: " + (!cb ? cb.message() : r.message())};
  }
  calib::RecordingRegisters rec;
  rec.C = cb->first;
  rec.B = cb->second;
  rec.rotation = *r;
  return rec;
}
}  // namespace

Outcome applyCalibration(Client& client, const std::string& path, const ApplyCalOptions& options) {
  auto file = calib::readCalibrationFile(path);
  if (!file) return Outcome::fail({Exit::kUsage, file.message()});
  std::string refused;
  for (auto kind : {calib::SensorKind::kMag, calib::SensorKind::kAccel, calib::SensorKind::kGyro}) {
    const auto& result = (*file)[kind];
    if (!result) continue;
    std::string why;
    if (result->verdict != calib::Verdict::kAccept && !options.force) {
      why = std::string(calib::sensorKey(kind)) + " verdict is " + calib::verdictName(result->verdict) +
            (result->reason.empty() ? "" : " (" + result->reason + ")") + " (--force applies it anyway)";
    } else if (!result->recorded_with && !options.recorded_with_current) {
      why = calib::registerValueFor(*result).message();
    }
    if (!why.empty()) refused += (refused.empty() ? "" : "; ") + why;
  }
  if (!refused.empty()) return Outcome::fail({Exit::kUsage, path + ": " + refused + "; nothing sent"});

  std::vector<RegisterValue> writes;
  std::string s;
  for (auto kind : {calib::SensorKind::kMag, calib::SensorKind::kAccel, calib::SensorKind::kGyro}) {
    const auto& result = (*file)[kind];
    if (!result) continue;
    std::optional<calib::RecordingRegisters> now;
    if (!result->recorded_with) {
      auto read = readRecording(client, kind);
      if (!read) return Outcome::fail(read.failure());
      now = *read;
      s += std::string(calib::sensorKey(kind)) + ": composed with " + calib::recordingRegistersText(kind) +
           " as the device holds them now (--recorded-with-current)\n";
    }
    auto value = calib::registerValueFor(*result, now);
    if (!value) return Outcome::fail({Exit::kUsage, path + " " + calib::sensorKey(kind) + ": " + value.message()});
    // C row-major, then B: the register's field order.
    std::vector<std::string> values;
    std::array<char, 32> buf{};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        std::snprintf(buf.data(), buf.size(), "%.9g", value->C(r, c));
        values.emplace_back(buf.data());
      }
    for (int i = 0; i < 3; ++i) {
      std::snprintf(buf.data(), buf.size(), "%.9g", value->B(i));
      values.emplace_back(buf.data());
    }
    const auto& spec = *protocol::findRegister(calib::compensationRegister(kind));
    auto parsed = parseWriteValues(spec, values);
    if (!parsed)
      return Outcome::fail({Exit::kUsage, path + " " + calib::sensorKey(kind) + ": " + parsed.failure().message});
    writes.push_back(*parsed);
  }
  if (writes.empty()) return Outcome::fail({Exit::kUsage, path + " holds no mag, accel or gyro result: nothing to apply"});
  for (const auto& w : writes) {
    auto before = client.read(w.spec());
    if (!before) return Outcome::fail(before.failure());
    auto back = client.write(w);
    if (!back) {
      Outcome o = Outcome::fail(back.failure());
      o.text = s;
      return o;
    }
    std::string changes = fieldChanges(*before, *back);
    s += registerTitle(w.spec()) + " written and read back" + (changes.empty() ? " (unchanged)" : ": " + changes) + "\n";
  }
  if (options.save) {
    auto saved = client.command(reg_request_t::OP_WRITE_SETTINGS);
    if (!saved) {
      Outcome o = Outcome::fail(saved.failure());
      o.text = s;
      return o;
    }
    s += "saved to flash (Write Settings)\n";
  } else {
    s += "not saved: a reset restores the previous compensation (--save, or `vnctl save`, keeps it)\n";
  }
  return Outcome::done(s);
}

}  // namespace vn::ctl
