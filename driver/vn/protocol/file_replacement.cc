#include "vn/protocol/file_replacement.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <utility>

#include <sys/stat.h>
#include <unistd.h>

namespace vn::protocol {
namespace {

std::string folderOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

FileReplacement::FileReplacement(std::string path) : path_(std::move(path)) {
  struct stat st {};
  direct_ = ::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
  partial_ = direct_ ? path_ : path_ + ".partial";
}

FileReplacement::~FileReplacement() {
  if (!committed_ && !direct_) std::remove(partial_.c_str());
}

Status FileReplacement::checkFolder() const {
  if (direct_) return Status::Ok();
  const std::string folder = folderOf(path_);
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0)
    return Status::Error("cannot write " + path_ + ": its folder " + folder + " does not exist (" +
                         std::strerror(errno) + "); create it first");
  if (!S_ISDIR(st.st_mode)) return Status::Error("cannot write " + path_ + ": " + folder + " is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    return Status::Error("cannot write " + path_ + ": its folder " + folder + " is not writable (" +
                         std::strerror(errno) + ")");
  return Status::Ok();
}

Status FileReplacement::commit() {
  if (direct_) return Status::Ok();
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    return Status::Error("cannot rename " + partial_ + " to " + path_ + ": " + why);
  }
  committed_ = true;
  return Status::Ok();
}

Status replaceFile(const std::string& path, std::string_view text) {
  FileReplacement file(path);
  if (Status s = file.checkFolder(); !s.ok()) return s;
  {
    std::ofstream out(file.partialPath(), std::ios::trunc | std::ios::binary);
    if (!out) return Status::Error("cannot write " + file.partialPath() + ": " + std::strerror(errno));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) return Status::Error("writing " + file.partialPath() + " failed (disk full?)");
  }
  return file.commit();
}

}  // namespace vn::protocol
