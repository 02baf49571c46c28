// The commands that move the arm or change its state: move, joints, run, jog, calibrate,
// gripper, stop, clear, estop; and the wait for a motion to complete that they share.
//
// A motion command is answered as soon as the controller has queued it; the end is the event
// `motion_complete` (docs/protocol.md). While waiting, the host sends a status query every
// 0.25 s (ArmLink::pump): that feeds the controller's link watchdog, which would otherwise
// stop the arm after link_timeout_ms of silence, and gives the progress line its numbers.
#include <cmath>
#include <iostream>
#include <memory>

#include "arm_commands.hpp"
#include "numbers.hpp"
#include "tendril/link/line_format.hpp"

namespace tendril::cli {

namespace {

// An arm that makes no progress for this long (or --timeout, if longer) is given up on.
constexpr double k_min_stall_s = 10.0;

bool moving_state(const std::string& state) {
  return state == "moving" || state == "tracking" || state == "jogging";
}

std::string join(const std::vector<std::string>& words) {
  std::string s;
  for (const std::string& w : words) s += (s.empty() ? "" : " ") + std::string(trim(w));
  return s;
}

std::string triple(const std::array<double, 3>& a, int decimals) {
  return "(" + fixed(a[0], decimals) + ", " + fixed(a[1], decimals) + ", " + fixed(a[2], decimals) +
         ")";
}

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// Three numbers from positionals, named for messages.
std::array<double, 3> three_numbers(const std::vector<std::string>& tokens,
                                    const std::vector<std::string>& names,
                                    const std::string& command, const std::string& usage) {
  if (tokens.size() != 3) {
    std::string got;
    for (const std::string& t : tokens) got += " '" + std::string(trim(t)) + "'";
    throw CliError::input(command + " takes 3 values (" + usage + "), got " +
                          std::to_string(tokens.size()) + (got.empty() ? "" : ":" + got));
  }
  const std::vector<double> v = parse_numbers(tokens, names);
  return {v[0], v[1], v[2]};
}

void clear_progress(ArmContext& ctx) {
  if (ctx.io.progress) ctx.err() << "\r\x1b[K" << std::flush;
}

// Waits until the arm is no longer moving (after `stop`), at most --timeout.
ArmStatus wait_stopped(ArmContext& ctx) {
  ArmLink& link = ctx.link;
  const double end = link.now_s() + link.options().timeout_s;
  ArmStatus s = link.status();
  while (moving_state(s.state) && link.now_s() < end) {
    link.wait_for(0.1, nullptr);
    s = link.status();
  }
  return s;
}

// The answer of a command that changed the arm's state: a sentence, then the status.
// `extra` adds lines between the two.
Output state_answer(ArmContext& ctx, const std::string& schema, const std::string& sentence,
                    const ArmStatus& s, const std::function<void(Text&)>& extra = nullptr) {
  Output out;
  out.json = arm_json_header(schema, ctx.link);
  out.json["result"] = sentence;
  out.json["status"] = status_json(s);
  Text t;
  t.field("result", sentence);
  if (extra) extra(t);
  add_status_text(t, s);
  out.text = t.str();
  return out;
}

// ---- move, joints, run ------------------------------------------------------------------

struct MotionState {
  ArmCommonOptions opt;
  std::vector<std::string> values;  // move: X Y Z; joints: T1 T2 T3; run: SHAPE [PLANE]
  std::string speed;                // empty: the controller's default
  bool no_wait = false;
};

enum class MotionKind { Move, Joints, Run };

Output run_motion(const MotionState& st, MotionKind kind, ArmContext& ctx) {
  std::string line, what;
  std::array<double, 3> target{};
  Json target_json;
  if (kind == MotionKind::Run) {
    if (st.values.empty() || st.values.size() > 2)
      throw CliError::input("run takes a shape: 'circle xy|xz|yz' or 'square', got " +
                            std::to_string(st.values.size()) + " words");
    line = "run " + join(st.values);
    what = line;
  } else {
    const bool move = kind == MotionKind::Move;
    target = move ? three_numbers(st.values, {"X", "Y", "Z"}, "move", "X Y Z in mm")
                  : three_numbers(st.values, {"T1", "T2", "T3"}, "joints", "T1 T2 T3 in deg");
    line = std::string(move ? "move " : "joints ") + num(target[0]) + " " + num(target[1]) + " " +
           num(target[2]);
    if (!st.speed.empty())
      line += " " + num(parse_number(st.speed, move ? "--speed MM_S" : "--speed DEG_S"));
    what = line;
    target_json =
        Json::array({json_number(target[0]), json_number(target[1]), json_number(target[2])});
  }
  send_motion(ctx, line);

  Output out;
  const std::string schema = kind == MotionKind::Move     ? "tendril.arm_move/1"
                             : kind == MotionKind::Joints ? "tendril.arm_joints/1"
                                                          : "tendril.arm_run/1";
  out.json = arm_json_header(schema, ctx.link);
  out.json["request"] = line;
  if (kind == MotionKind::Move) out.json["target_mm"] = target_json;
  if (kind == MotionKind::Joints) out.json["target_deg"] = target_json;
  out.json["waited"] = !st.no_wait;
  Text t;
  t.field("request", line);
  if (st.no_wait) {
    const ArmStatus s = ctx.link.status();
    t.field("result", "queued; the arm is " + s.state + " (tendril status shows it)");
    add_status_text(t, s);
    out.json["status"] = status_json(s);
    out.text = t.str();
    if (ctx.link.simulated())
      out.warnings.push_back("--no-wait: the built-in simulated arm stops with this command");
    return out;
  }
  const double took = wait_motion_complete(ctx, what);
  const ArmStatus s = ctx.link.status();
  t.field("result", "motion complete in " + fixed(took, 3) + " s");
  out.json["time_s"] = json_number(took);
  if (kind == MotionKind::Move) {
    const double d = distance(s.p_mm, target);
    t.numbers("distance to target", {d}, 2, "mm");
    out.json["distance_mm"] = json_number(d);
  } else if (kind == MotionKind::Joints) {
    double worst = 0;
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::fabs(s.q_deg[i] - target[i]));
    t.numbers("largest joint error", {worst}, 2, "deg");
    out.json["joint_error_deg"] = json_number(worst);
  }
  add_status_text(t, s);
  out.json["status"] = status_json(s);
  out.text = t.str();
  return out;
}

ArmCommand motion_command(CLI::App& app, MotionKind kind) {
  auto st = std::make_shared<MotionState>();
  CLI::App* cmd = nullptr;
  if (kind == MotionKind::Move) {
    cmd = app.add_subcommand("move", "Straight line to X Y Z (mm); waits for the arm to get there");
    cmd->add_option("target", st->values, "X Y Z: endpoint target in mm, base frame")
        ->type_name("MM");
    cmd->add_option("--speed", st->speed,
                    "Endpoint speed in mm/s (default: the controller's speed_mm_s)")
        ->type_name("MM_S");
  } else if (kind == MotionKind::Joints) {
    cmd = app.add_subcommand("joints",
                             "Joint move to T1 T2 T3 (deg); waits for the arm to get there");
    cmd->add_option("angles", st->values, "T1 T2 T3: joint targets theta1..theta3 in degrees")
        ->type_name("DEG");
    cmd->add_option("--speed", st->speed,
                    "Drive-axis speed in deg/s (default: the controller's joint_speed_deg_s)")
        ->type_name("DEG_S");
  } else {
    cmd = app.add_subcommand(
        "run", "Run a stored shape: 'circle xy|xz|yz' or 'square'; waits for it to finish");
    cmd->add_option("shape", st->values, "circle xy|xz|yz, or square")->type_name("SHAPE");
  }
  cmd->add_flag("--no-wait{true},--wait{false}", st->no_wait,
                "Return once the controller has queued the motion (default: --wait, until "
                "event motion_complete)");
  add_port_options(*cmd, st->opt);
  return ArmCommand{cmd, std::shared_ptr<ArmCommonOptions>(st, &st->opt),
                    [st, kind](ArmContext& ctx) { return run_motion(*st, kind, ctx); }};
}

// ---- jog ----------------------------------------------------------------------------------

struct JogState {
  ArmCommonOptions opt;
  std::string motor, direction, duty, for_s;
};

Output run_jog(const JogState& st, ArmContext& ctx) {
  const std::string motor(trim(st.motor)), dir(trim(st.direction));
  std::string line = "jog " + motor + " " + dir;
  if (!st.duty.empty()) line += " " + num(parse_number(st.duty, "--duty PCT"));
  double seconds = -1;
  if (!st.for_s.empty()) {
    seconds = parse_number(st.for_s, "--for S");
    if (!(seconds > 0)) throw CliError::input("--for " + num(seconds) + " s: must be > 0");
    if (dir == "0") throw CliError::input("--for with direction 0: a stopped motor has no time");
  }
  const ArmStatus before = ctx.link.status();
  ctx.link.command(line);
  std::string sentence;
  if (seconds > 0) {
    if (!ctx.link.wait_for(seconds, ctx.io.interrupted)) {
      ctx.link.command("jog " + motor + " 0");
      interrupted_stop(ctx, line);
    }
    ctx.link.command("jog " + motor + " 0");
    sentence = "jogged motor " + motor + " " + dir + " for " + fixed(seconds, 3) + " s, stopped";
  } else if (dir == "0") {
    sentence = "motor " + motor + " stopped";
  } else {
    sentence = "motor " + motor + " jogging " + dir + "; 'tendril jog " + motor +
               " 0' or 'tendril stop' stops it, and the controller "
               "does after link_timeout_ms of host silence";
  }
  const ArmStatus s = ctx.link.status();
  std::array<double, 3> moved{};
  for (int i = 0; i < 3; ++i) moved[i] = s.q_deg[i] - before.q_deg[i];
  Output out = state_answer(ctx, "tendril.arm_jog/1", sentence, s, [&](Text& t) {
    t.numbers("joints moved", {moved[0], moved[1], moved[2]}, 2, "deg");
  });
  out.json["request"] = line;
  out.json["joints_moved_deg"] =
      Json::array({json_number(moved[0]), json_number(moved[1]), json_number(moved[2])});
  if (seconds < 0 && dir != "0" && ctx.link.simulated())
    out.warnings.push_back("the built-in simulated arm stops with this command; use --for S");
  return out;
}

ArmCommand jog_command(CLI::App& app) {
  auto st = std::make_shared<JogState>();
  CLI::App* cmd = app.add_subcommand(
      "jog", "Turn one motor at a PWM duty, without position control (works uncalibrated)");
  cmd->add_option("motor", st->motor, "Motor 1, 2 or 3")->required()->type_name("MOTOR");
  cmd->add_option("direction", st->direction, "+, - or 0 (stop this motor)")
      ->required()
      ->type_name("+|-|0");
  cmd->add_option("--duty", st->duty, "PWM duty in % (default: the controller's jog_duty_pct)")
      ->type_name("PCT");
  cmd->add_option("--for", st->for_s, "Jog for S seconds, then stop the motor")->type_name("S");
  add_port_options(*cmd, st->opt);
  return ArmCommand{cmd, std::shared_ptr<ArmCommonOptions>(st, &st->opt),
                    [st](ArmContext& ctx) { return run_jog(*st, ctx); }};
}

// ---- one-line commands --------------------------------------------------------------------

struct SimpleState {
  ArmCommonOptions opt;
  std::string word;  // gripper: open|close
};

ArmCommand simple_command(CLI::App& app, const std::string& name, const std::string& help,
                          std::function<Output(const SimpleState&, ArmContext&)> run) {
  auto st = std::make_shared<SimpleState>();
  CLI::App* cmd = app.add_subcommand(name, help);
  if (name == "gripper")
    cmd->add_option("action", st->word, "open or close")->required()->type_name("open|close");
  add_port_options(*cmd, st->opt);
  return ArmCommand{cmd, std::shared_ptr<ArmCommonOptions>(st, &st->opt),
                    [st, run](ArmContext& ctx) { return run(*st, ctx); }};
}

}  // namespace

