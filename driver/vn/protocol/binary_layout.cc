#include "vn/protocol/binary_layout.h"

#include <bit>

namespace vn::protocol::binary {
namespace {

constexpr int kTableBits = 16;
using GroupTable = std::array<FieldInfo, kTableBits>;

// Payload sizes from the manual's table (4.3.6) and field sections.  An empty
// name marks a reserved bit.  Group 5: Heave is bit 12 and bits 0 and 9-11 are
// reserved, so the printed size column is read shifted (docs/manual-errata.md).
constexpr std::array<GroupTable, kGroupCount> kFields = {{
    {{{"TimeStartup", 8}, {"TimeGps", 8}, {"TimeSyncIn", 8}, {"YawPitchRoll", 12}, {"Quaternion", 16},
      {"AngularRate", 12}, {"Position", 24}, {"Velocity", 12}, {"Accel", 12}, {"Imu", 24}, {"MagPres", 20},
      {"DeltaThetaVel", 28}, {"InsStatus", 2}, {"SyncInCnt", 4}, {"TimeGpsPps", 8}, {}}},
    {{{"TimeStartup", 8}, {"TimeGps", 8}, {"GpsTow", 8}, {"GpsWeek", 2}, {"TimeSyncIn", 8}, {"TimeGpsPps", 8},
      {"TimeUtc", 8}, {"SyncInCnt", 4}, {"SyncOutCnt", 4}, {"TimeStatus", 1}, {}, {}, {}, {}, {}, {}}},
    {{{"ImuStatus", 2}, {"UncompMag", 12}, {"UncompAccel", 12}, {"UncompGyro", 12}, {"Temp", 4}, {"Pres", 4},
      {"DeltaTheta", 16}, {"DeltaVel", 12}, {"Mag", 12}, {"Accel", 12}, {"AngularRate", 12}, {}, {}, {}, {}, {}}},
    {{{"Utc", 8}, {"Tow", 8}, {"Week", 2}, {"NumSats", 1}, {"Fix", 1}, {"PosLla", 24}, {"PosEcef", 24},
      {"VelNed", 12}, {"VelEcef", 12}, {"PosU", 12}, {"VelU", 4}, {"TimeU", 4}, {"TimeInfo", 2}, {"Dop", 28},
      {"SatInfo", 2, 8, 0}, {"RawMeas", 12, 28, 10}}},
    {{{}, {"YawPitchRoll", 12}, {"Quaternion", 16}, {"Dcm", 36}, {"MagNed", 12}, {"AccelNed", 12},
      {"LinearAccelBody", 12}, {"LinearAccelNed", 12}, {"YprU", 12}, {}, {}, {}, {"Heave", 12}, {}, {}, {}}},
    {{{"InsStatus", 2}, {"PosLla", 24}, {"PosEcef", 24}, {"VelBody", 12}, {"VelNed", 12}, {"VelEcef", 12},
      {"MagEcef", 12}, {"AccelEcef", 12}, {"LinearAccelEcef", 12}, {"PosU", 4}, {"VelU", 4}, {}, {}, {}, {}, {}}},
}};

std::uint32_t definedMask(int group) {
  std::uint32_t mask = 0;
  for (int bit = 0; bit < kTableBits; ++bit)
    if (!kFields[group][bit].name.empty()) mask |= 1u << bit;
  return mask;
}

std::uint16_t readU16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }

}  // namespace

const FieldInfo* fieldInfo(Group group, int bit) {
  int g = static_cast<int>(group);
  if (g < 0 || g >= kGroupCount || bit < 0 || bit >= kTableBits) return nullptr;
  const FieldInfo& info = kFields[g][bit];
  return info.name.empty() ? nullptr : &info;
}

std::string_view groupName(Group group) {
  static constexpr std::array<std::string_view, kGroupCount> kNames = {"Common", "Time",     "IMU",
                                                                       "GNSS1",  "Attitude", "INS"};
  int g = static_cast<int>(group);
  return g >= 0 && g < kGroupCount ? kNames[g] : std::string_view("Reserved");
}

std::uint8_t OutputSelection::groupMask() const {
  std::uint8_t mask = 0;
  for (int g = 0; g < kGroupCount; ++g)
    if (fields[g] != 0) mask = static_cast<std::uint8_t>(mask | (1u << g));
  return mask;
}

