// Feeds arbitrary bytes to the NMEA, TSS1 and SPI decoders: they must never
// read outside their input, and whatever parses must format again.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "fuzz_runner.h"
#include <cstdint>
#include <span>
#include <string_view>

#include "vn/protocol/nmea.h"
#include "vn/protocol/spi.h"
#include "vn/protocol/tss1.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace p = vn::protocol;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::array<char, 2048> out{};
  if (auto s = p::nmea::parseSentence(text); s.ok()) {
    if (!p::nmea::formatSentence(*s, out).ok()) __builtin_trap();
  }
  if (auto t = p::tss1::parseTss1(text); t.ok()) {
    if (!p::tss1::formatTss1(*t, out).ok()) __builtin_trap();
  }
  const std::span<const std::uint8_t> bytes(data, size);
  (void)p::spi::decodeRequest(bytes);
  if (size >= 3) {
    const p::spi::ResponseOptions options{static_cast<p::spi::CountMode>(data[0] % 5),
                                          static_cast<p::spi::StatusMode>(data[1] % 3),
                                          data[2] % 2 ? p::spi::ChecksumMode::kCrc16 : p::spi::ChecksumMode::kChecksum8};
    (void)p::spi::decodeResponse(bytes.subspan(3), p::spi::Command::kReadRegister, data[1], data[2] % 80, options);
  }
  return 0;
}

// Seeds: well-formed sentences, a TSS1 line and the manual's SPI examples.
std::vector<std::vector<std::uint8_t>> vnFuzzSeeds() {
  std::vector<std::vector<std::uint8_t>> seeds;
  for (std::string text : {std::string("$GPTHS,88.01,A*36\r\n"),
                           std::string("$GPZDA,201530.00,04,07,2002,00,00*60\r\n"),
                           std::string(":00FFFF -0049 0088 -0043\r\n"), std::string("$GPGGA,,,,,,0,,,,,,,,*66\r\n")}) {
    seeds.emplace_back(text.begin(), text.end());
  }
  seeds.push_back({0x01, 0x05, 0x00, 0x00});
  seeds.push_back({0x00, 0x01, 0x05, 0x00, 0x00, 0xC2, 0x01, 0x00});
  seeds.push_back({0x02, 0x23, 0x00, 0x00, 0x01, 0x02, 0x01, 0x01});
  seeds.push_back({0x00, 0x02, 0x01, 0x09});
  return seeds;
}
