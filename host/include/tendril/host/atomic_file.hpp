// Replacing a file's contents so that a crash at any moment leaves either the old contents or
// the new, never an empty or half-written file.
//
// The bytes go to a temporary file in the same directory (FILE.tmp-PID), which is flushed to
// the disk (fsync), renamed over FILE (atomic within one file system) and the directory flushed
// too, so that the rename itself survives a power cut. A symbolic link is followed: the file it
// names is replaced, the link stays.
#pragma once

#include <span>
#include <stdexcept>
#include <string>

#include "tendril/port/types.hpp"

namespace tendril::host {

// A step of an atomic write that failed; the message names the file, the step and the
// system's reason.
class AtomicWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Replaces the file at `path` with `bytes` (creating it, mode 0666 less the umask, or keeping
// an existing file's mode). On failure throws AtomicWriteError and removes the temporary file;
// the file at `path` is then as it was, unless only the directory's flush failed (it holds the
// new bytes then, but a power cut could still undo the rename).
void write_file_atomic(const std::string& path, std::span<const u8> bytes);

}  // namespace tendril::host
