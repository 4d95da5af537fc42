// Removes an unfinished output file when SIGINT or SIGTERM ends a program
// while it writes it.  FileReplacement (file_replacement.h) writes PATH.partial
// and removes it in its destructor when the result is not complete, but a
// signal's default action runs no destructor: Ctrl-C during
// `vn-estimator --log big.lcm --out out.lcm` left out.lcm.partial (47-136 MB
// of a 190 MB output) beside an untouched out.lcm.
//
//   vn::protocol::FileReplacement out(path);
//   vn::cli::removePartialOnSignal(out);   // then write out.partialPath()
//
// The handler unlinks the partial file (async-signal-safe) and ends the
// process by the same signal with its default action, so the exit status
// stays "killed by SIGINT/SIGTERM".  One file per process; for the offline
// modes, which have no signal handling of their own.
//
// Header-only; in the protocol library's folder beside file_replacement.h.
#pragma once
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <string>

#include "vn/protocol/file_replacement.h"

namespace vn::cli {

namespace detail {
inline char g_partial_path[4096];
inline void removePartialAndEnd(int signal) {
  ::unlink(g_partial_path);
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}
}  // namespace detail

inline void removePartialOnSignal(const protocol::FileReplacement& file) {
  const std::string& partial = file.partialPath();
  // Written in place (a device, a FIFO): there is no partial file to remove.
  if (partial == file.path() || partial.size() >= sizeof detail::g_partial_path) return;
  std::memcpy(detail::g_partial_path, partial.c_str(), partial.size() + 1);
  std::signal(SIGINT, detail::removePartialAndEnd);
  std::signal(SIGTERM, detail::removePartialAndEnd);
}

}  // namespace vn::cli
