// `tendril ik X Y Z`: inverse kinematics for an endpoint target in millimetres.
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "command.hpp"
#include "error.hpp"
#include "joint_input.hpp"
#include "lingxtend_commands.hpp"
#include "numbers.hpp"
#include "posture.hpp"
#include "tendril/arms/worm3dof.hpp"
#include "units.hpp"

namespace tendril::cli {

namespace {

using worm3dof::Elbow;
using worm3dof::IkResult;
using worm3dof::Reach;

struct IkState {
  CommonOptions common;
  std::vector<std::string> target;
  std::string elbow = "down";
  bool no_back = false;
  bool all = false;
  LingxtendIkOptions lx;
  std::vector<CLI::Option*> worm_only;  // --elbow, --no-back, --all
  std::vector<CLI::Option*> lx_only;    // --pitch ... --reference
};

// Options of one arm given for the other: one clear error.
void reject_options(const std::vector<CLI::Option*>& opts, const std::string& arm) {
  for (const CLI::Option* o : opts)
    if (o->count() > 0)
      throw CliError::input("ik " + o->get_name() + " applies to --arm " + arm + " only");
}

const char* reach_name(Reach r) {
  return r == Reach::Front ? "front" : "back";
}
const char* elbow_name(Elbow e) {
  return e == Elbow::Down ? "down" : "up";
}

std::string target_text(const Vec3<double>& p_mm) {
  return "(" + num(p_mm[0]) + ", " + num(p_mm[1]) + ", " + num(p_mm[2]) + ") mm";
}

// How far a failed candidate is from success; the smallest is the most useful diagnostic.
double miss(const IkResult<double>& r) {
  if (r.status != Status::JointLimit) return std::numeric_limits<double>::infinity();
  const worm3dof::LimitViolation<double>& v = r.limit;
  return v.value_rad < v.min_rad ? v.min_rad - v.value_rad : v.value_rad - v.max_rad;
}

[[noreturn]] void fail(const IkResult<double>& r, const Vec3<double>& p_mm, bool no_back) {
  Json d = Json::object();
  d["target_mm"] = json_array(p_mm);
  d["reach"] = reach_name(r.reach);
  d["elbow"] = elbow_name(r.elbow);
  const std::string candidate =
      std::string(reach_name(r.reach)) + " reach, elbow " + elbow_name(r.elbow);
  const std::string back_note = no_back ? "; the back reach was not tried (--no-back)" : "";
  switch (r.status) {
    case Status::OutOfReach:
      d["wrist_distance_mm"] = json_number(r.wrist_distance_m * k_mm_per_m);
      d["reach_min_mm"] = json_number(r.reach_min_m * k_mm_per_m);
      d["reach_max_mm"] = json_number(r.reach_max_m * k_mm_per_m);
      throw CliError::from_status(
          Status::OutOfReach,
          "target " + target_text(p_mm) + " is out of reach: the wrist would be " +
              (std::isfinite(r.wrist_distance_m) ? fixed(r.wrist_distance_m * k_mm_per_m, 3) + " mm"
                                                 : std::string("too far to compute")) +
              " from the shoulder, but the upper arm and forearm reach only " +
              fixed(r.reach_min_m * k_mm_per_m, 3) + " to " + fixed(r.reach_max_m * k_mm_per_m, 3) +
              " mm (" + candidate + ")" + back_note,
          d);
    case Status::JointLimit: {
      Json l = limit_details(r.limit);
      for (auto it = l.begin(); it != l.end(); ++it) d[it.key()] = it.value();
      throw CliError::from_status(Status::JointLimit,
                                  "target " + target_text(p_mm) + " is reachable only with " +
                                      limit_message(r.limit, ", outside") +
                                      " (closest: " + candidate + ")" + back_note,
                                  d);
    }
    default:
      throw CliError::from_status(r.status, "no solution for target " + target_text(p_mm), d);
  }
}

Json solution_json(const worm3dof::Model<double>& m, const IkResult<double>& r,
                   const Vec3<double>& p_mm) {
  const worm3dof::Endpoint<double> e = worm3dof::forward(m, r.q);
  const Vec3<double> fk_mm = k_mm_per_m * e.p_m;
  Json s = Json::object();
  s["theta_deg"] = json_array(r.q, k_deg_per_rad);
  s["reach"] = reach_name(r.reach);
  s["elbow"] = elbow_name(r.elbow);
  add_drive_json(s, drive_state(m, r.q));
  Json fk = Json::object();
  fk["x_mm"] = json_number(fk_mm[0]);
  fk["y_mm"] = json_number(fk_mm[1]);
  fk["z_mm"] = json_number(fk_mm[2]);
  fk["theta_end_deg"] = json_number(e.theta_end_rad * k_deg_per_rad);
  s["fk"] = fk;
  s["residual_mm"] = json_number(norm(fk_mm - p_mm));
  return s;
}

void solution_text(Text& t, const worm3dof::Model<double>& m, const IkResult<double>& r,
                   const Vec3<double>& p_mm, const std::string& title) {
  const worm3dof::Endpoint<double> e = worm3dof::forward(m, r.q);
  const Vec3<double> fk_mm = k_mm_per_m * e.p_m;
  char residual[32];
  std::snprintf(residual, sizeof residual, "%.1e", norm(fk_mm - p_mm));
  t.field(title, std::string(reach_name(r.reach)) + " reach, elbow " + elbow_name(r.elbow));
  t.numbers("  joints theta1..theta4", values(r.q, k_deg_per_rad), 3, "deg");
  add_drive_text(t, drive_state(m, r.q), "  ");
  t.numbers("  FK check x y z", values(fk_mm), 3, "mm");
  t.field("  FK residual", std::string(residual) + " mm");
}

Output run_ik(const IkState& st, const Arm& arm) {
  if (arm.kind == ArmKind::Lingxtend) {
    reject_options(st.worm_only, "worm3dof");
    return run_lingxtend_ik(st.target, st.lx, arm);
  }
  reject_options(st.lx_only, "lingxtend");
  const worm3dof::Model<double>& m = arm.model;
  if (st.target.size() != 3)
    throw CliError::input("ik takes a target X Y Z in mm, got " + std::to_string(st.target.size()) +
                          " value" + (st.target.size() == 1 ? "" : "s"));
  const std::vector<double> v = parse_numbers(st.target, {"X", "Y", "Z"});
  const Vec3<double> p_mm{{v[0], v[1], v[2]}};
  const std::string elbow = unguard(st.elbow);
  if (elbow != "down" && elbow != "up")
    throw CliError::input("--elbow must be 'down' or 'up', got '" + elbow + "'");

  worm3dof::IkOptions<double> opt = worm3dof::default_ik_options<double>();
  opt.elbow = elbow == "up" ? Elbow::Up : Elbow::Down;
  opt.allow_back = !st.no_back;
  const Vec3<double> p_m = k_m_per_mm * p_mm;

  std::vector<IkResult<double>> solutions;
  if (st.all) {
    IkResult<double> found[4];
    const usize n = worm3dof::inverse_all(m, p_m, found);
    solutions.assign(found, found + n);
    if (n == 0) {
      // No candidate is within limits: report the closest of both elbows (back included).
      opt.allow_back = true;
      opt.elbow = Elbow::Down;
      const IkResult<double> down = worm3dof::inverse(m, p_m, opt);
      opt.elbow = Elbow::Up;
      const IkResult<double> up = worm3dof::inverse(m, p_m, opt);
      fail(miss(up) < miss(down) ? up : down, p_mm, false);
    }
  } else {
    const IkResult<double> r = worm3dof::inverse(m, p_m, opt);
    if (r.status != Status::Ok) fail(r, p_mm, st.no_back);
    solutions.push_back(r);
  }

  Output out;
  Json& j = out.json = json_header("tendril.ik/1", arm);
  j["target_mm"] = json_array(p_mm);
  Json o = Json::object();
  o["elbow"] = st.all ? "any" : elbow;
  o["allow_back"] = st.all || !st.no_back;
  o["all"] = st.all;
  j["options"] = o;
  Json list = Json::array();
  for (const IkResult<double>& r : solutions) list.push_back(solution_json(m, r, p_mm));
  j["solutions"] = list;

  Text t;
  t.field("arm", arm.name + " (" + arm.origin + " model)");
  t.numbers("target x y z", values(p_mm), 3, "mm");
  for (std::size_t i = 0; i < solutions.size(); ++i) {
    const std::string title = solutions.size() == 1 ? std::string("solution")
                                                    : "solution " + std::to_string(i + 1) + " of " +
                                                          std::to_string(solutions.size());
    solution_text(t, m, solutions[i], p_mm, title);
  }
  out.text = t.str();
  return out;
}

}  // namespace

Command add_ik_command(CLI::App& app) {
  auto st = std::make_shared<IkState>();
  CLI::App* cmd = app.add_subcommand(
      "ik",
      "Inverse kinematics: joint angles that put the endpoint at X Y Z in millimetres (lingxtend: "
      "the solution family of the tool tip at a pitch and roll, and the member a policy chooses)");
  cmd->add_option("target", st->target, "X Y Z: endpoint target in mm, base frame")
      ->type_name("MM");
  CLI::Option* elbow =
      cmd->add_option("--elbow", st->elbow, "Elbow branch: down (theta3 < 0) or up")
          ->type_name("down|up")
          ->capture_default_str();
  CLI::Option* no_back = cmd->add_flag(
      "--no-back", st->no_back,
      "Do not try the back reach (leaning over the base) when the front one is out of limits");
  CLI::Option* all = cmd->add_flag("--all", st->all, "List every solution within the joint ranges")
                         ->excludes(elbow)
                         ->excludes(no_back);
  st->worm_only = {elbow, no_back, all};
  LingxtendIkOptions& lx = st->lx;
  st->lx_only = {
      cmd->add_option("--pitch", lx.pitch, "lingxtend: pitch of the tool axis (theta3) in deg")
          ->type_name("DEG")
          ->capture_default_str(),
      cmd->add_option("--roll", lx.roll, "lingxtend: roll about the tool axis (theta4) in deg")
          ->type_name("DEG")
          ->capture_default_str(),
      cmd->add_option("--heading", lx.heading,
                      "lingxtend: also fix the heading theta1 + theta2 (a full pose: at most two "
                      "configurations)")
          ->type_name("DEG"),
      cmd->add_option("--policy", lx.policy,
                      "lingxtend: which member to choose: nearest (to --from), least-slider-travel "
                      "(from --from), most-clearance, preferred (--prefer-s1); default nearest "
                      "with --from, preferred with --prefer-s1, else most-clearance")
          ->type_name("POLICY"),
      cmd->add_option("--from", lx.from,
                      "lingxtend: the current configuration S1,S2,T1,T2,T3,T4 (mm, deg)")
          ->type_name("CONFIG"),
      cmd->add_option("--prefer-s1", lx.prefer_s1, "lingxtend: preferred slider 1 position in mm")
          ->type_name("MM"),
      cmd->add_flag("--reference", lx.reference,
                    "lingxtend: also run the paper's sweep of slider 1 (0 to 800 mm, 1 mm) and "
                    "check its solutions against the family")};
  add_common_options(*cmd, st->common);
  return Command{cmd, std::shared_ptr<CommonOptions>(st, &st->common),
                 [st](const Arm& arm) { return run_ik(*st, arm); }};
}

}  // namespace tendril::cli
