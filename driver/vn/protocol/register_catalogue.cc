#include "vn/protocol/register_catalogue.h"

#include <algorithm>

namespace vn::protocol {
namespace {

// Name comparison for vnctl: case and the manual's punctuation do not count.
bool skipped(char c) { return c == ' ' || c == '-' || c == ',' || c == '/' || c == '_'; }
char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

bool sameName(std::string_view a, std::string_view b) {
  std::size_t i = 0, j = 0;
  for (;;) {
    while (i < a.size() && skipped(a[i])) ++i;
    while (j < b.size() && skipped(b[j])) ++j;
    if (i == a.size() || j == b.size()) return i == a.size() && j == b.size();
    if (lower(a[i]) != lower(b[j])) return false;
    ++i;
    ++j;
  }
}

}  // namespace

std::string_view subsystemName(Subsystem subsystem) {
  switch (subsystem) {
    case Subsystem::kSystem: return "System";
    case Subsystem::kImu: return "IMU";
    case Subsystem::kGnss: return "GNSS";
    case Subsystem::kAttitude: return "Attitude";
    case Subsystem::kIns: return "INS";
    case Subsystem::kHardSoftIron: return "Hard/Soft Iron Estimator";
    case Subsystem::kWorldModel: return "World Magnetic & Gravity Module";
  }
  return "Unknown";
}

std::string_view fieldTypeName(FieldType type) {
  switch (type) {
    case FieldType::kU8: return "uint8";
    case FieldType::kU16: return "uint16";
    case FieldType::kU32: return "uint32";
    case FieldType::kS8: return "int8";
    case FieldType::kS16: return "int16";
    case FieldType::kS32: return "int32";
    case FieldType::kFloat: return "float";
    case FieldType::kDouble: return "double";
    case FieldType::kChars: return "char";
    case FieldType::kHex8: return "hex8";
    case FieldType::kHex16: return "hex16";
    case FieldType::kHex32: return "hex32";
  }
  return "unknown";
}

std::size_t fieldTypeSize(FieldType type) {
  switch (type) {
    case FieldType::kU8:
    case FieldType::kS8:
    case FieldType::kHex8:
    case FieldType::kChars: return 1;
    case FieldType::kU16:
    case FieldType::kS16:
    case FieldType::kHex16: return 2;
    case FieldType::kU32:
    case FieldType::kS32:
    case FieldType::kHex32:
    case FieldType::kFloat: return 4;
    case FieldType::kDouble: return 8;
  }
  return 0;
}

bool isReal(FieldType type) { return type == FieldType::kFloat || type == FieldType::kDouble; }
bool isInteger(FieldType type) { return !isReal(type) && type != FieldType::kChars; }

std::size_t RegisterSpec::requiredFields() const {
  if (repeats_last) return fields.size() - 1;
  return static_cast<std::size_t>(std::count_if(fields.begin(), fields.end(), [](const FieldSpec& f) { return !f.optional; }));
}

std::size_t RegisterSpec::maxFields() const {
  return repeats_last ? fields.size() - 1 + kMaxOutputFieldWords : fields.size();
}

const RegisterSpec* findRegister(int id) {
  auto table = allRegisters();
  auto it = std::lower_bound(table.begin(), table.end(), id, [](const RegisterSpec& r, int v) { return r.id < v; });
  return it != table.end() && it->id == id ? &*it : nullptr;
}

const RegisterSpec* findRegister(std::string_view name) {
  for (const RegisterSpec& r : allRegisters()) {
    if (sameName(name, r.name) || sameName(name, r.short_name) || (!r.alias.empty() && sameName(name, r.alias)))
      return &r;
  }
  return nullptr;
}

int fieldIndex(const RegisterSpec& spec, std::string_view field_name) {
  for (std::size_t i = 0; i < spec.fields.size(); ++i)
    if (sameName(field_name, spec.fields[i].name)) return static_cast<int>(i);
  return -1;
}

}  // namespace vn::protocol
