// `tendril plan hold-pose --arm lingxtend --from CONFIG (--base-speed MM_S [--for S] |
// --base-move MM [--base-limits V,A,J]) [--until-limit]`: the sliders run against the mobile
// base so that the tool keeps its pose in the world, as long as the rail and the sliders' limits
// allow (lingxtend_hold_pose.hpp).
#include <cmath>
#include <cstdio>

#include "error.hpp"
#include "lingxtend_input.hpp"
#include "numbers.hpp"
#include "plan_commands.hpp"
#include "plan_output.hpp"
#include "tendril/arms/lingxtend_hold_pose.hpp"
#include "units.hpp"

namespace tendril::cli {

namespace {

namespace lx = tendril::lingxtend;

// What ends the hold, as the end of a sentence.
std::string ending_reason(const LxCheck& c) {
  const double mm = k_mm_per_m;
  switch (c.quantity) {
    case lx::Quantity::Position:
      if (c.constraint == lx::Constraint::RailStart)
        return "slider 1 reaches the start of the rail";
      if (c.constraint == lx::Constraint::RailEnd)
        return "slider 2 reaches " + num(c.max * mm) +
               " mm, where its carriage meets the end of "
               "the rail";
      break;
    case lx::Quantity::Velocity:
      return "the base moves faster than " + lx_input_name(c.input) + " can follow (" +
             num(c.max * mm) + " mm/s)";
    case lx::Quantity::Acceleration:
      return "the base accelerates faster than " + lx_input_name(c.input) + " can follow (" +
             num(c.max * mm) + " mm/s^2)";
    default:
      break;
  }
  return check_failure(c);
}

}  // namespace

Output run_plan_hold_pose(const HoldPlanOptions& opt, const Arm& arm) {
  require_kind(arm, ArmKind::Lingxtend, "plan hold-pose");
  check_plan_output_options(opt.plan);
  const lx::Model<double>& m = arm.lingxtend;
  const double mm = k_mm_per_m;
  if (opt.from.empty())
    throw CliError::input(
        "plan hold-pose needs --from S1,S2,T1,T2,T3,T4: the configuration when "
        "the base starts moving");
  const bool speed = !opt.base_speed.empty(), move = !opt.base_move.empty();
  if (speed == move)
    throw CliError::input(
        "plan hold-pose needs the base's motion: either --base-speed MM_S (a "
        "constant velocity) or --base-move MM (an S-curve move), not " +
        std::string(speed ? "both" : "neither"));
  if (!opt.for_s.empty() && !speed)
    throw CliError::input("--for applies to --base-speed only (a move lasts what its limits say)");
  if (!opt.base_limits.empty() && !move)
    throw CliError::input("--base-limits applies to --base-move only");
  const LxInputs start = lx_parse_config(unguard(opt.from), "--from");

  lx::BaseMotion<double> base{};
  bool until = opt.until_limit;
  double v_mm_s = 0, for_s = 0, dist_mm = 0;
  std::vector<double> bl = {m.motion.slider_speed_m_s * mm, m.motion.slider_accel_m_s2 * mm,
                            m.motion.slider_jerk_m_s3 * mm};
  if (speed) {
    v_mm_s = parse_number(opt.base_speed, "--base-speed");
    if (opt.for_s.empty()) {
      // On for ever: long enough to run a slider off the rail, which is shorter than it.
      if (v_mm_s == 0) throw CliError::input("a base speed of 0 never ends the hold; give --for S");
      for_s = m.rail_length_m * mm / std::fabs(v_mm_s);
      until = true;
    } else {
      for_s = parse_number(opt.for_s, "--for");
      if (!(for_s >= 0))
        throw CliError::input("--for must not be negative (is " + num(for_s) + " s)");
    }
    base = lx::BaseMotion<double>{lx::BaseProfile::ConstantVelocity, v_mm_s / mm, for_s, 0, {}};
  } else {
    dist_mm = parse_number(opt.base_move, "--base-move");
    if (!opt.base_limits.empty())
      bl = parse_list(unguard(opt.base_limits), {"V", "A", "J"}, "--base-limits");
    for (int i = 0; i < 3; ++i)
      if (!(bl[i] > 0))
        throw CliError::input("--base-limits: " +
                              std::string(i == 0   ? "V"
                                          : i == 1 ? "A"
                                                   : "J") +
                              " must be greater than 0 (is " + num(bl[i]) + ")");
    base = lx::BaseMotion<double>{
        lx::BaseProfile::Move, 0, 0, dist_mm / mm, {bl[0] / mm, bl[1] / mm, bl[2] / mm}};
  }
  require_within_limits(m, start, "the start configuration (--from)");

  const LxLimits lim = lx::input_limits(m);
  const lx::HoldPlan<double> p =
      lx::plan_hold_pose(m, lx::HoldRequest<double>{start, base}, lim, k_plan_check_step_s);
  if (p.status == Status::InvalidArgument)
    throw CliError::from_status(p.status, "the hold cannot be planned (a value is not finite)");
  const bool early = p.ending.status != Status::Ok;
  if (early && !(p.held_s > 0)) {
    Json d = check_failure_details(p.ending);
    d["held_s"] = 0;
    d["base_duration_s"] = json_number(p.base_duration_s);
    throw CliError::from_status(
        p.ending.status,
        "the pose cannot be held at all: from the start " + ending_reason(p.ending), d);
  }
  if (p.check.status != Status::Ok)
    throw CliError::from_status(p.check.status,
                                "the planned hold fails its check: " + check_failure(p.check),
                                check_failure_details(p.check));
  if (early && !until) {
    Json d = check_failure_details(p.ending);
    d["held_s"] = json_number(p.held_s);
    d["base_duration_s"] = json_number(p.base_duration_s);
    throw CliError::from_status(p.ending.status,
                                "the pose can be held for " + fixed(p.held_s, 3) +
                                    " s of the base's " + fixed(p.base_duration_s, 3) +
                                    " s: then " + ending_reason(p.ending) +
                                    " (--until-limit plans the hold up to there)",
                                d);
  }

  const lx::HoldTrajectory<double>& tr = p.trajectory;
  const lx::Endpoint<double> e0 = lx::forward(m, start);
  double worst_mm = 0, worst_deg = 0;
  const long n = static_cast<long>(std::ceil(tr.duration() / k_plan_check_step_s));
  for (long k = 0; k <= n; ++k) {
    const double t = std::min(k * k_plan_check_step_s, tr.duration());
    const lx::Endpoint<double> e = lx::forward(m, tr.sample(t).q);
    Vec3<double> w = e.p_m;
    w[0] += tr.base.at(t).p;
    worst_mm = std::max(worst_mm, norm(w - e0.p_m) * mm);
    worst_deg = std::max(
        worst_deg, std::fabs(math::wrap_angle(e.heading_rad - e0.heading_rad)) * k_deg_per_rad);
  }
  const std::size_t rows =
      write_plan_csv(opt.plan, m, tr, {"base_mm"}, [&](double t, const lx::Sample<double>&) {
        return std::vector<double>{tr.base.at(t).p * mm};
      });
  lx::Sample<double> end = tr.sample(tr.duration());
  lx::enforce_limits(m, end.q);  // within rounding of a bound: onto it, for the printout
  const double peak = p.peak_slider_speed_m_s * mm, limit = p.slider_speed_limit_m_s * mm;

  Output out;
  Json& j = out.json = json_header("tendril.plan.hold_pose/1", arm);
  j["from"] = lx_config_json(start);
  Json pose = Json::object();
  pose["tip_mm"] = json_array(e0.p_m, mm);
  pose["heading_deg"] = json_number(e0.heading_rad * k_deg_per_rad);
  pose["pitch_deg"] = json_number(e0.pitch_rad * k_deg_per_rad);
  pose["roll_deg"] = json_number(e0.roll_rad * k_deg_per_rad);
  j["pose"] = pose;
  Json bj = Json::object();
  bj["profile"] = speed ? "constant_velocity" : "move";
  if (speed) {
    bj["speed_mm_s"] = json_number(v_mm_s);
    bj["for_s"] = json_number(for_s);
  } else {
    bj["distance_mm"] = json_number(dist_mm);
    bj["limits"] = {{"speed_mm_s", json_number(bl[0])},
                    {"accel_mm_s2", json_number(bl[1])},
                    {"jerk_mm_s3", json_number(bl[2])}};
  }
  bj["duration_s"] = json_number(p.base_duration_s);
  j["base"] = bj;
  j["until_limit"] = until;
  j["held_s"] = json_number(p.held_s);
  j["held_whole_motion"] = !early;
  if (early) {
    Json ej = check_failure_details(p.ending);
    ej["reason"] = ending_reason(p.ending);
    j["ending"] = ej;
  } else {
    j["ending"] = nullptr;
  }
  Json sj = Json::object();
  sj["peak_mm_s"] = json_number(peak);
  sj["limit_mm_s"] = json_number(limit);
  sj["fraction"] = json_number(peak / limit);
  j["slider_speed"] = sj;
  j["to"] = lx_config_json(end.q);
  j["max_tip_deviation_mm"] = json_number(worst_mm);
  j["max_heading_deviation_deg"] = json_number(worst_deg);
  j["duration_s"] = json_number(tr.duration());
  j["peaks"] = peaks_json(p.check, lim);
  j["check"] = check_json(p.check);
  j["csv"] = csv_json(opt.plan, rows);

  char dev[32], adev[32];
  std::snprintf(dev, sizeof dev, "%.1e", worst_mm);
  std::snprintf(adev, sizeof adev, "%.1e", worst_deg);
  Text t;
  t.field("arm", arm.name + " (" + arm.origin + " model)");
  t.field("motion", "hold the tool's pose while the base moves");
  t.field("from", lx_config_text(start));
  t.numbers("tool tip x y z (world)", values(e0.p_m, mm), 3, "mm");
  t.numbers(
      "heading pitch roll",
      {e0.heading_rad * k_deg_per_rad, e0.pitch_rad * k_deg_per_rad, e0.roll_rad * k_deg_per_rad},
      3, "deg");
  if (speed)
    t.field("base", "constant " + num(v_mm_s) + " mm/s along the rail for " + fixed(for_s, 3) +
                        " s" + (opt.for_s.empty() ? " (until a limit)" : ""));
  else
    t.field("base", "S-curve move of " + num(dist_mm) + " mm under " + num(bl[0]) + " mm/s, " +
                        num(bl[1]) + " mm/s^2, " + num(bl[2]) +
                        " mm/s^3: " + fixed(p.base_duration_s, 3) + " s");
  t.field("held", fixed(p.held_s, 6) + " s" +
                      (early ? " of the base's " + fixed(p.base_duration_s, 3) + " s: then " +
                                   ending_reason(p.ending)
                             : std::string(": the whole base motion")));
  t.field("slider speed", "peak " + fixed(peak, 3) + " mm/s of the " + num(limit) +
                              " mm/s limit (" + fixed(100 * peak / limit, 1) + "%)");
  t.field("pose held", "within " + std::string(dev) + " mm and " + adev +
                           " deg in the world at every 1 ms sample");
  t.field("to", lx_config_text(end.q));
  add_peaks_text(t, p.check, lim);
  t.field("check", std::to_string(p.check.samples) + " samples 1 ms apart: within every limit");
  if (rows > 0 && opt.plan.csv != "-")
    t.field("csv", opt.plan.csv + ": " + std::to_string(rows) + " rows at " +
                       num(opt.plan.rate_hz) + " Hz");
  out.text = opt.plan.csv == "-" ? std::string() : t.str();
  return out;
}

}  // namespace tendril::cli
