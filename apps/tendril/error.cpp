#include "error.hpp"

#include <utility>

namespace tendril::cli {

namespace {

// The error line must stay one line, whatever a library put into the text.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

CliError::CliError(int code, std::string name, std::string message, int exit_code,
                   nlohmann::ordered_json details)
    : code_(code),
      name_(std::move(name)),
      message_(one_line(std::move(message))),
      exit_code_(exit_code),
      details_(std::move(details)) {}

CliError CliError::from_status(Status s, std::string message, nlohmann::ordered_json details) {
  const int code = status_code(s);
  const int exit_code = code >= 200 && code < 400 ? k_exit_kinematics : k_exit_input;
  return CliError(code, status_name(s), std::move(message), exit_code, std::move(details));
}

CliError CliError::input(std::string message) {
  return from_status(Status::InvalidArgument, std::move(message));
}

CliError CliError::model(std::string message) {
  return CliError(static_cast<int>(CliCode::ModelError), "model_error", std::move(message),
                  k_exit_model);
}

CliError CliError::internal(std::string message) {
  return CliError(static_cast<int>(CliCode::InternalError), "internal_error", std::move(message),
                  k_exit_internal);
}

}  // namespace tendril::cli
