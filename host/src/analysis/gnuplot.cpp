// gnuplot as a child process: posix_spawnp with the output directory as working directory,
// its messages captured in a log file, its exit status checked.
#include "tendril/host/analysis/gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

extern char** environ;

namespace tendril::host::analysis {

namespace {

std::string missing_message() {
  return std::string(
             "gnuplot is not installed (no 'gnuplot' on the PATH); install the Debian "
             "package ") +
         k_gnuplot_package + " (apt-get install " + k_gnuplot_package + ")";
}

// The first lines gnuplot wrote, joined into one sentence.
std::string first_lines(const std::filesystem::path& log, int max_lines) {
  std::ifstream in(log);
  std::string line, out;
  int n = 0;
  while (n < max_lines && std::getline(in, line)) {
    if (line.find_first_not_of(" \t^") == std::string::npos) continue;
    out += (out.empty() ? "" : " / ") + line.substr(line.find_first_not_of(" \t"));
    ++n;
  }
  return out.empty() ? "no message" : out;
}

}  // namespace

bool gnuplot_on_path() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::string_view rest(path);
  while (true) {
    const std::size_t colon = rest.find(':');
    const std::string dir(rest.substr(0, colon));
    const std::filesystem::path candidate =
        std::filesystem::path(dir.empty() ? "." : dir) / "gnuplot";
    if (access(candidate.c_str(), X_OK) == 0) return true;
    if (colon == std::string_view::npos) return false;
    rest.remove_prefix(colon + 1);
  }
}

void run_gnuplot(const std::filesystem::path& out_dir, const std::string& script) {
  if (!gnuplot_on_path()) throw ToolError(missing_message());
  const std::filesystem::path dir = std::filesystem::absolute(out_dir);
  const std::filesystem::path log = dir / (script + ".log");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string prog = "gnuplot";
  std::string arg = script;
  std::vector<char*> argv = {prog.data(), arg.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc == ENOENT) throw ToolError(missing_message());
  if (rc != 0)
    throw ToolError("cannot start gnuplot on '" + (dir / script).string() +
                    "': " + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw ToolError(std::string("waiting for gnuplot failed: ") + std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    std::error_code ec;
    std::filesystem::remove(log, ec);
    return;
  }
  const std::string how = WIFEXITED(status)
                              ? "exit status " + std::to_string(WEXITSTATUS(status))
                              : "killed by signal " + std::to_string(WTERMSIG(status));
  throw ToolError("gnuplot failed on '" + (dir / script).string() + "' (" + how +
                  "): " + first_lines(log, 3) + " (full messages in " + log.string() + ")");
}

}  // namespace tendril::host::analysis
