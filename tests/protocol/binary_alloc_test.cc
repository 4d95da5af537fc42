// decodePacket and encodePacket must not allocate on the hot path (800 Hz
// packets): this program replaces the global operator new to count calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>
#include <random>
#include <vector>

#include "binary_test_util.h"
#include "vn/protocol/binary_output.h"

#include "../support/allocation_counter.h"

namespace vn::protocol::binary {
namespace {

TEST(BinaryAllocation, DecodeAndEncodeDoNotAllocate) {
  std::mt19937_64 rng(7);
  auto in = std::make_unique<BinaryOutput>();
  auto out = std::make_unique<BinaryOutput>();
  testing::randomFill(*in, rng);
  OutputSelection all;
  all.fields = {0x7FFF, 0x03FF, 0x07FF, 0xFFFF, 0x11FE, 0x07FF};
  std::vector<std::uint8_t> buf(kMaxPacketSize);

  long before = vn::test::allocations();
  auto n = encodePacket(all, *in, buf);
  Status s = decodePacket(std::span(buf).first(n.ok() ? *n : 0), *out);
  long after = vn::test::allocations();
  ASSERT_TRUE(n.ok());
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(after - before, 0);

  // The counter works: an error message does allocate.
  before = vn::test::allocations();
  Status bad = decodePacket(std::span(buf).first(*n - 1), *out);
  EXPECT_FALSE(bad.ok());
  EXPECT_GT(vn::test::allocations() - before, 0);
}

}  // namespace
}  // namespace vn::protocol::binary
