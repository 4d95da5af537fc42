// Test-side encoders for VN-200 serial streams: binary packets, ASCII and NMEA
// lines, TSS1 lines, garbage, and a mixed-stream generator that records what
// an ideal parser must report.  Shared by the stream parser's test, fuzzer
// corpus generator and benchmark; independent of the parser itself (the CRC
// is the manual's bitwise reference code, not the library's table version).
#pragma once

#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "vn/protocol/binary_layout.h"
#include "vn/protocol/stream_parser.h"

namespace vn::protocol::samples {

using Bytes = std::vector<std::uint8_t>;

// Manual 3.8.3, bit for bit.
inline std::uint16_t referenceCrc(const std::uint8_t* data, std::size_t length) {
  unsigned short crc = 0;
  for (std::size_t i = 0; i < length; ++i) {
    crc = static_cast<unsigned short>(static_cast<unsigned char>(crc >> 8) | (crc << 8));
    crc = static_cast<unsigned short>(crc ^ data[i]);
    crc = static_cast<unsigned short>(crc ^ (static_cast<unsigned char>(crc & 0xff) >> 4));
    crc = static_cast<unsigned short>(crc ^ (crc << 12));
    crc = static_cast<unsigned short>(crc ^ ((crc & 0x00ff) << 5));
  }
  return crc;
}

// Manual 3.8.2.
inline std::uint8_t referenceXor(std::string_view text) {
  unsigned char sum = 0;
  for (char c : text) sum = static_cast<unsigned char>(sum ^ static_cast<unsigned char>(c));
  return sum;
}

inline bool isStartByte(std::uint8_t b) { return b == 0xFA || b == '$' || b == ':'; }

// std::uniform_int_distribution differs between standard libraries; plain
// modulo keeps every stream identical everywhere.
struct Rng {
  std::mt19937_64 engine;
  explicit Rng(std::uint64_t seed) : engine(seed) {}
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(engine() % n); }
  bool chance(std::uint32_t percent) { return below(100) < percent; }
  std::uint8_t byte() { return static_cast<std::uint8_t>(engine()); }
};

// The packet for `selection`: sync, writeHeader(), random payload with the
// given element counts in SatInfo / RawMeas, CRC16 big-endian (manual 4.3.7).
inline Bytes encodePacket(const binary::OutputSelection& selection, Rng& rng, std::uint8_t sat_count = 0,
                          std::uint8_t raw_count = 0) {
  Bytes packet(32);
  packet[0] = binary::kSyncByte;
  packet.resize(1 + binary::writeHeader(selection, packet.data() + 1));
  for (int g = 0; g < binary::kGroupCount; ++g) {
    for (int bit = 0; bit < 16; ++bit) {
      if (!selection.has(static_cast<binary::Group>(g), bit)) continue;
      const binary::FieldInfo* info = binary::fieldInfo(static_cast<binary::Group>(g), bit);
      std::size_t size = info->size;
      std::size_t start = packet.size();
      std::uint8_t count = 0;
      if (info->variable()) {
        count = bit == binary::gnss::kSatInfo ? sat_count : raw_count;
        size += static_cast<std::size_t>(info->element_size) * count;
      }
      for (std::size_t i = 0; i < size; ++i) packet.push_back(rng.byte());
      if (info->variable()) packet[start + info->count_offset] = count;
    }
  }
  std::uint16_t crc = referenceCrc(packet.data() + 1, packet.size() - 1);
  packet.push_back(static_cast<std::uint8_t>(crc >> 8));
  packet.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  return packet;
}

// A random valid selection: 1-3 groups, a few defined fields each.
inline binary::OutputSelection randomSelection(Rng& rng) {
  binary::OutputSelection selection;
  int groups = 1 + static_cast<int>(rng.below(3));
  for (int k = 0; k < groups; ++k) {
    auto g = static_cast<binary::Group>(rng.below(binary::kGroupCount));
    int fields = 1 + static_cast<int>(rng.below(5));
    for (int f = 0; f < fields;) {
      int bit = static_cast<int>(rng.below(16));
      if (binary::fieldInfo(g, bit) == nullptr) continue;
      selection.set(g, bit);
      ++f;
    }
  }
  return selection;
}

