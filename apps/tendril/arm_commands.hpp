// The commands that drive an arm (docs/cli.md, "Driving an arm"): status, calibrate, move,
// joints, jog, run, gripper, stop, clear, estop, params, send, record and teleop.
//
// Each talks to the controller's line protocol through an ArmLink (arm_link.hpp): over
// --port PATH, or, without it, to a simulated arm started inside the process. A command is a
// CLI11 subcommand with its options and a run function that gets an ArmContext; like the
// other commands it returns its answer as an Output, printed when it is done, and prints live
// output (progress, reports) itself. The same commands are registered twice: on the main
// program (each opening its own link) and inside `record`, whose inner command shares its
// link. run_arm_command_line() runs a command line on a link given to it, which is how tests
// run several commands on one simulated arm.
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "arm_link.hpp"
#include "command.hpp"

namespace tendril::cli {

class KeySource;

// Where an arm command reads and writes, and how it learns of Ctrl-C.
struct ArmIo {
  std::ostream* out = nullptr;        // results and live reports (stdout)
  std::ostream* err = nullptr;        // notices, warnings, progress (stderr)
  bool progress = false;              // err is a terminal: show progress on one rewritten line
  std::function<bool()> interrupted;  // true once Ctrl-C or SIGTERM arrived
  KeySource* keys = nullptr;          // teleop's keys (nullptr: the terminal on stdin)
  bool terminal = false;              // out is a terminal (teleop: one rewritten status line)
};

// What a running arm command has.
struct ArmContext {
  ArmLink& link;
  ArmIo io;
  bool json = false;  // --json

  std::ostream& out() const { return *io.out; }
  std::ostream& err() const { return *io.err; }
  bool interrupted() const { return io.interrupted && io.interrupted(); }
};

// Options of every arm command: --port, --baud, --timeout, --checksum, --json.
struct ArmCommonOptions {
  CommonOptions common;  // only `json` is used: the arm is always worm3dof
  PortOptions port;
};

struct ArmCommand {
  CLI::App* app;
  std::shared_ptr<ArmCommonOptions> options;
  std::function<Output(ArmContext&)> run;
};

// Adds --port, --baud, --timeout, --checksum and --json to a command.
void add_port_options(CLI::App& cmd, ArmCommonOptions& opt);

// The commands, each added to `app` (arm_*.cpp).
ArmCommand add_arm_status_command(CLI::App& app);
ArmCommand add_arm_calibrate_command(CLI::App& app);
ArmCommand add_arm_move_command(CLI::App& app);
ArmCommand add_arm_joints_command(CLI::App& app);
ArmCommand add_arm_jog_command(CLI::App& app);
ArmCommand add_arm_run_command(CLI::App& app);
ArmCommand add_arm_gripper_command(CLI::App& app);
ArmCommand add_arm_stop_command(CLI::App& app);
ArmCommand add_arm_clear_command(CLI::App& app);
ArmCommand add_arm_estop_command(CLI::App& app);
ArmCommand add_arm_params_command(CLI::App& app);
ArmCommand add_arm_send_command(CLI::App& app);
ArmCommand add_arm_record_command(CLI::App& app);
ArmCommand add_arm_teleop_command(CLI::App& app);

// Every arm command added to `app`, in the order of the help text.
std::vector<ArmCommand> add_arm_commands(CLI::App& app);

// The arm commands as the main program runs them: each opens its port (or starts the simulated
// arm, saying so on stderr) and uses stdout, stderr, the terminal and the process's signals.
std::vector<Command> add_arm_commands_to_main(CLI::App& app);

// Parses `args` (a command name and its arguments, as after `tendril`) as an arm command and
// runs it on `link`, printing its answer or its error line (and the JSON error with --json) to
// io. Returns the exit code. --port given here is an error: the link is already open.
int run_arm_command_line(const std::vector<std::string>& args, ArmLink& link, const ArmIo& io);

// Runs an already parsed arm command of `commands` on `link`: the selected one, or CliError
// when none is.
Output run_parsed_arm_command(const std::vector<ArmCommand>& commands, ArmContext& ctx);

// ---- shared by the commands (arm_motion.cpp) --------------------------------------------

// Waits for `event motion_complete` after a motion was queued, pumping the link and showing
// progress; an alarm meanwhile throws its code, Ctrl-C stops the arm and throws 930, and an
// arm that makes no progress for max(--timeout, 10 s) throws 920. `what` names the motion in
// messages. Returns the seconds waited (arm clock).
double wait_motion_complete(ArmContext& ctx, const std::string& what);

// Sends a motion command, checking that the reply is `ok` (events from before are dropped).
void send_motion(ArmContext& ctx, const std::string& line);

// The final status of a motion as text and JSON fields.
void add_status_text(Text& t, const ArmStatus& s);
Json status_json(const ArmStatus& s);

// {"schema": schema, "link": the port's name, "simulated": bool}.
Json arm_json_header(const std::string& schema, const ArmLink& link);

// Ends a command interrupted by Ctrl-C: sends `stop` and throws 930 interrupted.
[[noreturn]] void interrupted_stop(ArmContext& ctx, const std::string& what);

}  // namespace tendril::cli
