// A bidirectional byte stream to a controller or from a client: a serial port, the master side
// of a pseudo-terminal, a socket, or a test double.
//
// The line client and the device server see nothing but this interface, so the same code runs
// against the Arduino on /dev/ttyACM0, the simulator's pty and scripted streams in tests.
// Timeouts are durations (any std::chrono unit; the streams here resolve them to nanoseconds).
// Failures throw LinkError (link_error.hpp) naming the stream.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>

namespace tendril::link {

using Nanoseconds = std::chrono::nanoseconds;

// How long write() waits for room before giving up, unless told otherwise.
inline constexpr Nanoseconds k_default_write_timeout = std::chrono::seconds(2);

class ByteStream {
 public:
  ByteStream() = default;
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;
  virtual ~ByteStream() = default;

  // Writes all `n` bytes, waiting up to `timeout` for room; LinkError on failure or timeout.
  void write(const void* data, std::size_t n, Nanoseconds timeout = k_default_write_timeout) {
    write_all(data, n, timeout);
  }
  // Writes all of `text` (see above).
  void write(std::string_view text, Nanoseconds timeout = k_default_write_timeout) {
    write_all(text.data(), text.size(), timeout);
  }
  // Writes what fits without waiting; returns the count written (possibly 0).
  std::size_t try_write(const void* data, std::size_t n) { return write_some(data, n); }

  // Reads up to `cap` bytes, waiting up to `timeout` for the first one. Returns the count,
  // 0 when nothing came in time. May return 0 early when a signal interrupts the wait, and a
  // server-side stream (Pty) returns 0 at once while no client is connected (see connected()).
  std::size_t read(void* buf, std::size_t cap, Nanoseconds timeout) {
    return read_some(buf, cap, timeout);
  }

  // True when someone is at the other end. A client-side stream is connected while open; a
  // Pty only while a client has its slave open.
  virtual bool connected() { return is_open(); }
  // Closes the stream; further reads and writes throw. Closing twice is harmless.
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  // The port's name for messages: a device path, "pty /dev/pts/3", "socket ...".
  virtual const std::string& name() const = 0;

 private:
  virtual void write_all(const void* data, std::size_t n, Nanoseconds timeout) = 0;
  virtual std::size_t write_some(const void* data, std::size_t n) = 0;
  virtual std::size_t read_some(void* buf, std::size_t cap, Nanoseconds timeout) = 0;
};

}  // namespace tendril::link
