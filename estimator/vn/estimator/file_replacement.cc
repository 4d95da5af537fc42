#include "vn/estimator/file_replacement.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

#include <sys/stat.h>

namespace vn::estimator {

FileReplacement::FileReplacement(std::string path) : path_(std::move(path)) {
  struct stat st {};
  direct_ = ::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
  partial_ = direct_ ? path_ : path_ + ".partial";
}

FileReplacement::~FileReplacement() {
  if (!committed_ && !direct_) std::remove(partial_.c_str());
}

vn::nav::Status FileReplacement::commit() {
  if (direct_) return vn::nav::Status::Ok();
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    return vn::nav::Status::Error("cannot rename " + partial_ + " to " + path_ + ": " + why);
  }
  committed_ = true;
  return vn::nav::Status::Ok();
}

}  // namespace vn::estimator
