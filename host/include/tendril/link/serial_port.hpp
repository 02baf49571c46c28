// A serial port opened the way the controller link needs it: raw bytes, 8N1, no flow control.
//
// Used for the Arduino Mega's USB serial (/dev/ttyACM0) and for the slave side of the
// simulator's pseudo-terminal (/dev/pts/N, or the symlink tendril-sim makes). Raw mode
// (cfmakeraw) means no echo, no line editing, no CR/LF translation and no signal characters,
// so the real-time byte 0x18 arrives as itself. The port is opened with O_NOCTTY (it never
// becomes our controlling terminal) and made exclusive so two programs cannot interleave their
// commands: an flock, which refuses a second client whoever runs it and names the one holding
// the port (LinkError), and TIOCEXCL (a second open fails with EBUSY, except for root), cleared
// again on close. Input and output queued before opening are discarded.
#pragma once

#include <string>

#include "tendril/link/fd_stream.hpp"

namespace tendril::link {

// The controller's default line speed (docs/protocol.md): 115200 baud, 8 data bits, no
// parity, 1 stop bit.
inline constexpr int k_default_baud = 115200;

struct SerialOptions {
  int baud = k_default_baud;  // bits per second; one of the standard rates (9600 ... 4000000)
  bool exclusive = true;      // flock and TIOCEXCL while open
};

class SerialPort final : public FdStream {
 public:
  // Opens and configures `path`. LinkError Io names the path and the reason: missing, not a
  // terminal device, in use, permission denied; Refused (100) for a baud rate not offered.
  explicit SerialPort(const std::string& path, const SerialOptions& options = {});
  ~SerialPort() override;

  // Clears the exclusive flag and closes the port.
  void close() override;
  const std::string& path() const { return name(); }
  int baud() const { return baud_; }

 private:
  int baud_;
  bool exclusive_;
};

// True when the system offers `baud` as a line speed.
bool baud_supported(int baud);

}  // namespace tendril::link
