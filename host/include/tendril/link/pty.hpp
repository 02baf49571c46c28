// A pseudo-terminal pair: the simulator holds the master, a client opens the slave as if it
// were the Arduino's serial port.
//
// The master is raw (no echo, no CR/LF translation: raw settings on the master apply to the
// slave's line discipline, so even `cat` or `screen` on the slave see bytes unchanged) and
// non-blocking. The slave's name (/dev/pts/N) changes from run to run; an optional symbolic
// link gives it a stable one (symlink.hpp).
//
// Clients come and go: connected() is true while some process has the slave open, detected by
// POLLHUP on the master. (Linux raises POLLHUP only after a slave has been closed once, so the
// constructor opens and closes it.) While nobody is connected, reads return 0 at once and
// writes are dropped, so the next client does not receive output meant for the previous one.
// A client that exits without clearing TIOCEXCL (e.g. killed) leaves the slave exclusive, and
// only root can open it again: SerialPort clears the flag on close.
#pragma once

#include <memory>
#include <string>

#include "tendril/link/fd_stream.hpp"
#include "tendril/link/symlink.hpp"

namespace tendril::link {

class Pty final : public FdStream {
 public:
  // Creates the pair; with a non-empty `link_path`, also a symbolic link there to the slave.
  // LinkError Io when the system has no pseudo-terminals left; see Symlink for the link.
  explicit Pty(const std::string& link_path = "");
  ~Pty() override;

  // The slave's device path, e.g. /dev/pts/3.
  const std::string& slave_path() const { return slave_path_; }
  // The stable link's path, "" when none was asked for.
  std::string link_path() const { return link_ ? link_->path() : std::string(); }
  // The path to give clients: the link if there is one, else the slave.
  std::string client_path() const { return link_ ? link_->path() : slave_path_; }

  // True while some process has the slave open (checked now, without waiting).
  bool connected() override;

 private:
  void hung_up(const char* during) override;
  void write_all(const void* data, std::size_t n, Nanoseconds timeout) override;
  std::size_t write_some(const void* data, std::size_t n) override;

  std::string slave_path_;
  std::unique_ptr<Symlink> link_;
};

}  // namespace tendril::link
