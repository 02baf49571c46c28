// Errors of the `tendril` program: a stable code and its name, one sentence for people, and
// the process exit code. Kinematic failures carry the core's Status code (status.hpp); the
// program's own failures use the 9xx block, which the line protocol never sends.
#pragma once

#include <exception>
#include <string>

#include <nlohmann/json.hpp>

#include "tendril/status.hpp"

namespace tendril::cli {

// Codes of the program itself, beside the core's 1xx and 2xx (docs/cli.md).
enum class CliCode : int {
  ModelError = 900,     // --model file unreadable or invalid, or a broken built-in model
  InternalError = 999,  // a bug: an exception nobody expected
};

// Process exit codes (docs/cli.md, "Exit codes").
enum ExitCode : int {
  k_exit_ok = 0,
  k_exit_input = 1,       // usage error or invalid input (codes 1xx)
  k_exit_kinematics = 2,  // well formed, but the arm or the limits cannot do it (2xx, 3xx)
  k_exit_model = 3,       // the model could not be loaded (code 900)
  k_exit_internal = 4,    // internal error (code 999)
};

// A failure that ends the command. `message` is one sentence naming the value, the joint and
// the limit involved; `details` optionally carries the same numbers for scripts (--json).
class CliError : public std::exception {
 public:
  CliError(int code, std::string name, std::string message, int exit_code,
           nlohmann::ordered_json details = nullptr);

  // A kinematic or input failure with the core's code; the exit code follows its class.
  static CliError from_status(Status s, std::string message,
                              nlohmann::ordered_json details = nullptr);
  // Bad usage or input: code 100 invalid_argument, exit 1.
  static CliError input(std::string message);
  // The model could not be loaded: code 900 model_error, exit 3.
  static CliError model(std::string message);
  // An unexpected failure: code 999 internal_error, exit 4.
  static CliError internal(std::string message);

  int code() const { return code_; }
  const std::string& name() const { return name_; }
  const std::string& message() const { return message_; }
  int exit_code() const { return exit_code_; }
  const nlohmann::ordered_json& details() const { return details_; }
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  int code_;
  std::string name_;
  std::string message_;
  int exit_code_;
  nlohmann::ordered_json details_;
};

}  // namespace tendril::cli
