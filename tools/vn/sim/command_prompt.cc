#include "vn/sim/command_prompt.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "vn/protocol/register_value.h"
#include "vn/sim/output_bandwidth.h"

namespace vn::sim {
namespace {

using protocol::ErrorCode;
using protocol::RegisterValue;

constexpr double kRadToDeg = 57.29577951308232;

// Appends formatted lines to a caller buffer; a line that does not fit is
// left out whole (the screen is cut at a line end).
class Screen {
 public:
  explicit Screen(std::span<char> out) : out_(out) {}

  __attribute__((format(printf, 2, 3))) void line(const char* format, ...) {
    if (full_) return;
    char text[256];
    va_list args;
    va_start(args, format);
    const int n = std::vsnprintf(text, sizeof text, format, args);
    va_end(args);
    const std::size_t length = n < 0 ? 0 : std::min<std::size_t>(static_cast<std::size_t>(n), sizeof text - 1);
    if (size_ + length + 2 > out_.size()) {
      full_ = true;
      return;
    }
    std::copy(text, text + length, out_.begin() + static_cast<std::ptrdiff_t>(size_));
    size_ += length;
    out_[size_++] = '\r';
    out_[size_++] = '\n';
  }
  void blank() { line("%s", ""); }
  std::string_view text() const { return {out_.data(), size_}; }

