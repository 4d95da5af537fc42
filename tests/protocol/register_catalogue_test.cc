// The catalogue against the manual: which registers exist, their access and
// sizes (typed here from the manual's register tables, not from the code),
// layouts that fit, lookups, and the factory defaults.
#include <gtest/gtest.h>

#include <cctype>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "vn/protocol/register_catalogue.h"
#include "vn/protocol/register_value.h"

namespace vn::protocol {
namespace {

// Every register of chapters 5-11, with 30, 33, 239 and 46 from ARCHITECTURE.md.
const std::set<int> kManualIds = {0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  15, 17, 18,  19,  20,  21,  23, 25,
                                  26, 27, 30, 32, 33, 35, 44, 46, 47, 54, 55, 57, 58,  59,  63,  64,  67, 72,
                                  73, 74, 75, 76, 77, 80, 82, 83, 84, 85, 101, 102, 115, 116, 239, 240};
const std::set<int> kReadOnly = {1, 2, 3, 4, 8, 9, 15, 17, 18, 19, 20, 27, 46, 47, 54, 58, 59, 63, 64, 72, 73, 80, 115, 239, 240};

TEST(RegisterCatalogue, HasEveryManualRegisterAndNoOther) {
  std::set<int> ids;
  for (const RegisterSpec& r : allRegisters()) ids.insert(r.id);
  EXPECT_EQ(ids, kManualIds);
  EXPECT_EQ(allRegisters().size(), kManualIds.size());  // no duplicates
}

TEST(RegisterCatalogue, OrderedById) {
  auto table = allRegisters();
  for (std::size_t i = 1; i < table.size(); ++i) EXPECT_LT(table[i - 1].id, table[i].id);
}

TEST(RegisterCatalogue, AccessAsTheManualSays) {
  for (const RegisterSpec& r : allRegisters()) {
    EXPECT_EQ(r.access == Access::kReadOnly, kReadOnly.count(r.id) == 1) << r.id << " " << r.name;
  }
}

TEST(RegisterCatalogue, BinarySizesFromTheManual) {
  // "Size (Bytes)" rows; 1 (24 characters), 30 (seven u8), 33 (three u32),
  // 239 (as 240) have no row.  83 prints 32, but its offsets end at 40 (errata).
  const std::map<int, int> sizes = {
      {0, 20},  {1, 24},  {2, 4},   {3, 4},   {4, 4},   {5, 4},   {6, 4},   {7, 4},   {8, 12},  {9, 16},  {15, 52},
      {17, 12}, {18, 12}, {19, 12}, {20, 36}, {21, 24}, {23, 48}, {25, 48}, {26, 36}, {27, 48}, {30, 7},  {32, 20},
      {33, 12}, {35, 4},  {44, 4},  {47, 48}, {54, 44}, {55, 5},  {57, 12}, {58, 72}, {59, 72}, {63, 72}, {64, 72},
      {67, 4},  {72, 80}, {73, 80}, {74, 28}, {75, 6},  {76, 6},  {77, 6},  {80, 28}, {82, 6},  {83, 40}, {84, 48},
      {85, 15}, {101, 8}, {102, 8}, {115, 12}, {116, 28}, {239, 36}, {240, 36}};
  for (const auto& [id, size] : sizes) EXPECT_EQ(findRegister(id)->binary_size, size) << id;
}

TEST(RegisterCatalogue, FieldsFitAndDoNotOverlap) {
  for (const RegisterSpec& r : allRegisters()) {
    std::vector<bool> used(r.binary_size + 2u * kMaxOutputFieldWords, false);
    std::set<std::string> names;
    for (const FieldSpec& f : r.fields) {
      EXPECT_TRUE(names.insert(std::string(f.name)).second) << r.id << " repeats " << f.name;
      if (f.offset == kAsciiOnly) {
        EXPECT_TRUE(f.optional) << r.id << " " << f.name;
        continue;
      }
      std::size_t size = f.type == FieldType::kChars ? f.length : fieldTypeSize(f.type);
      std::size_t end = f.offset + size;
      if (!(r.repeats_last && &f == &r.fields.back())) {
        EXPECT_LE(end, r.binary_size) << r.id << " " << f.name;
      }
      // Multi-byte fields sit on their natural alignment in every manual table.
      if (f.type != FieldType::kChars) {
        EXPECT_EQ(f.offset % size, 0u) << r.id << " " << f.name;
      }
      for (std::size_t b = f.offset; b < end; ++b) {
        EXPECT_FALSE(used[b]) << r.id << " " << f.name << " overlaps at byte " << b;
        used[b] = true;
      }
    }
  }
}

TEST(RegisterCatalogue, FieldCountsFromTheManualTables) {
  const std::map<int, std::size_t> counts = {
      {0, 1},   {4, 4},   {5, 2},   {30, 7},  {32, 9},  {33, 3},  {54, 11}, {80, 7},  {23, 12},  {26, 9},
      {85, 10}, {82, 5},  {58, 15}, {59, 15}, {55, 5},  {57, 3},  {27, 12}, {15, 13}, {20, 9},   {239, 9},
      {240, 9}, {115, 3}, {35, 4},  {116, 7}, {63, 15}, {64, 15}, {72, 15}, {73, 15}, {67, 4},   {74, 7},
      {44, 3},  {47, 12}, {21, 6},  {83, 9},  {101, 5}, {75, 4}};
  for (const auto& [id, n] : counts) EXPECT_EQ(findRegister(id)->fields.size(), n) << id;
}

TEST(RegisterCatalogue, FindById) {
  ASSERT_NE(findRegister(23), nullptr);
  EXPECT_EQ(findRegister(23)->name, "Magnetometer Compensation");
  EXPECT_EQ(findRegister(23)->short_name, "MagnetometerCompensation");
  EXPECT_EQ(findRegister(23)->subsystem, Subsystem::kImu);
  EXPECT_EQ(findRegister(10), nullptr);
  EXPECT_EQ(findRegister(-1), nullptr);
  EXPECT_EQ(findRegister(241), nullptr);
  EXPECT_EQ(findRegister(1000), nullptr);
}

TEST(RegisterCatalogue, FindByEitherNameIgnoringCase) {
  EXPECT_EQ(findRegister("Magnetometer Compensation")->id, 23);
  EXPECT_EQ(findRegister("magnetometercompensation")->id, 23);
  EXPECT_EQ(findRegister("MAGNETOMETER COMPENSATION")->id, 23);
  EXPECT_EQ(findRegister("Accelerometer Compensation")->id, 25);  // the manual's other name
  EXPECT_EQ(findRegister("yaw pitch roll")->id, 8);
  EXPECT_EQ(findRegister("GNSS Solution - LLA")->id, 58);
  EXPECT_EQ(findRegister("gnsssolutionlla")->id, 58);
  EXPECT_EQ(findRegister("Heave")->id, 115);
  EXPECT_EQ(findRegister("Heave Basic Configuration")->id, 116);
  EXPECT_EQ(findRegister("Binary Output Register 2")->id, 76);
  EXPECT_EQ(findRegister("Communication Protocol Control")->id, 30);
  EXPECT_EQ(findRegister("Synchronization Status")->id, 33);
  EXPECT_EQ(findRegister("Magnetometer Calibration Status")->id, 46);
  EXPECT_EQ(findRegister("Yaw, Pitch, Roll, True Body Acceleration, and Angular Rates")->id, 239);
  EXPECT_EQ(findRegister("No Such Register"), nullptr);
  EXPECT_EQ(findRegister(""), nullptr);
}

TEST(RegisterCatalogue, EveryNameFindsItsOwnRegister) {
  for (const RegisterSpec& r : allRegisters()) {
    EXPECT_EQ(findRegister(r.name), &r) << r.name;
    EXPECT_EQ(findRegister(r.short_name), &r) << r.short_name;
    for (char c : r.short_name) EXPECT_TRUE(std::isalnum(static_cast<unsigned char>(c))) << r.short_name;
  }
}

TEST(RegisterCatalogue, AsyncHeadersMatchTheAdorTable) {
  // Manual 5.2.7: ADOR value -> header.
  const std::map<int, std::pair<int, std::string>> ador = {
      {1, {8, "VNYPR"}},   {2, {9, "VNQTN"}},   {8, {15, "VNQMR"}},  {10, {17, "VNMAG"}}, {11, {18, "VNACC"}},
      {12, {19, "VNGYR"}}, {13, {20, "VNMAR"}}, {14, {27, "VNYMR"}}, {16, {239, "VNYBA"}}, {17, {240, "VNYIA"}},
      {19, {54, "VNIMU"}}, {20, {58, "VNGPS"}}, {21, {59, "VNGPE"}}, {22, {63, "VNINS"}}, {23, {64, "VNINE"}},
      {28, {72, "VNISL"}}, {29, {73, "VNISE"}}, {30, {80, "VNDTV"}}, {34, {115, "VNHVE"}}};
  for (const auto& [value, reg] : ador) {
    const RegisterSpec* r = findRegister(reg.first);
    EXPECT_EQ(r->ador, value) << reg.first;
    EXPECT_EQ(r->async_header, reg.second) << reg.first;
  }
}

TEST(RegisterCatalogue, MatrixFieldsNamedAsTheManual) {
  const RegisterSpec& r = *findRegister(23);
  const char* names[] = {"c00", "c01", "c02", "c10", "c11", "c12", "c20", "c21", "c22", "b0", "b1", "b2"};
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(r.fields[static_cast<std::size_t>(i)].name, names[i]);
    EXPECT_EQ(r.fields[static_cast<std::size_t>(i)].offset, 4 * i);
  }
  EXPECT_EQ(fieldIndex(r, "B1"), 10);
  EXPECT_EQ(fieldIndex(r, "nope"), -1);
}

// --- Factory defaults ----------------------------------------------------------------

TEST(RegisterFactoryDefaults, EveryDefaultIsValid) {
  for (const RegisterSpec& r : allRegisters()) {
    RegisterValue v = factoryDefault(r);
    RegisterStatus s = validate(v);
    EXPECT_TRUE(s.ok()) << r.id << " " << r.name << ": " << s.message();
  }
}

TEST(RegisterFactoryDefaults, AsTheManualListsThem) {
  // Manual 5.4, 6.3, 7.4, 8.4, 9.4, 10.3, 11.2 in the device's formatting;
  // rows with missing values completed per docs/manual-errata.md.
  const std::map<int, std::string> defaults = {
      {0, ""},
      {5, "115200"},
      {6, "22"},  // INS_LLA
      {7, "40"},
      {32, "3,0,0,0,6,1,0,100000000,0"},  // row lists 8 of 9 values and 1000000000 ns
      {30, "0,0,0,0,1,0,1"},              // row lists 6 of 7 values
      {75, "0,0,00"},
      {76, "0,0,00"},
      {77, "0,0,00"},
      {101, "0,0,0,0,0"},
      {102, "0,0,0,0,0"},
      {23, "1,0,0,0,1,0,0,0,1,0,0,0"},
      {25, "1,0,0,0,1,0,0,0,1,0,0,0"},
      {84, "1,0,0,0,1,0,0,0,1,0,0,0"},
      {26, "1,0,0,0,1,0,0,0,1"},
      {85, "0,4,4,4,0,0,3,3,3,0"},  // row lists 9 of 10 values
      {82, "0,0,0,0,0"},            // row lists 4 of 5 values
      {55, "0,0,5,0,1"},
      {57, "+00.000,+00.000,+00.000"},
      {35, "1,1,1,1"},
      {116, "0,0.05,20,0.05,0.08,0,0"},
      {67, "3,0,1,0"},
      {74, "0,0,0,0,0,0,0"},  // row lists 6 of 7 values
      {44, "1,3,5"},
      {21, "1,0,1.8,0,0,-9.793746"},
      {83, "1,1,0,0,1000,0.000,+00.0000000,+000.0000000,+00000.000"},
  };
  for (const auto& [id, text] : defaults) EXPECT_EQ(formatAsciiFields(factoryDefault(*findRegister(id))), text) << id;
}

TEST(RegisterFactoryDefaults, IdentityRegistersHaveSimulatedValues) {
  EXPECT_EQ(formatAsciiFields(factoryDefault(*findRegister(1))), "VN-200T-CR");
  EXPECT_EQ(formatAsciiFields(factoryDefault(*findRegister(2))), "3");
  EXPECT_EQ(formatAsciiFields(factoryDefault(*findRegister(3))), "0100011981");
  EXPECT_EQ(formatAsciiFields(factoryDefault(*findRegister(4))), "2.0.0.1");
  // A measurement register starts at zero; the quaternion at identity.
  EXPECT_EQ(formatAsciiFields(factoryDefault(*findRegister(8))), "+000.000,+000.000,+000.000");
  EXPECT_EQ(formatAsciiFields(factoryDefault(*findRegister(9))), "+0.000000,+0.000000,+0.000000,+1.000000");
}

TEST(RegisterFactoryDefaults, BinaryOutputDefaultSelectsNothing) {
  RegisterResult<BinaryOutputConfig> c = binaryOutputConfig(factoryDefault(*findRegister(75)));
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->async_mode, 0);
  EXPECT_TRUE(c->selection.empty());
}

}  // namespace
}  // namespace vn::protocol
