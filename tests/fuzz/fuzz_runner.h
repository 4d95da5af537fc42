// Convention for tests/fuzz/<name>_fuzz.cc: besides the libFuzzer entry point,
// each fuzzer defines vnFuzzSeeds(), a small generated corpus.  fuzz_runner.cc
// turns a fuzzer into a plain program (<name>_run) that feeds those seeds and
// any files given to the entry point, so every build runs the targets as a
// ctest, and scripts/fuzz seeds the libFuzzer corpus from them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

std::vector<std::vector<std::uint8_t>> vnFuzzSeeds();
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
