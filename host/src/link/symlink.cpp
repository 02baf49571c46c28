// Symlink: create or replace a symbolic link, refuse to replace other files, remove on exit.
#include "tendril/link/symlink.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <vector>

#include "tendril/link/link_error.hpp"

namespace tendril::link {

namespace {

const char* file_kind(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a named pipe";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a symbolic link";
}

// Where the symbolic link `path` points, or "" when it is not one.
std::string link_target(const std::string& path) {
  std::vector<char> buf(4096);
  const ssize_t n = readlink(path.c_str(), buf.data(), buf.size());
  if (n < 0 || static_cast<std::size_t>(n) >= buf.size()) return "";
  return std::string(buf.data(), static_cast<std::size_t>(n));
}

}  // namespace

Symlink::Symlink(std::string path, std::string target)
    : path_(std::move(path)), target_(std::move(target)) {
  if (path_.empty()) {
    throw LinkError(LinkError::Kind::Refused, Status::InvalidArgument,
                    "the link path is empty (link to " + target_ + ")");
  }
  struct stat st {};
  if (lstat(path_.c_str(), &st) == 0 && !S_ISLNK(st.st_mode)) {
    throw LinkError(LinkError::Kind::Refused, Status::InvalidArgument,
                    "refusing to replace " + path_ + " with a link to " + target_ + ": it is " +
                        file_kind(st.st_mode) + ", not a symbolic link");
  }
  // A fresh link beside the old one, then rename over it: readers never see PATH missing.
  const std::string temp = path_ + ".tmp-" + std::to_string(getpid());
  unlink(temp.c_str());
  if (symlink(target_.c_str(), temp.c_str()) < 0) {
    throw LinkError(LinkError::Kind::Io, "cannot create the link " + path_ + " -> " + target_ +
                                             ": " + errno_text(errno));
  }
  if (rename(temp.c_str(), path_.c_str()) < 0) {
    const int err = errno;
    unlink(temp.c_str());
    throw LinkError(LinkError::Kind::Io,
                    "cannot create the link " + path_ + " -> " + target_ + ": " + errno_text(err));
  }
}

Symlink::~Symlink() {
  if (link_target(path_) == target_) unlink(path_.c_str());
}

}  // namespace tendril::link
