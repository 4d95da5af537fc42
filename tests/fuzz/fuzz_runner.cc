// Usage: <name>_run                   feed the built-in seeds
//        <name>_run FILE|DIR...       feed the seeds, then every file given
//        <name>_run --write-seeds DIR write the seeds to DIR (one file each)
// A failed invariant aborts inside the target, so the exit status says it all.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_runner.h"

namespace {

bool feedFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    return false;
  }
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::vector<std::uint8_t>> seeds = vnFuzzSeeds();
  if (argc == 3 && std::string(argv[1]) == "--write-seeds") {
    std::filesystem::create_directories(argv[2]);
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      std::ofstream out(std::filesystem::path(argv[2]) / ("seed-" + std::to_string(i)), std::ios::binary);
      out.write(reinterpret_cast<const char*>(seeds[i].data()), static_cast<std::streamsize>(seeds[i].size()));
      if (!out) {
        std::fprintf(stderr, "cannot write seed %zu to %s\n", i, argv[2]);
        return 1;
      }
    }
    std::printf("%zu seeds written to %s\n", seeds.size(), argv[2]);
    return 0;
  }
  for (const std::vector<std::uint8_t>& seed : seeds) LLVMFuzzerTestOneInput(seed.data(), seed.size());
  std::size_t files = 0;
  for (int i = 1; i < argc; ++i) {
    std::filesystem::path path(argv[i]);
    if (std::filesystem::is_directory(path)) {
      for (const auto& entry : std::filesystem::directory_iterator(path))
        if (entry.is_regular_file()) files += feedFile(entry.path());
    } else {
      if (!feedFile(path)) return 1;
      ++files;
    }
  }
  std::printf("%zu seeds and %zu files passed\n", seeds.size(), files);
  return 0;
}
