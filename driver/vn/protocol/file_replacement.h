// An output file that takes its path only when it is complete.  The results
// that replace a previous one (vn-estimator's --out LCM log and .nav file,
// vn-calib's calibration YAML, vn-sim's non-volatile settings) are written as
// PATH.partial beside PATH (the same folder, so the rename is atomic) and
// renamed onto PATH by commit().  Destroyed uncommitted (an input that fails
// to read half way, a full disk, a crash's unwinding) it removes the partial
// file: PATH stays what it was, the previous file or nothing, never half of
// one.  A path that is not a regular file (/dev/stdout, a FIFO) cannot be
// replaced by a rename: that is written directly.
//
// It lives in the protocol library because that is the one every other
// library links (as status.h does), not because it is about the protocol.
#pragma once

#include <string>
#include <string_view>

#include "vn/protocol/status.h"

namespace vn::protocol {

class FileReplacement {
 public:
  explicit FileReplacement(std::string path);
  ~FileReplacement();
  FileReplacement(const FileReplacement&) = delete;
  FileReplacement& operator=(const FileReplacement&) = delete;

  const std::string& path() const { return path_; }
  // Where the writer writes; close it before commit().
  const std::string& partialPath() const { return partial_; }
  // Ok when a file can be created beside the path; otherwise an error that
  // names the path and what is wrong with its folder (missing, not a folder,
  // not writable), which the partial path alone would not tell a user.
  Status checkFolder() const;
  // Renames the partial file onto the path.  Errors name both.
  Status commit();

 private:
  std::string path_, partial_;
  bool committed_ = false;
  bool direct_ = false;  // not a regular file: written in place
};

// Replaces the file at `path` with `text` through a FileReplacement: after it
// the file is the old one or the new one, whatever happened.
Status replaceFile(const std::string& path, std::string_view text);

}  // namespace vn::protocol
