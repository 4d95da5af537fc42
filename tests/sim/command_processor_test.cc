// vn-sim's command processor: golden conversations from the manual (5.1,
// 5.2, 8.1, 9.1, 3.5.1, 3.7, 3.8), every error code a host can provoke,
// ErrorMode, CRC mode, bypass, line assembly, effects and the Write Settings
// busy time.  Expected bytes are the manual's text (with the corrections of
// docs/manual-errata.md) or checksums computed here from the text.
#include "vn/sim/command_processor.h"

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "vn/protocol/async_ascii.h"
#include "vn/protocol/checksum.h"
#include "vn/protocol/register_value.h"

namespace vn::sim {
namespace {

namespace ascii = protocol::ascii;
using protocol::ErrorCode;

// "$<body>*<XOR>\r\n", the checksum computed from the text independently of
// the processor.
std::string with8(std::string_view body) {
  char hex[3];
  std::snprintf(hex, sizeof hex, "%02X", protocol::checksum8(body));
  return "$" + std::string(body) + "*" + hex + "\r\n";
}

// A measurement source holding one YPR value, as the output side would.
class FakeMeasurements : public MeasurementSource {
 public:
  bool writeRegisterFields(int id, ascii::LineWriter& writer) override {
    ++reads;
    last_id = id;
    if (id == 8) {
      ascii::writeAsyncFields(ascii::YawPitchRoll{ypr}, writer);
      return true;
    }
    return false;
  }
  ascii::Vec3f ypr{};
  int reads = 0;
  int last_id = -1;
};

struct Exchange {
  std::string text;
  std::vector<CommandEffects> effects;
};

class Device : public ::testing::Test {
 protected:
  Device() : processor(registers, SerialPort::kOne, &measurements) {}

  // Sends `bytes` in one chunk and collects every answer due at `now`.
  Exchange send(std::string_view bytes, double now = 0.0) {
    processor.feed(bytes);
    return drain(now);
  }
  Exchange drain(double now) {
    Exchange e;
    while (auto a = processor.next(now, buffer)) {
      e.text += a->text;
      e.effects.push_back(a->effects);
    }
    return e;
  }
  void setRegister(int id, std::string_view parameters, SerialPort port = SerialPort::kOne) {
    const protocol::RegisterSpec* spec = protocol::findRegister(id);
    ASSERT_NE(spec, nullptr);
    auto value = protocol::parseAsciiFields(*spec, parameters);
    ASSERT_TRUE(value.ok()) << value.message();
    registers.set(*value, port);
  }
  std::uint32_t errors(ErrorCode code) const { return processor.errorCounts()[static_cast<std::size_t>(code)]; }

