// OutputGenerator::tick must not allocate (800 Hz): every output kind on, the
// global operator new replaced to count calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "../support/allocation_counter.h"
#include "sim_test_snapshot.h"
#include "vn/protocol/register_value.h"
#include "vn/sim/output_generator.h"

namespace vn::sim {
namespace {

namespace bin = protocol::binary;

TEST(OutputAllocation, TickDoesNotAllocate) {
  auto snapshot = testing::makeSnapshot();
  snapshot->tick_delta_theta = {1e-4, 2e-4, 3e-4};
  snapshot->gnss_updated = true;
  auto regs = std::make_unique<RegisterFile>();
  ASSERT_TRUE(regs->write(6, "30", SerialPort::kOne).ok());  // DTV
  ASSERT_TRUE(regs->write(7, "200", SerialPort::kOne).ok());
  ASSERT_TRUE(regs->write(6, "22", SerialPort::kTwo).ok());  // INS
  ASSERT_TRUE(regs->write(7, "200", SerialPort::kTwo).ok());
  ASSERT_TRUE(regs->write(30, "1,2,0,0,3,0,1", SerialPort::kOne).ok());
  ASSERT_TRUE(regs->write(82, "1,1,1,0,0", SerialPort::kOne).ok());
  ASSERT_TRUE(regs->write(101, "3,5,0,0,1FFFF", SerialPort::kOne).ok());
  bin::OutputSelection sel;
  sel.fields = {0x7FFF, 0x03FF, 0x07FF, 0x3FFF, 0x11FE, 0x07FF};
  for (int n = 1; n <= 3; ++n) {
    regs->set(protocol::binaryOutputValue(*protocol::findRegister(74 + n),
                                          bin::BinaryOutputConfig{3, static_cast<std::uint16_t>(n), sel}));
  }
  auto out = std::make_unique<PortOutputs>();
  auto gen = std::make_unique<OutputGenerator>();
  std::array<char, 256> buf{};
  std::size_t bytes = 0;
  const long before = vn::test::allocations();
  for (std::int64_t t = 0; t < 1600; ++t) {
    snapshot->tick = t;
    out->clear();
    gen->tick(*snapshot, *regs, *out);
    bytes += out->ports[0].size() + out->ports[1].size();
    protocol::ascii::LineWriter w(buf);
    w.header("VNRRG");
    (void)gen->writeRegisterFields(t % 2 ? 80 : 27, w);
  }
  EXPECT_EQ(vn::test::allocations() - before, 0);
  EXPECT_GT(bytes, 1600u * 3u * 100u);  // the outputs really went out
  EXPECT_FALSE(out->ports[0].overflowed());
}

}  // namespace
}  // namespace vn::sim
