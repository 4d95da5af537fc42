#include "vn/sim/baud_pacer.h"

#include <algorithm>
#include <cmath>

namespace vn::sim {

BaudPacer::BaudPacer(int baud, double lookahead_s) : baud_(baud > 0 ? baud : 1), lookahead_(lookahead_s) {}

void BaudPacer::setBaud(int baud) { baud_ = baud > 0 ? baud : 1; }

std::size_t BaudPacer::allowance(double now) const {
  // An idle line saves up no credit: it can only start sending from now.
  // A line with bytes waiting has been sending all along.
  double start = backlog_ ? free_at_ : std::max(free_at_, now);
  double room = now + lookahead_ - start;
  if (room <= 0.0) return 0;
  return static_cast<std::size_t>(std::floor(room / byteTime()));
}

void BaudPacer::consume(double now, std::size_t bytes, bool backlog) {
  double start = backlog_ ? free_at_ : std::max(free_at_, now);
  free_at_ = start + static_cast<double>(bytes) * byteTime();
  backlog_ = backlog;
}

}  // namespace vn::sim