// Selections a VN-200 streams at IMU rate.
inline std::vector<binary::OutputSelection> imuSelections() {
  using binary::Group;
  std::vector<binary::OutputSelection> list(3);
  // Common: time, attitude, rates, accel, INS status (the usual 800 Hz packet).
  list[0]
      .set(Group::kCommon, binary::common::kTimeStartup)
      .set(Group::kCommon, binary::common::kYawPitchRoll)
      .set(Group::kCommon, binary::common::kAngularRate)
      .set(Group::kCommon, binary::common::kAccel)
      .set(Group::kCommon, binary::common::kInsStatus);
  // Raw IMU for calibration: uncompensated sensors, temperature, pressure.
  list[1]
      .set(Group::kTime, binary::time::kTimeStartup)
      .set(Group::kImu, binary::imu::kUncompMag)
      .set(Group::kImu, binary::imu::kUncompAccel)
      .set(Group::kImu, binary::imu::kUncompGyro)
      .set(Group::kImu, binary::imu::kTemp)
      .set(Group::kImu, binary::imu::kPres);
  // Strapdown inputs: delta theta / velocity with time stamps.
  list[2]
      .set(Group::kCommon, binary::common::kTimeGps)
      .set(Group::kCommon, binary::common::kDeltaThetaVel)
      .set(Group::kImu, binary::imu::kImuStatus)
      .set(Group::kImu, binary::imu::kMag)
      .set(Group::kImu, binary::imu::kAccel)
      .set(Group::kImu, binary::imu::kAngularRate);
  return list;
}

inline Bytes toBytes(std::string_view text) { return Bytes(text.begin(), text.end()); }

// "$" body "*hh\r\n" (8-bit checksum) or "*hhhh\r\n" (CRC16).
inline Bytes asciiLine(std::string_view body, bool crc) {
  char trailer[8];
  if (crc) {
    std::snprintf(trailer, sizeof trailer, "*%04X\r\n",
                  referenceCrc(reinterpret_cast<const std::uint8_t*>(body.data()), body.size()));
  } else {
    std::snprintf(trailer, sizeof trailer, "*%02X\r\n", referenceXor(body));
  }
  return toBytes("$" + std::string(body) + trailer);
}

inline std::string signedNumber(Rng& rng, int int_digits, int frac_digits) {
  std::string s(1, rng.chance(50) ? '+' : '-');
  for (int i = 0; i < int_digits; ++i) s += static_cast<char>('0' + rng.below(10));
  s += '.';
  for (int i = 0; i < frac_digits; ++i) s += static_cast<char>('0' + rng.below(10));
  return s;
}

// An async output like $VNYMR / $VNYPR / a register reply.
inline std::string randomVnBody(Rng& rng) {
  static constexpr std::string_view kHeads[] = {"VNYMR", "VNYPR", "VNQTN", "VNRRG,08", "VNIMU", "VNINS"};
  std::string body(kHeads[rng.below(6)]);
  int values = 3 + static_cast<int>(rng.below(10));
  for (int i = 0; i < values; ++i) body += "," + signedNumber(rng, 3, 3);
  return body;
}

inline std::string randomNmeaBody(Rng& rng) {
  static constexpr std::string_view kHeads[] = {"GPGGA", "GPRMC", "GPZDA", "PASHR", "GPHDT", "GPTHS"};
  std::string body(kHeads[rng.below(6)]);
  int values = 2 + static_cast<int>(rng.below(10));
  for (int i = 0; i < values; ++i) body += "," + signedNumber(rng, 2, 4).substr(1);
  return body;
}

// ':' AA BBBB ' ' sHHHH Q sRRRR ' ' sPPPP CR LF (manual 7.3.11).
inline Bytes tss1Line(Rng& rng) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  auto signedField = [&] {
    std::string s(1, rng.chance(50) ? ' ' : '-');
    for (int i = 0; i < 4; ++i) s += static_cast<char>('0' + rng.below(10));
    return s;
  };
  std::string line = ":";
  for (int i = 0; i < 6; ++i) line += kHex[rng.below(16)];
  line += " " + signedField() + (rng.chance(50) ? "F" : "h") + signedField() + " " + signedField() + "\r\n";
  return toBytes(line);
}

struct Expected {
  MessageKind kind;
  Integrity integrity;
  Bytes bytes;
  friend bool operator==(const Expected&, const Expected&) = default;
};

enum class Garbage {
  kAnyByte,        // uniform random bytes, start bytes included
  kNoStartBytes,   // never 0xFA, '$' or ':', and messages without them inside:
                   // every counter, failures included, is then known exactly
};

struct MixedStream {
  Bytes bytes;
  std::vector<Expected> messages;
  std::uint64_t discarded = 0;   // bytes an ideal parser discards
  std::uint64_t runs = 0;        // maximal runs of them
  std::uint64_t crc_failures = 0;       // exact only for Garbage::kNoStartBytes
  std::uint64_t checksum_failures = 0;  // exact only for Garbage::kNoStartBytes
  bool last_discarded = false;

  void addMessage(Expected m) {
    bytes.insert(bytes.end(), m.bytes.begin(), m.bytes.end());
    messages.push_back(std::move(m));
    last_discarded = false;
  }
  void addDiscarded(const Bytes& b) {
    if (b.empty()) return;
    bytes.insert(bytes.end(), b.begin(), b.end());
    discarded += b.size();
    if (!last_discarded) ++runs;
    last_discarded = true;
  }
};

