#include "vn/sim/output_generator.h"

#include <cstring>
#include <string>

#include "vn/protocol/async_ascii.h"
#include "vn/protocol/binary_output_config.h"
#include "vn/protocol/register_value.h"
#include "vn/sim/async_payload.h"
#include "vn/sim/nmea_payload.h"

namespace vn::sim {

namespace bin = protocol::binary;
namespace ascii = protocol::ascii;

bool PortBuffer::append(std::span<const std::uint8_t> bytes) {
  if (bytes.size() > kCapacity - size_) {
    overflowed_ = true;
    return false;
  }
  std::memcpy(data_.data() + size_, bytes.data(), bytes.size());
  size_ += bytes.size();
  return true;
}

bool PortBuffer::append(std::string_view text) {
  return append(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

namespace {

constexpr SerialPort kPorts[] = {SerialPort::kOne, SerialPort::kTwo};
constexpr std::int64_t kImuRate = bin::kImuRateHz;

// True at the ticks an output at `rate_hz` goes out: every 800 / rate ticks,
// starting at tick 0.  Every rate the registers accept divides 800.
bool dueAt(std::int64_t tick, std::int64_t rate_hz) {
  if (rate_hz <= 0 || rate_hz > kImuRate) return false;
  return tick % (kImuRate / rate_hz) == 0;
}

bool hasDeltaFields(const bin::OutputSelection& s) {
  return s.has(bin::Group::kCommon, bin::common::kDeltaThetaVel) || s.has(bin::Group::kImu, bin::imu::kDeltaTheta) ||
         s.has(bin::Group::kImu, bin::imu::kDeltaVel);
}

// Register 30's appended T and S fields and checksum for serial messages.
struct SerialFraming {
  std::optional<std::uint32_t> count;
  std::optional<std::uint16_t> status;
  ascii::Checksum checksum = ascii::Checksum::k8Bit;
};

SerialFraming serialFraming(const protocol::RegisterValue& reg30, const DeviceSnapshot& s) {
  SerialFraming f;
  switch (reg30.integer(0)) {  // SerialCount
    case 1: f.count = s.sync_in_count; break;
    case 2: f.count = s.sync_in_time_us; break;
    case 3: f.count = s.sync_out_count; break;
    case 4: f.count = s.gps_pps_time_us; break;
    default: break;
  }
  switch (reg30.integer(1)) {  // SerialStatus
    case 1: f.status = s.vpe_status; break;
    case 2: f.status = s.ins_status; break;
    default: break;
  }
  ascii::Checksum checksum = ascii::Checksum::k8Bit;
  if (ascii::checksumFromRegister30(static_cast<unsigned>(reg30.integer(4)), checksum)) f.checksum = checksum;
  return f;
}

}  // namespace

OutputGenerator::OutputGenerator() = default;

void OutputGenerator::tick(const DeviceSnapshot& snapshot, const RegisterFile& registers, PortOutputs& out) {
  last_ = snapshot;
  if (snapshot.gnss_updated) gnss_seen_ = true;
  delta_config_ = DeltaConfig::fromRegister(registers.get(82));
  for (auto& d : binary_delta_) d.add(snapshot, delta_config_);
  for (auto& d : async_delta_) d.add(snapshot, delta_config_);
  register_delta_.add(snapshot, delta_config_);

  for (SerialPort port : kPorts) {
    if (!paused(port)) emitAscii(port, registers, out);
  }
  for (int n = 1; n <= 3; ++n) emitBinary(n, registers, out);
  emitNmea(101, registers, out);
  emitNmea(102, registers, out);
}

void OutputGenerator::emitAscii(SerialPort port, const RegisterFile& registers, PortOutputs& out) {
  const auto type = ascii::asyncTypeFromAdor(static_cast<unsigned>(registers.get(6, port).integer(0)));
  if (!type || !dueAt(last_.tick, registers.get(7, port).integer(0))) return;
  const SerialFraming framing = serialFraming(registers.get(30), last_);
  DeltaOutput delta;
  if (*type == ascii::AsyncType::kDtv) delta = async_delta_[index(port)].take(delta_config_);
  ascii::AsyncMessage message{asyncPayload(*type, last_.out, delta), framing.count, framing.status};
  auto line = ascii::formatAsync(message, text_, {.checksum = framing.checksum});
  // Every payload the snapshot can hold fits a line; a non-finite value does
  // not format, and the device would not send it either.
  if (line) out.port(port).append(*line);
}

protocol::Result<std::size_t> OutputGenerator::encodeBinary(int n, const bin::OutputSelection& selection,
                                                            bin::BinaryOutput& values, std::span<std::uint8_t> out) {
  if (hasDeltaFields(selection)) {
    const DeltaOutput d = binary_delta_[static_cast<std::size_t>(n - 1)].take(delta_config_);
    values.imu.delta_time = d.delta_time;
    values.imu.delta_theta = d.delta_theta;
    values.imu.delta_vel = d.delta_velocity;
  }
  return bin::encodePacket(selection, values, out);
}

void OutputGenerator::emitBinary(int n, const RegisterFile& registers, PortOutputs& out) {
  const auto config = protocol::binaryOutputConfig(registers.get(74 + n));
  if (!config || config->selection.empty() || config->rate_divisor == 0) return;
  if (last_.tick % config->rate_divisor != 0) return;
  const bool to1 = bin::sendsOnPort(*config, 1) && !paused(SerialPort::kOne);
  const bool to2 = bin::sendsOnPort(*config, 2) && !paused(SerialPort::kTwo);
  if (!to1 && !to2) return;  // nothing goes out, so nothing is reset
  PortBuffer& first = out.port(to1 ? SerialPort::kOne : SerialPort::kTwo);
  auto size = encodeBinary(n, config->selection, last_.out, first.spare());
  if (!size) {
    first.markOverflow();
    if (to1 && to2) out.port(SerialPort::kTwo).markOverflow();
    return;
  }
  if (to1 && to2) out.port(SerialPort::kTwo).append(first.spare().first(*size));
  first.commit(*size);
}

protocol::Result<std::size_t> OutputGenerator::pollBinary(int n, const DeviceSnapshot& snapshot,
                                                          const RegisterFile& registers, std::span<std::uint8_t> out) {
  if (n < 1 || n > 3) {
    return protocol::Status::Error("binary output " + std::to_string(n) + " does not exist; expected 1, 2 or 3");
  }
  const auto config = protocol::binaryOutputConfig(registers.get(74 + n));
  if (!config) return config.error().status();
  if (config->selection.empty()) {
    return protocol::Status::Error("binary output " + std::to_string(n) + " (register " + std::to_string(74 + n) +
                                   ") selects no fields; write an OutputGroup and fields first");
  }
  poll_scratch_ = snapshot.out;
  return encodeBinary(n, config->selection, poll_scratch_, out);
}

bool OutputGenerator::writeRegisterFields(int id, ascii::LineWriter& writer) {
  if (id < 0) return false;
  const auto type = ascii::asyncTypeFromRegister(static_cast<unsigned>(id));
  if (!type) return false;
  DeltaOutput delta;
  if (*type == ascii::AsyncType::kDtv) delta = register_delta_.take(delta_config_);
  ascii::writeAsyncFields(asyncPayload(*type, last_.out, delta), writer);
  return true;
}

void OutputGenerator::emitNmea(int register_id, const RegisterFile& registers, PortOutputs& out) {
  const protocol::RegisterValue& reg = registers.get(register_id);
  protocol::nmea::NmeaOutputRegister fields;
  fields.port = static_cast<std::uint8_t>(reg.integer(0));
  fields.rate = static_cast<std::uint8_t>(reg.integer(1));
  fields.mode = static_cast<std::uint8_t>(reg.integer(2));
  fields.reserved = static_cast<std::uint8_t>(reg.integer(3));
  fields.selection = static_cast<std::uint32_t>(reg.integer(4));
  if (fields.port == 0 || fields.rate == 0 || fields.selection == 0) return;
  const auto config = protocol::nmea::NmeaOutputConfig::fromRegister(fields);
  if (!config || !dueAt(last_.tick, config->rate_hz)) return;
  const unsigned port_bits = static_cast<unsigned>(config->port);
  const bool to1 = (port_bits & 1u) != 0 && !paused(SerialPort::kOne);
  const bool to2 = (port_bits & 2u) != 0 && !paused(SerialPort::kTwo);
  if (!to1 && !to2) return;
  for (const auto& info : protocol::nmea::outputMessages()) {
    if (!config->has(info.message)) continue;
    if (info.source == protocol::nmea::DataSource::kGnss && !gnss_seen_) continue;
    auto size = formatNmeaOutput(info.message, last_, text_);
    if (!size) continue;
    const std::string_view text(text_.data(), *size);
    if (to1) out.port(SerialPort::kOne).append(text);
    if (to2) out.port(SerialPort::kTwo).append(text);
  }
}

}  // namespace vn::sim
