// The manual-coverage audit (docs/manual-coverage.md) as tests: every
// register, command and async ASCII output type the manual names, checked
// against the protocol library's register table and answered by vn-sim's
// command processor the way the manual says.  The expected values are
// transcribed here from the manual (vn200-user-manual.txt: "Register ID",
// "Access", "Size (Bytes)", the offset tables, the register 6 table and the
// command sections), with the decisions of docs/manual-errata.md where a value
// was lost; the responses' checksums are computed here from their text.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "vn/protocol/async_ascii.h"
#include "vn/protocol/checksum.h"
#include "vn/protocol/register_catalogue.h"
#include "vn/sim/command_processor.h"
#include "vn/sim/register_file.h"

namespace vn::sim {
namespace {

namespace ascii = protocol::ascii;

struct ManualRegister {
  int id;
  const char* section;  // where the manual defines it
  int size;             // "Size (Bytes)"; 75-77: with no OutputField word
  bool read_write;      // "Access"
  int fields;           // rows of the offset table (padding rows left out)
  int required;         // ASCII parameters a write needs (optional serial port / OutputField words left out)
  const char* header;   // "Async Header" (with the VN), "" if none
};

// Errata decisions used (docs/manual-errata.md, "Register catalogue"): 30 and
// 33 print no ID/size/access (30: 7 bytes R/W, 33: 12 bytes R/W), 46 has no
// table (inferred, 34 bytes), 239 has no ID/size (36 bytes), 54/80/19/115 lost
// their access (read-only measurements), 83's size says 32 but its offsets end
// at 40, 1's size is lost (24 characters), 2 and 3 are uint32 (4 bytes).
constexpr ManualRegister kManual[] = {
    {0, "5.2.1", 20, true, 1, 1, ""},
    {1, "5.2.2", 24, false, 1, 1, ""},
    {2, "5.2.3", 4, false, 1, 1, ""},
    {3, "5.2.4", 4, false, 1, 1, ""},
    {4, "5.2.5", 4, false, 4, 4, ""},
    {5, "5.2.6", 4, true, 2, 1, ""},
    {6, "5.2.7", 4, true, 2, 1, ""},
    {7, "5.2.8", 4, true, 2, 1, ""},
    {8, "8.2.1", 12, false, 3, 3, "VNYPR"},
    {9, "8.2.2", 16, false, 4, 4, "VNQTN"},
    {15, "8.2.4", 52, false, 13, 13, "VNQMR"},
    {17, "8.2.5", 12, false, 3, 3, "VNMAG"},
    {18, "8.2.6", 12, false, 3, 3, "VNACC"},
    {19, "8.2.7", 12, false, 3, 3, "VNGYR"},
    {20, "8.2.8", 36, false, 9, 9, "VNMAR"},
    {21, "11.1.1", 24, true, 6, 6, ""},
    {23, "6.2.1", 48, true, 12, 12, ""},
    {25, "6.2.2", 48, true, 12, 12, ""},
    {26, "6.2.4", 36, true, 9, 9, ""},
    {27, "8.2.3", 48, false, 12, 12, "VNYMR"},
    {30, "5.2.10", 7, true, 7, 7, ""},
    {32, "5.2.9", 20, true, 9, 9, ""},
    {33, "5.3.1", 12, true, 3, 3, ""},
    {35, "8.3.1", 4, true, 4, 4, ""},
    {44, "10.1.1", 4, true, 3, 3, ""},
    {46, "10.4.2", 34, false, 13, 13, ""},
    {47, "10.2.1", 48, false, 12, 12, ""},
    {54, "6.1.1", 44, false, 11, 11, "VNIMU"},
    {55, "7.2.1", 5, true, 5, 5, ""},
    {57, "7.2.2", 12, true, 3, 3, ""},
    {58, "7.1.1", 72, false, 15, 15, "VNGPS"},
    {59, "7.1.2", 72, false, 15, 15, "VNGPE"},
    {63, "9.2.1", 72, false, 15, 15, "VNINS"},
    {64, "9.2.2", 72, false, 15, 15, "VNINE"},
    {67, "9.3.1", 4, true, 4, 4, ""},
    {72, "9.2.3", 80, false, 15, 15, "VNISL"},
    {73, "9.2.4", 80, false, 15, 15, "VNISE"},
    {74, "9.3.2", 28, true, 7, 7, ""},
    {75, "5.2.11", 6, true, 4, 3, ""},
    {76, "5.2.12", 6, true, 4, 3, ""},
    {77, "5.2.13", 6, true, 4, 3, ""},
    {80, "6.1.2", 28, false, 7, 7, "VNDTV"},
    {82, "6.2.6", 6, true, 5, 5, ""},
    {83, "11.1.2", 40, true, 9, 9, ""},
    {84, "6.2.3", 48, true, 12, 12, ""},
    {85, "6.2.5", 15, true, 10, 10, ""},
    {101, "5.2.14", 8, true, 5, 5, ""},
    {102, "5.2.15", 8, true, 5, 5, ""},
    {115, "8.2.11", 12, false, 3, 3, "VNHVE"},
    {116, "8.3.2", 28, true, 7, 7, ""},
    {239, "8.2.9", 36, false, 9, 9, "VNYBA"},
    {240, "8.2.10", 36, false, 9, 9, "VNYIA"},
};

// Register 6's table (5.2.7): setting -> header.
struct ManualAsync {
  unsigned ador;
  const char* header;
};
constexpr ManualAsync kAsyncTypes[] = {
    {1, "VNYPR"},  {2, "VNQTN"},  {8, "VNQMR"},  {9, "VNDCM"},  {10, "VNMAG"}, {11, "VNACC"}, {12, "VNGYR"},
    {13, "VNMAR"}, {14, "VNYMR"}, {16, "VNYBA"}, {17, "VNYIA"}, {19, "VNIMU"}, {20, "VNGPS"}, {21, "VNGPE"},
    {22, "VNINS"}, {23, "VNINE"}, {28, "VNISL"}, {29, "VNISE"}, {30, "VNDTV"}, {34, "VNHVE"},
};

// "$<body>*<XOR>\r\n" computed here.
std::string with8(std::string_view body) {
  char hex[3];
  std::snprintf(hex, sizeof hex, "%02X", protocol::checksum8(body));
  return "$" + std::string(body) + "*" + hex + "\r\n";
}

// The body of a "$...*XX\r\n" line whose 8-bit checksum verifies, or "" if it does not.
std::string verifiedBody(const std::string& line) {
  if (line.size() < 6 || line[0] != '$' || line.compare(line.size() - 2, 2, "\r\n") != 0) return "";
  const std::size_t star = line.rfind('*');
  if (star == std::string::npos || star + 5 != line.size()) return "";
  const std::string body = line.substr(1, star - 1);
  char hex[3];
  std::snprintf(hex, sizeof hex, "%02X", protocol::checksum8(body));
  return line.compare(star + 1, 2, hex) == 0 ? body : "";
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  for (char c : s) {
    if (c == sep)
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

class ManualDevice : public ::testing::Test {
 protected:
  ManualDevice() : processor(registers, SerialPort::kOne) {}
  std::string send(std::string_view bytes) {
    processor.feed(bytes);
    std::string text;
    while (auto a = processor.next(0.0, buffer)) text += a->text;
    return text;
  }
  RegisterFile registers;
  CommandProcessor processor;
  std::array<char, CommandProcessor::kMinOutputSize> buffer{};
};

TEST(ManualCoverage, CatalogueHoldsEveryRegisterTheManualNamesAndNoOther) {
  std::set<int> manual_ids;
  for (const ManualRegister& m : kManual) {
    manual_ids.insert(m.id);
    SCOPED_TRACE("register " + std::to_string(m.id) + " (manual " + m.section + ")");
    const protocol::RegisterSpec* spec = protocol::findRegister(m.id);
    ASSERT_NE(spec, nullptr) << "not in the register table";
    EXPECT_EQ(spec->binary_size, m.size);
    EXPECT_EQ(spec->writable(), m.read_write);
    EXPECT_EQ(spec->fields.size(), static_cast<std::size_t>(m.fields));
    EXPECT_EQ(spec->requiredFields(), static_cast<std::size_t>(m.required));
    EXPECT_EQ(spec->async_header, m.header);
  }
  for (const protocol::RegisterSpec& spec : protocol::allRegisters())
    EXPECT_TRUE(manual_ids.count(spec.id)) << "register " << int{spec.id} << " is not in the manual";
  EXPECT_EQ(protocol::allRegisters().size(), std::size(kManual));
}

TEST(ManualCoverage, EveryAsyncOutputTypeOfRegister6HasItsHeaderAndRegister) {
  std::set<unsigned> settings = {0};
  for (const ManualAsync& a : kAsyncTypes) {
    settings.insert(a.ador);
    SCOPED_TRACE(a.header);
    const auto type = ascii::asyncTypeFromAdor(a.ador);
    ASSERT_TRUE(type.has_value());
    EXPECT_EQ(ascii::asyncHeader(*type), std::string_view(a.header));
    // The measurement register with the same header carries that setting (VNDCM has none).
    for (const ManualRegister& m : kManual)
      if (std::string_view(m.header) == a.header) {
        EXPECT_EQ(protocol::findRegister(m.id)->ador, a.ador) << "register " << m.id;
        EXPECT_EQ(ascii::measurementRegister(*type), std::optional<std::uint8_t>(static_cast<std::uint8_t>(m.id)));
      }
  }
  for (unsigned v = 0; v < 64; ++v)
    EXPECT_EQ(ascii::asyncTypeFromAdor(v).has_value(), settings.count(v) && v != 0) << "setting " << v;
  std::vector<std::int64_t> accepted(settings.begin(), settings.end());
  const auto table = protocol::acceptedAsyncOutputTypes();
  EXPECT_EQ(std::vector<std::int64_t>(table.begin(), table.end()), accepted);
}

// 5.1.1: a read answers "$VNRRG,<id>,<the register's parameters>" (3.7: an
// ID the manual does not define is Invalid Register, 08).
TEST_F(ManualDevice, VnSimAnswersAReadOfEveryRegisterWithItsParameters) {
  for (const ManualRegister& m : kManual) {
    SCOPED_TRACE("register " + std::to_string(m.id));
    char cmd[32];
    std::snprintf(cmd, sizeof cmd, "VNRRG,%02d", m.id);
    const std::string body = verifiedBody(send(with8(cmd)));
    ASSERT_FALSE(body.empty()) << "no answer with a valid checksum";
    const auto parts = split(body, ',');
    ASSERT_GE(parts.size(), 3u) << body;
    EXPECT_EQ(parts[0], "VNRRG");
    EXPECT_EQ(std::stoi(parts[1]), m.id) << body;
    // Register 4 prints its four numbers as one dotted parameter.
    const std::size_t params = parts.size() - 2;
    EXPECT_EQ(params, m.id == 4 ? 1u : static_cast<std::size_t>(m.required)) << body;
  }
}

TEST_F(ManualDevice, VnSimAnswersUndefinedRegistersWithInvalidRegister) {
  std::set<int> manual_ids;
  for (const ManualRegister& m : kManual) manual_ids.insert(m.id);
  int checked = 0;
  for (int id = 0; id < 256; ++id) {
    if (manual_ids.count(id)) continue;
    char cmd[32];
    std::snprintf(cmd, sizeof cmd, "VNRRG,%d", id);
    EXPECT_EQ(send(with8(cmd)), with8("VNERR,08")) << "read of " << id;
    std::snprintf(cmd, sizeof cmd, "VNWRG,%d,0", id);
    EXPECT_EQ(send(with8(cmd)), with8("VNERR,08")) << "write of " << id;
    ++checked;
  }
  EXPECT_EQ(checked, 256 - static_cast<int>(std::size(kManual)));
}

// 3.7 Unauthorized Access (09): a write to a read-only register, even of its
// own value; every read/write register takes its own value back and echoes
// the command (5.1.2).
TEST_F(ManualDevice, VnSimRefusesWritesToReadOnlyRegistersAndEchoesWritesToTheOthers) {
  for (const ManualRegister& m : kManual) {
    SCOPED_TRACE("register " + std::to_string(m.id));
    char cmd[32];
    std::snprintf(cmd, sizeof cmd, "VNRRG,%02d", m.id);
    const std::string read = verifiedBody(send(with8(cmd)));
    ASSERT_FALSE(read.empty());
    const std::string write = "VNWRG" + read.substr(5);
    const std::string answer = send(with8(write));
    if (m.read_write) {
      EXPECT_EQ(answer, with8(write));
      EXPECT_EQ(send(with8(cmd)), with8(read)) << "the value read back changed";
    } else {
      EXPECT_EQ(answer, with8("VNERR,09"));
    }
  }
}

// 5.2.7: every setting of the table is accepted, any other value is Invalid
// Parameter (07).  Register 7 at 1 Hz first: 3.7's Insufficient Baud Rate
// must not be what refuses a setting.
TEST_F(ManualDevice, VnSimTakesEveryAsyncOutputTypeOfTheTableAndNoOther) {
  ASSERT_EQ(send(with8("VNWRG,07,1")), with8("VNWRG,07,1"));
  std::set<unsigned> settings = {0};
  for (const ManualAsync& a : kAsyncTypes) settings.insert(a.ador);
  for (unsigned v = 0; v < 40; ++v) {
    const std::string write = "VNWRG,06," + std::to_string(v);
    EXPECT_EQ(send(with8(write)), settings.count(v) ? with8(write) : with8("VNERR,07")) << "setting " << v;
  }
}

// 5.1, 8.1, 9.1: every command the manual names is known to vn-sim (answered
// with something other than Invalid Command, 04); a name it does not define is
// Invalid Command.  Their effects: CommandProcessor tests (manual-coverage.md).
TEST_F(ManualDevice, VnSimKnowsEveryCommandTheManualNames) {
  // RRG and WRG are covered above; FWU and CMD change the port's mode (own tests).
  for (const char* body : {"VNWNV", "VNRFS", "VNRST", "VNASY,0", "VNASY,1", "VNKMD,1", "VNKMD,0", "VNKAD,1",
                           "VNKAD,0", "VNSGB", "VNSFB"}) {
    processor.feed(with8(body));
    std::string text;
    for (double t = 0.0; t < 2.0; t += 0.25)
      while (auto a = processor.next(t, buffer)) text += a->text;
    EXPECT_EQ(text, with8(body)) << body << " is echoed (5.1)";
  }
  EXPECT_EQ(send(with8("VNBOM,1")), with8("VNERR,07")) << "a poll of an empty binary output (errata)";
  EXPECT_EQ(send(with8("VNXYZ")), with8("VNERR,04"));
}

// 5.1.1: a read is the register ID alone.  The optional serial port of
// registers 5-7 (5.2.6-5.2.8) is described for writes; a read with it is
// Too Many Parameters (06) here (errata, a gap in docs/manual-coverage.md).
TEST_F(ManualDevice, OnlyRegisters5To7TakeASerialPortOnARead) {
  // 5.2.6-5.2.8: registers 5, 6 and 7 take an optional serial port, and "the
  // response ... will include the serial port parameter if the optional
  // parameter is provided"; a read naming it answers for that port (errata).
  // Port 2 at the factory defaults of 5.4: 115200, INS_LLA (22), 40 Hz.
  EXPECT_EQ(send(with8("VNRRG,05,2")), with8("VNRRG,05,115200,2"));
  EXPECT_EQ(send(with8("VNRRG,06,2")), with8("VNRRG,06,22,2"));
  EXPECT_EQ(send(with8("VNRRG,07,2")), with8("VNRRG,07,40,2"));
  EXPECT_EQ(send(with8("VNRRG,05,1")), with8("VNRRG,05,115200,1"));
  // Every other register takes the ID alone (5.1.1).
  for (const protocol::RegisterSpec& spec : protocol::allRegisters()) {
    if (spec.id >= 5 && spec.id <= 7) continue;
    EXPECT_EQ(send(with8("VNRRG," + std::to_string(spec.id) + ",2")), with8("VNERR,06")) << "register " << int{spec.id};
  }
  EXPECT_EQ(send(with8("VNRRG,05,3")), with8("VNERR,07")) << "there is no port 3";
  EXPECT_EQ(send(with8("VNRRG")), with8("VNERR,05"));
  EXPECT_EQ(send(with8("VNWRG,05,115200,2")), with8("VNWRG,05,115200,2")) << "a write takes it";
}

}  // namespace
}  // namespace vn::sim
