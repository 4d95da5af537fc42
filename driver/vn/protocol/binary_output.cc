#include "vn/protocol/binary_output.h"

#include <bit>
#include <string>
#include <type_traits>

#include "vn/protocol/checksum.h"

namespace vn::protocol::binary {
namespace {

template <std::size_t N>
using UnsignedOfSize = std::conditional_t<
    N == 1, std::uint8_t,
    std::conditional_t<N == 2, std::uint16_t, std::conditional_t<N == 4, std::uint32_t, std::uint64_t>>>;

template <class T>
concept WireScalar = std::is_arithmetic_v<T> || std::is_enum_v<T>;

// Little-endian reads from a payload.  Bounds are checked on every read even
// though decodePacket has sized the packet first: a table/decoder mismatch
// must show up as an error, never as a read past the buffer.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  template <WireScalar T>
  void operator()(T& value) {
    using U = UnsignedOfSize<sizeof(T)>;
    if (sizeof(T) > bytes_.size() - pos_) {
      overrun_ = true;
      value = T{};
      return;
    }
    U u = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) u = static_cast<U>(u | static_cast<U>(U{bytes_[pos_ + i]} << (8 * i)));
    pos_ += sizeof(T);
    value = std::bit_cast<T>(u);
  }
  template <class Scalar, int Rows, int Cols>
  void operator()(Eigen::Matrix<Scalar, Rows, Cols>& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) (*this)(m.data()[i]);
  }
  void operator()(Eigen::Quaternionf& q) { (*this)(q.coeffs()); }

  std::size_t position() const { return pos_; }
  bool overrun() const { return overrun_; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  bool overrun_ = false;
};

class Writer {
 public:
  explicit Writer(std::span<std::uint8_t> bytes) : bytes_(bytes) {}

  template <WireScalar T>
  void operator()(const T& value) {
    using U = UnsignedOfSize<sizeof(T)>;
    if (sizeof(T) > bytes_.size() - pos_) {
      overrun_ = true;
      return;
    }
    U u = std::bit_cast<U>(value);
    for (std::size_t i = 0; i < sizeof(T); ++i) bytes_[pos_ + i] = static_cast<std::uint8_t>(u >> (8 * i));
    pos_ += sizeof(T);
  }
  template <class Scalar, int Rows, int Cols>
  void operator()(const Eigen::Matrix<Scalar, Rows, Cols>& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) (*this)(m.data()[i]);
  }
  void operator()(const Eigen::Quaternionf& q) { (*this)(q.coeffs()); }

  std::size_t position() const { return pos_; }
  bool overrun() const { return overrun_; }

 private:
  std::span<std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  bool overrun_ = false;
};

template <class Io, class Utc>
void transferUtc(Io& io, Utc& utc) {
  io(utc.year);
  io(utc.month);
  io(utc.day);
  io(utc.hour);
  io(utc.minute);
  io(utc.second);
  io(utc.millisecond);
}

template <class Io, class Sat>
void transferSatInfoElement(Io& io, Sat& sat) {
  io(sat.sys);
  io(sat.sv_id);
  io(sat.flags);
  io(sat.cno);
  io(sat.qi);
  io(sat.el);
  io(sat.az);
}

template <class Io, class Sat>
void transferSatRawElement(Io& io, Sat& sat) {
  io(sat.sys);
  io(sat.sv_id);
  io(sat.freq);
  io(sat.chan);
  io(sat.slot);
  io(sat.cno);
  io(sat.flags);
  io(sat.pr);
  io(sat.cp);
  io(sat.dp);
}