// ---- shared -------------------------------------------------------------------------------

void send_motion(ArmContext& ctx, const std::string& line) {
  ctx.link.events().clear();
  ctx.link.command(line);
}

void interrupted_stop(ArmContext& ctx, const std::string& what) {
  clear_progress(ctx);
  std::string where;
  try {
    ctx.link.command("stop");
    const ArmStatus s = wait_stopped(ctx);
    where = ", the arm stopped at " + triple(s.p_mm, 2) + " mm (" + s.state + ")";
  } catch (const CliError& e) {
    where = ", but stopping failed: " + e.message();
  }
  throw coded_error(k_code_interrupted, "interrupted",
                    what + " interrupted (Ctrl-C): stop sent" + where);
}

double wait_motion_complete(ArmContext& ctx, const std::string& what) {
  ArmLink& link = ctx.link;
  const double start = link.now_s();
  const double stall_s = std::max(k_min_stall_s, link.options().timeout_s);
  double last_change = start;
  std::optional<ArmStatus> prev;
  const int id = link.add_status_listener([&](const link::StatusFields& f) {
    const ArmStatus s = ArmStatus::from(f);
    if (!prev || prev->q_deg != s.q_deg || prev->target_q_deg != s.target_q_deg ||
        prev->state != s.state)
      last_change = link.now_s();
    prev = s;
    if (ctx.io.progress)
      ctx.err() << "\r" << s.state << "  endpoint " << triple(s.p_mm, 1) << " mm  target "
                << triple(s.target_p_mm, 1) << " mm  " << fixed(link.now_s() - start, 1)
                << " s\x1b[K" << std::flush;
  });
  struct Unlisten {
    ArmLink& link;
    int id;
    ~Unlisten() { link.remove_listener(id); }
  } unlisten{link, id};

  while (true) {
    auto& events = link.events();
    while (!events.empty()) {
      const std::string line = events.front();
      events.pop_front();
      const std::string_view name = link::first_word(link::after_first_word(line));
      if (name == "motion_complete") {
        clear_progress(ctx);
        return link.now_s() - start;
      }
      if (name == "alarm") {
        // An alarm raised and cleared before this motion may be announced late (the
        // simulated arm's events wait for its next cycle): only a latched one ends the wait.
        if (link.status().state != "alarm") continue;
        clear_progress(ctx);
        const link::ErrorReply a =
            link::parse_coded_message(link::after_first_word(link::after_first_word(line)));
        throw coded_error(a.code, a.name, what + ": alarm: " + a.message);
      }
      if (name == "boot") {
        clear_progress(ctx);
        throw coded_error(
            920, "link_error",
            what + ": the controller on " + link.name() + " restarted (" + line + ")");
      }
    }
    if (ctx.interrupted()) interrupted_stop(ctx, what);
    if (link.now_s() - last_change > stall_s) {
      clear_progress(ctx);
      throw coded_error(920, "link_error",
                        what + ": no event motion_complete from " + link.name() +
                            ", and the arm has not moved for " + fixed(stall_s, 3) + " s (state " +
                            (prev ? prev->state : std::string("unknown")) + ")");
    }
    link.pump(0.05);
  }
}

