// `tendril jacobian --arm lingxtend S1 S2 T1 T2 T3 T4 [--velocity VX VY VZ [--angular WX WY WZ]]
// [--force FX FY FZ]`: the 6 x 6 geometric Jacobian of the tool frame, its determinant and the
// four singular configurations (lingxtend.hpp), the input rates for a tool twist (J^-1) checked
// against the motion limits, and the slider forces and joint torques for a force at the tip.
#include <cmath>

#include "error.hpp"
#include "lingxtend_commands.hpp"
#include "lingxtend_input.hpp"
#include "numbers.hpp"
#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_trajectory.hpp"
#include "units.hpp"

namespace tendril::cli {

namespace {

namespace lx = tendril::lingxtend;

// The tolerances of lingxtend::singularity() (its defaults), printed with the report.
constexpr double k_flat_tolerance_deg = 1.0;
constexpr double k_upright_tolerance_mm = 1.0;
constexpr double k_cos_tolerance = 1e-3;

// Rows v (linear, scaled to mm) and w (angular); columns sliders (per m) and joints (per rad).
// In the CLI's units: linear rows mm/mm (sliders) and mm/rad (joints); angular rows rad/mm
// (sliders: always 0) and rad/rad.
double scale(usize r, usize c) {
  const bool linear = r < 3, slider = c < 2;
  if (linear) return slider ? 1.0 : k_mm_per_m;
  return slider ? k_m_per_mm : 1.0;
}

std::string percent(double fraction) {
  return fixed(100.0 * fraction, 1) + "%";
}

[[noreturn]] void fail_singular(const lx::SingularityReport<double>& s, const LxInputs& q) {
  std::string why;
  auto add = [&](bool on, const std::string& what) {
    if (on) why += (why.empty() ? "" : "; ") + what;
  };
  add(s.linkage_flat, "the links are " + num(s.link_elevation_rad * k_deg_per_rad) +
                          " deg above flat (below " + num(k_flat_tolerance_deg) + " deg)");
  add(s.linkage_upright, "the links are upright (run " + num(s.spread_m * k_mm_per_m) +
                             " mm, below " + num(k_upright_tolerance_mm) + " mm)");
  add(s.theta1_across_rail, "link d2 is across the rail (cos theta1 = " + num(s.cos_theta1) +
                                ", below " + num(k_cos_tolerance) + ")");
  add(s.tool_vertical, "the tool is vertical (cos theta3 = " + num(s.cos_theta3) + ", below " +
                           num(k_cos_tolerance) + ")");
  if (why.empty()) why = "J cannot be inverted to working precision";
  Json d = lx_config_json(q);
  d["linkage_flat"] = s.linkage_flat;
  d["linkage_upright"] = s.linkage_upright;
  d["theta1_across_rail"] = s.theta1_across_rail;
  d["tool_vertical"] = s.tool_vertical;
  d["cos_theta1"] = json_number(s.cos_theta1);
  d["cos_theta3"] = json_number(s.cos_theta3);
  throw CliError::from_status(Status::Singular,
                              "the Jacobian is singular at " + lx_config_text(q) + ": " + why +
                                  "; no input rates give an arbitrary tool velocity",
                              d);
}

void add_velocity(Output& out, Text& t, const lx::Model<double>& m, const LxInputs& q,
                  const LingxtendJacobianOptions& opt) {
  const std::vector<double> v =
      parse_numbers(opt.velocity, {"--velocity VX", "--velocity VY", "--velocity VZ"});
  std::vector<double> w = {0, 0, 0};
  if (!opt.angular.empty())
    w = parse_numbers(opt.angular, {"--angular WX", "--angular WY", "--angular WZ"});
  const Vec3<double> v_mm_s{{v[0], v[1], v[2]}}, w_deg_s{{w[0], w[1], w[2]}};
  LxInputs qd{};
  const Status s = lx::input_rates(m, q, k_m_per_mm * v_mm_s, k_rad_per_deg * w_deg_s, qd);
  if (s == Status::Singular) fail_singular(lx::singularity(m, q), q);
  if (s != Status::Ok)
    throw CliError::from_status(s, "the input rates cannot be computed at " + lx_config_text(q));
  const lx::InputLimits<double> lim = lx::input_limits(m);
  std::vector<double> rates, limits, fraction;
  Json over = Json::array();
  bool any = false;
  std::string names;
  for (int i = 0; i < 6; ++i) {
    rates.push_back(lx_to_user(i + 1, qd[i]));
    limits.push_back(lx_to_user(i + 1, lim.speed[i]));
    fraction.push_back(std::fabs(qd[i]) / lim.speed[i]);
    const bool o = fraction.back() > 1;
    over.push_back(o);
    if (o) names += (names.empty() ? "" : ", ") + lx_input_name(i + 1);
    any = any || o;
  }
  Json j = Json::object();
  j["tip_mm_s"] = json_array(v_mm_s);
  j["angular_deg_s"] = json_array(w_deg_s);
  j["slider_mm_s"] = Json::array({json_number(rates[0]), json_number(rates[1])});
  j["joint_deg_s"] = Json::array(
      {json_number(rates[2]), json_number(rates[3]), json_number(rates[4]), json_number(rates[5])});
  j["slider_speed_limit_mm_s"] = json_number(limits[0]);
  j["joint_speed_limit_deg_s"] = json_number(limits[2]);
  Json fr = Json::array();
  for (double f : fraction) fr.push_back(json_number(f));
  j["speed_fraction"] = fr;
  j["over_limit"] = over;
  j["within_limits"] = !any;
  out.json["velocity"] = j;

  t.blank();
  t.numbers("tool tip velocity", values(v_mm_s), 3, "mm/s");
  t.numbers("angular velocity", values(w_deg_s), 3, "deg/s");
  t.numbers("slider rates s1 s2", {rates[0], rates[1]}, 3, "mm/s");
  t.numbers("joint rates theta1..theta4", {rates[2], rates[3], rates[4], rates[5]}, 3, "deg/s");
  t.field("speed limits", fixed(limits[0], 1) + " mm/s per slider, " + fixed(limits[2], 1) +
                              " deg/s per joint (models/lingxtend.yaml, motion)");
  std::vector<std::string> cells;
  for (int i = 0; i < 6; ++i) cells.push_back(percent(fraction[i]) + (fraction[i] > 1 ? "!" : ""));
  t.cells("speed use s1 s2 theta1..4", cells, "of the limit");
  t.field("", any ? "OVER THE LIMIT: " + names : "within the limits");
}

void add_force(Output& out, Text& t, const lx::Model<double>& m, const LxInputs& q,
               const LingxtendJacobianOptions& opt) {
  const std::vector<double> f =
      parse_numbers(opt.force, {"--force FX", "--force FY", "--force FZ"});
  lx::Mat6<double> jac{};
  lx::jacobian(m, q, jac);
  // Virtual work: the effort of input i is the linear column i dotted with the force.
  std::vector<double> effort;
  for (usize c = 0; c < 6; ++c)
    effort.push_back(jac.m[0][c] * f[0] + jac.m[1][c] * f[1] + jac.m[2][c] * f[2]);
  Json j = Json::object();
  j["force_n"] = Json::array({json_number(f[0]), json_number(f[1]), json_number(f[2])});
  j["slider_force_n"] = Json::array({json_number(effort[0]), json_number(effort[1])});
  j["joint_torque_nm"] = Json::array({json_number(effort[2]), json_number(effort[3]),
                                      json_number(effort[4]), json_number(effort[5])});
  out.json["force"] = j;
  t.blank();
  t.numbers("tool tip force fx fy fz", f, 3, "N");
  t.numbers("slider forces s1 s2", {effort[0], effort[1]}, 4, "N");
  t.numbers("joint torques theta1..4", {effort[2], effort[3], effort[4], effort[5]}, 4, "N m");
}

}  // namespace

Output run_lingxtend_jacobian(const JointInput& in, const LingxtendJacobianOptions& opt,
                              const Arm& arm) {
  const lx::Model<double>& m = arm.lingxtend;
  Output out;
  const LxInputs q = read_lingxtend_inputs(m, in, "jacobian", out.warnings);
  lx::Mat6<double> jac{};
  const Status js = lx::jacobian(m, q, jac);
  if (js != Status::Ok)
    throw CliError::from_status(
        js, "the Jacobian is undefined at " + lx_config_text(q) + ": the links lie flat");
  const double det_m = lx::jacobian_determinant(m, q);
  const lx::SingularityReport<double> s = lx::singularity(m, q);

  Json& j = out.json = json_header("tendril.jacobian.lingxtend/1", arm);
  j["inputs"] = lx_config_json(q);
  j["within_limits"] = out.warnings.empty();
  j["jacobian_rows"] = Json::array({"vx", "vy", "vz", "wx", "wy", "wz"});
  j["jacobian_columns"] = Json::array({"s1", "s2", "theta1", "theta2", "theta3", "theta4"});
  j["jacobian_units"] = Json::array({"mm/mm, mm/rad", "rad/mm, rad/rad"});
  Json rows = Json::array();
  for (usize r = 0; r < 6; ++r) {
    Json row = Json::array();
    for (usize c = 0; c < 6; ++c) row.push_back(json_number(jac.m[r][c] * scale(r, c)));
    rows.push_back(row);
  }
  j["jacobian"] = rows;
  j["determinant_mm"] = json_number(det_m * k_mm_per_m);
  j["determinant_m"] = json_number(det_m);
  Json sj = Json::object();
  sj["singular"] = s.singular;
  sj["linkage_flat"] = s.linkage_flat;
  sj["linkage_upright"] = s.linkage_upright;
  sj["theta1_across_rail"] = s.theta1_across_rail;
  sj["tool_vertical"] = s.tool_vertical;
  sj["link_elevation_deg"] = json_number(s.link_elevation_rad * k_deg_per_rad);
  sj["spread_mm"] = json_number(s.spread_m * k_mm_per_m);
  sj["cos_theta1"] = json_number(s.cos_theta1);
  sj["cos_theta3"] = json_number(s.cos_theta3);
  sj["flat_tolerance_deg"] = k_flat_tolerance_deg;
  sj["upright_tolerance_mm"] = k_upright_tolerance_mm;
  sj["cos_tolerance"] = k_cos_tolerance;
  j["singularity"] = sj;

  const std::vector<double> v = lx_user_values(q);
  Text t;
  t.field("arm", arm.name + " (" + arm.origin + " model)");
  t.numbers("sliders s1 s2", {v[0], v[1]}, 3, "mm");
  t.numbers("joints theta1..theta4", {v[2], v[3], v[4], v[5]}, 3, "deg");
  if (!out.warnings.empty()) t.field("", "outside the limits (--no-limits)");
  t.heading("Jacobian d(v, w)/d(s1, s2, theta1..theta4): tool tip velocity, angular velocity");
  t.cells("", {"s1", "s2", "theta1", "theta2", "theta3", "theta4"});
  const char* names[6] = {"  vx", "  vy", "  vz", "  wx", "  wy", "  wz"};
  for (usize r = 0; r < 6; ++r) {
    std::vector<double> row;
    for (usize c = 0; c < 6; ++c) row.push_back(jac.m[r][c] * scale(r, c));
    t.numbers(names[r], row, 4, r < 3 ? "mm/mm, mm/rad" : "rad/mm, rad/rad");
  }
  t.field("determinant", num(det_m * k_mm_per_m) +
                             " mm (closed form d2 w cos(theta1) "
                             "cos(theta3) / (2 H))");
  std::string report;
  auto add = [&](bool on, const char* what) {
    if (on) report += std::string(report.empty() ? "SINGULAR: " : ", ") + what;
  };
  add(s.linkage_flat, "links flat");
  add(s.linkage_upright, "links upright");
  add(s.theta1_across_rail, "link d2 across the rail");
  add(s.tool_vertical, "tool vertical");
  if (report.empty()) report = "none";
  t.field("singularity", report + " (links " + fixed(s.link_elevation_rad * k_deg_per_rad, 3) +
                             " deg above flat, run " + fixed(s.spread_m * k_mm_per_m, 3) +
                             " mm, cos theta1 = " + fixed(s.cos_theta1, 6) +
                             ", cos theta3 = " + fixed(s.cos_theta3, 6) + ")");
  if (!opt.velocity.empty()) add_velocity(out, t, m, q, opt);
  if (!opt.force.empty()) add_force(out, t, m, q, opt);
  j["warnings"] = out.warnings;
  out.text = t.str();
  return out;
}

}  // namespace tendril::cli