// One field, in the manual's byte order.  `Out` is BinaryOutput (decode) or
// const BinaryOutput (encode), so a single list serves both directions.
template <class Io, class Out>
void transferField(Io& io, Out& o, Group group, int bit) {
  switch (group) {
    case Group::kCommon:
      switch (bit) {
        case common::kTimeStartup: io(o.time.startup_ns); break;
        case common::kTimeGps: io(o.time.gps_ns); break;
        case common::kTimeSyncIn: io(o.time.sync_in_ns); break;
        case common::kYawPitchRoll: io(o.attitude.ypr); break;
        case common::kQuaternion: io(o.attitude.quaternion); break;
        case common::kAngularRate: io(o.imu.angular_rate); break;
        case common::kPosition: io(o.ins.pos_lla); break;
        case common::kVelocity: io(o.ins.vel_ned); break;
        case common::kAccel: io(o.imu.accel); break;
        case common::kImu:
          io(o.imu.uncomp_accel);
          io(o.imu.uncomp_gyro);
          break;
        case common::kMagPres:
          io(o.imu.mag);
          io(o.imu.temperature);
          io(o.imu.pressure);
          break;
        case common::kDeltaThetaVel:
          io(o.imu.delta_time);
          io(o.imu.delta_theta);
          io(o.imu.delta_vel);
          break;
        case common::kInsStatus: io(o.ins.status.raw); break;
        case common::kSyncInCnt: io(o.time.sync_in_count); break;
        case common::kTimeGpsPps: io(o.time.gps_pps_ns); break;
        default: break;
      }
      break;
    case Group::kTime:
      switch (bit) {
        case time::kTimeStartup: io(o.time.startup_ns); break;
        case time::kTimeGps: io(o.time.gps_ns); break;
        case time::kGpsTow: io(o.time.gps_tow_ns); break;
        case time::kGpsWeek: io(o.time.gps_week); break;
        case time::kTimeSyncIn: io(o.time.sync_in_ns); break;
        case time::kTimeGpsPps: io(o.time.gps_pps_ns); break;
        case time::kTimeUtc: transferUtc(io, o.time.utc); break;
        case time::kSyncInCnt: io(o.time.sync_in_count); break;
        case time::kSyncOutCnt: io(o.time.sync_out_count); break;
        case time::kTimeStatus: io(o.time.status.raw); break;
        default: break;
      }
      break;
    case Group::kImu:
      switch (bit) {
        case imu::kImuStatus: io(o.imu.status.raw); break;
        case imu::kUncompMag: io(o.imu.uncomp_mag); break;
        case imu::kUncompAccel: io(o.imu.uncomp_accel); break;
        case imu::kUncompGyro: io(o.imu.uncomp_gyro); break;
        case imu::kTemp: io(o.imu.temperature); break;
        case imu::kPres: io(o.imu.pressure); break;
        case imu::kDeltaTheta:
          io(o.imu.delta_time);
          io(o.imu.delta_theta);
          break;
        case imu::kDeltaVel: io(o.imu.delta_vel); break;
        case imu::kMag: io(o.imu.mag); break;
        case imu::kAccel: io(o.imu.accel); break;
        case imu::kAngularRate: io(o.imu.angular_rate); break;
        default: break;
      }
      break;
    case Group::kGnss:
      switch (bit) {
        case gnss::kUtc: transferUtc(io, o.gnss.utc); break;
        case gnss::kTow: io(o.gnss.tow_ns); break;
        case gnss::kWeek: io(o.gnss.week); break;
        case gnss::kNumSats: io(o.gnss.num_sats); break;
        case gnss::kFix: io(o.gnss.fix); break;
        case gnss::kPosLla: io(o.gnss.pos_lla); break;
        case gnss::kPosEcef: io(o.gnss.pos_ecef); break;
        case gnss::kVelNed: io(o.gnss.vel_ned); break;
        case gnss::kVelEcef: io(o.gnss.vel_ecef); break;
        case gnss::kPosU: io(o.gnss.pos_u); break;
        case gnss::kVelU: io(o.gnss.vel_u); break;
        case gnss::kTimeU: io(o.gnss.time_u); break;
        case gnss::kTimeInfo:
          io(o.gnss.time_info.status.raw);
          io(o.gnss.time_info.leap_seconds);
          break;
        case gnss::kDop:
          io(o.gnss.dop.gdop);
          io(o.gnss.dop.pdop);
          io(o.gnss.dop.tdop);
          io(o.gnss.dop.vdop);
          io(o.gnss.dop.hdop);
          io(o.gnss.dop.ndop);
          io(o.gnss.dop.edop);
          break;
        case gnss::kSatInfo: {
          auto& s = o.gnss.sat_info;
          io(s.num_sats);
          io(s.reserved);
          for (int i = 0; i < s.num_sats; ++i) transferSatInfoElement(io, s.sats[i]);
          break;
        }
        case gnss::kRawMeas: {
          auto& r = o.gnss.raw_meas;
          io(r.tow);
          io(r.week);
          io(r.num_sats);
          io(r.reserved);
          for (int i = 0; i < r.num_sats; ++i) transferSatRawElement(io, r.sats[i]);
          break;
        }
        default: break;
      }
      break;
    case Group::kAttitude:
      switch (bit) {
        case attitude::kYawPitchRoll: io(o.attitude.ypr); break;
        case attitude::kQuaternion: io(o.attitude.quaternion); break;
        case attitude::kDcm: io(o.attitude.dcm); break;
        case attitude::kMagNed: io(o.attitude.mag_ned); break;
        case attitude::kAccelNed: io(o.attitude.accel_ned); break;
        case attitude::kLinearAccelBody: io(o.attitude.linear_accel_body); break;
        case attitude::kLinearAccelNed: io(o.attitude.linear_accel_ned); break;
        case attitude::kYprU: io(o.attitude.ypr_u); break;
        case attitude::kHeave:
          io(o.attitude.heave.heave);
          io(o.attitude.heave.heave_rate);
          io(o.attitude.heave.delayed_heave);
          break;
        default: break;
      }
      break;
    case Group::kIns:
      switch (bit) {
        case ins::kInsStatus: io(o.ins.status.raw); break;
        case ins::kPosLla: io(o.ins.pos_lla); break;
        case ins::kPosEcef: io(o.ins.pos_ecef); break;
        case ins::kVelBody: io(o.ins.vel_body); break;
        case ins::kVelNed: io(o.ins.vel_ned); break;
        case ins::kVelEcef: io(o.ins.vel_ecef); break;
        case ins::kMagEcef: io(o.ins.mag_ecef); break;
        case ins::kAccelEcef: io(o.ins.accel_ecef); break;
        case ins::kLinearAccelEcef: io(o.ins.linear_accel_ecef); break;
        case ins::kPosU: io(o.ins.pos_u); break;
        case ins::kVelU: io(o.ins.vel_u); break;
        default: break;
      }
      break;
  }
}

