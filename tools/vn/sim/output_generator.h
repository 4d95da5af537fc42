// The output side of the virtual VN-200: at each 800 Hz IMU tick, everything
// the device sends out of its serial ports - the async ASCII output of
// registers 6/7 (per port), binary outputs 1-3 (registers 75-77) and the
// NMEA/TSS1 sets of registers 101/102 - plus polls of binary outputs
// ($VNBOM) and reads of the measurement registers (MeasurementSource).
//
// Within one tick the order on a port is: async ASCII, binary outputs 1, 2,
// 3, then NMEA register 101's sentences and 102's (each set in the bit order
// of its Message Selection).  The manual does not say; any order is a valid
// byte stream.
//
// Nothing allocates per tick: outputs are formatted into fixed buffers.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "vn/protocol/ascii_message.h"
#include "vn/protocol/binary_output.h"
#include "vn/protocol/status.h"
#include "vn/sim/delta_integrator.h"
#include "vn/sim/device_snapshot.h"
#include "vn/sim/measurement_source.h"
#include "vn/sim/register_file.h"

namespace vn::sim {

// The bytes one serial port has to send, appended tick by tick and drained
// by the caller (the baud pacer / pty writer).  Fixed capacity: what does not
// fit is dropped whole (no torn message) and flagged, like a device whose
// output exceeds its baud rate.
class PortBuffer {
 public:
  // Three binary packets of the largest selection with a full sky, the
  // longest ASCII line and two NMEA sets, with room to spare.
  static constexpr std::size_t kCapacity = 64 * 1024;

  std::span<const std::uint8_t> bytes() const { return {data_.data(), size_}; }
  std::string_view text() const { return {reinterpret_cast<const char*>(data_.data()), size_}; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // True when something was dropped since the last clear().
  bool overflowed() const { return overflowed_; }
  void clear() {
    size_ = 0;
    overflowed_ = false;
  }
  // Appends all of `bytes` or (when it does not fit) nothing.
  bool append(std::span<const std::uint8_t> bytes);
  bool append(std::string_view text);
  // Room to format into; commit(n) keeps the first n bytes of it.
  std::span<std::uint8_t> spare() { return {data_.data() + size_, kCapacity - size_}; }
  void commit(std::size_t n) { size_ += n; }
  void markOverflow() { overflowed_ = true; }

 private:
  std::array<std::uint8_t, kCapacity> data_{};
  std::size_t size_ = 0;
  bool overflowed_ = false;
};

// Port 1 and port 2.  128 KiB: allocate it once (std::make_unique), not on
// the stack.
struct PortOutputs {
  std::array<PortBuffer, 2> ports;
  PortBuffer& port(SerialPort p) { return ports[p == SerialPort::kOne ? 0 : 1]; }
  const PortBuffer& port(SerialPort p) const { return ports[p == SerialPort::kOne ? 0 : 1]; }
  void clear() {
    for (auto& p : ports) p.clear();
  }
};

class OutputGenerator final : public MeasurementSource {
 public:
  OutputGenerator();

  // One IMU tick: accumulates the snapshot's increments into every delta
  // integral, then appends to `out` whatever registers 6/7, 30, 75-77, 82 and
  // 101/102 say the device sends at snapshot.tick.  A paused port gets
  // nothing, and the outputs it would have carried keep integrating.
  void tick(const DeviceSnapshot& snapshot, const RegisterFile& registers, PortOutputs& out);

  // Async output paused on a port ($VNASY,0 received there); default running.
  void setPaused(SerialPort port, bool paused) { paused_[index(port)] = paused; }
  bool paused(SerialPort port) const { return paused_[index(port)]; }

  // $VNBOM,n: binary output n (1-3) as a packet now, with `snapshot`'s
  // values and that output's delta integrals (which it resets).  Errors: n
  // outside 1-3, an output with no fields selected, `out` too small.
  protocol::Result<std::size_t> pollBinary(int n, const DeviceSnapshot& snapshot, const RegisterFile& registers,
                                           std::span<std::uint8_t> out);

  // MeasurementSource: the fields of measurement registers 8, 9, 15, 17-20,
  // 27, 54, 58, 59, 63, 64, 72, 73, 80, 115, 239 and 240 from the last
  // tick's snapshot, as the async output prints them.  Register 80 uses the
  // poll integral and resets it.
  bool writeRegisterFields(int id, protocol::ascii::LineWriter& writer) override;

  // The delta integrals, for inspection: binary output n (1-3), the DTV async
  // output of a port, the register 80 reads.
  const DeltaIntegrator& binaryIntegral(int n) const { return binary_delta_[static_cast<std::size_t>(n - 1)]; }
  const DeltaIntegrator& asyncIntegral(SerialPort port) const { return async_delta_[index(port)]; }
  const DeltaIntegrator& registerIntegral() const { return register_delta_; }

 private:
  static std::size_t index(SerialPort port) { return port == SerialPort::kOne ? 0 : 1; }
  void emitAscii(SerialPort port, const RegisterFile& registers, PortOutputs& out);
  void emitBinary(int n, const RegisterFile& registers, PortOutputs& out);
  void emitNmea(int register_id, const RegisterFile& registers, PortOutputs& out);
  // Encodes binary output n with `values`, the delta fields taken from its
  // integral when selected.
  protocol::Result<std::size_t> encodeBinary(int n, const protocol::binary::OutputSelection& selection,
                                             protocol::binary::BinaryOutput& values, std::span<std::uint8_t> out);

  DeviceSnapshot last_;  // the last tick's snapshot; its `out` is reused as packet scratch
  protocol::binary::BinaryOutput poll_scratch_;
  DeltaConfig delta_config_;
  std::array<DeltaIntegrator, 3> binary_delta_;
  std::array<DeltaIntegrator, 2> async_delta_;
  DeltaIntegrator register_delta_;
  std::array<bool, 2> paused_{};
  bool gnss_seen_ = false;  // a GNSS solution has arrived since start-up
  std::array<char, 2048> text_{};  // one ASCII line or one NMEA sentence set
};

}  // namespace vn::sim
