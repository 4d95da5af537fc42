// Counts heap allocations, so a test can show a hot path makes none: read
// vn::test::allocations() before and after the code under test.  The global
// allocation functions that count are replaced once for every test program,
// in allocation_counter.cc (tests/CMakeLists.txt links it into each), since
// the tests of an area share one program.
#pragma once

#include <atomic>

namespace vn::test {
inline std::atomic<long> g_allocations{0};
inline long allocations() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace vn::test