// Calls fn(group, bit) for every selected field in payload order.
template <class Fn>
void forEachField(const OutputSelection& selection, Fn&& fn) {
  for (int g = 0; g < kGroupCount; ++g) {
    std::uint32_t mask = selection.fields[g];
    while (mask != 0) {
      int bit = std::countr_zero(mask);
      mask &= mask - 1;
      fn(static_cast<Group>(g), bit);
    }
  }
}

std::string hex(unsigned value, int digits) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string s = "0x";
  for (int i = digits - 1; i >= 0; --i) s += kDigits[(value >> (4 * i)) & 0xF];
  return s;
}

std::uint32_t definedFields(Group group) {
  std::uint32_t mask = 0;
  for (int bit = 0; bit < 32; ++bit)
    if (fieldInfo(group, bit) != nullptr) mask |= 1u << bit;
  return mask;
}

// Names the first thing wrong with a selection that is not valid().
Status selectionError(const OutputSelection& selection) {
  if (selection.empty()) return Status::Error("selection selects no field; select at least one field of groups 1-6");
  for (int g = 0; g < kGroupCount; ++g) {
    auto group = static_cast<Group>(g);
    std::uint32_t bad = selection.fields[g] & ~definedFields(group);
    if (bad != 0) {
      return Status::Error("group " + std::to_string(g + 1) + " (" + std::string(groupName(group)) +
                           ") selects reserved field bit " + std::to_string(std::countr_zero(bad)) +
                           "; defined fields are mask " + hex(definedFields(group), 4));
    }
  }
  return Status::Ok();
}

