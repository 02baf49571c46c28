// The `tendril` command-line program: builds the command tree, parses, runs the chosen
// command and turns every failure into one error line (docs/cli.md).
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "arm_commands.hpp"
#include "command.hpp"
#include "error.hpp"
#include "numbers.hpp"
#include "output.hpp"

namespace tendril::cli {

namespace {

// Whether the user asked for JSON, decided from the raw arguments so that even a command line
// CLI11 rejects gets its error as JSON.
bool wants_json(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i] != nullptr ? argv[i] : "";
    if (a == "--") return false;
    if (a == "--json") return true;
  }
  return false;
}

std::string command_list(const std::vector<Command>& commands) {
  std::string s;
  for (const Command& c : commands) s += (s.empty() ? "" : ", ") + c.app->get_name();
  return s;
}

std::string quoted(const std::vector<std::string>& tokens) {
  std::string s;
  for (const std::string& t : tokens) s += (s.empty() ? "'" : " '") + std::string(trim(t)) + "'";
  return s;
}

// CLI11's own parse errors, reworded as one sentence that says what to do.
CliError parse_failure(const CLI::App& app, const std::vector<Command>& commands,
                       const CLI::ParseError& e) {
  const CLI::App* selected = nullptr;
  for (const Command& c : commands)
    if (c.app->parsed()) selected = c.app;
  const std::string where = selected ? "tendril " + selected->get_name() : "tendril";
  const std::string see = " (see '" + where + " --help')";

  // Arguments nobody took: an unknown command before any command, else an unknown option or
  // a stray value of the command.
  std::vector<std::string> extras = selected ? selected->remaining() : app.remaining();
  if (extras.empty()) extras = app.remaining();
  const bool extra_is_option = !extras.empty() && trim(extras.front()).substr(0, 1) == "-" &&
                               !is_negative_number(trim(extras.front()));
  if (selected == nullptr && !extras.empty() && !extra_is_option)
    return CliError::input("unknown command '" + std::string(trim(extras.front())) +
                           "' (commands: " + command_list(commands) + ")");
  if (selected != nullptr && selected->remaining().empty() && !app.remaining().empty()) {
    // Left over by the main app: most likely a command's option typed before the command.
    return CliError::input("unexpected argument " + quoted(extras) +
                           " before the command; options go after it, as in 'tendril " +
                           selected->get_name() + " ... " + std::string(trim(extras.front())) +
                           "'");
  }
  if (extra_is_option || dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr)
    return CliError::input(
        std::string(extra_is_option ? "unknown option " : "unexpected argument ") + quoted(extras) +
        " for '" + where + "'" + see);
  if (selected == nullptr && dynamic_cast<const CLI::RequiredError*>(&e) != nullptr)
    return CliError::input("no command given (commands: " + command_list(commands) +
                           "; see 'tendril --help')");
  return CliError::input(std::string(e.what()) + see);
}

int run(int argc, char** argv) {
  CLI::App app{
      "Tendril: kinematics and drive train of low-cost fruit-harvesting arms. "
      "Millimetres and degrees in and out.",
      "tendril"};
  app.set_version_flag("--version", std::string("tendril ") + TENDRIL_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 ok, 1 usage or input error, 2 kinematic or motion failure, 3 model file "
      "error, 4 internal error, 5 refused by the arm or an alarm, 6 link error, 130 interrupted. "
      "Details in docs/cli.md.");
  std::vector<Command> commands = {add_info_command(app), add_fk_command(app),
                                   add_ik_command(app), add_jacobian_command(app),
                                   add_profile_command(app), add_analyze_command(app),
                                   add_plan_command(app), add_experiment_command(app)};
  for (Command& c : add_arm_commands_to_main(app)) commands.push_back(std::move(c));

  const std::vector<std::string> args = guard_negative_numbers(argc, argv);
  std::vector<const char*> ptrs;
  for (const std::string& a : args) ptrs.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(ptrs.size()), ptrs.data());
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --help-all, --version: printed on stdout, exit 0
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    throw parse_failure(app, commands, e);
  }

  for (const Command& c : commands) {
    if (!c.app->parsed()) continue;
    const Output out = c.run(select_arm(c.common->arm));
    for (const std::string& w : out.warnings) report_warning(w);
    if (c.common->json && !out.json.is_null())
      std::cout << dump(out.json) << '\n';
    else
      std::cout << out.text;
    std::cout << std::flush;
    return k_exit_ok;
  }
  throw CliError::internal("no command ran");
}

}  // namespace

}  // namespace tendril::cli

int main(int argc, char** argv) {
  using tendril::cli::CliError;
  const bool json = tendril::cli::wants_json(argc, argv);
  try {
    return tendril::cli::run(argc, argv);
  } catch (const CliError& e) {
    tendril::cli::report_error(e, json);
    return e.exit_code();
  } catch (const std::exception& e) {
    const CliError err = CliError::internal(std::string("unexpected failure: ") + e.what());
    tendril::cli::report_error(err, json);
    return err.exit_code();
  } catch (...) {
    const CliError err = CliError::internal("unexpected failure");
    tendril::cli::report_error(err, json);
    return err.exit_code();
  }
}
