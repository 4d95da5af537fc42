// NMEA Output Registers 101 and 102 (manual 5.2.14-5.2.15): which NMEA/TSS1
// messages go out of which serial port at which rate.  The register
// catalogue encodes the register; this maps its fields to sentence types.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "vn/protocol/nmea.h"
#include "vn/protocol/status.h"

namespace vn::protocol::nmea {

enum class OutputPort : std::uint8_t { kNone = 0, kSerial1 = 1, kSerial2 = 2, kBoth = 3 };
enum class DataSource : std::uint8_t { kGnss, kIns };

// Bit offsets of the Message Selection field ("NMEA MESSAGE SELECTION").
// The same sentence from GNSS and from INS data has two bits.
enum class OutputMessage : std::uint8_t {
  kRmcGnss = 0, kRmcIns = 1, kGgaGnss = 2, kGgaIns = 3, kGllGnss = 4, kGllIns = 5, kGsaGnss = 6,
  kGsvGnss = 7, kHdgIns = 8, kHdtIns = 9, kThsIns = 10, kVtgGnss = 11, kVtgIns = 12, kZdaGnss = 13,
  kZdaIns = 14, kPashrIns = 15, kTss1Ins = 16,
};
inline constexpr int kOutputMessageCount = 17;             // bits 17-31 are reserved
inline constexpr std::uint32_t kOutputMessageMask = 0x1FFFF;

struct OutputMessageInfo {
  OutputMessage message;
  std::optional<SentenceType> sentence;  // nullopt for TSS1 (tss1.h)
  DataSource source;
  std::string_view name;                 // "RMC (GNSS)", ..., "TSS1 (INS)"
};
const OutputMessageInfo& outputMessageInfo(OutputMessage message);
std::span<const OutputMessageInfo> outputMessages();  // in bit order

// The register's five fields as stored (offsets 0, 1, 2, 3, 4).
struct NmeaOutputRegister {
  std::uint8_t port = 0;
  std::uint8_t rate = 0;
  std::uint8_t mode = 0;       // "Reserved. Must be zero."
  std::uint8_t reserved = 0;   // "Reserved. Must be zero."
  std::uint32_t selection = 0;
  friend bool operator==(const NmeaOutputRegister&, const NmeaOutputRegister&) = default;
};

// The validated meaning of one NMEA Output Register.  Defaults are the
// factory setting 0,0,0,0,0: nothing goes out.
struct NmeaOutputConfig {
  OutputPort port = OutputPort::kNone;
  // 0, 1, 5, 10 or 20 Hz for the whole set; GNSS-derived messages accept only
  // 0, 1 or 5.  0 sends nothing at a fixed rate: in SyncIn mode ASYNC3 (5.2.9)
  // the set goes out on each SyncIn edge instead.
  std::uint8_t rate_hz = 0;
  std::uint32_t messages = 0;  // bit i = OutputMessage i

  bool has(OutputMessage m) const { return (messages >> static_cast<unsigned>(m)) & 1u; }
  NmeaOutputConfig& set(OutputMessage m) {
    messages |= 1u << static_cast<unsigned>(m);
    return *this;
  }
  // Hz at which `m` is sent at a fixed rate: rate_hz when selected and a port
  // is set, else 0.
  unsigned rateHz(OutputMessage m) const;
  // Register Mode must be zero, which leaves GP as the talker of every
  // sentence (PASHR and TSS1 have none).
  Talker talker(OutputMessage) const { return Talker::kGps; }

  NmeaOutputRegister toRegister() const;
  // Validates the fields; an error names the field, its value and what it accepts.
  static Result<NmeaOutputConfig> fromRegister(const NmeaOutputRegister& fields);
  friend bool operator==(const NmeaOutputConfig&, const NmeaOutputConfig&) = default;
};

// The register's ASCII field list as $VNRRG/$VNWRG carry it after the
// register ID: "1,5,0,0,1FF" (selection in hex, 5.2.14: "input this value in
// hexadecimal format").
Result<NmeaOutputConfig> parseNmeaOutputFields(std::string_view fields);
// The same list written back ("1,5,0,0,1FF"); returns its length.
Result<std::size_t> formatNmeaOutputFields(const NmeaOutputConfig& config, std::span<char> out);

}  // namespace vn::protocol::nmea
