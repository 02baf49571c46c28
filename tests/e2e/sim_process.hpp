// tendril-sim (or tendril-hil) as a child process for the end-to-end tests: started with the
// arguments given, its pty read from the one line it prints with --quiet, and stopped for sure
// at the end — SIGTERM, then SIGKILL if it lingers, when the object goes (a failed assertion
// included), and by the kernel (PR_SET_PDEATHSIG) should the test process itself die.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace tendril::e2e {

struct SimProcessOptions {
  std::string program = TENDRIL_SIM;  // the simulator to run
  bool capture_stderr = false;        // keep its stderr for err() instead of passing it on
};

class SimProcess {
 public:
  // Starts PROGRAM --quiet ARGS... and waits (up to 60 s) for its pty path; a test failure and
  // an empty port() when it does not come.
  explicit SimProcess(const std::vector<std::string>& args, SimProcessOptions options = {});
  ~SimProcess();
  SimProcess(const SimProcess&) = delete;
  SimProcess& operator=(const SimProcess&) = delete;

  // The pty's path to give --port.
  const std::string& port() const { return port_; }
  // True while the child runs.
  bool running();
  // Kills the child with SIGKILL, as a crash would (nothing of it runs at exit), and reaps it.
  void crash();
  // What the child wrote on stderr so far (capture_stderr).
  std::string err();

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  int err_fd_ = -1;
  std::string err_;
  std::string port_;
};

}  // namespace tendril::e2e
