// A symbolic link that gives a changing device a stable name: `tendril-sim --link PATH` points
// PATH at whichever /dev/pts/N the kernel handed out, so clients can be configured once.
//
// Creating replaces an existing symbolic link at PATH (a stale one from an earlier run) but
// refuses to replace anything else, so a mistyped PATH cannot destroy a file. The link is
// removed on destruction, unless someone has since pointed it elsewhere.
#pragma once

#include <string>

namespace tendril::link {

class Symlink {
 public:
  // Makes `path` a symbolic link to `target` (atomically, by rename). LinkError Refused (100)
  // when `path` exists and is not a symbolic link; Io when it cannot be created.
  Symlink(std::string path, std::string target);
  Symlink(const Symlink&) = delete;
  Symlink& operator=(const Symlink&) = delete;
  // Removes the link if it still points at our target.
  ~Symlink();

  const std::string& path() const { return path_; }
  const std::string& target() const { return target_; }

 private:
  std::string path_;
  std::string target_;
};

}  // namespace tendril::link
