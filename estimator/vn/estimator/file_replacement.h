// An output file that takes its path only when it is complete.  vn-estimator's
// outputs (the --log --out LCM log, the i2Nav .nav file) are written as
// PATH.partial beside PATH (the same folder, so the rename is atomic) and
// renamed onto PATH by commit().  Destroyed uncommitted (an input that fails
// to read half way, a full disk) it removes the partial file: PATH stays what
// it was, the previous result or nothing, never half of a run.  A path that
// is not a regular file (/dev/stdout, a FIFO) cannot be replaced by a rename:
// that is written directly.
#pragma once

#include <string>

#include "vn/nav/status.h"

namespace vn::estimator {

class FileReplacement {
 public:
  explicit FileReplacement(std::string path);
  ~FileReplacement();
  FileReplacement(const FileReplacement&) = delete;
  FileReplacement& operator=(const FileReplacement&) = delete;

  // Where the writer writes; close it before commit().
  const std::string& partialPath() const { return partial_; }
  // Renames the partial file onto the path.  Errors name both.
  vn::nav::Status commit();

 private:
  std::string path_, partial_;
  bool committed_ = false;
  bool direct_ = false;  // not a regular file: written in place
};

}  // namespace vn::estimator
