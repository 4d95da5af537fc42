#include "vn/protocol/spi.h"

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <random>
#include <vector>

namespace vn::protocol::spi {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes request(const Request& r) {
  std::array<std::uint8_t, 300> out{};
  auto n = encodeRequest(r, out);
  EXPECT_TRUE(n.ok()) << n.message();
  return n.ok() ? Bytes(out.begin(), out.begin() + static_cast<long>(*n)) : Bytes{};
}

Bytes response(const Response& r, const ResponseOptions& options = {}) {
  std::array<std::uint8_t, 300> out{};
  auto n = encodeResponse(r, options, out);
  EXPECT_TRUE(n.ok()) << n.message();
  return n.ok() ? Bytes(out.begin(), out.begin() + static_cast<long>(*n)) : Bytes{};
}

// Manual 3.6.3 "SPI Read Register Example": register 5 holds 115200.
TEST(Spi, ManualReadRegister5) {
  EXPECT_EQ(request({Command::kReadRegister, 5, {}}), (Bytes{0x01, 0x05, 0x00, 0x00}));
  EXPECT_EQ(responseLength(Command::kReadRegister, 4), 8u);  // "4 plus the size of the register"

  const Bytes reply = {0x00, 0x01, 0x05, 0x00, 0x00, 0xC2, 0x01, 0x00};
  auto decoded = decodeResponse(reply, Command::kReadRegister, 5, 4);
  ASSERT_TRUE(decoded.ok()) << decoded.message();
  EXPECT_TRUE(decoded->ok());
  ASSERT_EQ(decoded->payload.size(), 4u);
  const std::uint32_t baud = decoded->payload[0] | decoded->payload[1] << 8 | decoded->payload[2] << 16 |
                             static_cast<std::uint32_t>(decoded->payload[3]) << 24;
  EXPECT_EQ(baud, 115200u);

  const std::uint8_t value[] = {0x00, 0xC2, 0x01, 0x00};
  EXPECT_EQ(response({Command::kReadRegister, 5, 0, value, {}, {}}), reply);
}

// Manual 5.1.1 and 5.1.2: the register-5 examples with 9600 (0x2580).
TEST(Spi, ManualReadWriteRegister5At9600) {
  const std::uint8_t value[] = {0x80, 0x25, 0x00, 0x00};
  EXPECT_EQ(response({Command::kReadRegister, 5, 0, value, {}, {}}),
            (Bytes{0x00, 0x01, 0x05, 0x00, 0x80, 0x25, 0x00, 0x00}));
  EXPECT_EQ(request({Command::kWriteRegister, 5, value}), (Bytes{0x02, 0x05, 0x00, 0x00, 0x80, 0x25, 0x00, 0x00}));
  EXPECT_EQ(response({Command::kWriteRegister, 5, 0, value, {}, {}}),
            (Bytes{0x00, 0x02, 0x05, 0x00, 0x80, 0x25, 0x00, 0x00}));
}

// Manual 3.6.3 "SPI Write Register Example": {1, 2, 1, 1} to VPE Basic Control (35).
TEST(Spi, ManualWriteRegister35) {
  const std::uint8_t fields[] = {1, 2, 1, 1};
  const Bytes req = request({Command::kWriteRegister, 35, fields});
  EXPECT_EQ(req, (Bytes{0x02, 0x23, 0x00, 0x00, 0x01, 0x02, 0x01, 0x01}));

  auto split = decodeRequest(req);
  ASSERT_TRUE(split.ok()) << split.message();
  EXPECT_EQ(split->command, Command::kWriteRegister);
  EXPECT_EQ(split->argument, 35);
  EXPECT_EQ(Bytes(split->payload.begin(), split->payload.end()), (Bytes{1, 2, 1, 1}));

  // "the payload of the response packet should be the same as the request".
  const Bytes reply = response({Command::kWriteRegister, 35, 0, split->payload, {}, {}});
  EXPECT_EQ(reply, (Bytes{0x00, 0x02, 0x23, 0x00, 0x01, 0x02, 0x01, 0x01}));
  auto full = decodeResponse(reply, Command::kWriteRegister, 35, 4);
  ASSERT_TRUE(full.ok()) << full.message();
  EXPECT_EQ(Bytes(full->payload.begin(), full->payload.end()), (Bytes{1, 2, 1, 1}));

  // "it is sufficient to just clock in only four bytes".
  auto header = decodeResponse(std::span(reply).first(4), Command::kWriteRegister, 35, 0);
  ASSERT_TRUE(header.ok()) << header.message();
  EXPECT_TRUE(header->ok());
  EXPECT_TRUE(header->payload.empty());
}

// Manual 3.6.3 floating-point example: register 8 (yaw, pitch, roll) as
// three little-endian IEEE floats.  The figure's values were lost; these are
// 3.5.1's -114.314, +0.058, -1.773, with bytes from an independent packer.
TEST(Spi, ManualReadRegister8Floats) {
  const Bytes reply = {0x00, 0x01, 0x08, 0x00, 0xC5, 0xA0, 0xE4, 0xC2, 0x68, 0x91,
                       0x6D, 0x3D, 0xAA, 0xF1, 0xE2, 0xBF};
  EXPECT_EQ(responseLength(Command::kReadRegister, 12), reply.size());
  auto decoded = decodeResponse(reply, Command::kReadRegister, 8, 12);
  ASSERT_TRUE(decoded.ok()) << decoded.message();
  ASSERT_EQ(decoded->payload.size(), 12u);
  std::array<float, 3> ypr{};
  std::memcpy(ypr.data(), decoded->payload.data(), 12);  // the test host is little-endian, as the device
  EXPECT_FLOAT_EQ(ypr[0], -114.314f);
  EXPECT_FLOAT_EQ(ypr[1], 0.058f);
  EXPECT_FLOAT_EQ(ypr[2], -1.773f);
}

// The commands without a register payload (5.1.3-5.1.5, 8.1.1-8.1.3, 9.1.1).
TEST(Spi, ManualCommandExamples) {
  struct Case {
    Command command;
    std::uint8_t argument;
    Bytes request, response;
  };
  const Case cases[] = {
      {Command::kWriteSettings, 0, {0x03, 0, 0, 0}, {0, 0x03, 0, 0}},
      {Command::kRestoreFactorySettings, 0, {0x04, 0, 0, 0}, {0, 0x04, 0, 0}},
      {Command::kReset, 0, {0x06, 0, 0, 0}, {0, 0x06, 0, 0}},
      {Command::kKnownMagneticDisturbance, 1, {0x08, 0x01, 0, 0}, {0, 0x08, 0x01, 0}},
      {Command::kKnownAccelerationDisturbance, 1, {0x09, 0x01, 0, 0}, {0, 0x09, 0x01, 0}},
      {Command::kSetGyroBias, 0, {0x0C, 0, 0, 0}, {0, 0x0C, 0, 0}},
      {Command::kSetFilterBias, 0, {0x11, 0, 0, 0}, {0, 0x11, 0, 0}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(commandName(c.command)));
    EXPECT_EQ(request({c.command, c.argument, {}}), c.request);
    EXPECT_EQ(response({c.command, c.argument, 0, {}, {}, {}}), c.response);
    EXPECT_EQ(responseLength(c.command, 0), 4u);
    auto split = decodeRequest(c.request);
    ASSERT_TRUE(split.ok()) << split.message();
    EXPECT_EQ(split->command, c.command);
    EXPECT_EQ(split->argument, c.argument);
    auto back = decodeResponse(c.response, c.command, c.argument, 0);
    ASSERT_TRUE(back.ok()) << back.message();
    EXPECT_TRUE(back->ok());
  }
}

// Manual 3.6.3 error example: a write to a read-only register.  vnstack's
// device answers 9 (Unauthorized Access); the printed 8 still decodes to its
// name, Invalid Register (docs/manual-errata.md).
TEST(Spi, ManualErrorExampleWriteToReadOnly) {
  EXPECT_EQ(kReadOnlyWriteError, ErrorCode::kUnauthorizedAccess);
  const std::uint8_t ypr[12] = {};
  Response refused{Command::kWriteRegister, 8, static_cast<std::uint8_t>(kReadOnlyWriteError), ypr, {}, {}};
  const Bytes reply = response(refused);
  EXPECT_EQ(reply, (Bytes{0x00, 0x02, 0x08, 0x09}));  // "with no payload"

  Bytes clocked = reply;
  clocked.resize(responseLength(Command::kWriteRegister, 12), 0);
  auto decoded = decodeResponse(clocked, Command::kWriteRegister, 8, 12);
  ASSERT_TRUE(decoded.ok()) << decoded.message();
  EXPECT_FALSE(decoded->ok());
  EXPECT_EQ(decoded->error, 9);
  EXPECT_EQ(decoded->errorName(), "Unauthorized Access");
  EXPECT_TRUE(decoded->payload.empty());
  Status status = deviceStatus(*decoded);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("Unauthorized Access"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("Write Register 8"), std::string::npos) << status.message();

  auto printed = decodeResponse(Bytes{0x00, 0x02, 0x08, 0x08}, Command::kWriteRegister, 8, 12);
  ASSERT_TRUE(printed.ok());
  EXPECT_EQ(printed->errorName(), "Invalid Register");
  EXPECT_TRUE(deviceStatus(Response{}).ok());
}

TEST(Spi, CommandNumbers) {
  for (unsigned n = 0; n < 256; ++n) {
    const bool listed = n == 1 || n == 2 || n == 3 || n == 4 || n == 6 || n == 8 || n == 9 || n == 0x0C || n == 0x11;
    EXPECT_EQ(commandFromNumber(n).has_value(), listed) << n;
  }
  EXPECT_EQ(commandName(Command::kSetFilterBias), "Set Filter Bias");
  EXPECT_EQ(commandName(static_cast<Command>(5)), "Unknown Command");
}

TEST(Spi, DeviceRefusesMalformedRequests) {
  struct Case {
    Bytes packet;
    ErrorCode code;
    const char* names;  // a word the message must contain
  };
  const Case cases[] = {
      {{0x01, 0x05}, ErrorCode::kNotEnoughParameters, "4-byte header"},
      {{0x05, 0x00, 0x00, 0x00}, ErrorCode::kInvalidCommand, "0x05"},
      {{0x01, 0x05, 0x01, 0x00}, ErrorCode::kInvalidParameter, "always zero"},
      {{0x03, 0x07, 0x00, 0x00}, ErrorCode::kInvalidParameter, "no argument"},
      {{0x08, 0x02, 0x00, 0x00}, ErrorCode::kInvalidParameter, "expected 0 (no disturbance) or 1"},
      {{0x02, 0x05, 0x00, 0x00}, ErrorCode::kNotEnoughParameters, "no payload"},
      {{0x01, 0x05, 0x00, 0x00, 0x00}, ErrorCode::kTooManyParameters, "expected none"},
  };
  for (const Case& c : cases) {
    ErrorCode code{};
    auto r = decodeRequest(c.packet, &code);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(code, c.code) << r.message();
    EXPECT_NE(r.message().find(c.names), std::string::npos) << r.message();
  }
}

TEST(Spi, EncoderRefusesWhatTheDeviceWould) {
  std::array<std::uint8_t, 16> out{};
  const std::uint8_t payload[] = {1};
  EXPECT_FALSE(encodeRequest({Command::kWriteSettings, 0, payload}, out).ok());
  EXPECT_FALSE(encodeRequest({Command::kWriteRegister, 5, {}}, out).ok());
  EXPECT_FALSE(encodeRequest({Command::kReset, 1, {}}, out).ok());
  EXPECT_FALSE(encodeRequest({static_cast<Command>(0x07), 0, {}}, out).ok());
  std::array<std::uint8_t, 3> small{};
  auto r = encodeRequest({Command::kReadRegister, 5, {}}, small);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("needs 4"), std::string::npos) << r.message();
}

