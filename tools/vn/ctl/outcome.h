// What a vnctl command ends with: an exit code (documented in `vnctl --help`)
// and, on failure, one line saying what was wrong and what would be right.
// The library never prints; the program shows `text` on stdout and
// `message` on stderr.
#pragma once
#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace vn::ctl {

enum class Exit : int {
  kOk = 0,
  kUsage = 1,        // bad usage or input, or refused before sending: nothing was sent to the device
  kNoDevice = 2,     // no driver answered, the driver has no device link, or the port/device is unreachable
  kDeviceError = 3,  // the device answered with an error ($VNERR) or with something that did not parse
  kMismatch = 4,     // a write was accepted but the register reads back different
};
inline int exitCode(Exit e) { return static_cast<int>(e); }

struct Failure {
  Exit exit = Exit::kUsage;
  std::string message;
};

// A value, or the Failure saying why there is none.
template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}          // NOLINT: implicit by design
  Expected(Failure failure) : failure_(std::move(failure)) {}  // NOLINT
  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Failure& failure() const { return failure_; }
  const T& value() const& { assert(ok()); return *value_; }
  T& value() & { assert(ok()); return *value_; }
  T&& value() && { assert(ok()); return std::move(*value_); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  std::optional<T> value_;
  Failure failure_;
};

// A command's result: what to print and how to exit.
struct Outcome {
  Exit exit = Exit::kOk;
  std::string text;     // stdout; may be empty
  std::string message;  // stderr, one line, when exit != kOk
  static Outcome fail(Failure f) { return Outcome{f.exit, {}, std::move(f.message)}; }
  static Outcome done(std::string text) { return Outcome{Exit::kOk, std::move(text), {}}; }
};

}  // namespace vn::ctl
