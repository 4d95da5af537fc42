// The truth written to a file as well as published, so a run can be scored
// offline: one CSV line per SIM_TRUTH sample.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "vn/protocol/status.h"
#include "vn/sim/sim_truth.h"

namespace vn::sim {

class TruthFile {
 public:
  // Creates (truncates) the file and writes the header line.
  static protocol::Result<TruthFile> create(const std::string& path);
  // Appends one sample; the device's TimeStartup identifies it.
  protocol::Status write(const SimTruthRecord& record, std::int64_t time_startup_ns);
  // Flushes; errors (a full disk) are reported here at the latest.
  protocol::Status close();

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, Closer> file_;
  std::string path_;
};

}  // namespace vn::sim
