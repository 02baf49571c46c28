// `tendril plan rotate-about --arm lingxtend --from CONFIG --sweep DEG [--pitch-sweep DEG]`: the
// tool tip stays where the start configuration puts it while the heading (and the pitch) sweep
// (lingxtend_rotate_about.hpp).
#include <cmath>
#include <cstdio>

#include "error.hpp"
#include "lingxtend_input.hpp"
#include "numbers.hpp"
#include "plan_commands.hpp"
#include "plan_output.hpp"
#include "tendril/arms/lingxtend_rotate_about.hpp"
#include "units.hpp"

namespace tendril::cli {

namespace {

namespace lx = tendril::lingxtend;

double positive_or(const std::string& token, const std::string& what, double fallback) {
  if (token.empty()) return fallback;
  const double v = parse_number(token, what);
  if (!(v > 0)) throw CliError::input(what + " must be greater than 0 (is " + num(v) + ")");
  return v;
}

// What stops the sweep just beyond where it leaves the family.
std::string boundary_reason(const lx::Model<double>& m, const LxCheck& c) {
  const double mm = k_mm_per_m, dg = k_deg_per_rad;
  switch (c.constraint) {
    case lx::Constraint::RailStart:
      return "slider 1 would pass the start of the rail";
    case lx::Constraint::RailEnd:
      return "slider 2's carriage would pass the end of the rail (slider 2 at most " +
             num(c.max * mm) + " mm)";
    case lx::Constraint::SliderGap:
      return "the carriages would come closer than their minimum gap of " + num(c.min * mm) +
             " mm (C higher than the linkage lifts it)";
    case lx::Constraint::LinkageMargin:
      return "the links would be flatter than their margin of " + num(c.min * dg) +
             " deg (C lower than the linkage holds it)";
    case lx::Constraint::JointRange: {
      const double bound = std::fabs(c.value - c.min) < std::fabs(c.value - c.max) ? c.min : c.max;
      return lx_input_name(c.input) + " would pass its limit of " + num(bound * dg) + " deg";
    }
    case lx::Constraint::Reach:
      if (std::fabs(c.max - m.d2_m) < 1e-12)
        return "link d2 (" + num(m.d2_m * mm) +
               " mm) could not reach the elbow from C's line: the family turns back there, with "
               "link d2 across the rail (theta1 = +-90 deg)";
      return "C would have to be " + fixed(c.value * mm, 3) + " mm high, outside the " +
             fixed(c.min * mm, 3) + " to " + fixed(c.max * mm, 3) + " mm the links reach";
    case lx::Constraint::None:
      break;
  }
  return "a limit would be passed";
}

}  // namespace

Output run_plan_rotate_about(const RotatePlanOptions& opt, const Arm& arm) {
  require_kind(arm, ArmKind::Lingxtend, "plan rotate-about");
  check_plan_output_options(opt.plan);
  const lx::Model<double>& m = arm.lingxtend;
  if (opt.from.empty())
    throw CliError::input(
        "plan rotate-about needs --from S1,S2,T1,T2,T3,T4: the start "
        "configuration, whose tool tip stays put");
  if (opt.sweep.empty() && opt.pitch_sweep.empty())
    throw CliError::input(
        "plan rotate-about needs --sweep DEG (the heading's change) and/or "
        "--pitch-sweep DEG");
  const LxInputs start = lx_parse_config(unguard(opt.from), "--from");
  const double sweep =
      (opt.sweep.empty() ? 0.0 : parse_number(opt.sweep, "--sweep")) * k_rad_per_deg;
  const double pitch =
      (opt.pitch_sweep.empty() ? 0.0 : parse_number(opt.pitch_sweep, "--pitch-sweep")) *
      k_rad_per_deg;
  const motion::AxisLimits<double> al{
      positive_or(opt.speed, "--speed", m.motion.joint_speed_rad_s * k_deg_per_rad) * k_rad_per_deg,
      positive_or(opt.accel, "--accel", m.motion.joint_accel_rad_s2 * k_deg_per_rad) *
          k_rad_per_deg,
      positive_or(opt.jerk, "--jerk", m.motion.joint_jerk_rad_s3 * k_deg_per_rad) * k_rad_per_deg};
  require_within_limits(m, start, "the start configuration (--from)");
  const lx::RotateRequest<double> rq{start, sweep, pitch, al, al};
  const LxLimits lim = lx::input_limits(m);
  const lx::RotatePlan<double> p = lx::plan_rotate_about(m, rq, lim, k_plan_check_step_s);
  const lx::RotateTrajectory<double>& tr = p.trajectory;

  if (p.status != Status::Ok) {
    Json d = check_failure_details(p.check);
    d["from"] = lx_config_json(start);
    if (p.status == Status::InvalidArgument)
      throw CliError::from_status(p.status, "the sweep cannot be planned from " +
                                                lx_config_text(start) + " (a value is not finite)");
    if (p.check.quantity == lx::Quantity::Position) {
      d["leave_heading_deg"] = json_number(p.leave_heading_rad * k_deg_per_rad);
      d["leave_pitch_deg"] = json_number(p.leave_pitch_rad * k_deg_per_rad);
      d["inside_fraction"] = json_number(p.leave_fraction);
      const bool with_pitch = pitch != 0;
      throw CliError::from_status(
          p.status,
          "the sweep from heading " + fixed(tr.heading0_rad * k_deg_per_rad, 3) + " to " +
              fixed((tr.heading0_rad + sweep) * k_deg_per_rad, 3) + " deg" +
              (with_pitch ? " (pitch " + fixed(tr.pitch0_rad * k_deg_per_rad, 3) + " to " +
                                fixed((tr.pitch0_rad + pitch) * k_deg_per_rad, 3) + " deg)"
                          : std::string()) +
              " leaves the family at heading " + fixed(p.leave_heading_rad * k_deg_per_rad, 3) +
              " deg" +
              (with_pitch ? ", pitch " + fixed(p.leave_pitch_rad * k_deg_per_rad, 3) + " deg"
                          : std::string()) +
              ", " + fixed(100 * p.leave_fraction, 1) + "% of the way: beyond it " +
              boundary_reason(m, p.check),
          d);
    }
    throw CliError::from_status(p.status,
                                "the planned sweep fails its check: " + check_failure(p.check), d);
  }

  const lx::RotateSampler<double> traj{m, tr};
  double worst_mm = 0;
  const long n = static_cast<long>(std::ceil(tr.duration() / k_plan_check_step_s));
  for (long k = 0; k <= n; ++k) {
    const double t = std::min(k * k_plan_check_step_s, tr.duration());
    worst_mm =
        std::max(worst_mm, norm(lx::forward(m, traj.sample(t).q).p_m - tr.point_m) * k_mm_per_m);
  }
  const std::size_t rows =
      write_plan_csv(opt.plan, m, traj, {"heading_deg"}, [&](double t, const lx::Sample<double>&) {
        return std::vector<double>{tr.heading(t).v * k_deg_per_rad};
      });
  lx::Sample<double> end = traj.sample(tr.duration());
  lx::enforce_limits(m, end.q);  // within rounding of a bound: onto it, for the printout
  const double h0 = tr.heading0_rad * k_deg_per_rad, p0 = tr.pitch0_rad * k_deg_per_rad;

  Output out;
  Json& j = out.json = json_header("tendril.plan.rotate_about/1", arm);
  j["from"] = lx_config_json(start);
  j["point_mm"] = json_array(tr.point_m, k_mm_per_m);
  j["heading_deg"] = Json::array({json_number(h0), json_number(h0 + sweep * k_deg_per_rad)});
  j["pitch_deg"] = Json::array({json_number(p0), json_number(p0 + pitch * k_deg_per_rad)});
  j["roll_deg"] = json_number(tr.roll_rad * k_deg_per_rad);
  Json l = Json::object();
  l["speed_deg_s"] = json_number(al.v_max * k_deg_per_rad);
  l["accel_deg_s2"] = json_number(al.a_max * k_deg_per_rad);
  l["jerk_deg_s3"] = json_number(al.j_max * k_deg_per_rad);
  j["sweep_limits"] = l;
  j["speed_scale"] = json_number(p.speed_scale);
  j["limited_by"] = p.limiting_input > 0 ? Json(lx_input_name(p.limiting_input)) : Json(nullptr);
  j["duration_s"] = json_number(tr.duration());
  j["to"] = lx_config_json(end.q);
  j["max_tip_deviation_mm"] = json_number(worst_mm);
  j["tip_tolerance_mm"] = json_number(lx::drift_tolerance<double>() * k_mm_per_m);
  j["peaks"] = peaks_json(p.check, lim);
  j["check"] = check_json(p.check);
  j["csv"] = csv_json(opt.plan, rows);

  char dev[32];
  std::snprintf(dev, sizeof dev, "%.1e", worst_mm);
  Text t;
  t.field("arm", arm.name + " (" + arm.origin + " model)");
  t.field("motion", "rotate about the tool tip");
  t.field("from", lx_config_text(start));
  t.numbers("fixed point x y z", values(tr.point_m, k_mm_per_m), 3, "mm");
  t.numbers("heading from to", {h0, h0 + sweep * k_deg_per_rad}, 3, "deg");
  t.numbers("pitch from to", {p0, p0 + pitch * k_deg_per_rad}, 3, "deg");
  t.field("sweep limits",
          fixed(al.v_max * k_deg_per_rad, 1) + " deg/s, " + fixed(al.a_max * k_deg_per_rad, 1) +
              " deg/s^2, " + fixed(al.j_max * k_deg_per_rad, 1) + " deg/s^3" +
              (p.limiting_input > 0 ? "; time-scaled by " + fixed(p.speed_scale, 3) + " to keep " +
                                          lx_input_name(p.limiting_input) + " within its limits"
                                    : std::string("; used as given")));
  t.field("duration", fixed(tr.duration(), 6) + " s");
  t.field("to", lx_config_text(end.q));
  char tol[32];
  std::snprintf(tol, sizeof tol, "%.3g", lx::drift_tolerance<double>() * k_mm_per_m);
  t.field("tool tip held",
          "within " + std::string(dev) + " mm at every 1 ms sample (tolerance " + tol + " mm)");
  add_peaks_text(t, p.check, lim);
  t.field("check", std::to_string(p.check.samples) + " samples 1 ms apart: within every limit");
  if (rows > 0 && opt.plan.csv != "-")
    t.field("csv", opt.plan.csv + ": " + std::to_string(rows) + " rows at " +
                       num(opt.plan.rate_hz) + " Hz");
  out.text = opt.plan.csv == "-" ? std::string() : t.str();
  return out;
}

}  // namespace tendril::cli