TEST(Spi, DecoderRefusesWrongResponses) {
  const Bytes good = {0x00, 0x01, 0x05, 0x00, 0x00, 0xC2, 0x01, 0x00};
  auto stale = decodeResponse(good, Command::kReadRegister, 6, 4);
  ASSERT_FALSE(stale.ok());
  EXPECT_NE(stale.message().find("Read Register 6"), std::string::npos) << stale.message();

  auto shortPacket = decodeResponse(std::span(good).first(6), Command::kReadRegister, 5, 4);
  ASSERT_FALSE(shortPacket.ok());
  EXPECT_NE(shortPacket.message().find("expected 8"), std::string::npos) << shortPacket.message();

  Bytes notResponse = good;
  notResponse[0] = 0x01;
  EXPECT_FALSE(decodeResponse(notResponse, Command::kReadRegister, 5, 4).ok());
  EXPECT_FALSE(decodeResponse(Bytes{0x00, 0x01}, Command::kReadRegister, 5, 4).ok());
  EXPECT_FALSE(decodeResponse(Bytes{0x00, 0x03, 0x00, 0x00}, Command::kWriteSettings, 0, 4).ok());
}

TEST(Spi, ResponseOptionsFromRegister30) {
  auto off = responseOptionsFromRegister(0, 0, 0);
  ASSERT_TRUE(off.ok());
  EXPECT_EQ(off->trailerSize(), 0u);
  auto all = responseOptionsFromRegister(4, 2, 3);
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->count, CountMode::kGpsPps);
  EXPECT_EQ(all->status, StatusMode::kInsStatus);
  EXPECT_EQ(all->checksum, ChecksumMode::kCrc16);
  EXPECT_EQ(all->trailerSize(), 8u);
  EXPECT_EQ(responseOptionsFromRegister(1, 1, 1)->trailerSize(), 7u);

  auto badCount = responseOptionsFromRegister(5, 0, 0);
  ASSERT_FALSE(badCount.ok());
  EXPECT_NE(badCount.message().find("SPICount is 5"), std::string::npos);
  EXPECT_FALSE(responseOptionsFromRegister(0, 3, 0).ok());
  auto badSum = responseOptionsFromRegister(0, 0, 2);
  ASSERT_FALSE(badSum.ok());
  EXPECT_NE(badSum.message().find("3 (16-bit CRC)"), std::string::npos);
}

