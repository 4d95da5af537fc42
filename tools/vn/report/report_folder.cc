#include "vn/report/report_folder.h"

#include <fcntl.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

namespace vn::report {
namespace fs = std::filesystem;
namespace {

// A file vn-report writes into its folder.
bool reportFileName(const std::string& name) {
  for (const char* ext : {".html", ".png", ".csv", ".gp", ".log"}) {
    const std::string e(ext);
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0) return true;
  }
  return false;
}

std::string leftAsItIs(const std::string& path) {
  return "; it is left as it is: give another --out, or move " + path + " away to replace it";
}

}  // namespace

std::string reportFolderProblem(const std::string& path) {
  std::error_code ec;
  std::vector<std::string> foreign;
  bool has_index = false, empty = true;
  for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
    empty = false;
    const std::string name = it->path().filename().string();
    const bool regular = fs::is_regular_file(it->symlink_status());
    if (regular && name == "index.html") has_index = true;
    if (!regular || !reportFileName(name)) foreign.push_back(name + (fs::is_directory(it->symlink_status()) ? "/" : ""));
  }
  if (ec) return "cannot read the folder " + path + ": " + ec.message();
  if (empty) return {};
  if (!foreign.empty()) {
    std::string names;
    for (std::size_t i = 0; i < foreign.size() && i < 3; ++i) names += (i ? ", " : "") + foreign[i];
    if (foreign.size() > 3) names += ", ... (" + std::to_string(foreign.size()) + " in all)";
    return path + " is not a vn-report folder: it holds " + names + ", which a report does not" + leftAsItIs(path);
  }
  if (!has_index) return path + " is not a vn-report folder (no index.html)" + leftAsItIs(path);
  return {};
}

Result<ReportFolder> ReportFolder::create(const std::string& given) {
  std::string path = given;
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  const std::string name = fs::path(path).filename().string();
  if (name.empty() || name == "." || name == "..")
    return Status::Error("--out " + given + ": give the report folder a name of its own (e.g. " + path +
                         "/report)");
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st))
      return Status::Error(path + " exists and is not a folder" + leftAsItIs(path));
    if (std::string problem = reportFolderProblem(path); !problem.empty()) return Status::Error(problem);
  }
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec) return Status::Error("cannot create the report folder's parent " + parent.string() + ": " + ec.message());
  }
  std::string partial = path + ".partial-XXXXXX";
  if (::mkdtemp(partial.data()) == nullptr)
    return Status::Error("cannot create the report folder " + path + " (its temporary " + partial +
                         "): " + std::strerror(errno));
  return ReportFolder(path, partial);
}

ReportFolder::ReportFolder(ReportFolder&& other) noexcept
    : path_(std::move(other.path_)), partial_(std::move(other.partial_)), done_(other.done_) {
  other.done_ = true;
}

ReportFolder::~ReportFolder() {
  if (done_) return;
  std::error_code ec;
  fs::remove_all(partial_, ec);
}

Status ReportFolder::commit() {
  std::error_code ec;
  if (!fs::exists(path_, ec)) {
    if (std::rename(partial_.c_str(), path_.c_str()) != 0)
      return Status::Error("cannot rename " + partial_ + " to " + path_ + ": " + std::strerror(errno));
    done_ = true;
    return Status::Ok();
  }
  // Checked again: something may have been put there while the report was made.
  if (!fs::is_directory(path_, ec)) return Status::Error(path_ + " exists and is not a folder" + leftAsItIs(path_));
  if (std::string problem = reportFolderProblem(path_); !problem.empty()) return Status::Error(problem);
  if (::renameat2(AT_FDCWD, partial_.c_str(), AT_FDCWD, path_.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(partial_, ec);  // now the previous report
    done_ = true;
    return Status::Ok();
  }
  if (errno != EINVAL && errno != ENOSYS)
    return Status::Error("cannot put " + partial_ + " in the place of " + path_ + ": " + std::strerror(errno));
  // A file system without RENAME_EXCHANGE: the previous report moves aside,
  // the new one takes its name, and the previous one comes back if that fails.
  const std::string aside = partial_ + ".previous";
  if (std::rename(path_.c_str(), aside.c_str()) != 0)
    return Status::Error("cannot move the previous report " + path_ + " aside: " + std::strerror(errno));
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::rename(aside.c_str(), path_.c_str());
    return Status::Error("cannot rename " + partial_ + " to " + path_ + ": " + why);
  }
  fs::remove_all(aside, ec);
  done_ = true;
  return Status::Ok();
}

}  // namespace vn::report
