// Feeds arbitrary bytes to the register codec: the first byte picks a
// register, the rest is both an ASCII parameter string and a binary payload.
// Whatever parses must format, validate and re-parse without faults.
#include <cstddef>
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
