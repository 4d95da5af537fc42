// Building messages must not allocate per packet (800 Hz): the global
// operator new counts calls around decode + build (support/allocation_counter.h).
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "../protocol/binary_test_util.h"
#include "../support/allocation_counter.h"
#include "vn/driver/clock_offset.h"
#include "vn/driver/message_builder.h"
#include "vn/driver/rate_meter.h"
#include "vn/protocol/binary_output.h"

namespace vn::driver {
namespace {

namespace bin = vn::protocol::binary;

TEST(MessageAllocation, DecodeAndBuildEveryMessageDoNotAllocate) {
  std::mt19937_64 rng(11);
  auto in = std::make_unique<bin::BinaryOutput>();
  auto out = std::make_unique<bin::BinaryOutput>();
  bin::testing::randomFill(*in, rng);
  in->gnss.sat_info.num_sats = 255;
  in->gnss.raw_meas.num_sats = 255;
  bin::OutputSelection all;
  all.fields = {0x7FFF, 0x03FF, 0x07FF, 0xFFFF, 0x11FE, 0x07FF};
  std::vector<std::uint8_t> buf(bin::kMaxPacketSize);
  auto n = bin::encodePacket(all, *in, buf);
  ASSERT_TRUE(n.ok()) << n.message();
  MessageBuilder builder;

  long before = vn::test::allocations();
  for (int i = 0; i < 10; ++i) {
    if (!bin::decodePacket(std::span(buf).first(*n), *out).ok()) break;
    builder.build(*out, 1000 + i);
  }
  long after = vn::test::allocations();
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(builder.gnssRaw().sats.size(), 255u);
  EXPECT_EQ(builder.imu().utime, 1009);

  // The counter works: growing a vector past its capacity allocates.
  before = vn::test::allocations();
  std::vector<int> grow;
  grow.push_back(1);
  EXPECT_GT(vn::test::allocations() - before, 0);
}

TEST(MessageAllocation, ClockOffsetAndRatesDoNotAllocatePerPacket) {
  ClockOffset clock;
  ChannelRates rates;
  const int imu = rates.add("VN200_IMU");
  const int ins = rates.add("VN200_INS");
  vn::status_t status{};
  rates.fill(0, status);  // the first fill sizes the strings and vectors
  std::uint64_t sum = 0;  // unsigned: 40 000 host times overflow a signed sum
  long before = vn::test::allocations();
  for (std::int64_t i = 0; i < 40'000; ++i) {  // 50 s at 800 Hz: the bucket ring wraps
    const std::int64_t device_ns = 1'000'000'000 + i * 1'250'000;
    const std::int64_t host_us = 1'765'000'000'000'000 + device_ns / 1000 + (i * 7919) % 900;
    clock.add(host_us, device_ns);
    sum += static_cast<std::uint64_t>(*clock.map(device_ns));
    rates.count(imu, host_us);
    if (i % 2 == 0) rates.count(ins, host_us);
    if (i % 800 == 0) rates.fill(host_us, status);
  }
  long after = vn::test::allocations();
  EXPECT_EQ(after - before, 0);
  EXPECT_NE(sum, 0u);
  EXPECT_NEAR(status.rates_hz[0], 800.0f, 1.0f);
  EXPECT_NEAR(status.rates_hz[1], 400.0f, 1.0f);
}

}  // namespace
}  // namespace vn::driver
