// docs/channels.md maps every binary output field of the protocol library's
// table (manual 4.4-4.9) to the message members that carry it; these tests
// read that table and hold it against vn::protocol::binary::fieldInfo and the
// .lcm sources, so neither the document nor the messages can drift.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../support/channel_map_table.h"
#include "lcm_source.h"
#include "vn/protocol/binary_layout.h"

namespace {

using vn::protocol::binary::fieldInfo;
using vn::protocol::binary::FieldInfo;
using vn::protocol::binary::Group;
using vn::protocol::binary::kGroupCount;
using vn::test::LcmStruct;

using Row = vn::test::ChannelMapRow;

std::vector<Row> readMap() { return vn::test::readChannelMap(std::string(VN_SOURCE_DIR) + "/docs/channels.md"); }

class ChannelMap : public ::testing::Test {
 protected:
  void SetUp() override {
    rows_ = readMap();
    structs_ = vn::test::parseAllLcm();
  }
  const FieldInfo* info(const Row& r) const { return fieldInfo(static_cast<Group>(r.group - 1), r.bit); }

  std::vector<Row> rows_;
  std::map<std::string, LcmStruct> structs_;
};

// Bytes one member can hold: its type's width times its fixed dimensions
// (a nested type counts its own members); 0 for strings and variable arrays.
int capacity(const std::map<std::string, LcmStruct>& all, const vn::test::LcmMember& m) {
  static const std::map<std::string, int> kWidth = {{"boolean", 1}, {"byte", 1},  {"int8_t", 1},
                                                    {"int16_t", 2}, {"int32_t", 4}, {"int64_t", 8},
                                                    {"float", 4},   {"double", 8},  {"string", 0}};
  int count = 1;
  for (const std::string& d : m.dims) {
    if (d.empty() || !isdigit(static_cast<unsigned char>(d[0]))) return 0;
    count *= std::stoi(d);
  }
  auto width = kWidth.find(m.type);
  if (width != kWidth.end()) return count * width->second;
  std::string type = m.type.rfind("vn.", 0) == 0 ? m.type.substr(3) : m.type;
  auto nested = all.find(type);
  if (nested == all.end()) return -1000000;  // an unknown type fails every size check
  int total = 0;
  for (const auto& inner : nested->second.members) total += capacity(all, inner);
  return count * total;
}

TEST_F(ChannelMap, TableParses) {
  ASSERT_GT(rows_.size(), 60u) << "docs/channels.md: no field map table found";
  for (const auto& [name, s] : structs_) EXPECT_EQ(name.rfind("<unparsed", 0), std::string::npos) << name;
}

TEST_F(ChannelMap, NamesEveryDefinedFieldOnce) {
  std::map<std::pair<int, int>, int> seen;
  for (const Row& r : rows_) ++seen[{r.group, r.bit}];
  int defined = 0;
  for (int g = 0; g < kGroupCount; ++g) {
    for (int bit = 0; bit < 32; ++bit) {
      const FieldInfo* f = fieldInfo(static_cast<Group>(g), bit);
      int rows = seen.count({g + 1, bit}) ? seen[{g + 1, bit}] : 0;
      if (f) {
        ++defined;
        EXPECT_EQ(rows, 1) << "group " << g + 1 << " bit " << bit << " (" << f->name << ") needs one row";
      } else {
        EXPECT_EQ(rows, 0) << "group " << g + 1 << " bit " << bit << " is reserved but has a row";
      }
    }
  }
  EXPECT_EQ(defined, 15 + 10 + 11 + 16 + 9 + 11);  // per group, counted from manual 4.4-4.9
}

TEST_F(ChannelMap, FieldAndGroupNamesAreTheLibrarys) {
  for (const Row& r : rows_) {
    const FieldInfo* f = info(r);
    ASSERT_NE(f, nullptr) << "docs/channels.md:" << r.line;
    EXPECT_EQ(r.field, f->name) << "docs/channels.md:" << r.line;
    EXPECT_EQ(r.group_label, vn::protocol::binary::groupName(static_cast<Group>(r.group - 1)))
        << "docs/channels.md:" << r.line;
  }
}

TEST_F(ChannelMap, EveryMemberAndFlagExists) {
  for (const Row& r : rows_) {
    auto s = structs_.find(r.message);
    ASSERT_NE(s, structs_.end()) << "docs/channels.md:" << r.line << ": no lcmtypes/" << r.message << ".lcm";
    ASSERT_FALSE(r.members.empty());
    for (const std::string& m : r.members)
      EXPECT_NE(s->second.member(m), nullptr) << "docs/channels.md:" << r.line << ": " << r.message << " has no " << m;
    ASSERT_FALSE(r.presence.empty());
    for (const std::string& p : r.presence) {
      if (p == "message") {
        // Only a variable field gets a message of its own, and that message is published.
        const FieldInfo* f = info(r);
        ASSERT_NE(f, nullptr);
        EXPECT_TRUE(f->variable()) << "docs/channels.md:" << r.line;
        EXPECT_NE(s->second.member("utime"), nullptr) << "docs/channels.md:" << r.line;
        continue;
      }
      const vn::test::LcmMember* flag = s->second.member(p);
      ASSERT_NE(flag, nullptr) << "docs/channels.md:" << r.line << ": " << r.message << " has no flag " << p;
      EXPECT_EQ(flag->type, "boolean") << p;
      EXPECT_EQ(p.rfind("has_", 0), 0u) << p;
    }
  }
}

TEST_F(ChannelMap, MembersHoldTheWholeField) {
  // Members may be wider than the wire (u8 -> int16_t), never narrower, so a
  // row that forgets part of a field (e.g. dtime of DeltaThetaVel) fails.
  for (const Row& r : rows_) {
    const FieldInfo* f = info(r);
    auto s = structs_.find(r.message);
    ASSERT_TRUE(f && s != structs_.end()) << "docs/channels.md:" << r.line;
    int fixed = 0;
    const vn::test::LcmMember* elements = nullptr;
    for (const std::string& name : r.members) {
      const vn::test::LcmMember* m = s->second.member(name);
      ASSERT_NE(m, nullptr);
      if (!m->dims.empty() && !isdigit(static_cast<unsigned char>(m->dims[0][0])))
        elements = m;
      else
        fixed += capacity(structs_, *m);
    }
    if (f->variable()) {
      // The reserved byte before the elements carries nothing.
      EXPECT_GE(fixed + 1, f->size) << r.field;
      ASSERT_NE(elements, nullptr) << r.field << ": no variable-length member for the elements";
      vn::test::LcmMember one = *elements;
      one.dims.clear();
      EXPECT_GE(capacity(structs_, one), f->element_size) << r.field;
    } else {
      EXPECT_EQ(elements, nullptr) << r.field;
      EXPECT_GE(fixed, f->size) << "docs/channels.md:" << r.line << ": " << r.field;
    }
  }
}

TEST_F(ChannelMap, DriverMessagesHaveNoUnmappedData) {
  // The reverse direction: every member of the driver's data messages is in
  // the table, or is one of the few that say where the data came from.
  std::map<std::string, std::set<std::string>> mapped;
  for (const Row& r : rows_) {
    for (const std::string& m : r.members) mapped[r.message].insert(m);
    for (const std::string& p : r.presence) mapped[r.message].insert(p);
  }
  const auto derived = vn::test::readDerivedMembers(std::string(VN_SOURCE_DIR) + "/docs/channels.md");
  for (const Row& r : derived) {
    for (const std::string& m : r.members) mapped[r.message].insert(m);
    for (const std::string& p : r.presence) mapped[r.message].insert(p);
  }
  const std::set<std::string> metadata = {"utime", "time", "binary_output", "delta_frame"};
  for (const char* name : {"device_time_t", "imu_t", "gnss_t", "gnss_sat_info_t", "gnss_raw_t", "ins_t"}) {
    auto s = structs_.find(name);
    ASSERT_NE(s, structs_.end()) << name;
    for (const auto& m : s->second.members)
      EXPECT_TRUE(mapped[name].count(m.name) || metadata.count(m.name)) << name << "." << m.name
                                                                        << " is in no row of docs/channels.md";
  }
}

TEST_F(ChannelMap, DerivedMembersExistWithTheirFlags) {
  // docs/channels.md "Derived members": each named member and flag is in the
  // struct, the flag a boolean, and none of them is also a field's member.
  const auto derived = vn::test::readDerivedMembers(std::string(VN_SOURCE_DIR) + "/docs/channels.md");
  ASSERT_FALSE(derived.empty()) << "docs/channels.md: no Derived members table";
  for (const Row& r : derived) {
    SCOPED_TRACE("docs/channels.md:" + std::to_string(r.line));
    auto s = structs_.find(r.message);
    ASSERT_NE(s, structs_.end()) << r.message;
    for (const std::string& m : r.members) EXPECT_NE(s->second.member(m), nullptr) << r.message << "." << m;
    for (const std::string& p : r.presence) {
      const vn::test::LcmMember* flag = s->second.member(p);
      ASSERT_NE(flag, nullptr) << r.message << "." << p;
      EXPECT_EQ(flag->type, "boolean") << p;
    }
    for (const Row& field : rows_)
      for (const std::string& m : r.members)
        EXPECT_TRUE(field.message != r.message ||
                    std::find(field.members.begin(), field.members.end(), m) == field.members.end())
            << m << " is both derived and carried by " << field.field;
  }
  // The clock-offset mapping (clock_offset.h) reaches consumers in the time block.
  const vn::test::LcmMember* host_time = structs_.at("device_time_t").member("host_time_us");
  ASSERT_NE(host_time, nullptr);
  EXPECT_EQ(host_time->type, "int64_t");
}

TEST_F(ChannelMap, DriverMessagesCarryTheDeviceTime) {
  for (const char* name : {"timing_t", "imu_t", "gnss_t", "gnss_sat_info_t", "gnss_raw_t", "ins_t"}) {
    auto s = structs_.find(name);
    ASSERT_NE(s, structs_.end()) << name;
    const vn::test::LcmMember* utime = s->second.member("utime");
    const vn::test::LcmMember* time = s->second.member("time");
    ASSERT_TRUE(utime && time) << name;
    EXPECT_EQ(utime->type, "int64_t");
    EXPECT_EQ(time->type, "device_time_t");
    EXPECT_EQ(s->second.members.front().name, "utime") << name;
  }
}

TEST(Messages, EveryPublishedTypeStartsWithUtime) {
  // Types nested in others (never published alone) are the only exceptions.
  const std::set<std::string> nested = {"utc_time_t", "device_time_t", "gnss_sat_t", "gnss_raw_sat_t"};
  for (const auto& [name, s] : vn::test::parseAllLcm()) {
    if (nested.count(name)) {
      EXPECT_EQ(s.member("utime"), nullptr) << name;
      continue;
    }
    ASSERT_FALSE(s.members.empty()) << name;
    EXPECT_EQ(s.members.front().name, "utime") << name;
    EXPECT_EQ(s.members.front().type, "int64_t") << name;
  }
}

}  // namespace
