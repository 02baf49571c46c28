// Stopping a long-running loop (the device server, a monitor) cleanly on Ctrl-C or `kill`.
//
// While a SignalStop exists, SIGINT and SIGTERM set a flag instead of killing the process; the
// loop polls the flag (DeviceServerOptions::stop_also) and returns, so the pty's symlink is
// removed and the motors of a simulated arm are stopped by the normal exit path. The handlers
// do not restart interrupted waits, so a waiting loop notices at once. The previous handlers
// come back on destruction. One SignalStop at a time: the flag is necessarily process-wide.
#pragma once

#include <atomic>

namespace tendril::link {

class SignalStop {
 public:
  // Installs the handlers; LinkError Refused if another SignalStop exists, Io if sigaction fails.
  SignalStop();
  SignalStop(const SignalStop&) = delete;
  SignalStop& operator=(const SignalStop&) = delete;
  // Restores the previous handlers.
  ~SignalStop();

  // Set once SIGINT or SIGTERM has arrived.
  static const std::atomic<bool>& flag();
  static bool requested() { return flag().load(); }
  // The signal that arrived last (0 if none).
  static int signal_number();
};

}  // namespace tendril::link
