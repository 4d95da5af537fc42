// Feeds arbitrary bytes to the register codec: the first byte picks a
// register, the rest is both an ASCII parameter string and a binary payload.
// Whatever parses must format, validate and re-parse without faults.
#include <cstddef>
#include <vector>

#include "fuzz_runner.h"
#include <cstdint>
#include <string>
#include <string_view>

#include "vn/protocol/register_catalogue.h"
#include "vn/protocol/register_value.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vn::protocol;
  if (size == 0) return 0;
  auto table = allRegisters();
  const RegisterSpec& spec = table[data[0] % table.size()];
  std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  auto parsed = parseAsciiFields(spec, text);
  if (parsed.ok()) {
    (void)validate(*parsed);
    std::string again = formatAsciiFields(*parsed);
    auto reparsed = parseAsciiFields(spec, again);
    if (!reparsed.ok()) __builtin_trap();  // the device's own text must read back
  }
  auto decoded = decodeBinary(spec, {data + 1, size - 1});
  if (decoded.ok()) {
    (void)validate(*decoded);
    (void)formatAsciiFields(*decoded);
    if (spec.repeats_last) (void)binaryOutputConfig(*decoded);
  }
  return 0;
}

// Seeds: each register's factory default as ASCII and as binary, so every
// register's codec is exercised from the first run.
std::vector<std::vector<std::uint8_t>> vnFuzzSeeds() {
  using namespace vn::protocol;
  std::vector<std::vector<std::uint8_t>> seeds;
  auto table = allRegisters();
  for (std::size_t i = 0; i < table.size(); ++i) {
    RegisterValue value = factoryDefault(table[i]);
    std::string text = formatAsciiFields(value);
    std::vector<std::uint8_t> seed = {static_cast<std::uint8_t>(i)};
    seed.insert(seed.end(), text.begin(), text.end());
    seeds.push_back(seed);
    std::vector<std::uint8_t> binary(binarySize(value) + 1);
    binary[0] = static_cast<std::uint8_t>(i);
    if (encodeBinary(value, std::span(binary).subspan(1)).ok()) seeds.push_back(binary);
  }
  return seeds;
}
