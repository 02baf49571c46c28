#include "cli_runner.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

extern char** environ;

namespace tendril::cli_test {

std::vector<std::string> CliRun::err_lines() const {
  std::vector<std::string> lines;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

nlohmann::json CliRun::json() const {
  nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << "stdout is not JSON:\n" << out;
  return j.is_discarded() ? nlohmann::json() : j;
}

CliRun run_tendril(const std::vector<std::string>& args) {
  CliRun r;
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) {
    ADD_FAILURE() << "pipe() failed";
    return r;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&fa, out_pipe[0]);
  posix_spawn_file_actions_addclose(&fa, err_pipe[0]);
  posix_spawn_file_actions_addclose(&fa, out_pipe[1]);
  posix_spawn_file_actions_addclose(&fa, err_pipe[1]);

  std::vector<std::string> argv_s = {TENDRIL_CLI};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);

  pid_t pid = 0;
  const int rc = posix_spawn(&pid, TENDRIL_CLI, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (rc != 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    ADD_FAILURE() << "cannot start " << TENDRIL_CLI;
    return r;
  }

  // Read both pipes until both close, so that neither can fill up and block the child.
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_fds = 2;
  while (open_fds > 0) {
    if (poll(fds, 2, 30000) <= 0) break;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      char buf[4096];
      const ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(n));
      } else {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (pollfd& p : fds)
    if (p.fd >= 0) close(p.fd);

  int status = 0;
  waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

void expect_error(const CliRun& r, int code, const std::string& name, int exit_code,
                  const std::vector<std::string>& mentions) {
  EXPECT_EQ(r.exit_code, exit_code) << r.err;
  EXPECT_EQ(r.out, "") << "an error must leave stdout empty";
  const std::vector<std::string> lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << "expected one error line, got:\n" << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n');
  const std::string head = "tendril: error " + std::to_string(code) + " " + name + ": ";
  EXPECT_EQ(lines[0].rfind(head, 0), 0u) << lines[0];
  EXPECT_GT(lines[0].size(), head.size() + 10) << "the sentence is missing: " << lines[0];
  for (const std::string& m : mentions)
    EXPECT_NE(lines[0].find(m), std::string::npos) << "'" << m << "' not in: " << lines[0];
}

nlohmann::json expect_json_error(std::vector<std::string> args, int code, const std::string& name,
                                 int exit_code) {
  const CliRun text = run_tendril(args);
  args.push_back("--json");
  const CliRun r = run_tendril(args);
  EXPECT_EQ(r.exit_code, exit_code);
  EXPECT_EQ(r.err, text.err) << "--json must not change the error line";
  EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
  const nlohmann::json j = r.json();
  if (!j.is_object() || !j.contains("error")) {
    ADD_FAILURE() << "no error object in:\n" << r.out;
    return nlohmann::json();
  }
  EXPECT_EQ(j.value("schema", ""), "tendril.error/1");
  const nlohmann::json& e = j["error"];
  EXPECT_EQ(e.value("code", -1), code);
  EXPECT_EQ(e.value("name", ""), name);
  const std::string line =
      "tendril: error " + std::to_string(code) + " " + name + ": " + e.value("message", "") + "\n";
  EXPECT_EQ(r.err, line) << "the JSON message must be the sentence of the error line";
  return e;
}

TempFile::TempFile(const std::string& text, const std::string& suffix) {
  const char* dir = std::getenv("TMPDIR");
  std::string templ = std::string(dir && *dir ? dir : "/tmp") + "/tendril_cli_XXXXXX" + suffix;
  const int fd = mkstemps(templ.data(), static_cast<int>(suffix.size()));
  if (fd < 0) {
    ADD_FAILURE() << "cannot create a temporary file";
    return;
  }
  close(fd);
  path_ = templ;
  std::ofstream(path_) << text;
}

TempFile::~TempFile() {
  if (!path_.empty()) unlink(path_.c_str());
}

std::string builtin_model_yaml() {
  std::ifstream in(std::string(TENDRIL_MODELS_DIR) + "/worm3dof.yaml");
  EXPECT_TRUE(in) << "cannot read models/worm3dof.yaml";
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the model text";
  if (at == std::string::npos) return text;
  std::string out = text;
  out.replace(at, from.size(), to);
  return out;
}

}  // namespace tendril::cli_test
