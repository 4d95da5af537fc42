#include "vn/sim/output_bandwidth.h"

#include <array>
#include <string>

#include "vn/protocol/async_ascii.h"
#include "vn/protocol/binary_output_config.h"
#include "vn/protocol/nmea_output.h"
#include "vn/protocol/register_value.h"

namespace vn::sim {
namespace {

namespace ascii = protocol::ascii;
namespace binary = protocol::binary;
namespace nmea = protocol::nmea;

// NMEA 0183 caps a sentence at 82 characters including "$" and CR LF; TSS1
// is a fixed 27 (manual 7.3.11).  The device's actual lengths vary with the
// values, so the check counts each sentence at its longest.
constexpr double kNmeaSentenceMax = 82.0;
constexpr double kTss1Length = 27.0;

int portNumber(SerialPort port) { return static_cast<int>(port); }

std::uint32_t baudOf(const RegisterFile& registers, SerialPort port) {
  return static_cast<std::uint32_t>(registers.get(5, port).integer(0));
}

double binaryBytesPerSecond(const RegisterFile& registers, SerialPort port) {
  double total = 0.0;
  for (std::uint8_t id : binary::kBinaryOutputRegisters) {
    auto config = protocol::binaryOutputConfig(registers.get(id));
    if (!config || !binary::sendsOnPort(*config, portNumber(port))) continue;
    total += binary::bytesPerSecond(*config);
  }
  return total;
}

double nmeaBytesPerSecond(const RegisterFile& registers, SerialPort port) {
  double total = 0.0;
  for (int id : {101, 102}) {
    const protocol::RegisterValue& v = registers.get(id);
    nmea::NmeaOutputRegister fields{static_cast<std::uint8_t>(v.integer(0)), static_cast<std::uint8_t>(v.integer(1)),
                                    static_cast<std::uint8_t>(v.integer(2)), static_cast<std::uint8_t>(v.integer(3)),
                                    static_cast<std::uint32_t>(v.integer(4))};
    auto config = nmea::NmeaOutputConfig::fromRegister(fields);
    if (!config) continue;
    const auto p = static_cast<unsigned>(config->port);
    if ((p & static_cast<unsigned>(portNumber(port))) == 0) continue;
    for (const auto& info : nmea::outputMessages()) {
      total += config->rateHz(info.message) * (info.sentence ? kNmeaSentenceMax : kTss1Length);
    }
  }
  return total;
}

}  // namespace

std::size_t asciiAsyncMessageLength(const RegisterFile& registers, unsigned ador) {
  auto type = ascii::asyncTypeFromAdor(ador);
  if (!type) return 0;
  const protocol::RegisterValue& control = registers.get(30);
  ascii::AsyncMessage message{ascii::makePayload(*type), std::nullopt, std::nullopt};
  if (control.integer("SerialCount") != 0) message.count = UINT32_MAX;
  if (control.integer("SerialStatus") != 0) message.status = 0;
  ascii::AsyncFormatOptions options;
  if (!ascii::checksumFromRegister30(static_cast<unsigned>(control.integer("SerialChecksum")), options.checksum)) {
    options.checksum = ascii::Checksum::k8Bit;
  }
  std::array<char, 512> scratch{};
  auto line = ascii::formatAsync(message, scratch, options);
  return line ? line->size() : 0;
}

OutputBandwidth outputBandwidth(const RegisterFile& registers, SerialPort port) {
  OutputBandwidth b;
  const auto ador = static_cast<unsigned>(registers.get(6, port).integer(0));
  const auto adof = static_cast<double>(registers.get(7, port).integer(0));
  b.ascii = static_cast<double>(asciiAsyncMessageLength(registers, ador)) * adof;
  b.binary = binaryBytesPerSecond(registers, port);
  b.nmea = nmeaBytesPerSecond(registers, port);
  return b;
}

protocol::Status checkOutputBandwidth(const RegisterFile& registers, SerialPort port) {
  const OutputBandwidth b = outputBandwidth(registers, port);
  const std::uint32_t baud = baudOf(registers, port);
  const double capacity = baud / 10.0;
  if (b.total() <= capacity) return protocol::Status::Ok();
  std::string smallest = "none of the accepted rates";
  for (std::uint32_t rate : binary::kBaudRates) {
    if (b.total() <= rate / 10.0) {
      smallest = std::to_string(rate);
      break;
    }
  }
  return protocol::Status::Error(
      std::string(protocol::errorName(protocol::ErrorCode::kInsufficientBaudRate)) + ": serial port " +
      std::to_string(portNumber(port)) + " outputs need " + std::to_string(static_cast<long>(b.total())) +
      " bytes/s (ASCII " + std::to_string(static_cast<long>(b.ascii)) + ", binary " +
      std::to_string(static_cast<long>(b.binary)) + ", NMEA " + std::to_string(static_cast<long>(b.nmea)) +
      "), " + std::to_string(baud) + " baud carries " + std::to_string(static_cast<long>(capacity)) +
      "; smallest baud that fits: " + smallest);
}

double bandwidthPercent(const RegisterFile& registers, SerialPort port) {
  const double capacity = baudOf(registers, port) / 10.0;
  return capacity > 0 ? 100.0 * outputBandwidth(registers, port).total() / capacity : 0.0;
}

}  // namespace vn::sim
