#include "vn/calib/calibration_result.h"

#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "vn/protocol/file_replacement.h"

namespace vn::calib {
namespace {

constexpr SensorKind kKinds[] = {SensorKind::kMag, SensorKind::kAccel, SensorKind::kGyro};

YAML::Node matrixNode(const Eigen::Matrix3d& m) {
  YAML::Node rows(YAML::NodeType::Sequence);
  for (int r = 0; r < 3; ++r) {
    YAML::Node row(YAML::NodeType::Sequence);
    row.SetStyle(YAML::EmitterStyle::Flow);
    for (int c = 0; c < 3; ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  rows.SetStyle(YAML::EmitterStyle::Flow);
  return rows;
}

YAML::Node vectorNode(const Eigen::Vector3d& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  for (int i = 0; i < 3; ++i) n.push_back(v(i));
  return n;
}

Result<double> finiteNumber(const YAML::Node& node, const std::string& where) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    return Status::Error(where + ": expected a finite number");
  }
  return value;
}

Result<Eigen::Matrix3d> parseMatrix(const YAML::Node& c, const std::string& where) {
  if (!c || !c.IsSequence() || c.size() != 3) {
    return Status::Error(where + ": must be 3 rows of 3 numbers, [[c00, c01, c02], [c10, c11, c12], [c20, c21, c22]]");
  }
  Eigen::Matrix3d m;
  for (std::size_t row = 0; row < 3; ++row) {
    if (!c[row].IsSequence() || c[row].size() != 3) {
      return Status::Error(where + ": must be 3 rows of 3 numbers; row " + std::to_string(row) + " is not");
    }
    for (std::size_t col = 0; col < 3; ++col) {
      auto v = finiteNumber(c[row][col], where + "[" + std::to_string(row) + "][" + std::to_string(col) + "]");
      if (!v) return v.status();
      m(static_cast<int>(row), static_cast<int>(col)) = *v;
    }
  }
  return m;
}

Result<Eigen::Vector3d> parseVector(const YAML::Node& b, const std::string& where) {
  if (!b || !b.IsSequence() || b.size() != 3) return Status::Error(where + ": must be 3 numbers, [b0, b1, b2]");
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    auto x = finiteNumber(b[i], where + "[" + std::to_string(i) + "]");
    if (!x) return x.status();
    v(static_cast<int>(i)) = *x;
  }
  return v;
}

Result<CompensationResult> parseResult(const YAML::Node& node, SensorKind kind, const std::string& where) {
  if (!node.IsMap()) return Status::Error(where + ": expected a mapping with C and B");
  CompensationResult r;
  r.kind = kind;
  static const char* const kKnown[] = {"register", "C", "B", "reference_norm", "n_samples",
                                       "residual_rms_before", "residual_rms_after", "residual_max_before",
                                       "residual_max_after", "coverage", "condition_number", "verdict",
                                       "reason", "units", "source", "recorded_with", "samples_per_block",
                                       "residual_rms_after_raw"};
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    bool known = false;
    for (const char* k : kKnown) known = known || key == k;
    if (!known) {
      return Status::Error(where + ": unknown key '" + key +
                           "' (expected C, B, register, reference_norm, the residual figures, verdict, reason)");
    }
  }
  if (auto c = parseMatrix(node["C"], where + ".C"); !c) return c.status();
  else r.C = *c;
  if (auto b = parseVector(node["B"], where + ".B"); !b) return b.status();
  else r.B = *b;
  if (const YAML::Node w = node["recorded_with"]) {
    const std::string at = where + ".recorded_with";
    if (!w.IsMap()) return Status::Error(at + ": expected a mapping with C, B and rotation");
    for (const auto& entry : w) {
      const std::string key = entry.first.as<std::string>();
      if (key != "C" && key != "B" && key != "rotation") {
        return Status::Error(at + ": unknown key '" + key + "' (expected C, B, rotation)");
      }
    }
    RecordingRegisters rec;
    if (auto c = parseMatrix(w["C"], at + ".C"); !c) return c.status();
    else rec.C = *c;
    if (auto b = parseVector(w["B"], at + ".B"); !b) return b.status();
    else rec.B = *b;
    if (auto m = parseMatrix(w["rotation"], at + ".rotation"); !m) return m.status();
    else rec.rotation = *m;
    r.recorded_with = rec;
  }
  if (node["register"]) {
    auto v = finiteNumber(node["register"], where + ".register");
    if (!v) return v.status();
    if (*v != compensationRegister(kind)) {
      return Status::Error(where + ".register: " + std::to_string(static_cast<int>(*v)) + " does not hold " +
                           sensorKey(kind) + " compensation; expected " + std::to_string(compensationRegister(kind)));
    }
  }
  struct Field { const char* key; double* value; };
  const Field fields[] = {{"reference_norm", &r.reference_norm}, {"residual_rms_before", &r.residual_rms_before},
                          {"residual_rms_after", &r.residual_rms_after}, {"residual_max_before", &r.residual_max_before},
                          {"residual_max_after", &r.residual_max_after}, {"coverage", &r.coverage},
                          {"condition_number", &r.condition_number},
                          {"residual_rms_after_raw", &r.residual_rms_after_raw}};
  for (const Field& f : fields) {
    if (!node[f.key]) continue;
    auto v = finiteNumber(node[f.key], where + "." + f.key);
    if (!v) return v.status();
    *f.value = *v;
  }
  if (node["n_samples"]) {
    auto v = finiteNumber(node["n_samples"], where + ".n_samples");
    if (!v) return v.status();
    r.n_samples = static_cast<int>(*v);
  }
  if (!node["residual_rms_after_raw"]) r.residual_rms_after_raw = r.residual_rms_after;
  if (node["samples_per_block"]) {
    auto v = finiteNumber(node["samples_per_block"], where + ".samples_per_block");
    if (!v) return v.status();
    if (*v < 1 || *v != std::floor(*v)) return Status::Error(where + ".samples_per_block: expected a whole number >= 1");
    r.samples_per_block = static_cast<int>(*v);
  }
  // A file without a verdict was not produced by a judged fit: treat it as
  // marginal so that applying it needs no force, but is visible.
  r.verdict = Verdict::kMarginal;
  if (node["verdict"]) {
    const std::string v = node["verdict"].as<std::string>();
    if (v == "accept") r.verdict = Verdict::kAccept;
    else if (v == "marginal") r.verdict = Verdict::kMarginal;
    else if (v == "reject") r.verdict = Verdict::kReject;
    else return Status::Error(where + ".verdict: '" + v + "' is not one of accept, marginal, reject");
  }
  if (node["reason"]) r.reason = node["reason"].as<std::string>();
  return r;
}

}  // namespace