// Why parseHeader() refused `bytes` (which start with the sync byte).
Status headerError(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 2) return Status::Error("binary header is cut short");
  std::uint8_t groups = bytes[1];
  if (groups == 0) return Status::Error("binary header selects no group (group byte 0x00); expected bits 0-5 of 0x3F");
  if (groups & 0xC0)
    return Status::Error("binary header group byte " + hex(groups, 2) +
                         " sets reserved bits 6-7 (group 7 / extension byte); the VN-200 uses groups 1-6 (mask 0x3F)");
  std::size_t pos = 2;
  for (int g = 0; g < kGroupCount; ++g) {
    if (!((groups >> g) & 1u)) continue;
    auto group = static_cast<Group>(g);
    std::uint32_t mask = 0;
    for (int word_index = 0;; ++word_index) {
      if (word_index * 15 >= kMaxFieldBits)
        return Status::Error("binary header: group " + std::to_string(g + 1) +
                             " has more than two field words; at most two (30 field bits) are defined");
      if (pos + 2 > bytes.size()) return Status::Error("binary header is cut short");
      std::uint16_t word = static_cast<std::uint16_t>(bytes[pos] | (bytes[pos + 1] << 8));
      pos += 2;
      mask |= static_cast<std::uint32_t>(word & 0x7FFFu) << (15 * word_index);
      if (!(word & 0x8000u)) break;
    }
    if (mask == 0)
      return Status::Error("binary header: group " + std::to_string(g + 1) + " (" + std::string(groupName(group)) +
                           ") is selected but its field words select no field");
    OutputSelection one;
    one.fields[g] = mask;
    if (Status s = selectionError(one); !s.ok()) return Status::Error("binary header: " + s.message());
  }
  return Status::Error("binary header is malformed");
}

std::size_t headerSize(const OutputSelection& selection) {
  std::size_t n = 2;  // sync and group byte
  for (std::uint32_t mask : selection.fields)
    if (mask != 0) n += (mask >> 15) != 0 ? 4 : 2;
  return n;
}

}  // namespace

OutputSelection commonEquivalent(int common_bit) {
  OutputSelection s;
  switch (common_bit) {
    case common::kTimeStartup: s.set(Group::kTime, time::kTimeStartup); break;
    case common::kTimeGps: s.set(Group::kTime, time::kTimeGps); break;
    case common::kTimeSyncIn: s.set(Group::kTime, time::kTimeSyncIn); break;
    case common::kYawPitchRoll: s.set(Group::kAttitude, attitude::kYawPitchRoll); break;
    case common::kQuaternion: s.set(Group::kAttitude, attitude::kQuaternion); break;
    case common::kAngularRate: s.set(Group::kImu, imu::kAngularRate); break;
    case common::kPosition: s.set(Group::kIns, ins::kPosLla); break;
    case common::kVelocity: s.set(Group::kIns, ins::kVelNed); break;
    case common::kAccel: s.set(Group::kImu, imu::kAccel); break;
    case common::kImu: s.set(Group::kImu, imu::kUncompAccel).set(Group::kImu, imu::kUncompGyro); break;
    case common::kMagPres:
      s.set(Group::kImu, imu::kMag).set(Group::kImu, imu::kTemp).set(Group::kImu, imu::kPres);
      break;
    case common::kDeltaThetaVel: s.set(Group::kImu, imu::kDeltaTheta).set(Group::kImu, imu::kDeltaVel); break;
    case common::kInsStatus: s.set(Group::kIns, ins::kInsStatus); break;
    case common::kSyncInCnt: s.set(Group::kTime, time::kSyncInCnt); break;
    case common::kTimeGpsPps: s.set(Group::kTime, time::kTimeGpsPps); break;
    default: break;
  }
  return s;
}

OutputSelection BinaryOutput::quantities() const {
  OutputSelection q = present;
  q.fields[static_cast<int>(Group::kCommon)] = 0;
  std::uint32_t mask = present.fields[static_cast<int>(Group::kCommon)];
  while (mask != 0) {
    int bit = std::countr_zero(mask);
    mask &= mask - 1;
    OutputSelection e = commonEquivalent(bit);
    for (int g = 0; g < kGroupCount; ++g) q.fields[g] |= e.fields[g];
  }
  return q;
}

std::size_t packetSize(const OutputSelection& selection, int elements) {
  return headerSize(selection) + selection.payloadSize(elements) + 2;
}

