// The arm commands' common options, their registration on the main program, and running an
// arm command line on a link that is already open (record's inner command, tests).
#include <unistd.h>

#include <iostream>
#include <optional>

#include "arm_commands.hpp"
#include "numbers.hpp"
#include "tendril/link/signal_stop.hpp"

namespace tendril::cli {

namespace {

// The notice printed once when no --port is given.
constexpr const char* k_simulated_notice =
    "no --port: using the built-in simulated arm (calibrated, at the calibration posture; it "
    "stops when the command ends)";

void print_output(const Output& out, bool json, const ArmIo& io) {
  for (const std::string& w : out.warnings) *io.err << "tendril: warning: " << w << '\n';
  if (json) {
    if (!out.json.is_null()) *io.out << dump(out.json) << '\n';
  } else {
    *io.out << out.text;
  }
  io.out->flush();
  io.err->flush();
}

}  // namespace

void add_port_options(CLI::App& cmd, ArmCommonOptions& opt) {
  cmd.add_option("--port", opt.port.port,
                 "Serial port of the controller (/dev/ttyACM0, a tendril-sim pty); without it, "
                 "a simulated arm in this process")
      ->type_name("PATH");
  cmd.add_option("--baud", opt.port.baud, "Line speed in bit/s (default 115200)")->type_name("N");
  cmd.add_option("--timeout", opt.port.timeout_s,
                 "Longest wait for a reply from the controller in seconds (default 5)")
      ->type_name("S");
  cmd.add_flag("--checksum", opt.port.checksum,
               "Send every line with a *HH checksum (the controller then checksums its own)");
  cmd.add_flag("--json", opt.common.json,
               "Print one JSON object on stdout (schema in docs/cli.md)");
}

std::vector<ArmCommand> add_arm_commands(CLI::App& app) {
  return {add_arm_status_command(app),  add_arm_calibrate_command(app), add_arm_move_command(app),
          add_arm_joints_command(app),  add_arm_jog_command(app),       add_arm_run_command(app),
          add_arm_gripper_command(app), add_arm_stop_command(app),      add_arm_clear_command(app),
          add_arm_estop_command(app),   add_arm_params_command(app),    add_arm_send_command(app),
          add_arm_record_command(app),  add_arm_teleop_command(app)};
}

std::vector<Command> add_arm_commands_to_main(CLI::App& app) {
  std::vector<Command> out;
  for (const ArmCommand& c : add_arm_commands(app)) {
    auto common = std::shared_ptr<CommonOptions>(c.options, &c.options->common);
    out.push_back(Command{c.app, common, [c](const Arm&) {
                            std::optional<link::SignalStop> signals;
                            try {
                              signals.emplace();
                            } catch (const link::LinkError&) {
                              // Without handlers Ctrl-C simply ends the process.
                            }
                            if (c.options->port.port.empty())
                              std::cerr << "tendril: " << k_simulated_notice << std::endl;
                            std::unique_ptr<ArmLink> link = ArmLink::open(c.options->port);
                            ArmIo io;
                            io.out = &std::cout;
                            io.err = &std::cerr;
                            io.progress = isatty(STDERR_FILENO) == 1;
                            io.terminal = isatty(STDOUT_FILENO) == 1;
                            io.interrupted = [] { return link::SignalStop::requested(); };
                            ArmContext ctx{*link, io, c.options->common.json};
                            return c.run(ctx);
                          }});
  }
  return out;
}

Output run_parsed_arm_command(const std::vector<ArmCommand>& commands, ArmContext& ctx) {
  for (const ArmCommand& c : commands) {
    if (!c.app->parsed()) continue;
    if (!c.options->port.port.empty())
      throw CliError::input("'" + c.app->get_name() + " --port': the arm is already connected (" +
                            ctx.link.name() + ")");
    return c.run(ctx);
  }
  throw CliError::input("no arm command given");
}

int run_arm_command_line(const std::vector<std::string>& args, ArmLink& link, const ArmIo& io) {
  bool json = false;
  for (const std::string& a : args) {
    if (a == "--") break;
    if (a == "--json") json = true;
  }
  try {
    CLI::App app{"tendril arm commands", "tendril"};
    app.require_subcommand(1);
    const std::vector<ArmCommand> commands = add_arm_commands(app);
    std::vector<std::string> argv_s = {"tendril"};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<const char*> argv;
    for (const std::string& a : argv_s) argv.push_back(a.c_str());
    const std::vector<std::string> guarded =
        guard_negative_numbers(static_cast<int>(argv.size()), argv.data());
    std::vector<const char*> ptrs;
    for (const std::string& a : guarded) ptrs.push_back(a.c_str());
    try {
      app.parse(static_cast<int>(ptrs.size()), ptrs.data());
    } catch (const CLI::ParseError& e) {
      throw CliError::input(e.what());
    }
    ArmContext ctx{link, io, json};
    print_output(run_parsed_arm_command(commands, ctx), json, io);
    return k_exit_ok;
  } catch (const CliError& e) {
    *io.err << error_line(e) << '\n';
    if (json) *io.out << dump(error_json(e)) << '\n';
    io.out->flush();
    io.err->flush();
    return e.exit_code();
  }
}

}  // namespace tendril::cli
