// libFuzzer target for the command parser as vn-sim runs it on host input:
// any bytes must give a command or an error with a device code, never a read
// outside the input; a command that parses must survive format -> parse.
// The response and async parsers see the same bytes.
#include <cstddef>
#include <string>
#include <vector>

#include "fuzz_runner.h"
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "vn/protocol/ascii_command.h"
#include "vn/protocol/async_ascii.h"
#include "vn/protocol/error_code.h"

using namespace vn::protocol;
using namespace vn::protocol::ascii;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ParseOptions options = ParseOptions::fromHost();
  options.checksum_optional = size > 0 && (data[0] & 1);

  auto command = parseCommand(text, options);
  if (command.ok()) {
    char out[kMaxLineLength + 64];
    for (Checksum mode : {Checksum::k8Bit, Checksum::kCrc16}) {
      auto line = formatCommand(*command, mode, out);
      // A parsed command fits the device buffer, so formatting it cannot fail
      // except where the input was longer than what we write back.
      if (!line.ok()) continue;
      auto again = parseCommand(*line, ParseOptions::fromHost());
      if (!again.ok() || !(*again == *command)) std::abort();
    }
  } else {
    if (command.message().empty()) std::abort();
    if (!errorCodeFromNumber(static_cast<unsigned>(command.errorCode()))) std::abort();
  }

  auto response = parseResponse(text, options);
  if (response.ok()) {
    char out[kMaxLineLength + 64];
    auto line = formatResponse(*response, Checksum::k8Bit, out);
    if (line.ok()) {
      auto again = parseResponse(*line);
      if (!again.ok() || !(*again == *response)) std::abort();
    }
  }

  auto async = parseAsync(text, options);
  if (async.ok()) {
    char out[kMaxLineLength + 64];
    (void)formatAsync(*async, out);
  }
  return 0;
}

// Seeds: commands and replies as the manual prints them, plus broken forms.
std::vector<std::vector<std::uint8_t>> vnFuzzSeeds() {
  const char* lines[] = {
      "$VNRRG,8*4B\r\n",         "$VNRRG,08,-114.314,+000.058,-001.773*5F\r\n", "$VNWRG,5,9600*60\r\n",
      "$VNWNV*57\r\n",           "$VNRFS*5F\r\n",  "$VNRST*4D\r\n",  "$VNASY,0*XX\r\n", "$VNBOM,1*XX\r\n",
      "$VNKMD,1*XX\r\n",         "$VNKAD,0*XX\r\n", "$VNSGB*XX\r\n", "$VNSFB*4F\r\n",  "$VNERR,03*72\r\n",
      "$VNWRG,75,1,160,1D,0001,000C,8006,0001,0014*XX\r\n", "$VNRRG,1*XX", "$VNRRG,02,3*9472\r\n", "$VNRRG,05,2*XX\r\n",
      "$VNYPR,+010.071,+000.278,-002.026,T1162704,S0000*50\r\n", "$VNRRG,*", "$VN*", "$",
  };
  std::vector<std::vector<std::uint8_t>> seeds;
  for (const char* line : lines) {
    std::string text(line);
    seeds.emplace_back(text.begin(), text.end());
  }
  return seeds;
}
