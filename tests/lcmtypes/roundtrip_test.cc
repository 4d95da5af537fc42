// Every vnstack LCM type survives encode -> decode with non-trivial values in
// every member, rejects a wrong fingerprint and a truncated buffer, and the
// members the test fills are exactly those of the .lcm source.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "lcm_source.h"
#include "message_fill.h"

namespace {

using vn::test::AllTypes;
using vn::test::encode;
using vn::test::Filler;
using vn::test::Flattener;
using vn::test::flatten;
using vn::test::TypeNames;
using vn::test::visit;

template <class T>
class RoundTrip : public ::testing::Test {};

TYPED_TEST_SUITE(RoundTrip, AllTypes, TypeNames);

TYPED_TEST(RoundTrip, EveryMemberSurvivesEncodeDecode) {
  TypeParam in{};
  Filler filler;
  visit(in, filler);
  Flattener expected = flatten(in);
  ASSERT_FALSE(expected.any_zero) << "the filler left a member at zero";
  ASSERT_GT(expected.out.size(), 3u);

  std::vector<std::uint8_t> bytes = encode(in);
  TypeParam out{};
  ASSERT_EQ(out.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  EXPECT_EQ(flatten(out).out, expected.out);
  EXPECT_EQ(encode(out), bytes);
}

TYPED_TEST(RoundTrip, FilledMembersAreTheLcmSourceMembers) {
  TypeParam m{};
  Filler filler;
  visit(m, filler);
  vn::test::LcmStruct source =
      vn::test::parseLcmFile(vn::test::lcmDir() + "/" + std::string(TypeParam::getTypeName()) + ".lcm");
  ASSERT_EQ(source.name, TypeParam::getTypeName());
  EXPECT_EQ(source.package, "vn");
  std::set<std::string> declared;
  for (const auto& member : source.members) declared.insert(member.name);
  EXPECT_EQ(filler.top_level, declared);
}

TYPED_TEST(RoundTrip, RejectsAnotherTypesFingerprint) {
  TypeParam in{};
  Filler filler;
  visit(in, filler);
  std::vector<std::uint8_t> bytes = encode(in);
  bytes[7] ^= 0x01;  // the fingerprint is the first 8 bytes, big-endian
  TypeParam out{};
  EXPECT_LT(out.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
}

TYPED_TEST(RoundTrip, RejectsEveryTruncation) {
  TypeParam in{};
  Filler filler;
  visit(in, filler);
  std::vector<std::uint8_t> bytes = encode(in);
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    // A fresh copy of only n bytes, so a read past it is caught by ASan.
    std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    TypeParam out{};
    EXPECT_LT(out.decode(cut.data(), 0, static_cast<int>(n)), 0) << "decoded from " << n << " of "
                                                                  << bytes.size() << " bytes";
  }
}

TEST(RoundTrip, NegativeElementCountThrowsInsteadOfReading) {
  // lcm-gen 1.3's decode resizes the vector to the signed count before
  // reading: a corrupt negative count throws std::length_error (a consumer's
  // handler must not assume decode never throws), and nothing is read.
  vn::gnss_sat_info_t empty{};
  std::vector<std::uint8_t> bytes = encode(empty);
  ASSERT_EQ(empty.num_sats, 0);
  bytes[bytes.size() - 2] = 0xFF;  // num_sats is the last member: big-endian int16 -1
  bytes[bytes.size() - 1] = 0xFF;
  vn::gnss_sat_info_t out{};
  EXPECT_THROW(out.decode(bytes.data(), 0, static_cast<int>(bytes.size())), std::length_error);
}

TEST(RoundTrip, EveryLcmSourceIsInTheTypeList) {
  // A new .lcm file must be added to AllTypes above (and so gets tested).
  std::set<std::string> listed = {"utc_time_t", "device_time_t", "timing_t", "imu_t", "gnss_t", "gnss_sat_t",
                                  "gnss_sat_info_t", "gnss_raw_sat_t", "gnss_raw_t", "ins_t", "status_t",
                                  "reg_request_t", "reg_reply_t", "ins_state_t", "heave_t", "calibration_t",
                                  "sim_truth_t"};
  std::set<std::string> sources;
  for (const auto& [name, s] : vn::test::parseAllLcm()) sources.insert(name);
  EXPECT_EQ(sources, listed);
}

}  // namespace