 private:
  std::span<char> out_;
  std::size_t size_ = 0;
  bool full_ = false;
};

bool same(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

// Up to three words of the typed line.
struct Words {
  std::array<std::string_view, 3> word{};
  std::size_t count = 0;
};
Words split(std::string_view line) {
  Words w;
  std::size_t i = 0;
  while (i < line.size() && w.count < w.word.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) w.word[w.count++] = line.substr(start, i - start);
  }
  return w;
}

void commandTable(Screen& s, const char* title, std::span<const std::pair<const char*, const char*>> rows) {
  s.blank();
  s.line("%s", title);
  s.blank();
  s.line("Command:      Description:");
  s.line("----- -----");
  for (const auto& [name, description] : rows) s.line("%-13s %s", name, description);
}

// A 3x4 compensation register (C row-major then B) as the screens print it.
void matrixRows(Screen& s, const RegisterValue& v) {
  for (std::size_t r = 0; r < 3; ++r) {
    s.line("%+07.3f  %+07.3f  %+07.3f  %+07.3f", v.real(r * 3), v.real(r * 3 + 1), v.real(r * 3 + 2), v.real(9 + r));
  }
}

std::string_view text(const RegisterValue& v, std::array<char, 64>& scratch) {
  const std::size_t n = protocol::formatAsciiFields(v, scratch);
  return {scratch.data(), n};
}

// ---- system ----------------------------------------------------------------

void systemHelp(Screen& s) {
  static constexpr std::pair<const char*, const char*> kRows[] = {
      {"info", "Device specific information such as serial number and firmware version."},
      {"comm", "Information on the communication interfaces."},
      {"errors", "Overview of the logged system errors."},
      {"reset", "Perform a software reset on the unit."},
      {"save", "Save register settings to flash memory."},
      {"restore", "Restore register settings to their factory default state."},
  };
  commandTable(s, "System Module Commands:", kRows);
}

void systemInfo(Screen& s, const PromptContext& c) {
  std::array<char, 64> model{}, firmware{};
  const auto model_text = text(c.registers.get(1), model);
  const auto firmware_text = text(c.registers.get(4), firmware);
  s.blank();
  s.line("----- System Info -----");
  s.blank();
  s.line("Hardware:");
  s.line("    Product Model: %.*s", static_cast<int>(model_text.size()), model_text.data());
  s.line("    Serial Number: %lld", static_cast<long long>(c.registers.get(3).integer(0)));
  // Not in any register: vn-sim's fixed values.
  s.line("    MCU Serial Number: %s", "000000000000000000000000");
  s.line("    Hardware Revision: %lld", static_cast<long long>(c.registers.get(2).integer(0)));
  s.line("    Form Revision: %d", 1);
  s.blank();
  s.line("Software:");
  s.line("    Firmware Version: %.*s", static_cast<int>(firmware_text.size()), firmware_text.data());
  s.line("    Revision: %d", 0);
  s.line("    Build Number: %d", 0);
}

void systemComm(Screen& s, const PromptContext& c) {
  s.blank();
  s.line("----- System Communication Interfaces -----");
  s.blank();
  s.line("Communication Stats:");
  s.line("    Serial Messages Parsed      : %u", c.stats.serial_messages_parsed);
  s.line("    Spi Messages Parsed        : %u", 0u);
  s.line("    Max Serial RX Buffer Usage : %u", c.stats.max_serial_rx_usage);
  s.line("    Max Serial TX Buffer Usage : %u", c.stats.max_serial_tx_usage);
  s.line("    Max Spi RX Buffer Usage   : %u", 0u);
  s.line("    Max Spi TX Buffer Usage   : %u", 0u);
  s.blank();
  // Unmeasured usage falls back to what the configured outputs need.
  auto usage = [&](const std::array<double, 2>& measured, int i) {
    return measured[static_cast<std::size_t>(i)] >= 0
               ? measured[static_cast<std::size_t>(i)]
               : bandwidthPercent(c.registers, i == 0 ? SerialPort::kOne : SerialPort::kTwo);
  };
  for (int i = 0; i < 2; ++i) s.line("Current Serial %d TX Bandwidth Usage : %04.1f", i + 1, usage(c.stats.tx_usage_current, i));
  s.blank();
  for (int i = 0; i < 2; ++i) s.line("Max Serial %d TX Bandwidth Usage : %04.1f", i + 1, usage(c.stats.tx_usage_max, i));
  s.blank();
  for (int i = 0; i < 2; ++i) s.line("Min Serial %d TX Bandwidth Usage : %04.1f", i + 1, usage(c.stats.tx_usage_min, i));
}

void systemErrors(Screen& s, const PromptContext& c) {
  auto n = [&](ErrorCode code) { return c.errors[static_cast<std::size_t>(code)]; };
  s.line("-----");
  s.line("----- System Errors -----");
  s.line("Hard Fault Exceptions      : %u", n(ErrorCode::kHardFault));
  s.line("Serial Input Buffer Overflow : %u", n(ErrorCode::kSerialBufferOverflow));
  s.line("Serial Output Buffer Overflow : %u", n(ErrorCode::kOutputBufferOverflow));
  s.line("Serial Insufficient Bandwidth : %u", n(ErrorCode::kInsufficientBaudRate));
  s.line("Invalid Checksums          : %u", n(ErrorCode::kInvalidChecksum));
  s.line("Invalid Commands            : %u", n(ErrorCode::kInvalidCommand));
  s.line("Input Error - Too Few Parameters : %u", n(ErrorCode::kNotEnoughParameters));
  s.line("Input Error - Too Many Parameters : %u", n(ErrorCode::kTooManyParameters));
  s.line("Input Error - Invalid Parameter   : %u", n(ErrorCode::kInvalidParameter));
  s.line("Input Error - Invalid Register    : %u", n(ErrorCode::kInvalidRegister));
  s.line("Input Error - Unauthorized Access : %u", n(ErrorCode::kUnauthorizedAccess));
  s.line("Input Error - Watchdog Reset     : %u", n(ErrorCode::kWatchdogReset));
}

// ---- imu ---------------------------------------------------------------------

void imuHelp(Screen& s) {
  static constexpr std::pair<const char*, const char*> kRows[] = {
      {"info", "Imu specific information such as serial number and firmware version."},
      {"meas", "Current Imu measurement, and run-time statistics."},
  };
  commandTable(s, "Imu Module Commands:", kRows);
}

const char* hsiOutputName(std::int64_t mode) {
  switch (mode) {
    case 1: return "Not Using Onboard";
    case 3: return "Using Onboard";
    default: return "Unknown";
  }
}

void imuInfo(Screen& s, const PromptContext& c) {
  s.blank();
  s.line("----- Imu Information -----");
  s.blank();
  s.line("Magnetometer - HSI Settings (Register 44)");
  s.line("Mode : %s", hsiOutputName(c.registers.get(44).integer("HsiOutput")));
  s.blank();
  s.line("Magnetometer - User HSI Calibration (Register 23)");
  matrixRows(s, c.registers.get(23));
  s.blank();
  s.line("Magnetometer - Onboard HSI Calibration (Register 47)");
  matrixRows(s, c.registers.get(47));
  s.blank();
  s.line("Accelerometer - User Calibration (Register 25)");
  matrixRows(s, c.registers.get(25));
  s.blank();
  s.line("Sensor Self Test: (performed at startup)");
  s.line("Mag   : Passed");
  s.line("Accel : Passed");
  s.line("Gyro  : Passed");
  s.line("Pres  : Passed");
}

void imuMeas(Screen& s, const PromptContext& c) {
  const protocol::binary::ImuOutputs none;
  const protocol::binary::ImuOutputs& imu = c.snapshot ? c.snapshot->out.imu : none;
  s.blank();
  s.line("----- Imu Measurement -----");
  s.line("Current Sensor Measurements:");
  const char* axis[] = {"X", "Y", "Z"};
  for (int i = 0; i < 3; ++i) s.line("  Mag %s      : %+08.3f [Gauss]", axis[i], static_cast<double>(imu.mag[i]));
  // The manual's screen prints acceleration in "[m/s]"; the values are m/s^2.
  for (int i = 0; i < 3; ++i) s.line("  Acel %s     : %+08.3f [m/s]", axis[i], static_cast<double>(imu.accel[i]));
  for (int i = 0; i < 3; ++i) {
    s.line("  Gyro %s     : %+08.3f [deg/s]", axis[i], static_cast<double>(imu.angular_rate[i]) * kRadToDeg);
  }
  s.line("  Temp       : %+07.2f [C]", static_cast<double>(imu.temperature));
  s.line("  Temp Rate  : %+05.2f [C/min]", 0.0);
  s.line("  Pres       : %+07.2f [kPa]", static_cast<double>(imu.pressure));
  s.blank();
  s.line("Sensor noise statistics are not simulated.");
}

// ---- gnss --------------------------------------------------------------------

void gnssHelp(Screen& s) {
  static constexpr std::pair<const char*, const char*> kRows[] = {
      {"info", "Gps specific information such as serial number and firmware version."},
      {"meas", "Current gps navigation solution."},
      {"sat", "Current tracked satellite info."},
      {"raw", "Current gps raw measurement data."},
  };
  commandTable(s, "Gps Module Commands:", kRows);
}

void gnssInfo(Screen& s, const PromptContext& c) {
  s.blank();
  s.line("----- Gps Information -----");
  s.blank();
  s.line("Receiver Runtime Statistics:");
  s.line("  Receiver runtime statistics are not simulated.");
  s.blank();
  s.line("Timing Info:");
  s.line("  Update Rate   : %lld Hz", static_cast<long long>(c.registers.get(55).integer(2)));
}

char systemLetter(int sys) {
  switch (sys) {
    case 0: return 'G';
    case 1: return 'S';
    case 2: return 'E';
    case 3: return 'B';
    case 4: return 'I';
    case 5: return 'Q';
    case 6: return 'R';
    default: return '?';
  }
}

void gnssMeas(Screen& s, const PromptContext& c) {
  const protocol::binary::GnssOutputs none;
  const protocol::binary::GnssOutputs& g = c.snapshot ? c.snapshot->out.gnss : none;
  s.blank();
  s.line("----- Gps Measurement -----");
  s.line("Gnss Solution:");
  s.line("Week:Tow      : %u:%.6f (wk:s)", static_cast<unsigned>(g.week), static_cast<double>(g.tow_ns) * 1e-9);
  s.line("Sats visible  : %u", static_cast<unsigned>(g.sat_info.num_sats));
  s.line("Sats used     : %u", static_cast<unsigned>(g.num_sats));
  s.line("Latitude       : %+012.8f deg", g.pos_lla.x());
  s.line("Longitude      : %+013.8f deg", g.pos_lla.y());
  s.line("Altitude (WGS84) : %+010.3f m", g.pos_lla.z());
  s.line("Altitude (MSL)   : %+010.3f m", g.pos_lla.z() - (c.snapshot ? c.snapshot->geoid_undulation : 0.0));
  s.line("Pos Acc        : %05.2f %05.2f %05.2f m", static_cast<double>(g.pos_u.x()),
         static_cast<double>(g.pos_u.y()), static_cast<double>(g.pos_u.z()));
  // The outputs carry one velocity accuracy (VelU); vn-sim's GNSS velocity
  // noise is the same on every axis (errata).
  const double vel_u = static_cast<double>(g.vel_u);
  s.line("Vel Acc        : %05.2f %05.2f %05.2f m/s", vel_u, vel_u, vel_u);
  s.line("Speed Acc      : %05.2f m/s", static_cast<double>(g.vel_u));
  s.line("Time Acc        : %.0f ns", static_cast<double>(g.time_u) * 1e9);
  s.line("P/H/V DOPs     : %05.2f %05.2f %05.2f", static_cast<double>(g.dop.pdop), static_cast<double>(g.dop.hdop),
         static_cast<double>(g.dop.vdop));
  s.line("N/E/G/T DOPs   : %05.2f %05.2f %05.2f %05.2f", static_cast<double>(g.dop.ndop),
         static_cast<double>(g.dop.edop), static_cast<double>(g.dop.gdop), static_cast<double>(g.dop.tdop));
}

void gnssSat(Screen& s, const PromptContext& c) {
  using E = protocol::binary::SatInfoElement;
  s.blank();
  s.line("----- Gps Satellite Info -----");
  s.line("Gnss 1 Satellite Info:");
  s.line("Sys  SV  CN0  Residual  Nav  Hdg  Qi   E1   Az  Orbit  Healthy  DGPS");
  if (c.snapshot == nullptr) return;
  const auto& info = c.snapshot->out.gnss.sat_info;
  for (int i = 0; i < info.num_sats; ++i) {
    const E& e = info.sats[static_cast<std::size_t>(i)];
    auto yn = [&](std::uint8_t bit) { return (e.flags & bit) ? 'Y' : 'N'; };
    // The residual is not in SatInfo: vn-sim prints 0.
    s.line("%c  %3u   %2u   %+5.2f    %c    %c    %u  %3d  %4d %-5s  %c        %c", systemLetter(e.sys),
           static_cast<unsigned>(e.sv_id), static_cast<unsigned>(e.cno), 0.0, yn(E::kUsedForNavigation), 'N',
           static_cast<unsigned>(e.qi), static_cast<int>(e.el), static_cast<int>(e.az),
           (e.flags & E::kEphemeris) ? "Eph" : ((e.flags & E::kAlmanac) ? "Alm" : "None"), yn(E::kHealthy),
           yn(E::kDifferentialCorrection));
  }
}

void gnssRaw(Screen& s, const PromptContext& c) {
  using E = protocol::binary::SatRawElement;
  s.blank();
  s.line("----- GNSS Raw Measurements -----");
  s.blank();
  s.line("Gnss Receiver 1 Raw Measurements:");
  const protocol::binary::RawMeas none;
  const auto& raw = c.snapshot ? c.snapshot->out.gnss.raw_meas : none;
  s.line("Tow: %.6f  Week: %u", raw.tow, static_cast<unsigned>(raw.week));
  s.line("Sys  SV  CNO  Flags          PR              CP          DP");
  for (int i = 0; i < raw.num_sats; ++i) {
    const E& e = raw.sats[static_cast<std::size_t>(i)];
    char flags[8] = {};
    int n = 0;
    if (e.flags & E::kTimeValid) flags[n++] = 'T';
    if (e.flags & E::kCodeLock) flags[n++] = 'C';
    if (e.flags & E::kPhaseLock) flags[n++] = 'P';
    if (e.flags & E::kPhaseSlip) flags[n++] = 'S';
    if (e.flags & E::kPhaseHalfAmbiguity) flags[n++] = 'A';
    if (e.flags & E::kPhaseHalfSub) flags[n++] = 'U';
    s.line("%c  %3u   %2u  %-4s(%02X)  %15.3f %15.3f %10.3f", systemLetter(e.sys), static_cast<unsigned>(e.sv_id),
           static_cast<unsigned>(e.cno), flags, static_cast<unsigned>(e.flags & 0xFF), e.pr, e.cp,
           static_cast<double>(e.dp));
  }
  s.blank();
  s.line("Legend: T=Time Lock, C=Code Lock, P=Phase Lock, S=Phase Slip, A=Half-Wave Amb,");
  s.line("U=Half-Wave Sub");
}

// ---- hsi ---------------------------------------------------------------------

void hsiHelp(Screen& s) {
  static constexpr std::pair<const char*, const char*> kRows[] = {
      {"info", "Estimator state information and configuration settings."},
      {"plotInput", "Plot onboard HSI Input."},
      {"plotOutput", "Plot onboard HSI Output."},
  };
  commandTable(s, "Hard/Soft Iron Estimator Module Commands:", kRows);
}

const char* hsiModeName(std::int64_t mode) {
  switch (mode) {
    case 0: return "Off";
    case 1: return "Run";
    case 2: return "Reset";
    default: return "Unknown";
  }
}

void hsiInfo(Screen& s, const PromptContext& c) {
  const RegisterValue& control = c.registers.get(44);
  const RegisterValue& status = c.registers.get(46);
  s.line("----- Hard/Soft Iron Estimator State Information -----");
  s.line("Magnetometer Calibration Control (Register 44):");
  s.blank();
  s.line("HsiMode: %s", hsiModeName(control.integer("HsiMode")));
  s.line("OutMode: %s", control.integer("HsiOutput") == 3 ? "Use Onboard" : (control.integer("HsiOutput") == 1 ? "Use User" : "No Onboard"));
  s.line("ConvergeRate: %lld", static_cast<long long>(control.integer("ConvergeRate")));
  s.blank();
  s.line("Magnetometer Calibration Status (Register 46):");
  s.blank();
  s.line("LastBin: %lld", static_cast<long long>(status.integer("LastBin")));
  s.line("NumMeas: %lld", static_cast<long long>(status.integer("NumMeas")));
  s.line("AvgResidual: %.3f", status.real("AvgResidual"));
  s.line("LastMeas: %+.3f  %+.3f  %+.3f", status.real("LastMeasX"), status.real("LastMeasY"), status.real("LastMeasZ"));
  const char* bins[] = {"Bin0", "Bin1", "Bin2", "Bin3", "Bin4", "Bin5", "Bin6"};
  for (int i = 0; i < 7; ++i) s.line("Bins[%d]: %lld", i, static_cast<long long>(status.integer(bins[i])));
  s.blank();
  s.line("Calculated Magnetometer Calibration (Register 47):");
  s.blank();
  matrixRows(s, c.registers.get(47));
  s.blank();
  s.line("Num Measurements: %lld", static_cast<long long>(status.integer("NumMeas")));
  s.line("Filter Run Count: %lld", static_cast<long long>(status.integer("NumMeas")));
  s.line("Mag Uncertainty : %.2f", 0.0);
  s.line("-----");
}

void hsiPlot(Screen& s, const char* which) {
  s.blank();
  s.line("----- HSI Estimator Magnetic %s Plot -----", which);
  s.line("Plots are not simulated.");
}

// ---- refmodel ------------------------------------------------------------------

void refmodelHelp(Screen& s) {
  static constexpr std::pair<const char*, const char*> kRows[] = {
      {"info", "Information on the current available reference models."},
      {"calc", "Calculate the magnetic and gravity reference for a given position & time."},
  };
  commandTable(s, "World Magnetic & Gravity Reference Model Commands:", kRows);
}

void refmodelInfo(Screen& s, const PromptContext& c) {
  const RegisterValue& ref = c.registers.get(21);
  const RegisterValue& cfg = c.registers.get(83);
  s.blank();
  s.line("----- World Magnetic & Gravity Reference Model Information -----");
  s.blank();
  s.line("World Magnetic Model");
  s.line("  Status           : Present");
  s.line("  Name            : WMM2010");
  s.line("  Order           : 12");
  s.line("  Model Start Date : 01/01/2010");
  s.line("  Model Expiration Date : 01/01/2015");
  s.blank();
  s.line("World Gravity Model");
  s.line("  Status           : Present");
  s.line("  Name            : EGM96");
  s.line("  Order           : 12");
  s.line("  Model Start Date : 01/01/1986");
  s.line("  Model Expiration Date : 01/01/2100");
  s.blank();
  s.line("Magnetic and Gravity Reference Vectors (Register 21)");
  s.line("  MagRefX        : %+08.3f", ref.real("MagRefX"));
  s.line("  MagRefY        : %+08.3f", ref.real("MagRefY"));
  s.line("  MagRefZ        : %+08.3f", ref.real("MagRefZ"));
  s.line("  GravityRefX   : %+08.3f", ref.real("AccRefX"));
  s.line("  GravityRefY   : %+08.3f", ref.real("AccRefY"));
  s.line("  GravityRefZ   : %+08.3f", ref.real("AccRefZ"));
  s.blank();
  s.line("Reference Vector Configuration (Register 83)");
  s.line("  UseMagneticModel : %lld", static_cast<long long>(cfg.integer("UseMagModel")));
  s.line("  UseGravityModel  : %lld", static_cast<long long>(cfg.integer("UseGravityModel")));
  s.line("  RecalcThreshold  : %lld meters", static_cast<long long>(cfg.integer("RecalcThreshold")));
  s.line("  Year             : %.0f", cfg.real("Year"));
  s.line("  Latitude         : %+012.8f deg", cfg.real("Latitude"));
  s.line("  Longitude        : %+014.10f deg", cfg.real("Longitude"));
  s.line("  Altitude         : %+010.3f m", cfg.real("Altitude"));
}

void help(Screen& s) {
  s.line("Unknown command. Type 'system ?', 'imu ?', 'gnss ?', 'hsi ?' or 'refmodel ?'; 'exit' leaves the prompt.");
}

}  // namespace

PromptAnswer CommandPrompt::answer(std::string_view line, const PromptContext& c, std::span<char> out) const {
  PromptAnswer a;
  Screen s(out);
  const Words w = split(line);
  if (w.count == 0) return a;  // an empty line: nothing, as a terminal's Enter
  const std::string_view module = w.word[0];
  const std::string_view command = w.count > 1 ? w.word[1] : std::string_view();
  const bool one_word = w.count == 2;
  auto is = [&](std::string_view m, std::string_view cmd) { return same(module, m) && one_word && same(command, cmd); };

  if (same(module, "exit") && w.count == 1) {
    s.line("Leaving the command prompt.");
    a.exit = true;
  } else if (is("system", "?")) {
    systemHelp(s);
  } else if (is("system", "info")) {
    systemInfo(s, c);
  } else if (is("system", "comm")) {
    systemComm(s, c);
  } else if (is("system", "errors")) {
    systemErrors(s, c);
  } else if (is("system", "reset")) {
    a.reset = true;
  } else if (is("system", "save")) {
    a.save = true;
  } else if (is("system", "restore")) {
    a.restore = true;
  } else if (is("imu", "?")) {
    imuHelp(s);
  } else if (is("imu", "info")) {
    imuInfo(s, c);
  } else if (is("imu", "meas")) {
    imuMeas(s, c);
  } else if (is("gnss", "?")) {
    gnssHelp(s);
  } else if (is("gnss", "info")) {
    gnssInfo(s, c);
  } else if (is("gnss", "meas")) {
    gnssMeas(s, c);
  } else if (is("gnss", "sat")) {
    gnssSat(s, c);
  } else if (is("gnss", "raw")) {
    gnssRaw(s, c);
  } else if (is("hsi", "?")) {
    hsiHelp(s);
  } else if (is("hsi", "info")) {
    hsiInfo(s, c);
  } else if (is("hsi", "plotinput")) {
    hsiPlot(s, "Input");
  } else if (is("hsi", "plotoutput")) {
    hsiPlot(s, "Output");
  } else if (is("refmodel", "?")) {
    refmodelHelp(s);
  } else if (is("refmodel", "info")) {
    refmodelInfo(s, c);
  } else {
    help(s);
  }
  a.text = s.text();
  return a;
}

}  // namespace vn::sim
