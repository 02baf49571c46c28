// Runs the built `tendril` program and captures what it prints, for the CLI tests.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tendril::cli_test {

struct CliRun {
  int exit_code = -1;  // the process's exit status; -1 when it did not exit normally
  std::string out;     // stdout
  std::string err;     // stderr

  // The lines of stderr, without their newlines.
  std::vector<std::string> err_lines() const;
  // stdout parsed as JSON (a test failure and a null value when it is not JSON).
  nlohmann::json json() const;
};

// Runs `tendril args...` (TENDRIL_CLI) and waits for it.
CliRun run_tendril(const std::vector<std::string>& args);

// Checks an error run: exit status `exit_code`, nothing on stdout, and exactly one stderr line
// "tendril: error <code> <name>: ..." that contains every string of `mentions`.
void expect_error(const CliRun& r, int code, const std::string& name, int exit_code,
                  const std::vector<std::string>& mentions = {});

// Runs `args` with --json appended and checks the error: the same line on stderr as without
// --json, and {"schema": "tendril.error/1", "error": {"code", "name", "message"}} on stdout.
// Returns the "error" object.
nlohmann::json expect_json_error(std::vector<std::string> args, int code, const std::string& name,
                                 int exit_code);

// A file in the temporary directory holding `text`, removed when the object goes.
class TempFile {
 public:
  explicit TempFile(const std::string& text, const std::string& suffix = ".yaml");
  ~TempFile();
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// models/worm3dof.yaml as text (TENDRIL_MODELS_DIR).
std::string builtin_model_yaml();

// `text` with the first occurrence of `from` replaced by `to` (a test failure if absent).
std::string replaced(const std::string& text, const std::string& from, const std::string& to);

}  // namespace tendril::cli_test
