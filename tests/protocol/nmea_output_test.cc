#include "vn/protocol/nmea_output.h"

#include <gtest/gtest.h>

#include <array>
#include <string>

namespace vn::protocol::nmea {
namespace {

// The manual's NMEA MESSAGE SELECTION table (5.2.14), row by row.
TEST(NmeaOutput, BitTableMatchesManual) {
  struct Row {
    int bit;
    std::optional<SentenceType> type;
    DataSource source;
  };
  const Row rows[] = {
      {0, SentenceType::kRmc, DataSource::kGnss},   {1, SentenceType::kRmc, DataSource::kIns},
      {2, SentenceType::kGga, DataSource::kGnss},   {3, SentenceType::kGga, DataSource::kIns},
      {4, SentenceType::kGll, DataSource::kGnss},   {5, SentenceType::kGll, DataSource::kIns},
      {6, SentenceType::kGsa, DataSource::kGnss},   {7, SentenceType::kGsv, DataSource::kGnss},
      {8, SentenceType::kHdg, DataSource::kIns},    {9, SentenceType::kHdt, DataSource::kIns},
      {10, SentenceType::kThs, DataSource::kIns},   {11, SentenceType::kVtg, DataSource::kGnss},
      {12, SentenceType::kVtg, DataSource::kIns},   {13, SentenceType::kZda, DataSource::kGnss},
      {14, SentenceType::kZda, DataSource::kIns},   {15, SentenceType::kPashr, DataSource::kIns},
      {16, std::nullopt, DataSource::kIns},  // TSS1
  };
  ASSERT_EQ(outputMessages().size(), std::size(rows));
  for (const Row& row : rows) {
    const OutputMessageInfo& info = outputMessageInfo(static_cast<OutputMessage>(row.bit));
    EXPECT_EQ(static_cast<int>(info.message), row.bit);
    EXPECT_EQ(info.sentence, row.type) << info.name;
    EXPECT_EQ(info.source, row.source) << info.name;
  }
  EXPECT_EQ(outputMessageInfo(OutputMessage::kTss1Ins).name, "TSS1 (INS)");
  EXPECT_EQ(kOutputMessageMask, (1u << 17) - 1);
}

// 5.2.14's example "$VNWRG,101,1,5,0,0,1FF*XX": serial 1, 5 Hz, bits 0-8.
TEST(NmeaOutput, ManualExample) {
  auto config = parseNmeaOutputFields("1,5,0,0,1FF");
  ASSERT_TRUE(config.ok()) << config.message();
  EXPECT_EQ(config->port, OutputPort::kSerial1);
  EXPECT_EQ(config->rate_hz, 5);
  EXPECT_EQ(config->messages, 0x1FFu);
  for (int bit = 0; bit < kOutputMessageCount; ++bit) {
    const auto m = static_cast<OutputMessage>(bit);
    EXPECT_EQ(config->has(m), bit <= 8) << bit;
    EXPECT_EQ(config->rateHz(m), bit <= 8 ? 5u : 0u) << bit;
    EXPECT_EQ(config->talker(m), Talker::kGps);
  }
  EXPECT_EQ(config->toRegister(), (NmeaOutputRegister{1, 5, 0, 0, 0x1FF}));
  std::array<char, 32> buffer{};
  auto n = formatNmeaOutputFields(*config, buffer);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(std::string(buffer.data(), *n), "1,5,0,0,1FF");
}

// 5.4 factory default "0,0,0,0,0": nothing is sent.
TEST(NmeaOutput, FactoryDefault) {
  auto config = parseNmeaOutputFields("0,0,0,0,0");
  ASSERT_TRUE(config.ok()) << config.message();
  EXPECT_EQ(*config, NmeaOutputConfig{});
  NmeaOutputConfig selected = *config;
  selected.set(OutputMessage::kGgaGnss).rate_hz = 1;
  EXPECT_EQ(selected.rateHz(OutputMessage::kGgaGnss), 0u);  // port 0: none
}

TEST(NmeaOutput, RatesPerDataSource) {
  // INS-derived messages accept 10 and 20 Hz; GNSS-derived only 1 or 5.
  auto ins = NmeaOutputConfig::fromRegister({3, 20, 0, 0, (1u << 9) | (1u << 15) | (1u << 16)});
  ASSERT_TRUE(ins.ok()) << ins.message();
  EXPECT_EQ(ins->rateHz(OutputMessage::kPashrIns), 20u);
  EXPECT_EQ(ins->port, OutputPort::kBoth);

  auto gnss = NmeaOutputConfig::fromRegister({2, 10, 0, 0, (1u << 6) | (1u << 9)});
  ASSERT_FALSE(gnss.ok());
  EXPECT_NE(gnss.message().find("GSA (GNSS)"), std::string::npos) << gnss.message();
  EXPECT_NE(gnss.message().find("1 or 5 Hz"), std::string::npos) << gnss.message();
  EXPECT_TRUE(NmeaOutputConfig::fromRegister({2, 5, 0, 0, (1u << 6) | (1u << 9)}).ok());
}

TEST(NmeaOutput, RefusesInvalidFields) {
  const std::pair<NmeaOutputRegister, const char*> cases[] = {
      {{4, 1, 0, 0, 1}, "Port is 4"},
      {{1, 2, 0, 0, 1}, "expected 0, 1, 5, 10 or 20"},
      {{1, 1, 1, 0, 1}, "Mode is 1"},
      {{1, 1, 0, 7, 1}, "Reserved field is 7"},
      {{1, 1, 0, 0, 1u << 17}, "reserved bits 17-31"},
  };
  for (const auto& [fields, says] : cases) {
    auto r = NmeaOutputConfig::fromRegister(fields);
    ASSERT_FALSE(r.ok()) << says;
    EXPECT_NE(r.message().find(says), std::string::npos) << r.message();
  }
  for (std::string_view text : {"1,5,0,0", "1,5,0,0,1FF,2", "1,x,0,0,1", "1,5,0,0,", "300,5,0,0,1", "1,5,0,0,1G"}) {
    EXPECT_FALSE(parseNmeaOutputFields(text).ok()) << text;
  }
}

}  // namespace
}  // namespace vn::protocol::nmea
