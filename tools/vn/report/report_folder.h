// The report folder, whole or not at all.  vn-report wrote its CSVs, script
// and PNGs straight into --out, so a gnuplot that failed half way (or was
// missing) left a half-filled folder - over a previous report, a mix of the
// two.  The report is now built in a sibling folder OUT.partial-XXXXXX (the
// same parent, so renaming it is atomic) and takes OUT's name only when it is
// complete: a new OUT by rename(2), an existing one by renameat2's
// RENAME_EXCHANGE, so OUT is at every moment either the previous report or
// the new one.  Destroyed uncommitted, it removes the partial folder.
//
// OUT may exist only as an empty folder or a previous report (index.html and
// nothing but the regular files a report holds: *.html, *.png, *.csv, *.gp,
// *.log).  Anything else - a user's folder given as --out by mistake - is
// refused before anything is written, as replacing it would delete its files.
#pragma once
#include <string>

#include "vn/report/log_data.h"

namespace vn::report {

class ReportFolder {
 public:
  // The folder to build `path` in (created), or why `path` may not be
  // replaced by a report, naming it and what it holds.
  static Result<ReportFolder> create(const std::string& path);
  ~ReportFolder();
  ReportFolder(ReportFolder&& other) noexcept;
  ReportFolder& operator=(ReportFolder&&) = delete;
  ReportFolder(const ReportFolder&) = delete;
  ReportFolder& operator=(const ReportFolder&) = delete;

  const std::string& path() const { return path_; }
  // Where the report is written until commit().
  const std::string& partialPath() const { return partial_; }
  // Puts the partial folder at path() (a previous report there is removed
  // after the swap).  Errors name both folders; the partial one is then
  // removed and path() left as it was.
  Status commit();

 private:
  ReportFolder(std::string path, std::string partial) : path_(std::move(path)), partial_(std::move(partial)) {}
  std::string path_, partial_;
  bool done_ = false;  // committed or moved from: nothing to remove
};

// Why `path` (existing) may not be replaced by a report, or empty when it
// may: an empty folder or a previous report (see above).
std::string reportFolderProblem(const std::string& path);

}  // namespace vn::report
