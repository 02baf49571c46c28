// tendril-sim as a child process for the end-to-end tests: started with the arguments given,
// its pty read from the one line it prints with --quiet, and stopped for sure at the end —
// SIGTERM, then SIGKILL if it lingers, when the object goes (a failed assertion included), and
// by the kernel (PR_SET_PDEATHSIG) should the test process itself die.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace tendril::e2e {

class SimProcess {
 public:
  // Starts TENDRIL_SIM --quiet ARGS... and waits (up to 60 s) for its pty path; a test failure
  // and an empty port() when it does not come.
  explicit SimProcess(const std::vector<std::string>& args);
  ~SimProcess();
  SimProcess(const SimProcess&) = delete;
  SimProcess& operator=(const SimProcess&) = delete;

  // The pty's path to give --port.
  const std::string& port() const { return port_; }
  // True while the child runs.
  bool running();

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string port_;
};

}  // namespace tendril::e2e
