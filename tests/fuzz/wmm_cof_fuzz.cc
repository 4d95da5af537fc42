// Feeds arbitrary text to the WMM .COF reader; any model it accepts must
// evaluate to finite numbers.
#include <cmath>
#include <cstddef>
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
