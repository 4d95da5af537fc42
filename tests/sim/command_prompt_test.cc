// The $VNCMD command prompt: screens compared with the manual's (5.5, 6.4,
// 7.5, 10.4, 11.3) where the device's values can be set to the screen's,
// else checked for the register values they must show.
#include "vn/sim/command_prompt.h"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "vn/protocol/register_value.h"
#include "vn/sim/command_processor.h"

namespace vn::sim {
namespace {

// The manual's screen lines joined with the device's "\r\n".
std::string screen(std::initializer_list<const char*> lines) {
  std::string s;
  for (const char* l : lines) s += std::string(l) + "\r\n";
  return s;
}

class Prompt : public ::testing::Test {
 protected:
  Prompt() : processor(registers, SerialPort::kOne) {
    processor.feed("$VNCMD*XX\r\n");
    (void)processor.next(0.0, buffer);
  }
  std::string type(std::string_view line) {
    processor.feed(std::string(line) + "\r\n");
    std::string text;
    while (auto a = processor.next(0.0, buffer)) {
      text += a->text;
      last = a->effects;
    }
    return text;
  }
  void setRegister(int id, std::string_view parameters) {
    auto value = protocol::parseAsciiFields(*protocol::findRegister(id), parameters);
    ASSERT_TRUE(value.ok()) << value.message();
    registers.set(*value);
  }
  RegisterFile registers;
  CommandProcessor processor;
  std::array<char, CommandProcessor::kMinOutputSize> buffer{};
  CommandEffects last;
};

TEST_F(Prompt, SystemHelpIsTheManualsScreen) {
  EXPECT_EQ(type("system ?"),
            screen({"", "System Module Commands:", "", "Command:      Description:", "----- -----",
                    "info          Device specific information such as serial number and firmware version.",
                    "comm          Information on the communication interfaces.",
                    "errors        Overview of the logged system errors.",
                    "reset         Perform a software reset on the unit.",
                    "save          Save register settings to flash memory.",
                    "restore       Restore register settings to their factory default state."}));
}

TEST_F(Prompt, SystemErrorsCountsWhatTheHostProvoked) {
  processor.feed("exit\r\n");
  while (processor.next(0.0, buffer)) {
  }
  // The manual's screen: 6 invalid checksums, 2 invalid commands, 2 unauthorized accesses.
  for (int i = 0; i < 6; ++i) processor.feed("$VNRRG,5*00\r\n");
  processor.feed("$VNABC*XX\r\n$VNDEF*XX\r\n$VNWRG,1,X*XX\r\n$VNWRG,2,1*XX\r\n$VNCMD*XX\r\n");
  while (processor.next(0.0, buffer)) {
  }
  EXPECT_EQ(type("system errors"),
            screen({"-----", "----- System Errors -----", "Hard Fault Exceptions      : 0",
                    "Serial Input Buffer Overflow : 0", "Serial Output Buffer Overflow : 0",
                    "Serial Insufficient Bandwidth : 0", "Invalid Checksums          : 6",
                    "Invalid Commands            : 2", "Input Error - Too Few Parameters : 0",
                    "Input Error - Too Many Parameters : 0", "Input Error - Invalid Parameter   : 0",
                    "Input Error - Invalid Register    : 0", "Input Error - Unauthorized Access : 2",
                    "Input Error - Watchdog Reset     : 0"}));
}

TEST_F(Prompt, ImuInfoShowsTheCompensationRegisters) {
  setRegister(47, "1,0,0,0,1,0,0,0,1,-0,-0,-0");  // the screen prints -00.000 biases
  EXPECT_EQ(type("imu info"),
            screen({"", "----- Imu Information -----", "", "Magnetometer - HSI Settings (Register 44)",
                    "Mode : Using Onboard", "", "Magnetometer - User HSI Calibration (Register 23)",
                    "+01.000  +00.000  +00.000  +00.000", "+00.000  +01.000  +00.000  +00.000",
                    "+00.000  +00.000  +01.000  +00.000", "",
                    "Magnetometer - Onboard HSI Calibration (Register 47)", "+01.000  +00.000  +00.000  -00.000",
                    "+00.000  +01.000  +00.000  -00.000", "+00.000  +00.000  +01.000  -00.000", "",
                    "Accelerometer - User Calibration (Register 25)", "+01.000  +00.000  +00.000  +00.000",
                    "+00.000  +01.000  +00.000  +00.000", "+00.000  +00.000  +01.000  +00.000", "",
                    "Sensor Self Test: (performed at startup)", "Mag   : Passed", "Accel : Passed", "Gyro  : Passed",
                    "Pres  : Passed"}));
}

TEST_F(Prompt, ImuMeasPrintsTheSnapshot) {
  DeviceSnapshot snapshot;
  snapshot.out.imu.mag = {-0.866f, 1.016f, 2.365f};
  snapshot.out.imu.accel = {4.178f, -0.637f, -8.927f};
  snapshot.out.imu.angular_rate = Eigen::Vector3f(-0.417f, 0.668f, -1.102f) * static_cast<float>(M_PI / 180.0);
  snapshot.out.imu.temperature = 27.94f;
  snapshot.out.imu.pressure = 101.36f;
  processor.setSnapshot(&snapshot);
  const std::string text = type("imu meas");
  for (const char* line : {"  Mag X      : -000.866 [Gauss]", "  Mag Y      : +001.016 [Gauss]",
                           "  Mag Z      : +002.365 [Gauss]", "  Acel X     : +004.178 [m/s]",
                           "  Acel Y     : -000.637 [m/s]", "  Acel Z     : -008.927 [m/s]",
                           "  Gyro X     : -000.417 [deg/s]", "  Gyro Y     : +000.668 [deg/s]",
                           "  Gyro Z     : -001.102 [deg/s]", "  Temp       : +027.94 [C]",
                           "  Pres       : +101.36 [kPa]"}) {
    EXPECT_NE(text.find(std::string(line) + "\r\n"), std::string::npos) << line;
  }
}

TEST_F(Prompt, GnssMeasIsTheManualsScreen) {
  // 7.5.3's values in the snapshot; its MSL altitude gives the geoid (-25.278 m).
  DeviceSnapshot snapshot;
  auto& g = snapshot.out.gnss;
  g.week = 2093;
  g.tow_ns = 241971399966000;
  g.sat_info.num_sats = 27;
  g.num_sats = 16;
  g.pos_lla = {32.89197160, -96.70375440, 164.956};
  snapshot.geoid_undulation = 164.956 - 190.234;
  g.pos_u = {1.51f, 1.43f, 3.68f};
  g.vel_u = 0.15f;
  g.time_u = 15e-9f;
  g.dop.pdop = 1.60f;
  g.dop.hdop = 0.81f;
  g.dop.vdop = 1.38f;
  g.dop.ndop = 0.54f;
  g.dop.edop = 0.60f;
  g.dop.gdop = 1.92f;
  g.dop.tdop = 1.06f;
  processor.setSnapshot(&snapshot);
  // The manual's Vel Acc line has three accuracies (00.11 00.11 00.17); the
  // device's outputs carry one, VelU, printed for each axis (errata).
  EXPECT_EQ(type("gnss meas"),
            screen({"", "----- Gps Measurement -----", "Gnss Solution:",
                    "Week:Tow      : 2093:241971.399966 (wk:s)", "Sats visible  : 27", "Sats used     : 16",
                    "Latitude       : +32.89197160 deg", "Longitude      : -096.70375440 deg",
                    "Altitude (WGS84) : +00164.956 m", "Altitude (MSL)   : +00190.234 m",
                    "Pos Acc        : 01.51 01.43 03.68 m", "Vel Acc        : 00.15 00.15 00.15 m/s",
                    "Speed Acc      : 00.15 m/s", "Time Acc        : 15 ns", "P/H/V DOPs     : 01.60 00.81 01.38",
                    "N/E/G/T DOPs   : 00.54 00.60 01.92 01.06"}));
}

TEST_F(Prompt, RefmodelInfoIsTheManualsScreen) {
  setRegister(83, "0,0,0,0,1000,0,0,0,0");  // the screen's settings
  EXPECT_EQ(type("refmodel info"),
            screen({"", "----- World Magnetic & Gravity Reference Model Information -----", "",
                    "World Magnetic Model", "  Status           : Present", "  Name            : WMM2010",
                    "  Order           : 12", "  Model Start Date : 01/01/2010",
                    "  Model Expiration Date : 01/01/2015", "", "World Gravity Model",
                    "  Status           : Present", "  Name            : EGM96", "  Order           : 12",
                    "  Model Start Date : 01/01/1986", "  Model Expiration Date : 01/01/2100", "",
                    "Magnetic and Gravity Reference Vectors (Register 21)", "  MagRefX        : +001.000",
                    "  MagRefY        : +000.000", "  MagRefZ        : +001.800", "  GravityRefX   : +000.000",
                    "  GravityRefY   : +000.000", "  GravityRefZ   : -009.794", "",
                    "Reference Vector Configuration (Register 83)", "  UseMagneticModel : 0",
                    "  UseGravityModel  : 0", "  RecalcThreshold  : 1000 meters", "  Year             : 0",
                    "  Latitude         : +00.00000000 deg", "  Longitude        : +00.0000000000 deg",
                    "  Altitude         : +00000.000 m"}));
}

TEST_F(Prompt, SystemInfoShowsTheIdentityRegisters) {
  const std::string text = type("system info");
  EXPECT_NE(text.find("    Product Model: VN-200T-CR\r\n"), std::string::npos);
  EXPECT_NE(text.find("    Serial Number: 100011981\r\n"), std::string::npos);
  EXPECT_NE(text.find("    Hardware Revision: 3\r\n"), std::string::npos);
  EXPECT_NE(text.find("    Firmware Version: 2.0.0.1\r\n"), std::string::npos);
}

TEST_F(Prompt, SystemCommReportsParsedMessagesAndConfiguredUsage) {
  const std::string text = type("system comm");
  EXPECT_NE(text.find("    Serial Messages Parsed      : 1\r\n"), std::string::npos);  // the $VNCMD
  EXPECT_NE(text.find("Current Serial 1 TX Bandwidth Usage : "), std::string::npos);
}

TEST_F(Prompt, OtherHelpScreensAndModules) {
  EXPECT_NE(type("imu ?").find("meas          Current Imu measurement, and run-time statistics.\r\n"), std::string::npos);
  EXPECT_NE(type("gnss ?").find("raw           Current gps raw measurement data.\r\n"), std::string::npos);
  EXPECT_NE(type("hsi ?").find("plotOutput    Plot onboard HSI Output.\r\n"), std::string::npos);
  EXPECT_NE(type("refmodel ?").find("info          Information on the current available reference models.\r\n"),
            std::string::npos);
  EXPECT_NE(type("HSI PlotInput").find("----- HSI Estimator Magnetic Input Plot -----"), std::string::npos);
  EXPECT_NE(type("hsi info").find("ConvergeRate: 5\r\n"), std::string::npos);
  EXPECT_NE(type("gnss meas").find("----- Gps Measurement -----"), std::string::npos);
  EXPECT_NE(type("gnss sat").find("Sys  SV  CN0"), std::string::npos);
  EXPECT_NE(type("gnss raw").find("Legend: T=Time Lock"), std::string::npos);
  EXPECT_NE(type("gnss info").find("  Update Rate   : 5 Hz\r\n"), std::string::npos);
}

TEST_F(Prompt, UnknownWordsGetHelpAndSystemCommandsGiveEffects) {
  EXPECT_EQ(type("frobnicate").substr(0, 16), "Unknown command.");
  EXPECT_EQ(type("system").substr(0, 16), "Unknown command.");
  EXPECT_EQ(type("system reset"), "");
  EXPECT_TRUE(last.reset);
  type("system save");
  EXPECT_TRUE(last.write_settings);
  type("system restore");
  EXPECT_TRUE(last.restore_factory);
  EXPECT_EQ(type("exit"), "Leaving the command prompt.\r\n");
  EXPECT_EQ(last.command_prompt, std::optional<bool>(false));
}

}  // namespace
}  // namespace vn::sim
