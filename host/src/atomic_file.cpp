// write_file_atomic: temporary file, fsync, rename, fsync of the directory.
#include "tendril/host/atomic_file.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>

namespace tendril::host {

namespace {

// Throws for `path` with the step that failed; `err` is errno, taken right after the call.
[[noreturn]] void fail(const std::string& path, const std::string& step, int err) {
  throw AtomicWriteError("cannot write " + path + ": " + step + ": " + std::strerror(err));
}

// The file a symbolic link names (the link itself stays); other paths unchanged.
std::string resolve(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return path;
  std::unique_ptr<char, decltype(&free)> real(::realpath(path.c_str(), nullptr), &free);
  return real ? std::string(real.get()) : path;
}

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// The temporary file: closed and removed when the write does not get as far as the rename.
struct TempFile {
  std::string path;
  int fd = -1;
  ~TempFile() {
    if (fd >= 0) ::close(fd);
    if (!path.empty()) ::unlink(path.c_str());
  }
};

}  // namespace

void write_file_atomic(const std::string& path_given, std::span<const u8> bytes) {
  const std::string path = resolve(path_given);
  const std::string tmp_path = path + ".tmp-" + std::to_string(::getpid());
  struct stat old {};
  const bool exists = ::stat(path.c_str(), &old) == 0;

  TempFile tmp;
  tmp.fd = ::open(tmp_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (tmp.fd < 0) {
    const int err = errno;
    fail(path, "creating the temporary file " + tmp_path, err);
  }
  tmp.path = tmp_path;
  if (exists && ::fchmod(tmp.fd, old.st_mode & 07777) != 0) {
    const int err = errno;
    fail(path, "setting the mode of " + tmp_path, err);
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(tmp.fd, bytes.data() + done, bytes.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int err = w < 0 ? errno : EIO;
      fail(path,
           "writing " + tmp_path + " (" + std::to_string(done) + " of " +
               std::to_string(bytes.size()) + " bytes written)",
           err);
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(tmp.fd) != 0) {
    const int err = errno;
    fail(path, "flushing " + tmp_path, err);
  }
  const int fd = tmp.fd;
  tmp.fd = -1;
  if (::close(fd) != 0) {
    const int err = errno;
    fail(path, "closing " + tmp_path, err);
  }
  if (::rename(tmp_path.c_str(), path.c_str()) != 0) {
    const int err = errno;
    fail(path, "renaming " + tmp_path + " over it", err);
  }
  tmp.path.clear();  // renamed: it is the file now

  const std::string dir = directory_of(path);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) {
    const int err = errno;
    fail(path, "opening its directory " + dir + " to flush the rename", err);
  }
  const int r = ::fsync(dfd);
  const int err = errno;
  ::close(dfd);
  if (r != 0) fail(path, "flushing its directory " + dir, err);
}

}  // namespace tendril::host