// Status 0x1234 and count 0x12345678 after register 5's 115200; the checksum
// and CRC bytes were computed with an independent script (the manual's CRC
// reference code and a plain XOR).  Order status-before-count follows 5.2.10's
// rule for serial messages; the CRC is big-endian as in binary packets.
TEST(Spi, TrailerWithStatusCountAndChecks) {
  const std::uint8_t value[] = {0x00, 0xC2, 0x01, 0x00};
  Response r{Command::kReadRegister, 5, 0, value, std::uint16_t{0x1234}, std::uint32_t{0x12345678}};
  const Bytes base = {0x00, 0x01, 0x05, 0x00, 0x00, 0xC2, 0x01, 0x00, 0x34, 0x12, 0x78, 0x56, 0x34, 0x12};

  ResponseOptions crc{CountMode::kSyncInCount, StatusMode::kVpeStatus, ChecksumMode::kCrc16};
  Bytes withCrc = base;
  withCrc.insert(withCrc.end(), {0x93, 0x13});
  EXPECT_EQ(response(r, crc), withCrc);
  EXPECT_EQ(responseLength(Command::kReadRegister, 4, crc), withCrc.size());
  auto decoded = decodeResponse(withCrc, Command::kReadRegister, 5, 4, crc);
  ASSERT_TRUE(decoded.ok()) << decoded.message();
  EXPECT_EQ(decoded->status, 0x1234);
  EXPECT_EQ(decoded->count, 0x12345678u);
  EXPECT_EQ(decoded->payload.size(), 4u);

  ResponseOptions xorSum{CountMode::kSyncInCount, StatusMode::kVpeStatus, ChecksumMode::kChecksum8};
  Bytes withXor = base;
  withXor.push_back(0xE9);
  EXPECT_EQ(response(r, xorSum), withXor);
  EXPECT_TRUE(decodeResponse(withXor, Command::kReadRegister, 5, 4, xorSum).ok());

  Bytes corrupt = withCrc;
  corrupt[5] ^= 0x01;
  auto bad = decodeResponse(corrupt, Command::kReadRegister, 5, 4, crc);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("CRC"), std::string::npos) << bad.message();
  corrupt = withXor;
  corrupt[9] ^= 0x40;
  EXPECT_FALSE(decodeResponse(corrupt, Command::kReadRegister, 5, 4, xorSum).ok());

  Response missing = r;
  missing.count.reset();
  std::array<std::uint8_t, 32> out{};
  EXPECT_FALSE(encodeResponse(missing, crc, out).ok());
}

