// MessageBuilder against the field map table of docs/channels.md, row by
// row: a packet carrying only that row's field (every quantity non-zero)
// makes exactly the row's message, sets exactly the row's has_* flags, fills
// the row's members with non-zero values and leaves every other member 0.
// The table is the expectation; the builder's code is not consulted.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../support/channel_map_table.h"
#include "../lcmtypes/message_fill.h"
#include "../protocol/binary_test_util.h"
#include "vn/driver/message_builder.h"
#include "vn/protocol/binary_output.h"

namespace vn::driver {
namespace {

namespace bin = vn::protocol::binary;

using Row = vn::test::ChannelMapRow;

std::vector<Row> readMap() { return vn::test::readChannelMap(std::string(VN_SOURCE_DIR) + "/docs/channels.md"); }

// "a.b[2].c=v" -> "a", "time.x[0]=v" -> "x" when `in_time`.
std::string topMember(const std::string& path, bool in_time) {
  std::string p = path;
  if (in_time) {
    if (p.rfind("time.", 0) != 0) return "";
    p = p.substr(5);
  }
  return p.substr(0, p.find_first_of(".[="));
}

bool isZero(const std::string& entry) {
  const std::string v = entry.substr(entry.find('=') + 1);
  return v == "0" || v == "0x0p+0" || v == "-0x0p+0";
}

// Every quantity non-zero: random bits, then the few small fields that
// could come out 0 made non-zero.
std::unique_ptr<bin::BinaryOutput> nonZeroOutput() {
  std::mt19937_64 rng(2024);
  auto o = std::make_unique<bin::BinaryOutput>();
  bin::testing::randomFill(*o, rng);
  o->gnss.sat_info.num_sats = 3;
  o->gnss.raw_meas.num_sats = 2;
  o->gnss.fix = bin::GnssFix::k3D;
  return o;
}

template <class M>
std::vector<std::string> flat(const M& m) {
  M copy = m;
  return vn::test::flatten(copy).out;
}

TEST(ChannelMapBuilder, EveryRowMakesItsMessageFlagsAndMembers) {
  const std::vector<Row> rows = readMap();
  ASSERT_GT(rows.size(), 60u) << "docs/channels.md: no field map table found";
  auto out = nonZeroOutput();
  MessageBuilder builder{MessageBuilderOptions{1, vn::imu_t::DELTA_FRAME_BODY}};
  for (const Row& r : rows) {
    SCOPED_TRACE("docs/channels.md:" + std::to_string(r.line) + " " + r.field);
    out->present = bin::OutputSelection{}.set(static_cast<bin::Group>(r.group - 1), r.bit);
    const MessageSet made = builder.build(*out, 4242);

    const bool in_time = r.message == "device_time_t";
    MessageSet expected;
    std::vector<std::string> entries;
    if (in_time) {
      expected.add(Message::kTiming);
      entries = flat(builder.timing());
    } else if (r.message == "imu_t") {
      expected.add(Message::kImu);
      entries = flat(builder.imu());
    } else if (r.message == "gnss_t") {
      expected.add(Message::kGnss);
      entries = flat(builder.gnss());
    } else if (r.message == "gnss_sat_info_t") {
      expected.add(Message::kGnssSatInfo);
      entries = flat(builder.gnssSatInfo());
    } else if (r.message == "gnss_raw_t") {
      expected.add(Message::kGnssRaw);
      entries = flat(builder.gnssRaw());
    } else if (r.message == "ins_t") {
      expected.add(Message::kIns);
      entries = flat(builder.ins());
    } else {
      ADD_FAILURE() << "unknown message " << r.message;
      continue;
    }
    EXPECT_EQ(made, expected);
    const bool whole_message = r.presence.size() == 1 && r.presence[0] == "message";

    for (const std::string& member : r.members) {
      bool found = false, non_zero = false;
      for (const std::string& e : entries)
        if (topMember(e, in_time) == member) {
          found = true;
          non_zero |= !isZero(e);
        }
      EXPECT_TRUE(found) << member;
      EXPECT_TRUE(non_zero) << member << " reads 0";
    }
    for (const std::string& e : entries) {
      const std::string top = topMember(e, in_time);
      if (top.empty()) continue;  // outside the time block of a time row
      const bool listed_flag = std::find(r.presence.begin(), r.presence.end(), top) != r.presence.end();
      const bool listed_member = std::find(r.members.begin(), r.members.end(), top) != r.members.end();
      if (!in_time && top == "time") {
        // A field outside the Time group: the nested time block is all absent.
        if (topMember(e, true) == "binary_output")
          EXPECT_EQ(e, "time.binary_output=1");
        else
          EXPECT_TRUE(isZero(e)) << e;
      } else if (top.rfind("has_", 0) == 0) {
        EXPECT_EQ(e.substr(e.find('=') + 1), listed_flag ? "1" : "0") << e;
      } else if (top == "utime") {
        EXPECT_EQ(e, "utime=4242");
      } else if (top == "binary_output") {
        EXPECT_EQ(e, in_time ? "time.binary_output=1" : "binary_output=1");
      } else if (top == "delta_frame") {
        EXPECT_EQ(e, "delta_frame=0");
      } else if (!listed_member && !whole_message) {
        EXPECT_TRUE(isZero(e)) << e << " is not in the row, so it should read 0";
      }
    }
  }
}

}  // namespace
}  // namespace vn::driver
