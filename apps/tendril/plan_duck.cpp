// `tendril plan duck --arm lingxtend --from CONFIG --to CONFIG --bar UNDERSIDE,X_START,X_END
// [--clearance MM]`: lower the linkage before a bar across the rail, pass under it, rise after
// it (lingxtend_duck.hpp).
#include <cmath>

#include "error.hpp"
#include "lingxtend_input.hpp"
#include "numbers.hpp"
#include "plan_commands.hpp"
#include "plan_output.hpp"
#include "tendril/arms/lingxtend_duck.hpp"
#include "units.hpp"

namespace tendril::cli {

namespace {

namespace lx = tendril::lingxtend;

const char* phase_doing(lx::DuckPhase p) {
  return p == lx::DuckPhase::Lower  ? "while lowering"
         : p == lx::DuckPhase::Pass ? "while passing under the bar"
                                    : "while rising";
}

}  // namespace

Output run_plan_duck(const DuckPlanOptions& opt, const Arm& arm) {
  require_kind(arm, ArmKind::Lingxtend, "plan duck");
  check_plan_output_options(opt.plan);
  const lx::Model<double>& m = arm.lingxtend;
  if (opt.from.empty() || opt.to.empty() || opt.bar.empty())
    throw CliError::input(
        "plan duck needs --from CONFIG (the start), --to CONFIG (the goal, on "
        "the bar's other side) and --bar UNDERSIDE,X_START,X_END (mm)");
  const LxInputs start = lx_parse_config(unguard(opt.from), "--from");
  const LxInputs goal = lx_parse_config(unguard(opt.to), "--to");
  const std::vector<double> bar =
      parse_list(unguard(opt.bar), {"UNDERSIDE", "X_START", "X_END"}, "--bar");
  const double clearance = parse_number(opt.clearance, "--clearance");
  if (!(bar[1] <= bar[2]))
    throw CliError::input("--bar: X_START (" + num(bar[1]) + " mm) must not lie beyond X_END (" +
                          num(bar[2]) + " mm)");
  if (!(clearance >= 0))
    throw CliError::input("--clearance must not be negative (is " + num(clearance) + " mm)");
  require_within_limits(m, start, "the start configuration (--from)");
  require_within_limits(m, goal, "the goal configuration (--to)");

  const double mm = k_mm_per_m;
  const lx::DuckRequest<double> rq{
      start, goal, {bar[0] / mm, bar[1] / mm, bar[2] / mm}, clearance / mm};
  const LxLimits lim = lx::input_limits(m);
  const lx::DuckPlan<double> p = lx::plan_duck(m, rq, lim, k_plan_check_step_s);
  const lx::DuckTrajectory<double>& tr = p.trajectory;
  const double zone_lo = bar[1] - clearance, zone_hi = bar[2] + clearance;

  if (p.status != Status::Ok) {
    Json d = check_failure_details(p.check);
    d["ceiling_mm"] = json_number(p.ceiling_m * mm);
    d["lowest_top_mm"] = json_number(p.lowest_top_m * mm);
    d["phase"] = lx::duck_phase_name(p.phase);
    if (p.check.quantity == lx::Quantity::Clearance &&
        p.check.constraint == lx::Constraint::LinkageMargin)
      throw CliError::from_status(
          p.status,
          "the bar is too low: its underside at " + num(bar[0]) + " mm less the clearance of " +
              num(clearance) + " mm leaves " + fixed(p.ceiling_m * mm, 3) +
              " mm, but the arm cannot get lower than " + fixed(p.lowest_top_m * mm, 3) +
              " mm (C with the links at their " + num(m.min_link_elevation_rad * k_deg_per_rad) +
              " deg margin, the tool level or pitched down)",
          d);
    if (p.check.quantity == lx::Quantity::Clearance) {
      const lx::ArmOutline<double>& o = p.refused_outline;
      d["arm_x_mm"] = Json::array({json_number(o.x_min_m * mm), json_number(o.x_max_m * mm)});
      throw CliError::from_status(
          p.status,
          "at t = " + fixed(p.check.time_s, 3) + " s, " + phase_doing(p.phase) + ", the arm is " +
              fixed(p.check.value * mm, 3) + " mm high within the bar's zone [" + num(zone_lo) +
              ", " + num(zone_hi) + "] mm, above the ceiling of " + fixed(p.ceiling_m * mm, 3) +
              " mm (it spans x = [" + fixed(o.x_min_m * mm, 3) + ", " + fixed(o.x_max_m * mm, 3) +
              "] mm there); " + (p.phase == lx::DuckPhase::Rise ? "end" : "start") +
              " farther from the bar",
          d);
    }
    if (p.status == Status::InvalidArgument)
      throw CliError::from_status(p.status,
                                  "the pass under the bar cannot be planned (a value "
                                  "is not finite)");
    throw CliError::from_status(p.status,
                                std::string("the pass under the bar fails ") +
                                    phase_doing(p.phase) + ": " + check_failure(p.check),
                                d);
  }

  const std::size_t rows = write_plan_csv(
      opt.plan, m, tr, {"phase", "top_mm"}, [&](double t, const lx::Sample<double>& s) {
        return std::vector<double>{static_cast<double>(tr.phase_at(t)),
                                   lx::outline(m, s.q).top_m * mm};
      });

  Output out;
  Json& j = out.json = json_header("tendril.plan.duck/1", arm);
  j["from"] = lx_config_json(start);
  j["to"] = lx_config_json(goal);
  Json bj = Json::object();
  bj["underside_mm"] = json_number(bar[0]);
  bj["x_mm"] = Json::array({json_number(bar[1]), json_number(bar[2])});
  j["bar"] = bj;
  j["clearance_mm"] = json_number(clearance);
  j["zone_mm"] = Json::array({json_number(zone_lo), json_number(zone_hi)});
  j["ceiling_mm"] = json_number(p.ceiling_m * mm);
  j["lowest_top_mm"] = json_number(p.lowest_top_m * mm);
  j["duck_apex_mm"] = json_number(p.duck_apex_m * mm);
  j["ducked_from"] = lx_config_json(p.ducked_start);
  j["ducked_to"] = lx_config_json(p.ducked_goal);
  Json phases = Json::array();
  for (int i = 0; i < 3; ++i) {
    Json ph = Json::object();
    ph["name"] = lx::duck_phase_name(static_cast<lx::DuckPhase>(i));
    ph["start_s"] = json_number(tr.start_s[i]);
    ph["duration_s"] = json_number(tr.phase[i].duration);
    phases.push_back(ph);
  }
  j["phases"] = phases;
  j["duration_s"] = json_number(tr.duration());
  j["peaks"] = peaks_json(p.check, lim);
  j["check"] = check_json(p.check);
  j["csv"] = csv_json(opt.plan, rows);

  Text t;
  t.field("arm", arm.name + " (" + arm.origin + " model)");
  t.field("motion", "duck under a bar");
  t.field("from", lx_config_text(start));
  t.field("to", lx_config_text(goal));
  t.field("bar", "underside " + fixed(bar[0], 3) + " mm over x = [" + num(bar[1]) + ", " +
                     num(bar[2]) + "] mm, clearance " + num(clearance) + " mm");
  t.field("ceiling", fixed(p.ceiling_m * mm, 3) + " mm over x = [" + num(zone_lo) + ", " +
                         num(zone_hi) + "] mm (the arm can get down to " +
                         fixed(p.lowest_top_m * mm, 3) + " mm)");
  t.field("ducked", "C at " + fixed(p.duck_apex_m * mm, 3) + " mm; after lowering " +
                        lx_config_text(p.ducked_start));
  t.field("", "before rising " + lx_config_text(p.ducked_goal));
  t.numbers("phases lower pass rise",
            {tr.phase[0].duration, tr.phase[1].duration, tr.phase[2].duration}, 6, "s");
  t.field("duration", fixed(tr.duration(), 6) + " s");
  add_peaks_text(t, p.check, lim);
  t.field("check", std::to_string(p.check.samples) +
                       " samples 1 ms apart: within every limit, under the ceiling over the bar");
  if (rows > 0 && opt.plan.csv != "-")
    t.field("csv", opt.plan.csv + ": " + std::to_string(rows) + " rows at " +
                       num(opt.plan.rate_hz) + " Hz");
  out.text = opt.plan.csv == "-" ? std::string() : t.str();
  return out;
}

}  // namespace tendril::cli
