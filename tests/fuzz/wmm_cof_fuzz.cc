// Feeds arbitrary text to the WMM .COF reader; any model it accepts must
// evaluate to finite numbers.
#include <cmath>
#include <cstddef>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_runner.h"
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "vn/nav/wmm.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto model = vn::nav::MagneticModel::parse(text);
  if (model.ok()) {
    const vn::nav::MagneticField b = model->field(0.5, -1.0, 100.0, model->epoch() + 1.0);
    // Accepted coefficients are bounded (|value| <= 1e6), so the field at the
    // surface is finite; anything else is a broken evaluation.
    if (!std::isfinite(b.total_nT) || !std::isfinite(b.declination)) std::abort();
  }
  return 0;
}

// Seeds: the shipped WMM2025 coefficients, whole and cut short.
std::vector<std::vector<std::uint8_t>> vnFuzzSeeds() {
  std::ifstream in(VN_DATA_DIR "/wmm/WMM2025.COF", std::ios::binary);
  std::vector<std::uint8_t> cof((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (cof.empty()) std::abort();  // the data file must be there
  std::vector<std::vector<std::uint8_t>> seeds = {cof};
  seeds.emplace_back(cof.begin(), cof.begin() + static_cast<std::ptrdiff_t>(cof.size() / 2));
  return seeds;
}