bool OutputSelection::valid() const {
  for (int g = 0; g < kGroupCount; ++g)
    if (fields[g] & ~definedMask(g)) return false;
  return !empty();
}

std::size_t OutputSelection::payloadSize(int elements) const {
  std::size_t total = 0;
  for (int g = 0; g < kGroupCount; ++g) {
    for (int bit = 0; bit < kTableBits; ++bit) {
      if (!((fields[g] >> bit) & 1u)) continue;
      const FieldInfo& f = kFields[g][bit];
      total += f.size + static_cast<std::size_t>(f.element_size) * static_cast<std::size_t>(elements);
    }
  }
  return total;
}

std::size_t writeHeader(const OutputSelection& selection, std::uint8_t* out) {
  std::size_t n = 0;
  out[n++] = selection.groupMask();
  for (int g = 0; g < kGroupCount; ++g) {
    // Two words hold 30 bits: without the cap, bits 30-31 would ask for a
    // third word and overrun the documented 25-byte maximum.
    std::uint32_t mask = selection.fields[g] & ((1u << kMaxFieldBits) - 1);
    if (mask == 0) continue;
    // 15 field bits per word; bit 15 says another word follows.
    do {
      std::uint16_t word = static_cast<std::uint16_t>(mask & 0x7FFFu);
      mask >>= 15;
      if (mask != 0) word = static_cast<std::uint16_t>(word | 0x8000u);
      out[n++] = static_cast<std::uint8_t>(word & 0xFF);
      out[n++] = static_cast<std::uint8_t>(word >> 8);
    } while (mask != 0);
  }
  return n;
}

Scan parseHeader(std::span<const std::uint8_t> bytes, HeaderInfo& header) {
  header = HeaderInfo{};
  if (bytes.empty()) return Scan::kNeedMore;
  if (bytes[0] != kSyncByte) return Scan::kInvalid;
  if (bytes.size() < 2) return Scan::kNeedMore;
  std::uint8_t groups = bytes[1];
  // Groups 7 and up (bit 6, and the extension bit 7 that would introduce
  // groups 8-14) are reserved on the VN-200.
  if (groups == 0 || (groups & 0xC0)) return Scan::kInvalid;
  std::size_t pos = 2;
  for (int g = 0; g < kGroupCount; ++g) {
    if (!((groups >> g) & 1u)) continue;
    std::uint32_t mask = 0;
    for (int word_index = 0;; ++word_index) {
      if (word_index * 15 >= kMaxFieldBits) return Scan::kInvalid;
      if (pos + 2 > bytes.size()) return Scan::kNeedMore;
      std::uint16_t word = readU16(&bytes[pos]);
      pos += 2;
      mask |= static_cast<std::uint32_t>(word & 0x7FFFu) << (15 * word_index);
      if (!(word & 0x8000u)) break;
    }
    if (mask == 0 || (mask & ~definedMask(g))) return Scan::kInvalid;
    header.selection.fields[g] = mask;
  }
  header.header_size = pos;
  return Scan::kComplete;
}

PacketScan scanPacket(std::span<const std::uint8_t> bytes) {
  PacketScan scan;
  scan.state = parseHeader(bytes, scan.header);
  if (scan.state != Scan::kComplete) return scan;
  std::size_t pos = scan.header.header_size;
  for (int g = 0; g < kGroupCount; ++g) {
    std::uint32_t mask = scan.header.selection.fields[g];
    while (mask != 0) {
      int bit = std::countr_zero(mask);
      mask &= mask - 1;
      const FieldInfo& f = kFields[g][bit];
      if (f.variable()) {
        // The element count sits inside the field itself.
        if (pos + f.count_offset >= bytes.size()) {
          scan.state = Scan::kNeedMore;
          return scan;
        }
        pos += f.size + static_cast<std::size_t>(f.element_size) * bytes[pos + f.count_offset];
      } else {
        pos += f.size;
      }
    }
  }
  std::size_t total = pos + 2;  // CRC
  if (total > kMaxPacketSize) {
    scan.state = Scan::kInvalid;
    return scan;
  }
  scan.length = total;
  scan.state = total <= bytes.size() ? Scan::kComplete : Scan::kNeedMore;
  return scan;
}

}  // namespace vn::protocol::binary
