// `tendril plan rotate-about|duck|hold-pose`: the command tree of the LingXtend arm's signature
// motions; each motion's options are read and run in plan_<motion>.cpp.
#include <memory>

#include "command.hpp"
#include "error.hpp"
#include "plan_commands.hpp"

namespace tendril::cli {

namespace {

struct PlanState {
  CommonOptions common;  // --arm, --model, --json of whichever motion is given
  RotatePlanOptions rotate;
  DuckPlanOptions duck;
  HoldPlanOptions hold;
  CLI::App* rotate_app = nullptr;
  CLI::App* duck_app = nullptr;
  CLI::App* hold_app = nullptr;
};

void add_plan_output_options(CLI::App& cmd, PlanCommon& p, CommonOptions& common) {
  cmd.add_option("--csv", p.csv,
                 "Write the trajectory sampled at --rate as CSV: t_s, the six inputs, their "
                 "rates and the tool tip ('-': stdout, instead of the summary)")
      ->type_name("PATH");
  cmd.add_option("--rate", p.rate_hz, "Sample rate of --csv in Hz (the paper's control rate)")
      ->type_name("HZ")
      ->capture_default_str();
  add_common_options(cmd, common);
}

const char* const k_config_help =
    "S1,S2,T1,T2,T3,T4: sliders in mm, joints in degrees (as fk takes them)";

}  // namespace

Command add_plan_command(CLI::App& app) {
  auto st = std::make_shared<PlanState>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Plan a signature motion of the lingxtend arm, checked against every limit: rotate-about, "
      "duck, hold-pose");

  CLI::App* r = st->rotate_app = cmd->add_subcommand(
      "rotate-about", "Turn the tool's heading (and pitch) about its tip, which stays put");
  r->add_option("--from", st->rotate.from, std::string("Start configuration ") + k_config_help)
      ->type_name("CONFIG");
  r->add_option("--sweep", st->rotate.sweep,
                "Change of the heading theta1 + theta2 in deg (signed)")
      ->type_name("DEG");
  r->add_option("--pitch-sweep", st->rotate.pitch_sweep, "Change of the pitch theta3 in deg")
      ->type_name("DEG");
  r->add_option("--speed", st->rotate.speed,
                "Speed limit of the swept angles in deg/s (default: the joints' limit)")
      ->type_name("DEG_S");
  r->add_option("--accel", st->rotate.accel, "Their acceleration limit in deg/s^2")
      ->type_name("DEG_S2");
  r->add_option("--jerk", st->rotate.jerk, "Their jerk limit in deg/s^3")->type_name("DEG_S3");
  add_plan_output_options(*r, st->rotate.plan, st->common);

  CLI::App* d = st->duck_app = cmd->add_subcommand(
      "duck", "Lower the linkage before a bar across the rail, pass under it, rise after it");
  d->add_option("--from", st->duck.from, std::string("Start configuration ") + k_config_help)
      ->type_name("CONFIG");
  d->add_option("--to", st->duck.to, "Goal configuration, beyond the bar")->type_name("CONFIG");
  d->add_option("--bar", st->duck.bar,
                "The bar: height of its underside and its extent along the rail, in mm")
      ->type_name("UNDERSIDE,X_START,X_END");
  d->add_option("--clearance", st->duck.clearance,
                "Distance in mm to keep from the bar, below it and along the rail")
      ->type_name("MM")
      ->capture_default_str();
  add_plan_output_options(*d, st->duck.plan, st->common);

  CLI::App* h = st->hold_app = cmd->add_subcommand(
      "hold-pose", "Keep the tool's pose in the world while the mobile base moves along the rail");
  h->add_option("--from", st->hold.from,
                std::string("Configuration when the base starts ") + k_config_help)
      ->type_name("CONFIG");
  h->add_option("--base-speed", st->hold.base_speed,
                "The base moves at this constant speed along the rail (mm/s, signed)")
      ->type_name("MM_S");
  h->add_option("--for", st->hold.for_s,
                "How long the base moves at --base-speed (s; default: until a limit ends the hold)")
      ->type_name("S");
  h->add_option("--base-move", st->hold.base_move,
                "The base moves this far along the rail, from rest to rest on an S-curve (mm)")
      ->type_name("MM");
  h->add_option("--base-limits", st->hold.base_limits,
                "The move's speed, acceleration and jerk limits (default: the sliders' own)")
      ->type_name("V,A,J");
  h->add_flag("--until-limit", st->hold.until_limit,
              "A hold that ends before the base stops is not an error: plan it up to the limit");
  add_plan_output_options(*h, st->hold.plan, st->common);

  return Command{cmd, std::shared_ptr<CommonOptions>(st, &st->common), [st](const Arm& arm) {
                   if (st->rotate_app->parsed()) {
                     st->rotate.plan.common = st->common;
                     return run_plan_rotate_about(st->rotate, arm);
                   }
                   if (st->duck_app->parsed()) {
                     st->duck.plan.common = st->common;
                     return run_plan_duck(st->duck, arm);
                   }
                   if (st->hold_app->parsed()) {
                     st->hold.plan.common = st->common;
                     return run_plan_hold_pose(st->hold, arm);
                   }
                   throw CliError::input(
                       "plan needs a motion: rotate-about, duck or hold-pose (see 'tendril plan "
                       "--help')");
                 }};
}

}  // namespace tendril::cli
