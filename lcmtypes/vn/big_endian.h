// LCM's wire order is big-endian (the log's event headers and every message
// field); one swap serves both directions.  The log reader/writer and
// vn-estimator's own message codecs use it.
#pragma once
#include <bit>
#include <cstdint>

namespace vn::lcmlog {

// An unsigned integer between host order and big-endian.
template <typename U>
constexpr U swapBigEndian(U v) {
  if constexpr (std::endian::native == std::endian::little) {
    if constexpr (sizeof(U) == 2) return __builtin_bswap16(v);
    if constexpr (sizeof(U) == 4) return __builtin_bswap32(v);
    if constexpr (sizeof(U) == 8) return __builtin_bswap64(v);
  }
  return v;
}

}  // namespace vn::lcmlog
