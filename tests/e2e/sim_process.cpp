#include "sim_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>

#include <gtest/gtest.h>

namespace tendril::e2e {

namespace {

// Waits up to `seconds` for the child to exit; true once reaped.
bool reap(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (true) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid || r < 0) return true;
    if (std::chrono::steady_clock::now() >= end) return false;
    usleep(10000);
  }
}

}  // namespace

SimProcess::SimProcess(const std::vector<std::string>& args, SimProcessOptions options) {
  int out[2];
  int err_pipe[2] = {-1, -1};
  if (pipe(out) != 0 || (options.capture_stderr && pipe(err_pipe) != 0)) {
    ADD_FAILURE() << "pipe() failed";
    return;
  }
  std::vector<std::string> argv_s = {options.program, "--quiet"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ == 0) {
    // The kernel ends the simulator when the test process dies, however it dies.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    close(out[1]);
    if (err_pipe[1] >= 0) {
      dup2(err_pipe[1], STDERR_FILENO);
      close(err_pipe[0]);
      close(err_pipe[1]);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(out[1]);
  out_fd_ = out[0];
  if (err_pipe[1] >= 0) {
    close(err_pipe[1]);
    err_fd_ = err_pipe[0];
    fcntl(err_fd_, F_SETFL, fcntl(err_fd_, F_GETFL) | O_NONBLOCK);
  }
  if (pid_ < 0) {
    ADD_FAILURE() << "fork() failed";
    return;
  }
  // The one line --quiet prints: the pty's path.
  std::string line;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (line.find('\n') == std::string::npos && std::chrono::steady_clock::now() < end) {
    pollfd p{out_fd_, POLLIN, 0};
    if (poll(&p, 1, 200) <= 0) continue;
    char buf[256];
    const ssize_t n = read(out_fd_, buf, sizeof buf);
    if (n <= 0) break;
    line.append(buf, static_cast<std::size_t>(n));
  }
  const std::size_t nl = line.find('\n');
  if (nl == std::string::npos) {
    ADD_FAILURE() << options.program << " printed no pty path (got '" << line << "')"
                  << (err_fd_ >= 0 ? "; stderr: " + err() : std::string());
    return;
  }
  port_ = line.substr(0, nl);
}

bool SimProcess::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == 0) return true;
  pid_ = -1;  // reaped: nothing left to stop
  return false;
}

void SimProcess::crash() {
  if (pid_ <= 0) return;
  kill(pid_, SIGKILL);
  reap(pid_, 10.0);
  pid_ = -1;
}

std::string SimProcess::err() {
  char buf[4096];
  while (err_fd_ >= 0) {
    const ssize_t n = read(err_fd_, buf, sizeof buf);
    if (n <= 0) break;
    err_.append(buf, static_cast<std::size_t>(n));
  }
  return err_;
}

SimProcess::~SimProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    if (!reap(pid_, 10.0)) {
      kill(pid_, SIGKILL);
      reap(pid_, 10.0);
    }
  }
  if (out_fd_ >= 0) close(out_fd_);
  if (err_fd_ >= 0) close(err_fd_);
}

}  // namespace tendril::e2e
