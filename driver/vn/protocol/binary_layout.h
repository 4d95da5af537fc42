// Layout of the user-configurable binary output messages (manual chapter 4):
// the groups, the fields of each group with their payload sizes, the header
// with its extension bits, and the length of a packet found in a stream.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace vn::protocol::binary {

inline constexpr std::uint8_t kSyncByte = 0xFA;
inline constexpr int kGroupCount = 6;           // groups 1..6; group 7 and up are reserved
inline constexpr int kMaxFieldBits = 30;        // two field words of 15 bits each
inline constexpr std::size_t kMaxPacketSize = 16384;  // far above any real selection (RawMeas with 255 sats is 7152 B)

// Bit offset of each group in the OutputGroup byte (manual 4.2.1).
enum class Group : std::uint8_t { kCommon = 0, kTime = 1, kImu = 2, kGnss = 3, kAttitude = 4, kIns = 5 };

// Field bit offsets inside each group (manual 4.2.2).
namespace common {
enum Field : std::uint8_t {
  kTimeStartup = 0, kTimeGps = 1, kTimeSyncIn = 2, kYawPitchRoll = 3, kQuaternion = 4, kAngularRate = 5,
  kPosition = 6, kVelocity = 7, kAccel = 8, kImu = 9, kMagPres = 10, kDeltaThetaVel = 11, kInsStatus = 12,
  kSyncInCnt = 13, kTimeGpsPps = 14,
};
}
namespace time {
enum Field : std::uint8_t {
  kTimeStartup = 0, kTimeGps = 1, kGpsTow = 2, kGpsWeek = 3, kTimeSyncIn = 4, kTimeGpsPps = 5, kTimeUtc = 6,
  kSyncInCnt = 7, kSyncOutCnt = 8, kTimeStatus = 9,
};
}
namespace imu {
enum Field : std::uint8_t {
  kImuStatus = 0, kUncompMag = 1, kUncompAccel = 2, kUncompGyro = 3, kTemp = 4, kPres = 5, kDeltaTheta = 6,
  kDeltaVel = 7, kMag = 8, kAccel = 9, kAngularRate = 10,
};
}
namespace gnss {
enum Field : std::uint8_t {
  kUtc = 0, kTow = 1, kWeek = 2, kNumSats = 3, kFix = 4, kPosLla = 5, kPosEcef = 6, kVelNed = 7, kVelEcef = 8,
  kPosU = 9, kVelU = 10, kTimeU = 11, kTimeInfo = 12, kDop = 13, kSatInfo = 14, kRawMeas = 15,
};
}
namespace attitude {
enum Field : std::uint8_t {
  kYawPitchRoll = 1, kQuaternion = 2, kDcm = 3, kMagNed = 4, kAccelNed = 5, kLinearAccelBody = 6,
  kLinearAccelNed = 7, kYprU = 8, kHeave = 12,
};
}
namespace ins {
enum Field : std::uint8_t {
  kInsStatus = 0, kPosLla = 1, kPosEcef = 2, kVelBody = 3, kVelNed = 4, kVelEcef = 5, kMagEcef = 6,
  kAccelEcef = 7, kLinearAccelEcef = 8, kPosU = 9, kVelU = 10,
};
}

struct FieldInfo {
  std::string_view name;  // the manual's name, e.g. "YawPitchRoll"
  std::uint16_t size;     // payload bytes; for a variable field, the fixed part before the repeated elements
  std::uint16_t element_size = 0;    // bytes per repeated element (SatInfo 8, RawMeas 28), 0 if fixed
  std::uint16_t count_offset = 0;    // offset of the u8 element count inside the field
  bool variable() const { return element_size != 0; }
};

// The field at `bit` of `group`, or nullptr where the manual marks it reserved
// or defines nothing.
const FieldInfo* fieldInfo(Group group, int bit);
std::string_view groupName(Group group);  // "Common", "Time", "IMU", "GNSS1", "Attitude", "INS"

// Which fields are selected: one mask per group, bit i = field at offset i.
struct OutputSelection {
  std::array<std::uint32_t, kGroupCount> fields{};

  bool has(Group g, int bit) const { return (fields[static_cast<int>(g)] >> bit) & 1u; }
  OutputSelection& set(Group g, int bit) {
    fields[static_cast<int>(g)] |= 1u << bit;
    return *this;
  }
  std::uint8_t groupMask() const;  // the OutputGroup byte
  bool empty() const { return groupMask() == 0; }
  // True when every selected bit names a defined field.
  bool valid() const;
  // Payload bytes, with `elements` repeated elements assumed for variable fields.
  std::size_t payloadSize(int elements = 0) const;
  friend bool operator==(const OutputSelection&, const OutputSelection&) = default;
};

// The header bytes after the sync byte: the group byte(s) and each selected
// group's field word(s), little-endian, with extension bits where needed.
// Returns the number of bytes written (at most 1 + 6 * 4).  Mask bits 30
// and 31 have no place in two field words and are not written (no such
// field exists; valid() is false for them).
std::size_t writeHeader(const OutputSelection& selection, std::uint8_t* out);

enum class Scan : std::uint8_t {
  kComplete,  // `length` is the whole packet: sync, header, payload, CRC
  kNeedMore,  // the bytes so far are a valid prefix; wait for more
  kInvalid,   // not a packet header this library can size (reserved bits, empty selection)
};

struct HeaderInfo {
  OutputSelection selection;
  std::size_t header_size = 0;  // sync byte included
};

struct PacketScan {
  Scan state = Scan::kNeedMore;
  std::size_t length = 0;
  HeaderInfo header;
};

// Looks at bytes that start with the sync byte and says how long the packet
// is, without checking its CRC.  Reads only inside `bytes`.
PacketScan scanPacket(std::span<const std::uint8_t> bytes);

// Splits a header; kNeedMore if it is cut short, kInvalid if malformed.
Scan parseHeader(std::span<const std::uint8_t> bytes, HeaderInfo& header);

}  // namespace vn::protocol::binary
