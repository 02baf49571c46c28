// `tendril ik --arm lingxtend X Y Z [--pitch] [--roll] [--heading] [--policy] [--from]
// [--prefer-s1] [--reference]`: the whole solution family of a tool-tip target (intervals of
// slider 1, lingxtend_ik.hpp), the member a policy chooses (lingxtend_ik_choose.hpp), the members
// of a full pose when a heading is given, and optionally the paper's 1 mm sweep as a cross-check.
#include <cmath>
#include <cstdio>
#include <memory>

#include "error.hpp"
#include "lingxtend_commands.hpp"
#include "lingxtend_input.hpp"
#include "numbers.hpp"
#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_ik.hpp"
#include "tendril/arms/lingxtend_ik_choose.hpp"
#include "tendril/arms/lingxtend_ik_sweep.hpp"
#include "tendril/arms/lingxtend_rotate_about.hpp"
#include "units.hpp"

namespace tendril::cli {

namespace {

namespace lx = tendril::lingxtend;
using Family = lx::IkFamily<double>;

// Capacity of the sweep's output: every grid point on both branches.
constexpr usize k_sweep_capacity = 2 * 801;
struct SweepBuffer {
  lx::SweepSolution<double> s[k_sweep_capacity];
};

std::string target_text(const lx::Target<double>& t) {
  return "target (" + num(t.p_m[0] * k_mm_per_m) + ", " + num(t.p_m[1] * k_mm_per_m) + ", " +
         num(t.p_m[2] * k_mm_per_m) + ") mm at pitch " + num(t.pitch_rad * k_deg_per_rad) +
         " deg, roll " + num(t.roll_rad * k_deg_per_rad) + " deg";
}

Json target_details(const lx::Target<double>& t) {
  Json d = Json::object();
  d["target_mm"] = json_array(t.p_m, k_mm_per_m);
  d["pitch_deg"] = json_number(t.pitch_rad * k_deg_per_rad);
  d["roll_deg"] = json_number(t.roll_rad * k_deg_per_rad);
  return d;
}

// Why the family is empty, as one sentence.
std::string family_failure(const lx::Model<double>& m, const Family& f,
                           const lx::Target<double>& t) {
  const lx::LimitViolation<double>& v = f.limit;
  const std::string tt = target_text(t);
  const double mm = k_mm_per_m, dg = k_deg_per_rad;
  const double zc = t.p_m[2] - m.d4_m * std::sin(t.pitch_rad);
  const lx::Range<double> apex = lx::apex_height_range(m);
  const double base = m.pivot_height_m + m.apex_height_m;
  switch (v.constraint) {
    case lx::Constraint::Reach:
      if (zc < base - 1e-9 || zc > base + m.link_m + 1e-9)
        return tt + " is out of reach: C would have to be " + fixed(zc * mm, 3) +
               " mm high, but the links hold it between " + fixed(base * mm, 3) + " and " +
               fixed((base + m.link_m) * mm, 3) + " mm";
      return tt + " is out of reach: the tool tip is " + fixed(v.value * mm, 3) +
             " mm across the rail from C's line (y = " + num(m.apex_lateral_m * mm) +
             " mm), but the serial part reaches only " + fixed(v.max * mm, 3) + " mm at this pitch";
    case lx::Constraint::SliderGap:
      return tt + " needs C at " + fixed(zc * mm, 3) +
             " mm, higher than the linkage lifts it: the carriages would be " +
             fixed(v.value * mm, 3) + " mm apart, closer than their minimum gap of " +
             num(v.min * mm) + " mm (C reaches at most " + fixed(apex.max * mm, 3) + " mm)";
    case lx::Constraint::LinkageMargin:
      return tt + " needs C at " + fixed(zc * mm, 3) + " mm: the links would be " +
             fixed(v.value * dg, 3) + " deg above the rail, flatter than their margin of " +
             num(v.min * dg) + " deg (C at least " + fixed(apex.min * mm, 3) + " mm)";
    case lx::Constraint::RailStart:
      return tt + " is reachable only with slider 1 at " + fixed(v.value * mm, 3) +
             " mm, before the start of the rail (at this split slider 1 travels [" +
             num(v.min * mm) + ", " + fixed(v.max * mm, 3) + "] mm)";
    case lx::Constraint::RailEnd:
      return tt + " is reachable only with slider 2 at " + fixed(v.value * mm, 3) +
             " mm, its carriage past the end of the rail (at this split slider 2 travels [" +
             fixed(v.min * mm, 3) + ", " + fixed(v.max * mm, 3) + "] mm)";
    case lx::Constraint::JointRange:
      if (v.input >= 5)
        return tt + ": " + (v.input == 5 ? "the pitch" : "the roll") + " " + num(v.value * dg) +
               " deg is outside the range of " + lx_input_name(v.input) + ", [" + num(v.min * dg) +
               ", " + num(v.max * dg) + "] deg";
      return tt + " is reachable only with " + lx_input_name(v.input) + " = " +
             fixed(v.value * dg, 3) + " deg, outside its range [" + num(v.min * dg) + ", " +
             num(v.max * dg) + "] deg (on the elbow branch that came closest)";
    default:
      return tt + " has no solution";
  }
}

[[noreturn]] void fail_family(const lx::Model<double>& m, const Family& f,
                              const lx::Target<double>& t) {
  Json d = target_details(t);
  const Json l = lx_limit_details(f.limit);
  for (auto it = l.begin(); it != l.end(); ++it) d[it.key()] = it.value();
  throw CliError::from_status(f.status, family_failure(m, f, t), d);
}

lx::Policy parse_policy(const std::string& s) {
  if (s == "nearest") return lx::Policy::Nearest;
  if (s == "least-slider-travel" || s == "least_slider_travel")
    return lx::Policy::LeastSliderTravel;
  if (s == "most-clearance" || s == "most_clearance") return lx::Policy::MostClearance;
  if (s == "preferred") return lx::Policy::Preferred;
  throw CliError::input(
      "--policy must be nearest, least-slider-travel, most-clearance or "
      "preferred, got '" +
      s + "'");
}

Json member_json(const lx::Model<double>& m, const LxInputs& q) {
  Json j = lx_config_json(q);
  j["heading_deg"] = json_number(lx::forward(m, q).heading_rad * k_deg_per_rad);
  return j;
}

std::string member_text(const lx::Model<double>& m, const LxInputs& q) {
  const std::vector<double> v = lx_user_values(q);
  return "s " + fixed(v[0], 3) + " " + fixed(v[1], 3) + " mm, theta " + fixed(v[2], 3) + " " +
         fixed(v[3], 3) + " " + fixed(v[4], 3) + " " + fixed(v[5], 3) + " deg, heading " +
         fixed(lx::forward(m, q).heading_rad * k_deg_per_rad, 3) + " deg";
}

bool in_family(const Family& f, double s1, lx::Elbow e, double tol) {
  for (usize i = 0; i < f.count; ++i)
    if (f.interval[i].elbow == e && s1 >= f.interval[i].s1_min_m - tol &&
        s1 <= f.interval[i].s1_max_m + tol)
      return true;
  return false;
}

// The members of the target at a heading, or the reason there is none (a full pose: one
// candidate per sign of cos(theta1)).
std::vector<LxInputs> heading_members(const lx::Model<double>& m, const Family& f,
                                      const lx::Target<double>& t, double heading_rad) {
  LxInputs out[2];
  const usize n = lx::members_at_heading(m, f, heading_rad, out);
  if (n > 0) return std::vector<LxInputs>(out, out + n);
  // Why not: the candidate that came closest (a limit before geometry).
  lx::LimitViolation<double> why = lx::no_violation<double>();
  Status st = Status::OutOfReach;
  for (double sign : {1.0, -1.0}) {
    const lx::detail::PoseJets<double> j = lx::detail::pose_jets(
        m, t.p_m, constant(heading_rad), constant(t.pitch_rad), t.roll_rad, sign);
    if (j.status != Status::Ok) {
      if (!why.violated) why = j.limit;
      continue;
    }
    LxInputs q{};
    for (int i = 0; i < 6; ++i) q[i] = j.q[i].v;
    const lx::LimitViolation<double> v = lx::enforce_limits(m, q);
    if (v.violated && st != Status::JointLimit) {
      why = v;
      st = Status::JointLimit;
    }
  }
  Json d = target_details(t);
  d["heading_deg"] = json_number(heading_rad * k_deg_per_rad);
  const Json l = lx_limit_details(why);
  for (auto it = l.begin(); it != l.end(); ++it) d[it.key()] = it.value();
  const std::string head = target_text(t) + " has no configuration with heading " +
                           num(heading_rad * k_deg_per_rad) + " deg: ";
  if (st == Status::JointLimit)
    throw CliError::from_status(st, head + "the closest needs " + lx_limit_message(why), d);
  throw CliError::from_status(st,
                              head + "the elbow would be " + fixed(why.value * k_mm_per_m, 3) +
                                  " mm across the rail from C's line, farther than link d2 (" +
                                  num(m.d2_m * k_mm_per_m) + " mm) reaches",
                              d);
}

}  // namespace

Output run_lingxtend_ik(const std::vector<std::string>& target, const LingxtendIkOptions& opt,
                        const Arm& arm) {
  const lx::Model<double>& m = arm.lingxtend;
  if (target.size() != 3)
    throw CliError::input("ik takes a target X Y Z in mm, got " + std::to_string(target.size()) +
                          " value" + (target.size() == 1 ? "" : "s"));
  const std::vector<double> p = parse_numbers(target, {"X", "Y", "Z"});
  const double pitch = parse_number(opt.pitch, "--pitch") * k_rad_per_deg;
  const double roll = parse_number(opt.roll, "--roll") * k_rad_per_deg;
  const bool have_heading = !opt.heading.empty();
  const double heading = have_heading ? parse_number(opt.heading, "--heading") * k_rad_per_deg : 0;
  const bool have_from = !opt.from.empty(), have_pref = !opt.prefer_s1.empty();
  const LxInputs current = have_from ? lx_parse_config(unguard(opt.from), "--from") : LxInputs{};
  const double prefer = have_pref ? parse_number(opt.prefer_s1, "--prefer-s1") * k_m_per_mm : 0;
  const lx::Policy policy = !opt.policy.empty() ? parse_policy(unguard(opt.policy))
                            : have_from         ? lx::Policy::Nearest
                            : have_pref         ? lx::Policy::Preferred
                                                : lx::Policy::MostClearance;
  if ((policy == lx::Policy::Nearest || policy == lx::Policy::LeastSliderTravel) && !have_from)
    throw CliError::input(std::string("--policy ") + lx::policy_name(policy) +
                          " needs --from S1,S2,T1,T2,T3,T4 (the current configuration)");
  if (policy == lx::Policy::Preferred && !have_pref)
    throw CliError::input("--policy preferred needs --prefer-s1 MM");
  if (policy != lx::Policy::Preferred && have_pref)
    throw CliError::input(std::string("--prefer-s1 is used only by --policy preferred, not ") +
                          lx::policy_name(policy));

  const lx::Target<double> t{
      {{p[0] * k_m_per_mm, p[1] * k_m_per_mm, p[2] * k_m_per_mm}}, pitch, roll};
  const Family f = lx::solve(m, t);
  if (f.status != Status::Ok) fail_family(m, f, t);
  const lx::ChooseOptions<double> copt{policy, current, prefer};

  // The chosen member: of the family, or of the members at the heading.
  std::vector<LxInputs> members;
  LxInputs chosen{};
  lx::Elbow chosen_elbow = lx::Elbow::Positive;
  double cost = 0;
  usize chosen_interval = 0;
  if (have_heading) {
    members = heading_members(m, f, t, heading);
    const lx::detail::PolicyCost<double> c{m, f, copt};
    for (std::size_t i = 0; i < members.size(); ++i) {
      const lx::Elbow e = lx::detail::elbow_of(members[i]);
      const double ci = c(members[i][0], e);
      if (i == 0 || ci < cost) {
        cost = ci;
        chosen = members[i];
        chosen_elbow = e;
      }
    }
    for (usize i = 0; i < f.count; ++i)
      if (f.interval[i].elbow == chosen_elbow && chosen[0] >= f.interval[i].s1_min_m - 1e-9 &&
          chosen[0] <= f.interval[i].s1_max_m + 1e-9)
        chosen_interval = i;
  } else {
    const lx::Choice<double> c = lx::choose(m, f, copt);
    if (c.status != Status::Ok)
      throw CliError::from_status(c.status, "no member of the family of " + target_text(t) +
                                                " could be chosen: " + lx_limit_message(c.limit));
    chosen = c.q;
    chosen_elbow = c.elbow;
    cost = c.cost;
    chosen_interval = c.interval;
  }
  const lx::Endpoint<double> e = lx::forward(m, chosen);
  const double residual_mm = norm(e.p_m - t.p_m) * k_mm_per_m;

  Output out;
  Json& j = out.json = json_header("tendril.ik.lingxtend/1", arm);
  j["target_mm"] = json_array(t.p_m, k_mm_per_m);
  j["pitch_deg"] = json_number(pitch * k_deg_per_rad);
  j["roll_deg"] = json_number(roll * k_deg_per_rad);
  j["heading_deg"] = have_heading ? Json(json_number(heading * k_deg_per_rad)) : Json(nullptr);
  Json o = Json::object();
  o["policy"] = lx::policy_name(policy);
  o["from"] = have_from ? lx_config_json(current) : Json(nullptr);
  o["prefer_s1_mm"] = have_pref ? Json(json_number(prefer * k_mm_per_m)) : Json(nullptr);
  o["reference"] = opt.reference;
  j["options"] = o;
  Json fam = Json::object();
  fam["apex_z_mm"] = json_number(f.apex_z_m * k_mm_per_m);
  fam["span_mm"] = json_number(f.span_m * k_mm_per_m);
  fam["gap_mm"] = json_number((f.span_m - m.slider_length_m) * k_mm_per_m);
  Json ivs = Json::array();

  Text tx;
  tx.field("arm", arm.name + " (" + arm.origin + " model)");
  tx.numbers("target x y z", {p[0], p[1], p[2]}, 3, "mm");
  tx.numbers("pitch roll", {pitch * k_deg_per_rad, roll * k_deg_per_rad}, 3, "deg");
  tx.field("every solution has", "C at " + fixed(f.apex_z_m * k_mm_per_m, 3) + " mm, s2 = s1 + " +
                                     fixed(f.span_m * k_mm_per_m, 3) + " mm (gap " +
                                     fixed((f.span_m - m.slider_length_m) * k_mm_per_m, 3) +
                                     " mm)");
  tx.field("solution family",
           std::to_string(f.count) + " interval" + (f.count == 1 ? "" : "s") + " of slider 1");
  for (usize i = 0; i < f.count; ++i) {
    const lx::SliderInterval<double>& iv = f.interval[i];
    const LxInputs a = lx::member(m, f, iv.s1_min_m, iv.elbow).q;
    const LxInputs b = lx::member(m, f, iv.s1_max_m, iv.elbow).q;
    Json ij = Json::object();
    ij["s1_min_mm"] = json_number(iv.s1_min_m * k_mm_per_m);
    ij["s1_max_mm"] = json_number(iv.s1_max_m * k_mm_per_m);
    ij["elbow"] = lx::elbow_name(iv.elbow);
    ij["at_min"] = member_json(m, a);
    ij["at_max"] = member_json(m, b);
    ivs.push_back(ij);
    tx.field("  interval " + std::to_string(i + 1), "s1 in [" + fixed(iv.s1_min_m * k_mm_per_m, 3) +
                                                        ", " + fixed(iv.s1_max_m * k_mm_per_m, 3) +
                                                        "] mm, elbow " + lx::elbow_name(iv.elbow));
    tx.field("    at s1 min", member_text(m, a));
    tx.field("    at s1 max", member_text(m, b));
  }
  fam["intervals"] = ivs;
  j["family"] = fam;
  if (have_heading) {
    Json mj = Json::array();
    tx.field("at heading " + fixed(heading * k_deg_per_rad, 3) + " deg",
             std::to_string(members.size()) + " configuration" + (members.size() == 1 ? "" : "s"));
    for (std::size_t i = 0; i < members.size(); ++i) {
      mj.push_back(member_json(m, members[i]));
      tx.field("  member " + std::to_string(i + 1), member_text(m, members[i]));
    }
    j["members"] = mj;
  }
  Json c = member_json(m, chosen);
  c["interval"] = chosen_interval + 1;
  c["elbow"] = lx::elbow_name(chosen_elbow);
  c["cost"] = json_number(cost);
  c["tip_mm"] = json_array(e.p_m, k_mm_per_m);
  c["residual_mm"] = json_number(residual_mm);
  j["chosen"] = c;
  char residual[32];
  std::snprintf(residual, sizeof residual, "%.1e", residual_mm);
  const std::vector<double> v = lx_user_values(chosen);
  tx.field(std::string("chosen (") + lx::policy_name(policy) + ")",
           "interval " + std::to_string(chosen_interval + 1) + ", elbow " +
               lx::elbow_name(chosen_elbow) + ", cost " + num(cost) +
               (policy == lx::Policy::MostClearance ? " (minus the clearance, m)" : " m"));
  tx.numbers("  sliders s1 s2", {v[0], v[1]}, 3, "mm");
  tx.numbers("  joints theta1..theta4", {v[2], v[3], v[4], v[5]}, 3, "deg");
  tx.numbers("  heading", {e.heading_rad * k_deg_per_rad}, 3, "deg");
  tx.numbers("  FK check x y z", values(e.p_m, k_mm_per_m), 3, "mm");
  tx.field("  FK residual", std::string(residual) + " mm");

  if (opt.reference) {
    auto buf = std::make_unique<SweepBuffer>();
    const lx::SweepResult r = lx::sweep(m, t, buf->s);
    std::size_t outside = 0;
    for (usize i = 0; i < r.count; ++i)
      if (!in_family(f, buf->s[i].q[0], buf->s[i].elbow, 1e-9)) ++outside;
    const lx::SweepOptions<double> so = lx::paper_sweep<double>();
    Json rj = Json::object();
    rj["grid_points"] = so.steps;
    rj["step_mm"] = json_number(so.step_m * k_mm_per_m);
    rj["found"] = r.found;
    rj["outside_intervals"] = outside;
    rj["all_inside"] = outside == 0;
    j["reference"] = rj;
    tx.field("reference sweep",
             std::to_string(r.found) + " solutions on the paper's " + std::to_string(so.steps) +
                 " points of slider 1 (" + num(so.from_m * k_mm_per_m) + " to " +
                 num((so.from_m + so.step_m * (so.steps - 1)) * k_mm_per_m) + " mm, " +
                 num(so.step_m * k_mm_per_m) + " mm apart, both branches); " +
                 (outside == 0 ? std::string("all inside the intervals")
                               : std::to_string(outside) + " OUTSIDE the intervals"));
  }
  out.text = tx.str();
  return out;
}

}  // namespace tendril::cli