const char* sensorKey(SensorKind kind) {
  switch (kind) {
    case SensorKind::kMag: return "mag";
    case SensorKind::kAccel: return "accel";
    case SensorKind::kGyro: return "gyro";
  }
  return "?";
}

int compensationRegister(SensorKind kind) {
  switch (kind) {
    case SensorKind::kMag: return 23;
    case SensorKind::kAccel: return 25;
    case SensorKind::kGyro: return 84;
  }
  return 0;
}

const char* verdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kAccept: return "accept";
    case Verdict::kMarginal: return "marginal";
    case Verdict::kReject: return "reject";
  }
  return "?";
}

std::optional<CompensationResult>& CalibrationFile::operator[](SensorKind kind) {
  return kind == SensorKind::kMag ? mag : kind == SensorKind::kAccel ? accel : gyro;
}
const std::optional<CompensationResult>& CalibrationFile::operator[](SensorKind kind) const {
  return kind == SensorKind::kMag ? mag : kind == SensorKind::kAccel ? accel : gyro;
}

Status writeCalibrationFile(const std::string& path, const CalibrationFile& file) {
  YAML::Node root(YAML::NodeType::Map);
  for (SensorKind kind : kKinds) {
    const auto& r = file[kind];
    if (!r) continue;
    YAML::Node n;
    n["register"] = compensationRegister(kind);
    n["C"] = matrixNode(r->C);
    n["B"] = vectorNode(r->B);
    n["reference_norm"] = r->reference_norm;
    n["n_samples"] = r->n_samples;
    n["residual_rms_before"] = r->residual_rms_before;
    n["residual_rms_after"] = r->residual_rms_after;
    n["residual_max_before"] = r->residual_max_before;
    n["residual_max_after"] = r->residual_max_after;
    n["coverage"] = r->coverage;
    n["condition_number"] = r->condition_number;
    n["verdict"] = verdictName(r->verdict);
    n["reason"] = r->reason;
    if (r->samples_per_block > 1) {
      n["samples_per_block"] = r->samples_per_block;
      n["residual_rms_after_raw"] = r->residual_rms_after_raw;
    }
    if (r->recorded_with) {
      YAML::Node w;
      w["C"] = matrixNode(r->recorded_with->C);
      w["B"] = vectorNode(r->recorded_with->B);
      w["rotation"] = matrixNode(r->recorded_with->rotation);
      n["recorded_with"] = w;
    }
    root[sensorKey(kind)] = n;
  }
  if (root.size() == 0) return Status::Error("calibration file " + path + ": nothing to write (no mag, accel or gyro result)");
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << root;
  return vn::protocol::replaceFile(path, std::string(out.c_str()) + "\n");
}

Result<CalibrationFile> parseCalibrationYaml(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::Error(origin + ": not valid YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) return Status::Error(origin + ": expected a mapping with mag, accel and/or gyro");
  CalibrationFile file;
  try {
    for (const auto& entry : root) {
      const std::string key = entry.first.as<std::string>();
      bool matched = false;
      for (SensorKind kind : kKinds) {
        if (key != sensorKey(kind)) continue;
        auto r = parseResult(entry.second, kind, origin + ": " + key);
        if (!r) return r.status();
        file[kind] = *r;
        matched = true;
      }
      if (!matched) return Status::Error(origin + ": unknown top-level key '" + key + "' (expected mag, accel or gyro)");
    }
  } catch (const YAML::Exception& e) {
    return Status::Error(origin + ": " + e.msg);
  }
  if (!file.mag && !file.accel && !file.gyro) return Status::Error(origin + ": no mag, accel or gyro result in the file");
  return file;
}

Result<CalibrationFile> readCalibrationFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) return Status::Error("cannot open calibration file " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return parseCalibrationYaml(ss.str(), path);
}

Result<CalibrationFile> replaceableCalibrationFile(const std::string& path) {
  struct stat st {};
  // Missing, or written in place (a device, a FIFO): nothing there to lose.
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size == 0) return CalibrationFile{};
  auto existing = readCalibrationFile(path);
  if (existing) return existing;
  return Status::Error(path + " exists but is not a calibration file (" + existing.message() +
                       "); it is left as it is: give another --out, or move " + path + " away to replace it");
}

}  // namespace vn::calib
