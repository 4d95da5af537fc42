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

namespace {
std::atomic<long> g_allocations{0};
}

// GCC pairs the replaced new/delete with malloc/free and, once inlined
// (sanitizer builds), warns about the very pairing a replacement requires.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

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

  long before = g_allocations.load();
  auto n = encodePacket(all, *in, buf);
  Status s = decodePacket(std::span(buf).first(n.ok() ? *n : 0), *out);
  long after = g_allocations.load();
  ASSERT_TRUE(n.ok());
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(after - before, 0);

  // The counter works: an error message does allocate.
  before = g_allocations.load();
  Status bad = decodePacket(std::span(buf).first(*n - 1), *out);
  EXPECT_FALSE(bad.ok());
  EXPECT_GT(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace vn::protocol::binary