  RegisterFile registers;
  FakeMeasurements measurements;
  CommandProcessor processor;
  std::array<char, CommandProcessor::kMinOutputSize> buffer{};
};

// ---- golden conversations ----------------------------------------------------

TEST_F(Device, ReadRegisterExample511) {
  setRegister(5, "9600");
  EXPECT_EQ(send("$VNRRG,5*46\r\n").text, "$VNRRG,5,9600*65\r\n");
}

TEST_F(Device, ReadNamingASerialPortAnswersForThatPortAndNamesIt) {
  // 5.1.1's example, then the same read naming a port (5.2.6: the response
  // includes the port when the command gave it).
  setRegister(5, "9600");
  EXPECT_EQ(send("$VNRRG,5*46\r\n").text, "$VNRRG,5,9600*65\r\n");
  EXPECT_EQ(send("$VNRRG,5,1*XX\r\n").text, with8("VNRRG,5,9600,1"));
  EXPECT_EQ(send("$VNRRG,5,2*XX\r\n").text, with8("VNRRG,5,115200,2")) << "port 2 keeps the factory baud";
  setRegister(6, "0");
  EXPECT_EQ(send("$VNRRG,06,1*XX\r\n").text, with8("VNRRG,06,0,1"));
  EXPECT_EQ(send("$VNRRG,06,2*XX\r\n").text, with8("VNRRG,06,22,2"));
  setRegister(7, "10", SerialPort::kTwo);
  EXPECT_EQ(send("$VNRRG,07,2*XX\r\n").text, with8("VNRRG,07,10,2"));
  EXPECT_EQ(send("$VNRRG,07*XX\r\n").text, with8("VNRRG,07,40")) << "this port's own";
  EXPECT_EQ(send("$VNRRG,05,0*XX\r\n").text, with8("VNERR,07"));
  EXPECT_EQ(errors(ErrorCode::kTooManyParameters), 0u);
}

TEST_F(Device, WriteRegisterExample512EchoesAndSwitchesBaudAfterTheReply) {
  setRegister(6, "0");  // the factory INS output at 40 Hz would not fit 9600 baud
  auto e = send("$VNWRG,5,9600*60\r\n");
  EXPECT_EQ(e.text, "$VNWRG,5,9600*60\r\n");
  ASSERT_EQ(e.effects.size(), 1u);
  ASSERT_TRUE(e.effects[0].baud_change.has_value());
  EXPECT_EQ(e.effects[0].baud_change->baud, 9600u);
  EXPECT_EQ(e.effects[0].baud_change->port, SerialPort::kOne);
  EXPECT_EQ(registers.get(5, SerialPort::kOne).integer(0), 9600);
}

TEST_F(Device, BaudChangeOnTheOtherPortNamesThatPort) {
  auto e = send("$VNWRG,05,921600,2*XX\r\n");
  EXPECT_EQ(e.text, with8("VNWRG,05,921600,2"));  // the optional port is echoed when given (5.2.6)
  ASSERT_TRUE(e.effects[0].baud_change.has_value());
  EXPECT_EQ(e.effects[0].baud_change->port, SerialPort::kTwo);
  EXPECT_EQ(registers.get(5, SerialPort::kTwo).integer(0), 921600);
  EXPECT_EQ(registers.get(5, SerialPort::kOne).integer(0), 115200);
}

TEST_F(Device, ConfigurationRegisterExamples) {
  EXPECT_EQ(send("$VNWRG,05,115200*58\r\n").text, "$VNWRG,05,115200*58\r\n");  // 5.2.6
  EXPECT_EQ(send("$VNWRG,06,0*6C\r\n").text, "$VNWRG,06,0*6C\r\n");            // 5.2.7
  EXPECT_EQ(send("$VNWRG,07,40*59\r\n").text, "$VNWRG,07,40*59\r\n");          // 5.2.8
  EXPECT_EQ(send("$VNRRG,03*XX\r\n").text, "$VNRRG,03,0100011981*5D\r\n");     // 5.2.3, factory serial number
  EXPECT_EQ(send("$VNRRG,32*XX\r\n").text, "$VNRRG,32,3,0,0,0,6,1,0,100000000,0*6B\r\n");  // 5.2.9
  EXPECT_EQ(send("$VNRRG,23*XX\r\n").text, "$VNRRG,23,1,0,0,0,1,0,0,0,1,0,0,0*73\r\n");    // 6.2.1
  EXPECT_EQ(send("$VNRRG,25*XX\r\n").text, "$VNRRG,25,1,0,0,0,1,0,0,0,1,0,0,0*75\r\n");    // 6.2.2
  EXPECT_EQ(send("$VNRRG,84*XX\r\n").text, "$VNRRG,84,1,0,0,0,1,0,0,0,1,0,0,0*7E\r\n");    // 6.2.3
  EXPECT_EQ(send("$VNRRG,26*XX\r\n").text, "$VNRRG,26,1,0,0,0,1,0,0,0,1*6A\r\n");          // 6.2.4
  EXPECT_EQ(send("$VNRRG,55*XX\r\n").text, "$VNRRG,55,0,0,5,0,1*6B\r\n");                  // 7.2.1
}

TEST_F(Device, WrittenValuesReadBackAsTheManualPrintsThem) {
  EXPECT_EQ(send("$VNWRG,00,SENSOR_A14*XX\r\n").text, with8("VNWRG,00,SENSOR_A14"));
  EXPECT_EQ(send("$VNRRG,00*XX\r\n").text, "$VNRRG,00,SENSOR_A14*52\r\n");  // 5.2.1
  ASSERT_EQ(send("$VNWRG,85,0,5,5,5,0,0,3,3,3,0*XX\r\n").text, with8("VNWRG,85,0,5,5,5,0,0,3,3,3,0"));
  EXPECT_EQ(send("$VNRRG,85*XX\r\n").text, "$VNRRG,85,0,5,5,5,0,0,3,3,3,0*78\r\n");  // 6.3.1
  ASSERT_EQ(send("$VNWRG,67,3,1,1,0*XX\r\n").text, with8("VNWRG,67,3,1,1,0"));
  EXPECT_EQ(send("$VNRRG,67*XX\r\n").text, "$VNRRG,67,3,1,1,0*71\r\n");  // 9.3.1
  EXPECT_EQ(send("$VNWRG,21,1,0,1.8,0,0,-9.79375*56\r\n").text, "$VNWRG,21,1,0,1.8,0,0,-9.79375*56\r\n");  // 11.1.1
}

TEST_F(Device, BinaryAndNmeaOutputRegisterExamples) {
  // 5.2.11 prints "2,4,1,8*XX"; the device pads the group to 2 and the word
  // to 4 hex digits (docs/manual-errata.md, register catalogue).
  EXPECT_EQ(send("$VNWRG,75,2,4,1,8*XX\r\n").text, with8("VNWRG,75,2,4,01,0008"));
  EXPECT_EQ(send("$VNWRG,101,1,5,0,0,1FF*XX\r\n").text, with8("VNWRG,101,1,5,0,0,1FF"));  // 5.2.14
}

TEST_F(Device, MeasurementRegistersComeFromTheOutputSide) {
  measurements.ypr = {6.271f, 0.031f, -2.000f};
  EXPECT_EQ(send("$VNRRG,8*4B\r\n").text, "$VNRRG,8,+006.271,+000.031,-002.000*66\r\n");  // 8.2.1
  EXPECT_EQ(measurements.reads, 1);
  // 3.5.1 prints the reply to "$VNRRG,8" with "08"; the device echoes the id
  // as the host wrote it (5.1.1, 8.2.1), so the 3.5.1 reply loses the '0'
  // and the XOR loses 0x30: 5F ^ 30 = 6F.
  measurements.ypr = {-114.314f, 0.058f, -1.773f};
  EXPECT_EQ(send("$VNRRG,8*4B\r\n").text, "$VNRRG,8,-114.314,+000.058,-001.773*6F\r\n");
  EXPECT_EQ(send("$VNRRG,08*XX\r\n").text, "$VNRRG,08,-114.314,+000.058,-001.773*5F\r\n");
}

TEST_F(Device, MeasurementRegisterWithoutASourceValueUsesTheRegisterFile) {
  auto e = send("$VNRRG,80*XX\r\n");
  EXPECT_EQ(measurements.last_id, 80);  // asked (the source resets its DTV integral)
  const std::string stored = protocol::formatAsciiFields(registers.get(80));
  EXPECT_EQ(e.text, with8("VNRRG,80," + stored));
}

TEST_F(Device, CommandsEchoAndReturnTheirEffects) {
  auto e = send("$VNRFS*5F\r\n");  // printed $VNRF5*5F (errata)
  EXPECT_EQ(e.text, "$VNRFS*5F\r\n");
  EXPECT_TRUE(e.effects.at(0).restore_factory);
  e = send("$VNRST*4D\r\n");
  EXPECT_EQ(e.text, "$VNRST*4D\r\n");
  EXPECT_TRUE(e.effects.at(0).reset);
  e = send("$VNKMD,1*47\r\n");
  EXPECT_EQ(e.text, "$VNKMD,1*47\r\n");
  EXPECT_EQ(e.effects.at(0).known_magnetic_disturbance, std::optional<bool>(true));
  e = send("$VNKAD,1*4B\r\n");
  EXPECT_EQ(e.text, "$VNKAD,1*4B\r\n");
  EXPECT_EQ(e.effects.at(0).known_acceleration_disturbance, std::optional<bool>(true));
  e = send("$VNKMD,0*XX\r\n");
  EXPECT_EQ(e.effects.at(0).known_magnetic_disturbance, std::optional<bool>(false));
  e = send("$VNSGB*XX\r\n");
  EXPECT_EQ(e.text, with8("VNSGB"));
  EXPECT_TRUE(e.effects.at(0).set_gyro_bias);
  e = send("$VNSFB*4F\r\n");  // printed *4D (errata)
  EXPECT_EQ(e.text, "$VNSFB*4F\r\n");
  EXPECT_TRUE(e.effects.at(0).set_filter_bias);
  e = send("$VNASY,0*XX\r\n");
  EXPECT_EQ(e.text, with8("VNASY,0"));
  EXPECT_EQ(e.effects.at(0).async_enabled, std::optional<bool>(false));
  e = send("$VNASY,1*XX\r\n");
  EXPECT_EQ(e.text, with8("VNASY,1"));
  EXPECT_EQ(e.effects.at(0).async_enabled, std::optional<bool>(true));
}

TEST_F(Device, ReferenceFrameRotationIsFlaggedPending) {
  auto e = send("$VNWRG,26,0,1,0,1,0,0,0,0,-1*XX\r\n");
  EXPECT_EQ(e.text, with8("VNWRG,26,0,1,0,1,0,0,0,0,-1"));
  EXPECT_TRUE(e.effects.at(0).reference_frame_pending);
  EXPECT_EQ(e.effects.at(0).register_written, std::optional<int>(26));
}

TEST_F(Device, BinaryPollAsksTheOutputSideForAPacket) {
  ASSERT_EQ(send("$VNWRG,76,0,0,1,8*XX\r\n").text, with8("VNWRG,76,0,0,01,0008"));
  auto e = send("$VNBOM,2*XX\r\n");
  EXPECT_EQ(e.text, "");  // the answer is the binary packet
  ASSERT_EQ(e.effects.size(), 1u);
  EXPECT_EQ(e.effects[0].binary_poll, 2);
  // Register 75 selects nothing: nothing to poll.
  EXPECT_EQ(send("$VNBOM,1*XX\r\n").text, with8("VNERR,07"));
}

// ---- Write Settings takes ~500 ms ------------------------------------------------

TEST_F(Device, WriteSettingsAnswersAfterItCompletesAndKeepsOrder) {
  auto e = send("$VNWNV*57\r\n$VNRRG,5*XX\r\n", 10.0);
  EXPECT_EQ(e.text, "");
  EXPECT_DOUBLE_EQ(processor.busyUntil(), 10.5);
  processor.feed("$VNRRG,7*XX\r\n");  // arrives while flash is written
  EXPECT_EQ(drain(10.49).text, "");
  e = drain(10.5);
  EXPECT_EQ(e.text, "$VNWNV*57\r\n" + with8("VNRRG,5,115200") + with8("VNRRG,7,40"));
  ASSERT_EQ(e.effects.size(), 3u);
  EXPECT_TRUE(e.effects[0].write_settings);
  EXPECT_FALSE(e.effects[1].write_settings);
}

TEST_F(Device, LinesBeyondThePendingQueueAreLostAsOverflows) {
  CommandProcessor small(registers, SerialPort::kOne, nullptr, CommandProcessor::Options{.write_settings_s = 0.5, .max_pending_lines = 4});
  small.feed("$VNWNV*57\r\n");
  ASSERT_FALSE(small.next(0.0, buffer).has_value());  // flash busy
  for (int i = 0; i < 6; ++i) small.feed("$VNRRG,7*XX\r\n");
  std::string text;
  while (auto a = small.next(1.0, buffer)) text += a->text;
  std::string expected = "$VNWNV*57\r\n";
  for (int i = 0; i < 4; ++i) expected += with8("VNRRG,7,40");
  EXPECT_EQ(text, expected);
  EXPECT_EQ(small.errorCounts()[static_cast<std::size_t>(ErrorCode::kSerialBufferOverflow)], 2u);
}

// ---- errors -------------------------------------------------------------------------

TEST_F(Device, EveryErrorAHostCanProvoke) {
  // 5.2.10 prints "$VNERR, 03*72"; the space is a conversion artefact.
  EXPECT_EQ(send("$VNRRG,5*47\r\n").text, "$VNERR,03*72\r\n");
  EXPECT_EQ(send("$VNRRG,5\r\n").text, "$VNERR,03*72\r\n");  // no checksum at all
  EXPECT_EQ(send("$VNXYZ*XX\r\n").text, with8("VNERR,04"));
  EXPECT_EQ(send("$VNRRG*XX\r\n").text, with8("VNERR,05"));
  EXPECT_EQ(send("$VNWRG,5*XX\r\n").text, with8("VNERR,05"));
  EXPECT_EQ(send("$VNWRG,23,1,0,0*XX\r\n").text, with8("VNERR,05"));
  EXPECT_EQ(send("$VNRRG,8,1*XX\r\n").text, with8("VNERR,06"));  // only 5-7 take a serial port
  EXPECT_EQ(send("$VNWNV,1*XX\r\n").text, with8("VNERR,06"));
  EXPECT_EQ(send("$VNWRG,7,40,1,1*XX\r\n").text, with8("VNERR,06"));
  EXPECT_EQ(send("$VNWRG,5,12345*XX\r\n").text, with8("VNERR,07"));
  EXPECT_EQ(send("$VNASY,2*XX\r\n").text, with8("VNERR,07"));
  EXPECT_EQ(send("$VNBOM,4*XX\r\n").text, with8("VNERR,07"));
  EXPECT_EQ(send("$VNRRG,abc*XX\r\n").text, with8("VNERR,07"));
  EXPECT_EQ(send("$VNRRG,200*XX\r\n").text, with8("VNERR,08"));
  EXPECT_EQ(send("$VNRRG,256*XX\r\n").text, with8("VNERR,08"));
  EXPECT_EQ(send("$VNWRG,200,1*XX\r\n").text, with8("VNERR,08"));
  EXPECT_EQ(send("$VNWRG,1,VN-100*XX\r\n").text, with8("VNERR,09"));
  EXPECT_EQ(send("$VNWRG,8,1,2,3*XX\r\n").text, with8("VNERR,09"));
  // 0x0C: the factory VNINS output at 40 Hz does not fit 9600 baud.
  EXPECT_EQ(send("$VNWRG,5,9600*60\r\n").text, with8("VNERR,0C"));
  EXPECT_EQ(registers.get(5).integer(0), 115200);  // refused: nothing changed
  std::string overflow = "$VNRRG,5*XX" + std::string(300, 'A') + "\r\n";
  EXPECT_EQ(send(overflow).text, with8("VNERR,02"));

  EXPECT_EQ(errors(ErrorCode::kInvalidChecksum), 2u);
  EXPECT_EQ(errors(ErrorCode::kInvalidCommand), 1u);
  EXPECT_EQ(errors(ErrorCode::kNotEnoughParameters), 3u);
  EXPECT_EQ(errors(ErrorCode::kTooManyParameters), 3u);
  EXPECT_EQ(errors(ErrorCode::kInvalidParameter), 4u);
  EXPECT_EQ(errors(ErrorCode::kInvalidRegister), 3u);
  EXPECT_EQ(errors(ErrorCode::kUnauthorizedAccess), 2u);
  EXPECT_EQ(errors(ErrorCode::kInsufficientBaudRate), 1u);
  EXPECT_EQ(errors(ErrorCode::kSerialBufferOverflow), 1u);
}

TEST_F(Device, InsufficientBaudRateCountsTheAsciiOutputAndUndoesTheWrite) {
  setRegister(6, "0");
  ASSERT_EQ(send("$VNWRG,5,9600*60\r\n").text, "$VNWRG,5,9600*60\r\n");
  // YPR: "$VNYPR,+000.000,+000.000,+000.000*hh\r\n" is 38 characters; 38 x 20 Hz
  // = 760 B/s fits 960, 38 x 25 = 950 fits, 38 x 40 = 1520 does not.
  EXPECT_EQ(send("$VNWRG,6,1*XX\r\n").text, with8("VNERR,0C"));  // at the factory 40 Hz
  EXPECT_EQ(send("$VNWRG,7,25*XX\r\n").text, with8("VNWRG,7,25"));
  EXPECT_EQ(send("$VNWRG,6,1*XX\r\n").text, with8("VNWRG,6,1"));
  EXPECT_EQ(send("$VNWRG,7,40*XX\r\n").text, with8("VNERR,0C"));
  EXPECT_EQ(registers.get(7).integer(0), 25);
  // CRC16 adds two characters: 40 x 25 = 1000 > 960.
  EXPECT_EQ(send("$VNWRG,30,0,0,0,0,3,0,1*XX\r\n").text, with8("VNERR,0C"));
  EXPECT_EQ(registers.get(30).integer("SerialChecksum"), 1);
  // ... but with 8-bit checksums and T appended (",T" + 10 digits): 50 x 20 = 1000 > 960.
  ASSERT_EQ(send("$VNWRG,7,20*XX\r\n").text, with8("VNWRG,7,20"));
  EXPECT_EQ(send("$VNWRG,30,1,0,0,0,1,0,1*XX\r\n").text, with8("VNERR,0C"));
  EXPECT_EQ(send("$VNWRG,30,0,1,0,0,1,0,1*XX\r\n").text, with8("VNWRG,30,0,1,0,0,1,0,1"));  // ",S0000": 44 x 20 = 880
  // A binary output on the port counts too: 800/8 = 100 packets/s of
  // 8 + 2 + 12 bytes (header, group 1 word, YPR, CRC) = 2200 B/s.
  EXPECT_EQ(send("$VNWRG,75,1,8,1,8*XX\r\n").text, with8("VNERR,0C"));
  // The same on port 2 (115200) is fine.
  EXPECT_EQ(send("$VNWRG,75,2,8,1,8*XX\r\n").text, with8("VNWRG,75,2,8,01,0008"));
}

TEST_F(Device, ErrorModeZeroCountsButSendsNothing) {
  ASSERT_EQ(send("$VNWRG,30,0,0,0,0,1,0,0*XX\r\n").text, with8("VNWRG,30,0,0,0,0,1,0,0"));
  auto e = send("$VNXYZ*XX\r\n");
  EXPECT_EQ(e.text, "");
  EXPECT_EQ(e.effects.size(), 1u);
  EXPECT_EQ(errors(ErrorCode::kInvalidCommand), 1u);
}

TEST_F(Device, ErrorModeTwoAlsoTurnsThisPortsAsciiOutputOff) {
  ASSERT_EQ(send("$VNWRG,30,0,0,0,0,1,0,2*XX\r\n").text, with8("VNWRG,30,0,0,0,0,1,0,2"));
  ASSERT_EQ(registers.get(6, SerialPort::kOne).integer(0), 22);
  auto e = send("$VNRRG,200*XX\r\n");
  EXPECT_EQ(e.text, with8("VNERR,08"));
  EXPECT_TRUE(e.effects.at(0).async_output_disabled);
  EXPECT_EQ(registers.get(6, SerialPort::kOne).integer(0), 0);
  EXPECT_EQ(registers.get(6, SerialPort::kTwo).integer(0), 22);  // the other port keeps its output
}

TEST_F(Device, CrcModeAnswersWithCrc16) {
  // The reply to the write itself still uses the checksum it came under.
  ASSERT_EQ(send("$VNWRG,30,0,0,0,0,3,0,1*XX\r\n").text, with8("VNWRG,30,0,0,0,0,3,0,1"));
  // Register 4's example (5.2.4, corrected in the errata) verifies with CRC16.
  EXPECT_EQ(send("$VNRRG,04*XXXX\r\n").text, "$VNRRG,04,2.0.0.1*9986\r\n");
  EXPECT_EQ(send("$VNRRG,02*XX\r\n").text, "$VNRRG,02,3*9472\r\n");  // 5.2.2
  // A host may protect its command with either check.
  char crc[5];
  std::snprintf(crc, sizeof crc, "%04X", protocol::crc16(std::string_view("VNRRG,02")));
  EXPECT_EQ(send("$VNRRG,02*" + std::string(crc) + "\r\n").text, "$VNRRG,02,3*9472\r\n");
  crc[3] = crc[3] == '0' ? '1' : '0';
  EXPECT_EQ(send("$VNRRG,02*" + std::string(crc) + "\r\n").text.substr(0, 10), "$VNERR,03*");
  EXPECT_EQ(send("$VNRRG,02*71\r\n").text, "$VNRRG,02,3*9472\r\n");  // 8-bit XOR of VNRRG,02
}

TEST_F(Device, BypassIsAcceptedInEitherCase) {
  EXPECT_EQ(send("$VNRRG,1*XX\r\n").text, with8("VNRRG,1,VN-200T-CR"));  // 3.8.1
  EXPECT_EQ(send("$VNRRG,1*xx\r\n").text.substr(0, 9), "$VNERR,03");     // "uppercase X characters"
}

// ---- line assembly -----------------------------------------------------------------

TEST_F(Device, LineEndsAndGarbage) {
  const std::string reply = with8("VNRRG,5,115200");
  EXPECT_EQ(send("$VNRRG,5*XX\r").text, reply);
  EXPECT_EQ(send("$VNRRG,5*XX\n").text, reply);
  EXPECT_EQ(send("\n\r\r\n").text, "");  // empty lines are nothing
  EXPECT_EQ(send("noise \x01\xff$VNRRG,5*XX\r\n").text, reply);
  EXPECT_EQ(send("$VNRRG,1*X$VNRRG,5*XX\r\n").text, reply);  // an abandoned command before a '$'
  EXPECT_EQ(send("hello\r\n").text, "");                      // no '$': ignored
  EXPECT_EQ(processor.errorCounts()[4], 0u);
}

TEST_F(Device, OverflowThenRecovery) {
  // 255 characters and the line end fit the 256-character buffer: the line
  // is parsed (its 244-digit register id is an Invalid Parameter).
  std::string padded = "$VNRRG," + std::string(255 - 11, '0') + "5*XX";
  ASSERT_EQ(padded.size(), 255u);
  EXPECT_EQ(send(padded + "\r\n").text, with8("VNERR,07"));
  EXPECT_EQ(errors(ErrorCode::kSerialBufferOverflow), 0u);

  std::string too_long = "$VNRRG," + std::string(256 - 11, '0') + "5*XX";  // 256 characters
  auto e = send(too_long + "\r\n$VNRRG,5*XX\r\n");
  EXPECT_EQ(e.text, with8("VNERR,02") + with8("VNRRG,5,115200"));
  EXPECT_EQ(errors(ErrorCode::kSerialBufferOverflow), 1u);
}

TEST_F(Device, ByteByByteFeedingAnswersTheSame) {
  const std::string conversation =
      "$VNRRG,5*XX\r\n junk$VNWRG,07,20*XX\r$VNXYZ*XX\n$VNRRG,7*00\r\n$VNKMD,1*47\r\n" +
      std::string(400, 'Z') + "\r\n$VNRRG," + std::string(300, '1') + "\r\n$VNRRG,0*XX\r\n";
  RegisterFile other_registers;
  CommandProcessor other(other_registers, SerialPort::kOne, nullptr);
  std::string bytewise;
  for (char c : conversation) {
    other.feed(std::string_view(&c, 1));
    while (auto a = other.next(0.0, buffer)) bytewise += a->text;
  }
  const std::string chunk = send(conversation).text;
  EXPECT_EQ(bytewise, chunk);
  EXPECT_EQ(chunk, with8("VNRRG,5,115200") + with8("VNWRG,07,20") + with8("VNERR,04") + with8("VNERR,03") +
                       "$VNKMD,1*47\r\n" + with8("VNERR,02") + with8("VNRRG,0,"));
}

// ---- firmware update and the prompt switch ------------------------------------------------

TEST_F(Device, FirmwareUpdateOnPortOneSilencesThePort) {
  auto e = send("$VNFWU*XX\r\n$VNRRG,5*XX\r\n");
  EXPECT_EQ(e.text, with8("VNFWU"));
  ASSERT_EQ(e.effects.size(), 1u);
  EXPECT_TRUE(e.effects[0].firmware_update);
  EXPECT_TRUE(processor.inFirmwareUpdate());
  EXPECT_EQ(send("$VNRST*4D\r\n").text, "");
  processor.powerCycle();
  EXPECT_EQ(send("$VNRRG,5*XX\r\n").text, with8("VNRRG,5,115200"));
}

TEST_F(Device, FirmwareUpdateOnPortTwoIsInvalidCommand) {
  CommandProcessor port2(registers, SerialPort::kTwo, nullptr);
  port2.feed("$VNFWU*XX\r\n");
  auto a = port2.next(0.0, buffer);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->text, with8("VNERR,04"));
  EXPECT_FALSE(a->effects.firmware_update);
}

TEST_F(Device, CommandPromptIsEnteredAndLeft) {
  auto e = send("$VNCMD*XX\r\n");
  EXPECT_EQ(e.text, with8("VNCMD"));
  EXPECT_EQ(e.effects.at(0).command_prompt, std::optional<bool>(true));
  EXPECT_TRUE(processor.inCommandPrompt());
  e = send("exit\r\n");
  EXPECT_EQ(e.effects.at(0).command_prompt, std::optional<bool>(false));
  EXPECT_FALSE(processor.inCommandPrompt());
  EXPECT_EQ(send("$VNRRG,5*XX\r\n").text, with8("VNRRG,5,115200"));
}

TEST_F(Device, ADollarLineLeavesThePrompt) {
  auto e = send("$VNCMD*XX\r\n$VNRRG,5*XX\r\n");
  EXPECT_EQ(e.text, with8("VNCMD") + with8("VNRRG,5,115200"));
  EXPECT_EQ(e.effects.at(1).command_prompt, std::optional<bool>(false));
}

// ---- errors the device raises itself (device_fault.h) ----------------------

TEST_F(Device, DeviceRaisedErrorsAreSentAsErrorModeSaysAndCounted) {
  // 3.7's codes no host can provoke, as two hex digits (5.2.10, errata).
  EXPECT_EQ(processor.raiseError(ErrorCode::kHardFault, buffer).text, with8("VNERR,01"));
  EXPECT_EQ(processor.raiseError(ErrorCode::kWatchdogReset, buffer).text, with8("VNERR,0A"));
  EXPECT_EQ(processor.raiseError(ErrorCode::kErrorBufferOverflow, buffer).text, with8("VNERR,FF"));
  ASSERT_EQ(send("$VNWRG,30,0,0,0,0,1,0,0*XX\r\n").text, with8("VNWRG,30,0,0,0,0,1,0,0"));
  EXPECT_EQ(processor.raiseError(ErrorCode::kHardFault, buffer).text, "") << "ErrorMode 0 sends nothing";
  EXPECT_EQ(errors(ErrorCode::kHardFault), 2u) << "but counts (5.2.10)";
  EXPECT_EQ(errors(ErrorCode::kWatchdogReset), 1u);
  EXPECT_EQ(errors(ErrorCode::kErrorBufferOverflow), 1u);
  ASSERT_EQ(send("$VNWRG,30,0,0,0,0,1,0,2*XX\r\n").text, with8("VNWRG,30,0,0,0,0,1,0,2"));
  const Answer a = processor.raiseError(ErrorCode::kErrorBufferOverflow, buffer);
  EXPECT_EQ(a.text, with8("VNERR,FF"));
  EXPECT_TRUE(a.effects.async_output_disabled);
  EXPECT_EQ(registers.get(6, SerialPort::kOne).integer(0), 0) << "ErrorMode 2 turns this port's ADOR off";
}

TEST_F(Device, ARestartedProcessorKeepsTheRestartCausesOnly) {
  (void)processor.raiseError(ErrorCode::kHardFault, buffer);
  (void)processor.raiseError(ErrorCode::kWatchdogReset, buffer);
  (void)processor.raiseError(ErrorCode::kWatchdogReset, buffer);
  ASSERT_EQ(send("$VNXYZ*XX\r\n").text, with8("VNERR,04"));
  CommandProcessor restarted(registers, SerialPort::kOne);
  restarted.inheritRestartCauses(processor);
  EXPECT_EQ(restarted.errorCounts()[static_cast<std::size_t>(ErrorCode::kInvalidCommand)], 0u);
  // The counters of the prompt's system errors screen (5.5.4).
  restarted.feed("$VNCMD*XX\r\nsystem errors\r\n");
  std::string screen;
  while (auto answer = restarted.next(0.0, buffer)) screen += answer->text;
  EXPECT_NE(screen.find("Hard Fault Exceptions      : 1\r\n"), std::string::npos) << screen;
  EXPECT_NE(screen.find("Input Error - Watchdog Reset     : 2\r\n"), std::string::npos) << screen;
  EXPECT_NE(screen.find("Invalid Commands            : 0\r\n"), std::string::npos) << screen;
}

}  // namespace
}  // namespace vn::sim