Status decodePacket(std::span<const std::uint8_t> packet, BinaryOutput& out) {
  if (packet.empty()) return Status::Error("binary packet is empty; expected the sync byte 0xFA first");
  if (packet[0] != kSyncByte)
    return Status::Error("binary packet starts with " + hex(packet[0], 2) + "; expected the sync byte 0xFA");
  const PacketScan scan = scanPacket(packet);
  if (scan.state == Scan::kInvalid) {
    if (scan.header.header_size == 0) return headerError(packet);
    return Status::Error("binary packet would be longer than " + std::to_string(kMaxPacketSize) + " bytes");
  }
  if (scan.state == Scan::kNeedMore) {
    if (scan.length == 0)
      return Status::Error("binary packet of " + std::to_string(packet.size()) +
                           " bytes is truncated: its header or a SatInfo/RawMeas count is cut off");
    return Status::Error("binary packet is " + std::to_string(packet.size()) + " bytes; its header and counts make " +
                         std::to_string(scan.length));
  }
  if (scan.length != packet.size())
    return Status::Error("binary packet is " + std::to_string(packet.size()) + " bytes; its header and counts make " +
                         std::to_string(scan.length));
  // Over everything after the sync byte, the CRC included, the residue is 0.
  if (crc16(packet.subspan(1)) != 0) {
    std::uint16_t sent = static_cast<std::uint16_t>((packet[packet.size() - 2] << 8) | packet[packet.size() - 1]);
    std::uint16_t computed = crc16(packet.subspan(1, packet.size() - 3));
    return Status::Error("binary packet CRC is " + hex(sent, 4) + "; its bytes give " + hex(computed, 4));
  }

  return decodeVerifiedPacket(packet, scan.header, out);
}

Status decodeVerifiedPacket(std::span<const std::uint8_t> packet, const HeaderInfo& header, BinaryOutput& out) {
  const std::size_t size = header.header_size;
  if (size == 0 || size + 2 > packet.size())
    return Status::Error("binary header of " + std::to_string(size) + " bytes does not fit a packet of " +
                         std::to_string(packet.size()) + " bytes; expected the header the packet was verified with");
  const std::span<const std::uint8_t> payload = packet.subspan(size, packet.size() - size - 2);
  // The length matches the size table (checked by the caller's scan), so
  // every read stays inside the payload; the reader still checks bounds so
  // that a decoder disagreeing with the table - or a header that is not this
  // packet's - fails here instead of reading past the buffer.
  Reader reader(payload);
  forEachField(header.selection, [&](Group g, int bit) { transferField(reader, out, g, bit); });
  if (reader.overrun() || reader.position() != payload.size())
    return Status::Error("binary decoder read " + std::to_string(reader.position()) + " payload bytes of " +
                         std::to_string(payload.size()) + " (decoder and size table disagree)");
  out.present = header.selection;
  return Status::Ok();
}

Result<std::size_t> encodePacket(const OutputSelection& selection, const BinaryOutput& values,
                                 std::span<std::uint8_t> out) {
  if (!selection.valid()) return selectionError(selection);
  std::size_t payload = selection.payloadSize(0);
  if (selection.has(Group::kGnss, gnss::kSatInfo))
    payload += std::size_t{values.gnss.sat_info.num_sats} * fieldInfo(Group::kGnss, gnss::kSatInfo)->element_size;
  if (selection.has(Group::kGnss, gnss::kRawMeas))
    payload += std::size_t{values.gnss.raw_meas.num_sats} * fieldInfo(Group::kGnss, gnss::kRawMeas)->element_size;
  const std::size_t header = headerSize(selection);
  const std::size_t total = header + payload + 2;
  if (out.size() < total)
    return Status::Error("output buffer is " + std::to_string(out.size()) + " bytes; the packet needs " +
                         std::to_string(total));

  out[0] = kSyncByte;
  std::size_t written = 1 + writeHeader(selection, &out[1]);
  if (written != header) return Status::Error("binary header size disagrees with writeHeader (internal error)");
  Writer writer(out.subspan(header, payload));
  forEachField(selection, [&](Group g, int bit) { transferField(writer, values, g, bit); });
  if (writer.overrun() || writer.position() != payload)
    return Status::Error("binary encoder wrote " + std::to_string(writer.position()) + " payload bytes of " +
                         std::to_string(payload) + " (encoder and size table disagree)");
  // The CRC goes out most significant byte first, so that the running CRC
  // over the whole packet ends at zero (manual 4.3.5, example 1).
  std::uint16_t crc = crc16(out.subspan(1, header + payload - 1));
  out[header + payload] = static_cast<std::uint8_t>(crc >> 8);
  out[header + payload + 1] = static_cast<std::uint8_t>(crc & 0xFF);
  return total;
}

}  // namespace vn::protocol::binary