// ---- registration ---------------------------------------------------------------------------

ArmCommand add_arm_move_command(CLI::App& app) {
  return motion_command(app, MotionKind::Move);
}

ArmCommand add_arm_joints_command(CLI::App& app) {
  return motion_command(app, MotionKind::Joints);
}

ArmCommand add_arm_run_command(CLI::App& app) {
  return motion_command(app, MotionKind::Run);
}

ArmCommand add_arm_jog_command(CLI::App& app) {
  return jog_command(app);
}

ArmCommand add_arm_calibrate_command(CLI::App& app) {
  return simple_command(
      app, "calibrate",
      "Reset the encoders: the arm must stand still at the calibration posture (0, 90, -90) deg",
      [](const SimpleState&, ArmContext& ctx) {
        ctx.link.command("calibrate");
        return state_answer(
            ctx, "tendril.arm_calibrate/1",
            "calibrated: the encoders read the calibration posture (0, 90, -90) deg",
            ctx.link.status());
      });
}

ArmCommand add_arm_gripper_command(CLI::App& app) {
  return simple_command(app, "gripper", "Open or close the gripper",
                        [](const SimpleState& st, ArmContext& ctx) {
                          const std::string word(trim(st.word));
                          ctx.link.command("gripper " + word);
                          const ArmStatus s = ctx.link.status();
                          return state_answer(ctx, "tendril.arm_gripper/1", "gripper " + s.grip, s);
                        });
}

