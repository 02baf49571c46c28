// A ByteStream over a POSIX file descriptor: the common part of serial ports, pseudo-terminal
// masters and sockets.
//
// The descriptor is non-blocking and every wait is a ppoll() with a nanosecond timeout, so a
// reader can wait for input and a deadline at once (the device server's 1 kHz loop needs more
// than poll()'s milliseconds). What happens when the other end goes away is up to the
// subclass: a client's port throws (LinkError::Kind::HungUp); a pty master just notes it.
#pragma once

#include <string>
#include <utility>

#include "tendril/link/byte_stream.hpp"

namespace tendril::link {

class FdStream : public ByteStream {
 public:
  // Takes ownership of `fd` and makes it non-blocking; `name` names it in messages.
  FdStream(int fd, std::string name);
  ~FdStream() override;

  void close() override;
  bool is_open() const override { return fd_ >= 0; }
  const std::string& name() const override { return name_; }
  // The descriptor (-1 once closed), for poll loops that wait on several streams.
  int fd() const { return fd_; }

 protected:
  // Called when the other end has gone (hang-up, end of file, EIO). `during` is "read" or
  // "write". The default throws LinkError HungUp; an override that returns makes the read
  // return 0 and the write count as done (the bytes are dropped).
  virtual void hung_up(const char* during);
  // Throws LinkError Io: "<name>: <what> failed: <errno text>".
  [[noreturn]] void fail(const std::string& what, int err) const;
  // Renames the stream for messages (once a subclass knows a better name).
  void set_name(std::string name) { name_ = std::move(name); }
  // The descriptor's poll() events now (0 when none), without waiting.
  short poll_now(short events) const;

  void write_all(const void* data, std::size_t n, Nanoseconds timeout) override;
  std::size_t write_some(const void* data, std::size_t n) override;
  std::size_t read_some(void* buf, std::size_t cap, Nanoseconds timeout) override;

 private:
  void require_open(const char* during) const;

  int fd_;
  std::string name_;
};

}  // namespace tendril::link