inline bool hasInnerStartByte(const Bytes& b) {
  for (std::size_t i = 1; i < b.size(); ++i)
    if (isStartByte(b[i])) return true;
  return false;
}

// One random intact message of any kind (binary about half the time).
inline Expected randomMessage(Rng& rng, bool clean) {
  for (;;) {
    Expected m{};
    std::uint32_t pick = rng.below(100);
    if (pick < 50) {
      binary::OutputSelection selection = randomSelection(rng);
      m = {MessageKind::kBinary, Integrity::kCrc16,
           encodePacket(selection, rng, static_cast<std::uint8_t>(rng.below(6)),
                        static_cast<std::uint8_t>(rng.below(4)))};
    } else if (pick < 65) {
      m = {MessageKind::kAsciiVn, Integrity::kChecksum8, asciiLine(randomVnBody(rng), false)};
    } else if (pick < 80) {
      m = {MessageKind::kAsciiVn, Integrity::kCrc16, asciiLine(randomVnBody(rng), true)};
    } else if (pick < 90) {
      m = {MessageKind::kNmea, Integrity::kChecksum8, asciiLine(randomNmeaBody(rng), false)};
    } else {
      m = {MessageKind::kTss1, Integrity::kNone, tss1Line(rng)};
    }
    if (!clean || !hasInnerStartByte(m.bytes)) return m;
  }
}

// The same message made invalid: a CRC or checksum failure for binary and
// ASCII, a broken field for TSS1.  Returns false for the kinds of damage
// that need no integrity check to be noticed.
inline bool corrupt(Expected& m, Rng& rng) {
  if (m.kind == MessageKind::kTss1) {
    m.bytes[2] = 'Z';  // not a hex digit
    return false;
  }
  if (m.kind == MessageKind::kBinary) {
    // One flipped bit in the CRC or in the last payload byte (never a count
    // byte, so the length stays): a CRC16 always sees a one-bit change.
    std::size_t at = m.bytes.size() - 1 - rng.below(3);
    m.bytes[at] = static_cast<std::uint8_t>(m.bytes[at] ^ (1u << rng.below(8)));
    return true;
  }
  // ASCII: change one digit of the body (between '$' and '*'); XOR and CRC
  // both see a one-byte change.
  std::size_t star = 1;
  while (m.bytes[star] != '*') ++star;
  for (;;) {
    std::size_t at = 1 + rng.below(static_cast<std::uint32_t>(star - 1));
    if (m.bytes[at] >= '0' && m.bytes[at] <= '9') {
      m.bytes[at] = static_cast<std::uint8_t>('0' + (m.bytes[at] - '0' + 1) % 10);
      return true;
    }
  }
}

inline Bytes garbage(Rng& rng, std::size_t length, Garbage kind) {
  Bytes out;
  while (out.size() < length) {
    std::uint8_t b = rng.byte();
    if (kind == Garbage::kNoStartBytes && isStartByte(b)) continue;
    out.push_back(b);
  }
  return out;
}

// `count` segments: garbage (sometimes none), then a message that is intact,
// corrupted (percent `corrupted`) or cut short (percent `truncated`).  Ends
// with kMaxPacketSize zero bytes so any false start near the end is decided.
inline MixedStream mixedStream(std::uint64_t seed, int count, Garbage kind, std::uint32_t corrupted = 5,
                               std::uint32_t truncated = 5) {
  Rng rng(seed);
  const bool clean = kind == Garbage::kNoStartBytes;
  MixedStream s;
  for (int i = 0; i < count; ++i) {
    if (rng.chance(40)) s.addDiscarded(garbage(rng, 1 + rng.below(40), kind));
    Expected m = randomMessage(rng, clean);
    std::uint32_t fate = rng.below(100);
    if (fate < corrupted) {
      bool integrity = corrupt(m, rng);
      if (clean && hasInnerStartByte(m.bytes)) continue;  // would add false starts of unknown outcome
      if (integrity) ++(m.kind == MessageKind::kBinary ? s.crc_failures : s.checksum_failures);
      s.addDiscarded(m.bytes);
    } else if (fate < corrupted + truncated && !clean) {
      m.bytes.resize(1 + rng.below(static_cast<std::uint32_t>(m.bytes.size() - 1)));
      s.addDiscarded(m.bytes);
    } else {
      // The device sends messages back to back, so an intact packet is
      // followed by a start byte unless corruption hit.  A packet ending in a
      // start byte with garbage after it is what a packet that lost a byte
      // and swallowed the next sync byte looks like; the parser rejects it
      // when the garbage is already received (its framing rule, tested on
      // its own), so it has no place in a stream of known content.
      if (m.kind == MessageKind::kBinary && isStartByte(m.bytes.back())) continue;
      s.addMessage(std::move(m));
    }
  }
  s.addDiscarded(Bytes(binary::kMaxPacketSize, 0));
  return s;
}

}  // namespace vn::protocol::samples