ArmCommand add_arm_stop_command(CLI::App& app) {
  return simple_command(app, "stop", "Controlled stop: decelerate along the path, clear the queue",
                        [](const SimpleState&, ArmContext& ctx) {
                          ctx.link.command("stop");
                          const ArmStatus s = wait_stopped(ctx);
                          return state_answer(ctx, "tendril.arm_stop/1",
                                              "stopped (" + s.state + ")", s);
                        });
}

ArmCommand add_arm_clear_command(CLI::App& app) {
  return simple_command(
      app, "clear", "Clear a latched alarm (the arm stays stopped)",
      [](const SimpleState&, ArmContext& ctx) {
        const ArmStatus was = ctx.link.status();
        ctx.link.command("clear");
        const ArmStatus s = ctx.link.status();
        return state_answer(
            ctx, "tendril.arm_clear/1",
            was.fault == "none" ? "no alarm was latched" : "alarm " + was.fault + " cleared", s);
      });
}

ArmCommand add_arm_estop_command(CLI::App& app) {
  return simple_command(
      app, "estop", "Emergency stop: outputs off at once, alarm 501 latched until 'tendril clear'",
      [](const SimpleState&, ArmContext& ctx) {
        ctx.link.command("estop");
        return state_answer(ctx, "tendril.arm_estop/1",
                            "emergency stop: outputs off, alarm emergency_stop latched "
                            "('tendril clear' releases it)",
                            ctx.link.status());
      });
}

}  // namespace tendril::cli
