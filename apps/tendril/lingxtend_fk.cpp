// `tendril fk --arm lingxtend S1 S2 T1 T2 T3 T4`: the tool tip, heading, pitch, roll, the apex C
// and the linkage for slider positions in mm and joint angles in degrees.
#include "error.hpp"
#include "lingxtend_commands.hpp"
#include "lingxtend_input.hpp"
#include "tendril/arms/lingxtend.hpp"
#include "units.hpp"

namespace tendril::cli {

lingxtend::Inputs<double> read_lingxtend_inputs(const lingxtend::Model<double>& m,
                                                const JointInput& in, const std::string& command,
                                                std::vector<std::string>& warnings) {
  const LxInputs q = lx_parse_inputs(in.angles, command);
  const lingxtend::Linkage<double> l = lingxtend::linkage(m, q[0], q[1]);
  if (l.status != Status::Ok) {
    Json d = lx_config_json(q);
    d["gap_mm"] = json_number(l.gap_m * k_mm_per_m);
    d["link_mm"] = json_number(m.link_m * k_mm_per_m);
    throw CliError::from_status(
        Status::OutOfReach,
        "the sliders at " + num(q[0] * k_mm_per_m) + " and " + num(q[1] * k_mm_per_m) +
            " mm are too far apart for the links to close: each would have to span " +
            num(l.spread_m * k_mm_per_m) +
            " mm along the rail, longer than the link d1 = " + num(m.link_m * k_mm_per_m) + " mm",
        d);
  }
  LxInputs c = q;
  const LxViolation v = lingxtend::enforce_limits(m, c);
  if (!v.violated) return q;
  if (!in.no_limits)
    throw CliError::from_status(
        v.constraint == lingxtend::Constraint::Reach ? Status::OutOfReach : Status::JointLimit,
        lx_limit_message(v) +
            "; the arm cannot take this configuration (--no-limits computes it "
            "anyway)",
        lx_limit_details(v));
  warnings.push_back(lx_limit_message(v) +
                     "; computing anyway (--no-limits): the physical arm cannot be there");
  return q;
}

Output run_lingxtend_fk(const JointInput& in, const Arm& arm) {
  const lingxtend::Model<double>& m = arm.lingxtend;
  Output out;
  const LxInputs q = read_lingxtend_inputs(m, in, "fk", out.warnings);
  const lingxtend::Endpoint<double> e = lingxtend::forward(m, q);
  const lingxtend::Linkage<double> l = lingxtend::linkage(m, q[0], q[1]);
  Mat4<double> h{};
  lingxtend::pose(m, q, h);

  Json& j = out.json = json_header("tendril.fk.lingxtend/1", arm);
  j["inputs"] = lx_config_json(q);
  j["within_limits"] = out.warnings.empty();
  j["tip_mm"] = json_array(e.p_m, k_mm_per_m);
  j["heading_deg"] = json_number(e.heading_rad * k_deg_per_rad);
  j["pitch_deg"] = json_number(e.pitch_rad * k_deg_per_rad);
  j["roll_deg"] = json_number(e.roll_rad * k_deg_per_rad);
  j["apex_mm"] = json_array(e.apex_m, k_mm_per_m);
  Json lj = Json::object();
  lj["span_mm"] = json_number(l.span_m * k_mm_per_m);
  lj["gap_mm"] = json_number(l.gap_m * k_mm_per_m);
  lj["spread_mm"] = json_number(l.spread_m * k_mm_per_m);
  lj["rise_mm"] = json_number(l.rise_m * k_mm_per_m);
  lj["elevation_deg"] = json_number(l.elevation_rad * k_deg_per_rad);
  j["linkage"] = lj;
  j["pose_mm"] = pose_json(h);
  j["warnings"] = out.warnings;

  const std::vector<double> v = lx_user_values(q);
  Text t;
  t.field("arm", arm.name + " (" + arm.origin + " model)");
  t.numbers("sliders s1 s2", {v[0], v[1]}, 3, "mm");
  t.numbers("joints theta1..theta4", {v[2], v[3], v[4], v[5]}, 3, "deg");
  if (!out.warnings.empty()) t.field("", "outside the limits (--no-limits)");
  t.numbers("tool tip x y z", values(e.p_m, k_mm_per_m), 3, "mm");
  t.numbers(
      "heading pitch roll",
      {e.heading_rad * k_deg_per_rad, e.pitch_rad * k_deg_per_rad, e.roll_rad * k_deg_per_rad}, 3,
      "deg");
  t.numbers("apex C x y z", values(e.apex_m, k_mm_per_m), 3, "mm");
  t.numbers("span gap (s2 - s1, b)", {l.span_m * k_mm_per_m, l.gap_m * k_mm_per_m}, 3, "mm");
  t.numbers("links: run rise", {l.spread_m * k_mm_per_m, l.rise_m * k_mm_per_m}, 3, "mm");
  t.numbers("links above the rail", {l.elevation_rad * k_deg_per_rad}, 3, "deg");
  t.heading("pose (tool frame in frame A; rotation, translation in mm)");
  pose_text(t, h);
  out.text = t.str();
  return out;
}

}  // namespace tendril::cli