TEST(Spi, RandomRoundTrips) {
  std::mt19937 rng(7);
  const Command commands[] = {Command::kReadRegister, Command::kWriteRegister, Command::kWriteSettings,
                              Command::kKnownMagneticDisturbance, Command::kSetFilterBias};
  const std::uint8_t checks[] = {0, 1, 3};
  for (int trial = 0; trial < 2000; ++trial) {
    const Command command = commands[rng() % 5];
    std::uint8_t argument = 0;
    if (carriesRegister(command)) argument = static_cast<std::uint8_t>(rng());
    if (command == Command::kKnownMagneticDisturbance) argument = static_cast<std::uint8_t>(rng() % 2);
    Bytes payload;
    if (carriesRegister(command)) payload.resize(1 + rng() % 72);
    for (auto& b : payload) b = static_cast<std::uint8_t>(rng());

    auto options = responseOptionsFromRegister(static_cast<std::uint8_t>(rng() % 5),
                                               static_cast<std::uint8_t>(rng() % 3), checks[rng() % 3]);
    ASSERT_TRUE(options.ok());

    if (command != Command::kReadRegister) {
      Request req{command, argument, command == Command::kWriteRegister ? std::span<const std::uint8_t>(payload)
                                                                        : std::span<const std::uint8_t>()};
      Bytes wire = request(req);
      auto back = decodeRequest(wire);
      ASSERT_TRUE(back.ok()) << back.message();
      EXPECT_EQ(back->command, command);
      EXPECT_EQ(back->argument, argument);
      EXPECT_EQ(Bytes(back->payload.begin(), back->payload.end()),
                command == Command::kWriteRegister ? payload : Bytes{});
    }

    Response resp{command, argument, 0, payload, static_cast<std::uint16_t>(rng()), static_cast<std::uint32_t>(rng())};
    Bytes wire = response(resp, *options);
    ASSERT_EQ(wire.size(), responseLength(command, payload.size(), *options));
    auto back = decodeResponse(wire, command, argument, payload.size(), *options);
    ASSERT_TRUE(back.ok()) << back.message();
    EXPECT_EQ(Bytes(back->payload.begin(), back->payload.end()), payload);
    EXPECT_EQ(back->status.has_value(), options->status != StatusMode::kOff);
    if (back->status) {
      EXPECT_EQ(*back->status, *resp.status);
    }
    if (back->count) {
      EXPECT_EQ(*back->count, *resp.count);
    }
  }
}

}  // namespace
}  // namespace vn::protocol::spi
