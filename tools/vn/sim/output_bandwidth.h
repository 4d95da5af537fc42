// The serial bandwidth the configured outputs of a port need, and the
// device's Insufficient Baud Rate check (manual 3.7 code 0x0C, 5.2.11): the
// ASCII async output (register 6/7), the binary outputs (75-77) and the NMEA
// outputs (101/102) sending on a port must fit in baud / 10 bytes per second
// (8 data bits, start and stop bit).
#pragma once

#include <cstdint>

#include "vn/protocol/status.h"
#include "vn/sim/register_file.h"

namespace vn::sim {

// Bytes per second of each kind of output on `port`, as configured now.
struct OutputBandwidth {
  double ascii = 0.0;   // ADOR message length x ADOF
  double binary = 0.0;  // protocol::binary::bytesPerSecond of each config sending on the port
  double nmea = 0.0;    // selected sentences x rate, each counted at its longest
  double total() const { return ascii + binary + nmea; }
};
OutputBandwidth outputBandwidth(const RegisterFile& registers, SerialPort port);

// Characters of one ASCII async message of type `ador` as register 30 makes
// it now (checksum kind, appended T/S; T counted with all 10 digits of a
// uint32), line end included; 0 for ADOR 0 or an unknown value.
std::size_t asciiAsyncMessageLength(const RegisterFile& registers, unsigned ador);

// Insufficient Baud Rate (the message begins with the error's name, as
// protocol::binary::deviceError reads it) when the port's outputs exceed its
// baud; names the bytes per second needed and the smallest baud that fits.
protocol::Status checkOutputBandwidth(const RegisterFile& registers, SerialPort port);

// Used bandwidth in percent of the port's baud.
double bandwidthPercent(const RegisterFile& registers, SerialPort port);

}  // namespace vn::sim
