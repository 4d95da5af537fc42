// The parse path allocates nothing: global operator new is counted while
// good lines of every kind are parsed (and async outputs formatted).  Its own
// program, because it replaces the global allocation functions.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string_view>

#include "vn/protocol/ascii_command.h"
#include "vn/protocol/ascii_message.h"
#include "vn/protocol/async_ascii.h"

#include "../support/allocation_counter.h"

namespace vn::protocol::ascii {
namespace {

TEST(AsciiAllocation, ParsingGoodLinesAllocatesNothing) {
  constexpr std::string_view kCommand = "$VNWRG,75,1,160,1D,0001,000C,8006,0001,0014*XX\r\n";
  constexpr std::string_view kPortRead = "$VNRRG,05,2*XX\r\n";  // a read naming the serial port
  constexpr std::string_view kReply = "$VNRRG,08,-114.314,+000.058,-001.773*5F\r\n";
  constexpr std::string_view kError = "$VNERR,03*72\r\n";
  constexpr std::string_view kYpr = "$VNYPR,+010.071,+000.278,-002.026,T1162704,S0000*50\r\n";
  constexpr std::string_view kGps =
      "$VNGPS,333733.000159,1694,3,05,+32.95622080,-096.71415970,+00169.457,-000.850,-000.580,-002.860,+005.573,"
      "+003.644,+009.760,+003.320,2.00E-08*2C\r\n";
  char out[kMaxLineLength];
  // One round first, so nothing lazily initialised is counted.
  ASSERT_TRUE(parseAsync(kGps).ok()) << parseAsync(kGps).message();

  const long before = vn::test::allocations();
  bool ok = true;
  for (int i = 0; i < 100; ++i) {
    ok &= parseLine(kReply).ok();
    ok &= parseCommand(kCommand).ok();
    ok &= parseCommand(kPortRead).ok();
    ok &= parseResponse(kReply).ok();
    ok &= parseResponse(kError).ok();
    auto ypr = parseAsync(kYpr);
    ok &= ypr.ok();
    auto gps = parseAsync(kGps);
    ok &= gps.ok();
    if (gps.ok()) ok &= formatAsync(*gps, out).ok();
    if (ypr.ok()) ok &= formatAsync(*ypr, out).ok();
    ok &= formatCommand(readRegister(8), Checksum::kCrc16, out).ok();
    ok &= formatCommand(readRegister(5, 2), Checksum::k8Bit, out).ok();
  }
  const long after = vn::test::allocations();
  EXPECT_TRUE(ok);
  EXPECT_EQ(after - before, 0);
}

TEST(AsciiAllocation, CounterWorks) {
  // The count must be able to fail: an error message is a std::string.
  const long before = vn::test::allocations();
  auto r = parseLine("$VNRRG,8*4A");
  EXPECT_FALSE(r.ok());
  EXPECT_GT(vn::test::allocations() - before, 0);
}

}  // namespace
}  // namespace vn::protocol::ascii
