// What every subcommand has in common: the options shared by all (--arm, --model, --json),
// and the shape of a command as main.cpp runs it.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "arm_select.hpp"
#include "output.hpp"

namespace tendril::cli {

struct CommonOptions {
  ArmOptions arm;
  bool json = false;
};

// A command's complete answer. Nothing is printed until the command has finished, so that a
// failure never leaves half an answer on stdout.
struct Output {
  Json json;                          // the object printed with --json
  std::string text;                   // the text printed otherwise
  std::vector<std::string> warnings;  // printed on stderr in both cases
};

struct Command {
  CLI::App* app;                          // the subcommand, owned by the main app
  std::shared_ptr<CommonOptions> common;  // its --arm, --model, --json
  std::function<Output(const Arm&)> run;  // runs after a successful parse; throws CliError
};

// Adds --arm, --model and --json to a subcommand.
inline void add_common_options(CLI::App& cmd, CommonOptions& opt) {
  add_arm_options(cmd, opt.arm);
  cmd.add_flag("--json", opt.json, "Print one JSON object on stdout (schema in docs/cli.md)");
}

// The first fields of every JSON answer.
inline Json json_header(const std::string& schema, const Arm& arm) {
  Json j = Json::object();
  j["schema"] = schema;
  j["arm"] = arm.name;
  j["model"] = arm.origin;
  return j;
}

// The subcommands (cmd_*.cpp).
Command add_info_command(CLI::App& app);
Command add_fk_command(CLI::App& app);
Command add_ik_command(CLI::App& app);
Command add_jacobian_command(CLI::App& app);
Command add_profile_command(CLI::App& app);
Command add_analyze_command(CLI::App& app);
Command add_plan_command(CLI::App& app);
Command add_experiment_command(CLI::App& app);

}  // namespace tendril::cli
